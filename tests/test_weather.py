"""Weather (issue 12): trims in steady wind and steady flight, the air at each body in a
flown mission, gusts arriving with their delay, turbulence from its seed, and every number
a run-time input (no compile). The Dryden engines themselves: tests/test_atmosphere.py (the
1-D record, model dryden_line) and tests/test_dryden_field.py (the field, model dryden)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import EX
from twinlift import Mission, compiled, signals
from twinlift.air import atmosphere
from twinlift.model import system
from twinlift.model.structure import Plant, Structure
from twinlift.flight import trim
from twinlift.air import dryden_field
from twinlift.air import points as air_data
from twinlift.aero.frames import KT
from twinlift.flight.trim_single import trim_single

HOVER = ["mission.segments=[]"]
ANGLES = ("phi_deg", "theta_deg", "theta0_deg", "A1s_deg", "B1s_deg", "theta0TR_deg")


def test_galilean_single_helicopter():
    """Hovering in a 20-kt headwind is flying 20 kt in still air (only the velocity relative
    to the air enters the aerodynamics): attitudes and controls within 0.01 deg."""
    a = trim_single(0.0, wind_kt=20.0, wind_from_deg=0.0)
    b = trim_single(20.0)
    for k in ANGLES:
        assert getattr(a, k) == pytest.approx(getattr(b, k), abs=0.01), k
    # and a crosswind is not a headwind (the check can fail): the helicopter rolls into it
    c = trim_single(0.0, wind_kt=20.0, wind_from_deg=90.0)
    assert abs(c.phi_deg - b.phi_deg) > 0.5


@pytest.fixture(scope="module")
def wind_trims():
    hover = Mission.from_dict({"atmosphere": {"wind": {"speed_kt": 20, "from_deg": 0}}}).trim()
    flying = Mission.from_dict({"trim": {"airspeed_kt": 20, "track_deg": 0}}).trim()
    cross = Mission.from_dict({"atmosphere": {"wind": {"speed_kt": 15, "from_deg": 90}}}).trim()
    still = Mission.from_dict({}).trim()
    return hover, flying, cross, still


def test_galilean_twin_lift(wind_trims):
    """The formation hovering in a 20-kt wind trims like the formation flying 20 kt in still
    air: attitudes and controls within 0.01 deg; the geometry the same."""
    hover, flying, _, still = wind_trims
    assert hover.method == flying.method == "steady"
    np.testing.assert_allclose(np.degrees(hover.attitudes), np.degrees(flying.attitudes), atol=0.01)
    np.testing.assert_allclose(np.degrees(hover.u), np.degrees(flying.u), atol=0.01)
    np.testing.assert_allclose(hover.x[:24] - hover.x[18:21].tolist() * 8, flying.x[:24] - flying.x[18:21].tolist() * 8,
                               atol=1e-6)
    assert np.all(hover.x[24:] == 0) and np.allclose(flying.x[[24, 30, 36, 42]], 20 * KT)
    # ... and not like the hover in still air: the helicopters pitch into the relative wind
    assert np.degrees(hover.attitudes[1] - still.attitudes[1]) < -0.3


def test_trim_in_a_15_kt_crosswind(wind_trims):
    _, _, cross, still = wind_trims
    assert cross.residual < 1e-8 and cross.residual_equations < 1e-8
    assert np.all(cross.T > 0)
    g = cross.geometry()
    # the load trails downwind (toward -y): the drag of the 8 x 8 x 20 ft box at 15 kt is a
    # few hundred pounds against 23,600 lb: an inclination of about 0.3-0.6 deg, 127 ft down
    load_y = cross.x[signals.body_position(4)][1]
    hooks_y = 0.5 * (cross.x[signals.body_position(1)][1] + cross.x[signals.body_position(2)][1])
    assert load_y < hooks_y and 0.2 < g["load_horizontal_offset_ft"] < 3.0
    # the helicopters roll into the wind (from +y): roll more positive than in still air
    assert np.degrees(cross.attitudes[0] - still.attitudes[0]) > 0.3


def test_the_steady_trim_in_still_air_is_the_eq59_trim():
    """Two formulations: the steady-flight solver (free cable angles, parallel cables) at
    zero wind and speed must land on the paper's Eq. 59 trim."""
    from twinlift.model import params
    structure, P = Structure(), params.defaults()
    base = trim.trim(structure, P, 0.0023769)
    steady = trim._trim_steady(structure.plant, P, 0.0023769, (0.0, 0.0, 0.0), -math.pi / 4, None, system.aero_vector(),
                               system.still_air(), np.zeros(3), (0.0, 0.0), base)
    np.testing.assert_allclose(steady.u, base.u, atol=1e-9)
    np.testing.assert_allclose(steady.attitudes, base.attitudes, atol=1e-9)
    np.testing.assert_allclose(steady.T, base.T, rtol=1e-9)


