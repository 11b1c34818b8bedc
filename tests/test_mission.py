"""Missions end to end through the Python API and the CLI: the paper's mission, the result
files, the two paths and the schemes, the other examples, and mild model uncertainty."""

import json
import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from conftest import BIN, EX
from twinlift import ConfigError, Mission, TrimError
from twinlift.flight import fly, mission, simulate
from twinlift.io import results
from twinlift.cli import sim
from twinlift.cli import trim as trim_cli


def fly_cli(tmp_path_factory, example, *sets, name=None):
    out = tmp_path_factory.mktemp(name or str(example).replace(".yaml", ""))
    args = [str(EX / example), "--out", str(out), "--quiet", "--overwrite"]
    for s in sets:
        args += ["--set", s]
    code = sim.main(args)
    return code, out


# ---------------------------------------------------------------- the Python API

def test_api_mission_run_and_run_object(paper_run):
    run = paper_run
    assert run.complete and run.failure is None and run.raise_for_failure() is run
    df = run.series
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(results.columns())
    assert df.attrs["units"]["x4"] == "ft" and df.attrs["units"]["theta1"] == "deg"
    assert len(df) == 8961 and df["t"].iloc[1] == pytest.approx(0.0125)  # 112 s at 0.0125 s, both ends
    assert df["t"].iloc[-1] == pytest.approx(112.0)  # the series ends with the state at t_end
    assert run.summary["complete"] and run.summary["steps"] == 8960
    prov = run.summary["provenance"]
    assert prov["casadi"] and prov["twinlift"] and prov["mission"]["mission"]["end_time_s"] == 112.0
    figs = run.figures()
    assert sorted(figs) == sorted(f"fig{n:02d}_{s}" for n, s in [(5, "load_x"), (6, "load_y"), (7, "load_height"),
                                                                  (8, "roll"), (9, "pitch"), (10, "yaw"),
                                                                  (11, "tensions"), (12, "load_aero")])
    assert "Fig. 5" in figs["fig05_load_x"].axes[0].get_title()


def test_with_overrides_is_validated_and_new(paper_mission):
    m2 = paper_mission.with_overrides({"m4": 850, "mission.integrator": "rk4"})
    assert m2.parameters["m4"] == 850.0 and m2.config.mission.integrator == "rk4"
    assert paper_mission.parameters["m4"] == pytest.approx(734.59)  # the original is unchanged
    with pytest.raises(ConfigError) as err:
        paper_mission.with_overrides({"mission.integrator": "euler"})
    assert str(err.value) == ("examples/paper_mission.yaml (with_overrides({'mission.integrator': 'euler'})): "
                              "mission.integrator: expected one of 'paper' or 'rk4', got 'euler'").replace(
        "examples/paper_mission.yaml", str(EX / "paper_mission.yaml"))
    with pytest.raises(ConfigError, match="unknown name 'm5'"):
        paper_mission.with_overrides({"m5": 1})
    m3 = Mission.from_dict({"mission": {"end_time_s": 1}}, overrides=["m4=800"])
    assert m3.parameters["m4"] == 800 and m3.config.mission.end_time_s == 1


def test_trim_object(paper_mission):
    tr = paper_mission.trim()
    d = tr.to_dict()
    assert len(d["helicopters"]) == 2 and d["residual"] < 1e-9 and d["method"] == "eq59"
    np.testing.assert_allclose(d["tensions_lb"], [12300, 12300, 16711.5, 16711.5], rtol=1e-4)


def test_save_writes_every_file_and_refuses_a_used_folder(paper_run, tmp_path):
    paths = paper_run.save(tmp_path / "r", formats=("csv", "parquet"), figure_format="svg")
    names = sorted(p.name for p in paths)
    assert "timeseries.parquet" in names and "fig05_load_x.svg" in names and names[-1] == "trim.json"
    pq = results.read_series(tmp_path / "r")
    csv = pd.read_csv(tmp_path / "r" / "timeseries.csv")
    np.testing.assert_array_equal(pq.to_numpy(), csv.to_numpy())  # the same numbers in both
    import pyarrow.parquet as pqm
    field = pqm.read_schema(tmp_path / "r" / "timeseries.parquet").field("T1")
    assert field.metadata[b"unit"] == b"lb"
    assert pd.read_parquet(tmp_path / "r" / "timeseries.parquet").attrs["units"] == paper_run.series.attrs["units"]
    with pytest.raises(ConfigError, match="exists and is not empty"):
        paper_run.save(tmp_path / "r")
    assert (tmp_path / "r" / "fig05_load_x.svg").read_text().startswith("<?xml")


def test_the_units_survive_pandas_read_parquet(tmp_path):
    """pandas' own reader gives the units in .attrs["units"] (pandas keeps attrs in the
    schema's PANDAS_ATTRS entry), the same as each field's metadata and column_units(); the
    other schema metadata stays."""
    import json

    import pyarrow.parquet as pqm
    cols = list(results.columns())
    path = results.write_parquet(tmp_path / "s.parquet", np.arange(3.0 * len(cols)).reshape(3, len(cols)),
                                 metadata={"twinlift": {"complete": True}})
    df = pd.read_parquet(path)
    assert list(df.columns) == cols and df.attrs["units"] == results.column_units()
    assert df.attrs["units"]["T1"] == "lb" and df.attrs["units"]["t"] == "s"
    schema = pqm.read_schema(path)
    assert {n: schema.field(n).metadata[b"unit"].decode() for n in cols} == df.attrs["units"]
    assert json.loads(schema.metadata[b"twinlift"]) == {"complete": True}


def test_python_api_example_runs(tmp_path):
    r = subprocess.run([sys.executable, str(EX / "python_api.py"), "--out", str(tmp_path / "api")],
                       cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "load mass" in r.stdout and "tracking_overshoot" in r.stdout
    assert (tmp_path / "api" / "load_x.png").stat().st_size > 10000


# ---------------------------------------------------------------- the paper's mission by the CLI

@pytest.fixture(scope="module")
def paper_cli(tmp_path_factory):
    code, out = fly_cli(tmp_path_factory, "paper_mission.yaml")
    return code, out, json.loads((out / "summary.json").read_text())


def test_paper_mission_by_the_cli_holds_the_papers_claims(paper_cli):
    code, out, card = paper_cli
    assert code == 0 and card["complete"]
    c = card["paper_claims"]
    # every claim of the paper's text holds on its own 112-s mission, but the one about
    # steady state, which that mission does not reach (examples/paper_mission_hold.yaml)
    assert {k for k, v in c.items() if v["status"] != "holds"} == {"lateral_deviation_vanishes"}
    assert c["lateral_deviation_vanishes"]["status"] == "not reached"
    # the figures the paper quotes
    assert 24.7 <= c["peak_load_speed"]["value"] <= 27.3
    assert c["tension_difference_bound"]["value"] < 1100


def test_paper_mission_tensions_behave_as_the_paper_says(paper_run):
    """Fig. 11's text: T1 - T2 and T3 - T4 positive while accelerating forward, negative
    while decelerating; T1 + T2 and T3 + T4 close to their initial values meanwhile (an
    independent reading of the claims the scorecard scores)."""
    d = paper_run.series
    t = d["t"].to_numpy()
    acc = (t > 15) & (t < 50)
    dec = (t > 62) & (t < 97)
    dT12, dT34 = (d["T1"] - d["T2"]).to_numpy(), (d["T3"] - d["T4"]).to_numpy()
    assert dT12[acc].mean() > 100 and dT12[dec].mean() < -100
    assert dT34[acc].mean() > 100 and dT34[dec].mean() < -100
    move = (t > 15) & (t < 97)
    s12 = (d["T1"] + d["T2"]).to_numpy()
    assert np.abs(s12[move] - s12[0]).max() < 0.02 * s12[0]


def test_result_files_columns_and_units(paper_cli):
    _, out, card = paper_cli
    names = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    assert names == sorted(card["files"])
    header = (out / "timeseries.csv").read_text().split("\n", 1)[0].split(",")
    want = (["t"] + [f"{v}{n}" for n in (1, 2, 3, 4) for v in ("x", "y", "z", "phi", "theta", "psi")]
            + [f"{v}{n}" for n in (1, 2, 3, 4) for v in ("xd", "yd", "zd", "p", "q", "r")]
            + ["T1", "T2", "T3", "T4"]
            + [f"{c}_{i}" for i in (1, 2) for c in ("theta0", "A1s", "B1s", "theta0TR")]
            + ["xbar_c", "ybar_c", "z4_c"])
    assert header[:len(want)] == want and header == list(results.columns())
    d = results.read_csv(out / "timeseries.csv")
    trim = json.loads((out / "trim.json").read_text())
    h1 = trim["helicopters"][0]
    # angles in degrees, at t = 0 equal to the trim's
    assert d["theta1"][0] == pytest.approx(h1["theta_deg"], abs=1e-9)
    assert d["phi1"][0] == pytest.approx(h1["phi_deg"], abs=1e-9)
    assert d["theta0_1"][0] == pytest.approx(h1["theta0_deg"], abs=1e-9)
    np.testing.assert_allclose([d[f"T{i}"][0] for i in (1, 2, 3, 4)], trim["tensions_lb"], rtol=1e-9)
    # z down inside and in the files: the lift makes z4 negative; 112 s at 0.0125 s
    assert d["z4"].min() < -24.9 and d["z4_c"].min() == pytest.approx(-25.0)
    assert d["t"].size == 8961 and d["t"][1] - d["t"][0] == pytest.approx(0.0125)
    # rates in deg/s: q1 integrates to theta1 (trapezoid over the first 10 s)
    k = d["t"] <= 10.0
    assert np.trapezoid(d["q1"][k], d["t"][k]) == pytest.approx(d["theta1"][k][-1] - d["theta1"][0], abs=0.05)
    # full precision: the CSV value round-trips the float
    text = (out / "timeseries.csv").read_text().split("\n")[5].split(",")
    assert float(text[1]) == d["x1"][4] and len(text[1]) > 8
    for f in ("fig05_load_x.png", "fig08_roll.png", "fig11_tensions.png", "fig12_load_aero.png"):
        assert (out / f).stat().st_size > 10000
    # power of the loaded hover: about 3,500 hp per helicopter by the model's own rotor (issue 13)
    assert 3000 < d["P_mr_1"][0] + d["P_tr_1"][0] < 4000
    # still air: the wind columns are zero
    assert all(np.all(d[f"wind_{c}_{n}"] == 0) for c in "uvw" for n in (1, 2, 3, 4))


def test_trim_json_is_twinlift_trim_json(paper_cli, capsys):
    _, out, _ = paper_cli
    assert trim_cli.main([str(EX / "paper_mission.yaml"), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    saved = json.loads((out / "trim.json").read_text())
    assert printed.keys() == saved.keys()
    for a, b in zip(printed["helicopters"], saved["helicopters"]):
        for key in a:
            assert a[key] == pytest.approx(b[key], abs=1e-9)


def test_twinlift_trim_refuses_controls_beyond_limits(capsys):
    """issue 10: `twinlift-trim ... --set m4=3000` must exit 3 naming the controls beyond
    their limits (it printed a 39 deg collective and exited 0)."""
    assert trim_cli.main([str(EX / "paper_mission.yaml"), "--set", "m4=3000"]) == 3
    err = capsys.readouterr().err
    assert "the trim needs controls outside the limits" in err
    assert "theta01 = " in err and "(limits 13, 29)" in err and "theta0TR1 = " in err
    with pytest.raises(TrimError):
        Mission.from_yaml(EX / "paper_mission.yaml", {"m4": 3000}).trim()
    # --ignore-limits reports the same trim instead (the 39.2-deg collective, 50.3-deg tail rotor)
    assert trim_cli.main([str(EX / "paper_mission.yaml"), "--set", "m4=3000", "--ignore-limits", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["helicopters"][0]["theta0_deg"] == pytest.approx(39.23, abs=0.01)
    assert d["helicopters"][0]["theta0TR_deg"] == pytest.approx(50.26, abs=0.01)


# ---------------------------------------------------------------- paths and schemes

def test_fused_and_step_by_step_paths_agree(lift_mission):
    setup = lift_mission.prepare()
    a = fly.fly(setup, path="fused")
    b = fly.fly(setup, path="steps")
    assert a.complete and b.complete and a.steps == b.steps == 800
    np.testing.assert_allclose(a.data, b.data, rtol=0, atol=1e-9)


@pytest.mark.parametrize("sets", [{}, {"system.aero.uh60.mr_delta3_deg": 10.0, "system.aero.uh60.mr_tip_loss": 0.99,
                                       "system.aero.uh60.tr_kappa": 1.2, "m4": 650}])
def test_the_compiled_step_computes_its_run_constants_from_the_runs_data(lift_mission, sets):
    """The compiled step takes what depends on the data alone as an input h, computed once
    per chunk (simulate.hoist, Stepper.par): against the step as built, nothing hoisted, in
    CasADi's VM, for the mission's data and for other data in the hoisted coefficients
    (pitch-flap coupling, which is in the closed-form flapping's coefficients only; tip
    loss; kappa; another load mass). Stale or misplaced run constants would change the flight."""
    setup = lift_mission.with_overrides({**sets, "mission.end_time_s": 6.0}).prepare()
    assert setup.stepper.par is not None and setup.stepper.par.size1_out(0) > 500
    vm = mission.Setup(**{**setup.__dict__, "stepper": simulate.Stepper(setup.structure, jit=False)})
    assert vm.stepper.par is None
    a, b = fly.fly(setup), fly.fly(vm)
    assert a.complete and b.complete and a.steps == b.steps == 480
    np.testing.assert_allclose(a.data, b.data, rtol=0, atol=1e-8)
    if sets:  # the data reach the flight: not the mission's own
        base = fly.fly(lift_mission.with_overrides({"mission.end_time_s": 6.0}).prepare())
        assert np.abs(base.data - a.data).max() > 1e-3


def test_shortened_mission_tracks_the_lift(lift_mission):
    run = lift_mission.run()
    s = run.series
    assert np.abs(s["y_z4"] - s["yc_z4"]).max() < 0.1
    assert -s["z4"].iloc[-1] == pytest.approx(25.0, abs=0.1)
    assert np.abs(s["y_dx"] - s["yc_dx"]).max() < 0.05


@pytest.mark.slow
def test_schemes_and_plants_agree_on_a_short_mission(lift_mission):
    """The paper's scheme against RK4, and the lagged rotor state (Eq. 41) against the
    physical one (Eq. 39): the same 10-s lift. Tolerances: measured 0.003 ft and 0.018 deg
    (RK4, the larger), with a margin of 3 (the schemes' errors are O(dt^2) of the same size)."""
    runs = {name: lift_mission.with_overrides(sets).run().series
            for name, sets in {"paper": {}, "rk4": {"mission.integrator": "rk4"},
                               "physical": {"mission.plant_flapping": "physical"}}.items()}
    for other in ("rk4", "physical"):
        assert np.abs(runs[other]["z4"] - runs["paper"]["z4"]).max() < 0.01
        assert np.abs(runs[other]["theta1"] - runs["paper"]["theta1"]).max() < 0.06
    # ... but they are different computations
    assert np.abs(runs["rk4"]["theta1"] - runs["paper"]["theta1"]).max() > 1e-8


@pytest.mark.slow
def test_frozen_rotor_design_is_unstable(lift_mission):
    """The paper's Eq. 41 read literally in the controller (S at frozen flapping) diverges
    within seconds (docs/controller.md); the run stops."""
    run = lift_mission.with_overrides({"mission.controller_rotor": "frozen"}).run()
    assert not run.complete and run.failure.time_s < 10
    with pytest.raises(type(run.failure)):
        run.raise_for_failure()


# ---------------------------------------------------------------- the other examples

@pytest.mark.slow
@pytest.mark.parametrize("example", ["sideways_move.yaml", "diagonal_hold.yaml", "paper_mission_hold.yaml"])
def test_other_examples_fly(example):
    run = Mission.from_yaml(EX / example).run()
    c, k = run.summary["paper_claims"], run.summary["checks"]
    assert run.complete
    assert k["final_position_error"]["status"] == "holds"
    assert c["controls_within_limits"]["status"] == "holds" and c["vertical_tracking"]["status"] == "holds"
    assert c["tracking_overshoot"]["status"] == "holds" and c["attitudes"]["status"] == "holds"
    assert c["lateral_deviation_vanishes"]["status"] == "holds"
    d = run.series
    if example.startswith("sideways"):
        # the load went 500 ft to the right and the helicopters kept their heading
        assert d["y4"].iloc[-1] == pytest.approx(500.0, abs=1.0) and abs(d["x4"].iloc[-1]) < 1.0
        assert np.abs(d["psi1"]).max() < 5
        # the documented miss (docs/mission.md): the lateral deviation of the sideways move
        # peaks just above 1 % of the 500-ft move
        assert c["lateral_deviation"]["status"] == "fails"
        assert 5.0 < c["lateral_deviation"]["value"] < 6.0
    elif example.startswith("diagonal"):
        assert d["x4"].iloc[-1] == pytest.approx(300.0, abs=1.0) and d["y4"].iloc[-1] == pytest.approx(300.0, abs=1.0)
        # the figure the example's comment quotes (698 lb measured; +-100 lb)
        assert 600.0 < (d["T1"] - d["T2"]).abs().max() < 800.0
    else:
        assert c["lateral_deviation_vanishes"]["value"] < 1.0



def _flies_as_the_paper_mission(example, paper_run, figures):
    """Fly an example of the paper's mission: complete, the same claim statuses as the paper's
    mission with the defaults, and the claim figures the docs quote (within 2 %); the run."""
    run = Mission.from_yaml(EX / example).run()
    c, c0 = run.summary["paper_claims"], paper_run.summary["paper_claims"]
    assert run.complete
    assert {k: v["status"] for k, v in c.items()} == {k: v["status"] for k, v in c0.items()}
    for key, value in figures.items():
        assert c[key]["value"] == pytest.approx(value, rel=0.02), key
    return run


@pytest.mark.slow
def test_the_table4_model_flies_the_papers_mission_as_the_default_does(paper_run):
    """examples/paper_mission_table4_model.yaml (the UH-60 options that meet TM-85890 Table 4,
    docs/uh60.md 11.9): the paper's mission holds the same claims as with the default model,
    with the figures the docs quote (overshoot 13.4 ft, lateral deviation 3.64 ft, smallest
    control margin 0.495 deg, peak tension difference 880 lb), and it is another plant: the
    helicopters' pitch attitudes differ during the 26-kt move."""
    run = _flies_as_the_paper_mission("paper_mission_table4_model.yaml", paper_run, {
        "tracking_overshoot": 13.4, "lateral_deviation": 3.64, "controls_within_limits": 0.495,
        "tension_difference_bound": 880.0})
    d, d0 = run.series, paper_run.series
    assert (d["theta1"] - d0["theta1"]).abs().max() > 0.1  # measured 0.27 deg (roll 0.50)


@pytest.mark.slow
def test_the_dynamic_rotor_example_flies_the_papers_mission(paper_run):
    """examples/paper_mission_dynamic_rotor.yaml: against the dynamic rotor (Pitt-Peters with its
    moment forcing), with the pitch attitudes' K_D at 20 /s, the paper's mission holds the same
    claims as the quasi-steady plant with Table 3's gains (14 of 15), with the figures of
    docs/uh60.md 11.7; with Table 3's gains it stops before the move's middle (test above and
    docs)."""
    _flies_as_the_paper_mission("paper_mission_dynamic_rotor.yaml", paper_run, {
        "tracking_overshoot": 13.4, "lateral_deviation": 3.64, "attitudes": 7.05, "controls_within_limits": 0.494,
        "tension_difference_bound": 884.0})


@pytest.mark.slow
def test_elastic_cables_example_flies():
    run = Mission.from_yaml(EX / "elastic_cables.yaml").run()
    assert run.complete, run.summary.get("stopped")
    assert run.summary["checks"]["final_position_error"]["status"] == "holds"
    assert run.summary["paper_claims"]["vertical_tracking"]["status"] == "holds"
    d = run.series
    assert d["T1"].min() > 0 and d["T3"].min() > 0  # taut throughout


@pytest.mark.slow
def test_load_mass_uncertainty_bounded():
    """The controller's model believes the load 10 % heavier: errors stay bounded (the
    paper's claim of tolerance to mild uncertainty). Tolerances: the measured values
    (height 1.3 ft, final 1.3 ft) with a margin."""
    run = Mission.from_yaml(EX / "load_mass_uncertainty.yaml").run()
    m = run.summary["metrics"]
    assert run.complete
    assert m["height_error_max_ft"] < 2.0        # nominal: 0.04 ft
    assert m["final_position_error_ft"] < 2.0    # nominal: 0.8 ft
    assert m["yaw_peak_deg"] < 5.0               # a heading error, with the heading stiffness
    assert m["saturated_steps"] == 0
    assert m["T1_minus_T2_peak_lb"] < 1100


def test_console_scripts_have_versions():
    for prog in ("twinlift-sim", "twinlift-trim"):
        r = subprocess.run([str(BIN / prog), "--version"], capture_output=True, text=True)
        assert r.returncode == 0 and "twinlift" in r.stdout and "CasADi" in r.stdout


@pytest.mark.parametrize("n,kind", [(8961, "noise"), (8961, "ties"), (100003, "sine"), (20000, "flat"),
                                    (20000, "nan")])
def test_figure_envelope_keeps_each_buckets_first_last_min_and_max(n, kind):
    """plots.envelope (vectorized) against its definition written as a loop over the buckets:
    the first, the first minimum, the first maximum and the last sample of each, in time order."""
    from twinlift.io import plots
    rng = np.random.default_rng(3)
    t = np.arange(n) * 0.0125
    y = {"noise": rng.standard_normal(n), "ties": np.round(rng.standard_normal(n), 1), "sine": np.sin(t),
         "flat": np.zeros(n), "nan": np.where(np.arange(n) % 997 == 5, np.nan, np.cos(t))}[kind]
    buckets = 1500
    edges = np.linspace(0, n, buckets + 1).astype(int)
    want = []
    for a, b in zip(edges[:-1], edges[1:]):
        want += sorted({a, a + int(np.argmin(y[a:b])), a + int(np.argmax(y[a:b])), b - 1})
    tt, yy = plots.envelope(t, y, buckets)
    np.testing.assert_array_equal(tt, t[want])
    np.testing.assert_array_equal(yy, y[want])
    assert plots.envelope(t[:100], y[:100])[0] is not None and len(plots.envelope(t[:100], y[:100])[0]) == 100


# ---------------------------------------------------------------- the dynamic rotor (issue 17)

def test_the_dynamic_rotor_plant_starts_at_rest_in_the_trim():
    """system.rotor_model: dynamic carries each main rotor's Pitt-Peters inflow and tip-path
    plane in the step (signals.ROTOR_STATES); the run starts with them at rest
    (system rotor_rest), so a hover hold stays at the trim to rounding for its first seconds
    (its closed loop is unstable, test below: rounding errors grow at 0.54/s). The quasi-steady
    plant carries them as zeros, unchanged."""
    for rm in ("dynamic", "quasi_steady"):
        m = Mission.from_yaml(EX / "paper_mission.yaml", [f"system.rotor_model={rm}", "mission.segments=[]",
                                                          "mission.end_time_s=2"])
        setup = m.prepare(jit=False)
        assert setup.structure.plant.dynamic == (rm == "dynamic")
        flight = fly.fly(setup)
        assert flight.complete
        cols = list(results.columns())
        for c in ("phi1", "theta1", "phi2", "theta2", "x4", "y4", "z4"):
            k = cols.index(c)
            assert np.abs(flight.data[:, k] - flight.data[0, k]).max() < 1e-9, (rm, c)
    from twinlift import signals
    s0 = simulate.carried_state(setup.structure, setup.trim.x, setup.trim.u, setup.plant_aero, setup.rho)
    assert not np.any(s0[signals.CARRIED.slice("r")])
    dyn = setup.structure.replace(rotor_model="dynamic")
    s1 = simulate.carried_state(dyn, setup.trim.x, setup.trim.u, setup.plant_aero, setup.rho)
    r = signals.CARRIED.unpack(s1)["r"]
    # momentum theory: lambda_0 grows as sqrt(T), from 0.0538 at 16,400 lb (docs/uh60.md 11.7) to the
    # loaded hover's thrust, about 16,400 + 12,300 lb (paper Table 2's cable force)
    assert r[0] == pytest.approx(0.0538 * math.sqrt(28700 / 16400), rel=0.03) and r[5] == pytest.approx(r[0], rel=1e-6)


@pytest.mark.slow
def test_the_paper_controller_is_unstable_against_the_dynamic_rotor_at_hover():
    """The finding of docs/uh60.md 11.7, pinned: the closed-loop step linearized at the paper's
    hover (twinlift.linear.linearize_step) has no unstable root with the quasi-steady plant,
    and with the dynamic rotor a pair near 2.85 rad/s with real part about +0.54/s (the pitch
    rates and horizontal velocities of both helicopters; +0.55 /s at 2.82 rad/s with the moment
    forcing of the inflow): the controller's exact inversion of the quasi-steady rotor does not
    tolerate the UH-60A's rotor lags (the loaded hover's flapping-inflow root -7.1 /s)."""
    from twinlift import linear
    worst = {}
    for rm in ("quasi_steady", "dynamic"):
        setup = Mission.from_yaml(EX / "paper_mission.yaml", [f"system.rotor_model={rm}"]).prepare(jit=False)
        lin = linear.linearize_step(setup)
        s = np.log(np.linalg.eigvals(lin.Phi).astype(complex)) / setup.dt
        worst[rm] = s[np.argmax(s.real)]
    assert worst["quasi_steady"].real < 1e-4
    assert 0.3 < worst["dynamic"].real < 0.8 and 2.4 < abs(worst["dynamic"].imag) < 3.3