def _air_columns(run):
    return {n: np.vstack([run.series[f"wind_{c}_{n}"] for c in "uvw"]) for n in (1, 2, 3, 4)}


def test_steady_wind_with_shear_in_the_series():
    """The air at each body: the log profile of MIL-F-8785C at each body's own height (the
    load 127 ft below the helicopters meets less wind)."""
    m = Mission.from_yaml(EX / "paper_mission.yaml", [*HOVER, "mission.end_time_s=2",
                                                      "atmosphere.wind={speed_kt: 15, from_deg: 0, shear: log, z0_ft: 2}"])
    run = m.run()
    air = _air_columns(run)
    h = {n: -run.series[f"z{n}"].iloc[0] for n in (1, 4)}
    for n in (1, 4):
        want = 15 * KT * math.log(max(h[n] + (4.0 if n == 1 else 0.0), 3.0) / 2.0) / math.log(20.0 / 2.0)
        # from 0 deg: the air blows toward -x; the helicopter's point is its fuselage
        # reference (a few feet above its c.g.): within 2 % of the profile at the c.g. height
        assert -air[n][0, 0] == pytest.approx(want, rel=0.03), n
    assert -air[4][0, 0] < -air[1][0, 0]


def test_a_gust_arrives_at_each_body_with_its_delay():
    """A gust from the left (from_deg 90: its front moves toward -y at 30 ft/s): each body's
    gust starts when the front reaches it, delayed by (y_ref - y_body) / 30 s... for bodies
    farther along -y, later; the build-up time is length / front speed."""
    m = Mission.from_yaml(EX / "hover_gust.yaml", ["mission.end_time_s=40", "output.figures=false"])
    run = m.run()
    t = run.series["t"].to_numpy()
    air = _air_columns(run)
    y = {n: run.series[f"y{n}"].iloc[0] for n in (1, 2, 3, 4)}
    start = {}
    for n in (1, 2, 3, 4):
        v = air[n][1]                                   # the gust blows toward -y
        k = int(np.argmax(v < -1e-9))
        start[n] = t[k]
        assert np.min(v) == pytest.approx(-15.0, abs=1e-6)   # the amplitude, at full build-up
    for n in (1, 2, 3):  # the load (the reference) meets the front at start_s = 20 s
        expected = 20.0 + (y[4] - y[n]) / 30.0
        assert start[n] == pytest.approx(expected, abs=0.02), n
    assert start[4] == pytest.approx(20.0, abs=0.02)
    assert start[1] < start[4] < start[2]  # helicopter 1 sits upwind (+y), helicopter 2 downwind


def test_turbulence_is_reproducible_from_its_seed_and_matches_the_engine():
    # (the blended heading policy, as the turbulent examples: with Table 3's K_P = 0 on the
    # headings a seed may turn a helicopter past the 30-deg monitor within 5 s)
    sets = [*HOVER, "mission.end_time_s=5", "atmosphere.wind.speed_kt=10", "mission.heading={policy: blended}",
            "atmosphere.turbulence={intensity: moderate, seed: 3}"]
    a = Mission.from_yaml(EX / "paper_mission.yaml", sets).run()
    b = Mission.from_yaml(EX / "paper_mission.yaml", sets).run()
    c = Mission.from_yaml(EX / "paper_mission.yaml", [*sets[:-1], "atmosphere.turbulence={intensity: moderate, seed: 4}"]).run()
    wa, wb, wc = (np.vstack(list(_air_columns(r).values())) for r in (a, b, c))
    np.testing.assert_array_equal(wa, wb)
    assert np.abs(wa - wc).max() > 0.5
    # the moderate Dryden intensity at the rotors' height: sigma_w = 0.1 W20 = 5.06 ft/s
    p = atmosphere.dryden_parameters(150.0, 30 * KT)
    assert p.sigma_w == pytest.approx(5.06, abs=0.01)


def _turbulence(setup, t):
    """(N, 12, 3) turbulence (plant air minus the mean wind the controller is given)."""
    a = setup.air(t)
    return (a[signals.AIR.slice("plant")] - a[signals.AIR.slice("controller")]).T.reshape(t.size, -1, 3)


def test_each_body_samples_the_field_and_the_line_model_one_record():
    """model dryden (the default): the air of every point is the field's at its nominal
    position (the engine, twinlift.air.dryden_field, fed the provider's positions, gives the same
    numbers), so the two helicopters, side by side across a wind from 135 deg, meet different
    gusts. model dryden_line: every point reads one 1-D record along the formation's path at
    its offset along the wind, so the helicopters (1.3 ft apart along it) meet the same
    turbulence, delayed by 0.04 s (the earlier model, kept to reproduce earlier results)."""
    sets = [*HOVER, "mission.end_time_s=2", "atmosphere.wind={speed_kt: 10, from_deg: 135}",
            "atmosphere.turbulence={intensity: moderate, seed: 3}"]
    m = Mission.from_yaml(EX / "paper_mission.yaml", sets)
    setup = m.prepare()
    t = np.arange(setup.n_steps + 1) * setup.dt
    turb = _turbulence(setup, t)
    cfg = m.config
    ft = dryden_field.FormationTurbulence(t, setup.air._points, air_data.field_groups(), air_data.field_spec(cfg),
                                          air_data.spec(cfg))
    np.testing.assert_allclose(turb, ft.at(t, setup.air._points(t)), atol=1e-9)
    i1, i2 = signals.AIR_POINTS.index("mr_1"), signals.AIR_POINTS.index("mr_2")
    assert np.abs(turb[:, i1] - turb[:, i2]).max() > 0.5
    heights = {g["name"]: g["height_ft"] for g in setup.air.field.groups}
    assert heights["helicopters"] > heights["bar"] > heights["load"]
    line = Mission.from_yaml(EX / "paper_mission.yaml", [*sets, "atmosphere.turbulence.model=dryden_line"]).prepare()
    assert line.air.field is None
    tl = _turbulence(line, t)
    assert np.abs(tl[:, i1]).max() > 0.5
    for c in range(3):
        assert np.corrcoef(tl[:, i1, c], tl[:, i2, c])[0, 1] > 0.99


@pytest.mark.parametrize("item", ["system.aero.load.C_x=1.234", "system.aero.uh60.mr_lift_slope=5.9",
                                  "atmosphere.wind={speed_kt: 7.3, from_deg: 33}",
                                  "atmosphere.turbulence={intensity: light, seed: 99}", "m4=777"])
def test_no_number_recompiles(item):
    """A coefficient, the wind, the seed or a mass are inputs of the compiled step: a run
    with a value never used before compiles nothing (the compile log records no miss)."""
    Mission.from_yaml(EX / "paper_mission.yaml", [*HOVER, "mission.end_time_s=1"]).prepare()  # warm
    before = len(compiled.LOG.misses)
    run = Mission.from_yaml(EX / "paper_mission.yaml", [*HOVER, "mission.end_time_s=1", item]).run()
    assert run.complete and len(compiled.LOG.misses) == before


def test_the_controller_knows_the_mean_wind_only():
    sets = [*HOVER, "mission.end_time_s=1", "atmosphere.wind.speed_kt=12", "atmosphere.gusts=[{start_s: 0, "
            "length_ft: 50, amplitude_fps: 5, front_speed_fps: 100}]"]
    setup = Mission.from_yaml(EX / "paper_mission.yaml", sets).prepare()
    t = np.arange(80) * setup.dt
    air = setup.air(t)
    plant, model_air = air[signals.AIR.slice("plant")], air[signals.AIR.slice("controller")]
    assert np.abs(model_air[:, -1] - model_air[:, 0]).max() < 1e-9          # steady: the mean wind
    assert np.abs(plant[:, -1] - model_air[:, -1]).max() > 4.0               # + the gust
    none = Mission.from_yaml(EX / "paper_mission.yaml", [*sets, "atmosphere.controller_knows=none"]).prepare()
    assert np.all(none.air(t)[signals.AIR.slice("controller")] == 0)


@pytest.mark.slow
@pytest.mark.parametrize("example", ["paper_mission_crosswind.yaml", "hover_turbulence.yaml", "hover_gust.yaml"])
def test_the_disturbed_examples_fly(example):
    run = Mission.from_yaml(EX / example).run()
    assert run.complete, run.summary.get("stopped")
    m = run.summary["metrics"]
    assert m["wind_peak_fps"] > 10
    assert run.summary["mission"]["atmosphere"] == "disturbed"
    if example == "paper_mission_crosswind.yaml":
        assert m["final_position_error_ft"] < 2 and m["cross_track_peak_ft"] < 10
    assert m["load_swing_peak_ft"] > 0.5  # the air moves the load


# ------------------------------------------ the UH-60 model options: structure, not numbers

def _option(a, name, value):
    a = np.array(a, float)
    a[system.AERO.names.index(name)] = value
    return a


def test_a_plant_folds_its_model_options_and_gives_the_general_plants_values():
    """The model options (uh60.MODEL_OPTIONS) choose between equations; a plant folds its own
    values (structure.Plant.of). Second formulation: the general plant, with every option a
    run-time input, at the same data: the same rotor state and wrench, for the defaults and
    with each option flipped (mr_kappa 1.15, so that kappa_in_inflow matters)."""
    from twinlift.aero import uh60
    m = Mission.from_yaml(EX / "paper_mission.yaml")
    tr = m.trim()
    rng = np.random.default_rng(5)
    general = system.functions(Plant("inelastic"))
    base = _option(system.aero_vector(), "mr_kappa", 1.15)
    for flip in (None, *uh60.MODEL_OPTIONS):
        a = base if flip is None else _option(base, flip, 1.0 - base[system.AERO.names.index(flip)])
        plant = Plant.of("inelastic", a)
        assert plant.options is not None and dict(plant.options) == {
            n: a[system.AERO.names.index(n)] for n in uh60.MODEL_OPTIONS}
        f = system.functions(plant)
        for _ in range(2):
            x = tr.x + rng.normal(0, 0.02, tr.x.size) * np.r_[np.ones(24), 20 * np.ones(24)]
            u = tr.u + rng.normal(0, 0.01, 8)
            air = rng.normal(0, 5, signals.NAIR)
            z = np.array(general["rotor_state"](x, u, a, m.rho, air)).ravel()
            np.testing.assert_allclose(np.array(f["rotor_state"](x, u, a, m.rho, air)).ravel(), z,
                                       rtol=1e-12, atol=1e-12, err_msg=str(flip))
            for g, h in zip(general["wrench"](x, u, z, a, m.rho, air), f["wrench"](x, u, z, a, m.rho, air)):
                np.testing.assert_allclose(np.array(h), np.array(g), rtol=1e-12, atol=1e-9, err_msg=str(flip))


def test_a_model_option_is_in_the_plants_key_a_coefficient_is_not():
    a = system.aero_vector()
    key = Plant.of("inelastic", a).key()
    assert Plant.of("inelastic", _option(a, "mr_lift_slope", 6.1)).key() == key
    assert Plant.of("inelastic", _option(a, "tail_wake_model", 1.0)).key() != key
    assert Plant("inelastic").key() == "cables=inelastic"   # the general plant: options as inputs


def test_a_flight_refuses_data_with_other_model_options_than_its_compiled_plant():
    """The compiled step ignores the option entries of its data vectors: a setup whose data
    disagree with its plant would fly other equations than it says, so fly() refuses it."""
    from twinlift.flight import mission as mission_mod
    setup = Mission.from_yaml(EX / "paper_mission.yaml", [*HOVER, "mission.end_time_s=1"]).prepare()
    setup.plant_aero = _option(setup.plant_aero, "tail_wake_model", 1.0)
    with pytest.raises(ValueError, match="tail_wake_model = 1 .the plant's: 0."):
        mission_mod.fly(setup)
