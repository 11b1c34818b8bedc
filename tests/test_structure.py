"""One Structure (twinlift.model.structure): every choice that changes the equations, under
the mission file's names from the YAML to the compile cache's key; the vocabularies defined
once (twinlift.vocabulary), which the schema and the runtime share; validating a mission
file loads none of the physics; the step's run constants packed by name (Setup.constants).

Independent references: the derivation's manifest (the cable models), the physics modules
the light module replaces in the schema (second formulations of the names, the limits and
the options), the schema's own field types, and the dataclass fields of Setup."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
import typing
from importlib import resources

import numpy as np
import pytest

from conftest import EX, ROOT
from twinlift import Mission, signals, vocabulary
from twinlift.config import schema
from twinlift.errors import ConfigError
from twinlift.model import system
from twinlift.model.structure import Plant, Structure

#: every structural choice: (the Structure's path to it, the mission file's key, the vocabulary's tuple)
CHOICES = [(("plant", "cables"), "system.cables", vocabulary.CABLES),
           (("plant", "rotor_model"), "system.rotor_model", vocabulary.ROTOR_MODELS),
           (("integrator",), "mission.integrator", vocabulary.INTEGRATORS),
           (("plant_flapping",), "mission.plant_flapping", vocabulary.PLANT_FLAPPING),
           (("controller_rotor",), "mission.controller_rotor", vocabulary.CONTROLLER_ROTORS)]


def _get(obj, path):
    for p in path:
        obj = getattr(obj, p)
    return obj


# ---------------------------------------------------------------- the vocabularies, once

def test_the_schema_and_the_structure_type_each_choice_with_the_vocabularys_literal():
    """One definition: the mission file's key, the Structure's field and the tuple the
    runtime checks against all come from the same Literal (no second list of words)."""
    fields = {**{f"system.{k}": v for k, v in schema.System.model_fields.items()},
              **{f"mission.{k}": v for k, v in schema.FlightPlan.model_fields.items()}}
    hints = {**typing.get_type_hints(Plant), **typing.get_type_hints(Structure)}
    for path, key, values in CHOICES:
        lit = fields[key].annotation
        assert typing.get_args(lit) == values, key
        assert hints[path[-1]] == lit, key
        assert key.split(".")[-1] == path[-1]        # one name from the YAML to the Structure
    assert typing.get_args(hints["outputs"]) == vocabulary.OUTPUT_SETS == ("paper", "attachment")


def test_the_cable_models_are_the_derivations():
    """modeling/statespace.py CABLE_MODELS -> generated/manifest.json: what make generate built."""
    manifest = json.loads(resources.files("twinlift.generated").joinpath("manifest.json").read_text())
    assert tuple(manifest["cable_models"]) == vocabulary.CABLES


def test_a_wrong_word_is_one_line_naming_the_choice_and_its_words():
    with pytest.raises(ConfigError) as err:
        Structure(integrator="euler")
    assert str(err.value) == "integrator: expected one of 'paper' or 'rk4', got 'euler'"
    with pytest.raises(ConfigError, match=r"^rotor_model: expected one of 'quasi_steady' or 'dynamic', got 'x'$"):
        Plant(rotor_model="x")
    with pytest.raises(ConfigError, match="^outputs: "):
        Structure(outputs="c.g.")
    with pytest.raises(ConfigError, match="not a model option"):
        Plant(options=(("mr_lift_slope", 6.0),))   # a coefficient, not an option
    from twinlift.flight import integrators
    with pytest.raises(ConfigError, match="^integrator: "):
        integrators.free_flight_stepper("inelastic", "euler")


def test_the_data_tables_names_read_lightly_are_the_physics_modules():
    """Second formulation: the names the schema checks (read from the files) against those
    of the modules that use the data (which import CasADi)."""
    from twinlift.aero import bar, load, uh60
    from twinlift.control import sas, sas_gains
    assert vocabulary.entry_names("uh60") == tuple(uh60.describe_params())
    assert vocabulary.entry_names("load") == tuple(load.load_params())
    assert vocabulary.entry_names("bar") == tuple(bar.bar_params())
    from twinlift.model import contact
    assert vocabulary.entry_names("ground") == tuple(contact.ground_params())
    assert system.AERO.names == [*vocabulary.entry_names("uh60"), *vocabulary.entry_names("load"),
                                 *vocabulary.entry_names("bar"), *vocabulary.entry_names("ground")]
    assert vocabulary.entry_names("sas", "gains") == sas.GAIN_NAMES
    assert vocabulary.entry_names("sas", "authority") == sas_gains.AUTHORITY_NAMES
    # the model options: 0 or 1 in the data, the ones the plant folds
    P = uh60.load_params()
    assert uh60.MODEL_OPTIONS == vocabulary.model_options()
    assert {"tail_wake_model", "mr_inflow_gradient", "hs_surface_tables"} <= set(uh60.MODEL_OPTIONS)
    assert all(P[n] in (0.0, 1.0) for n in uh60.MODEL_OPTIONS)
    assert [n for n, _ in Plant.of("inelastic", system.aero_vector()).options] == list(uh60.MODEL_OPTIONS)


def test_the_default_blade_limits_are_the_runtimes_radians_in_degrees():
    """The schema's default limits (read without the aerodynamics) against the degrees of
    twinlift.aero.controls.control_limits (radians): exactly, so that a mission with the
    default limits flies the radians it always did (29 deg is 29.000000000000004 there)."""
    from twinlift.aero import uh60
    lo, hi = uh60.control_limits(uh60.load_params())
    want = {n: (math.degrees(a), math.degrees(b)) for n, a, b in zip(signals.CONTROL_NAMES, lo, hi)}
    assert schema.default_limits_deg() == want
    lim = vocabulary.blade_limits_deg(uh60.load_params())
    assert list(lim) == list(signals.CONTROL_NAMES)
    assert [math.radians(v[0]) for v in lim.values()] == list(lo)


def test_the_parameter_ranges_are_defined_once():
    from twinlift.model import params
    assert params.rule is vocabulary.param_rule and params.RANGES is vocabulary.PARAM_RANGES
    assert vocabulary.param_rule("m4") == (1.0, 1e5, "slug: a 32-lb to a 3.2-million-lb body")
    assert vocabulary.param_rule("Ixz1") == vocabulary.PARAM_RANGES["Ixz"]
    assert vocabulary.param_rule("l3") == vocabulary.PARAM_RANGES["lc"]
    for name in signals.PARAMS:     # every parameter has a family
        lo, hi, _ = vocabulary.param_rule(name)
        assert lo < hi


# ---------------------------------------------------------------- validation without physics

#: a mission that reaches every validator that used to import the physics
EVERY_VALIDATOR = {
    "system": {"parameters": {"m4": 800.0, "l3": 50.0}, "rotor_model": "dynamic",
               "aero": {"uh60": {"tail_wake_model": 1, "mr_lift_slope": 6.0}, "load": {}, "bar": {}},
               "sas": {"gains": {"K_q": 5.0, "authority_c": 0.5}}},
    "mission": {"controller_model_parameters": {"m4": 850.0}, "integrator": "rk4",
                "commands": {"file": "c.csv", "columns": {"xbar_ft": None, "xbar_fps": "v", "xbar_fps2": "a"}}},
}


def test_validating_a_mission_file_loads_no_casadi_and_no_physics():
    """config.load of every example mission, and of one that reaches every validator, in a
    fresh process: CasADi is never imported, nor any module of the model, the aerodynamics
    or the control law (the schema takes its words and ranges from light modules)."""
    files = sorted(str(p) for p in EX.glob("*.yaml") if not p.name.startswith(("campaign_", "optimize_")))
    code = f"""
import sys, json
import twinlift.config as config
for f in {files!r}:
    config.load(f)
cfg = config.parse({EVERY_VALIDATOR!r}, "<m>")
assert cfg.system.sas.gains["K_q"] == 5.0 and cfg.system.limits_deg.theta0[1] > 20
print(json.dumps(sorted(m for m in sys.modules if m == "casadi" or m.startswith(("casadi.", "twinlift.")))))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    loaded = json.loads(out.stdout)
    assert "casadi" not in loaded
    physics = [m for m in loaded if m.startswith(("twinlift.model", "twinlift.aero.", "twinlift.control",
                                                  "twinlift.flight", "twinlift.air"))]
    assert physics == [], physics
    assert len(files) >= 10


def test_the_vocabulary_module_is_light():
    code = ("import sys, twinlift.vocabulary; "
            "print([m for m in ('numpy', 'casadi', 'pandas', 'scipy') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "[]"


def test_the_schema_still_refuses_what_the_physics_modules_refused():
    """The checks moved to light modules keep their messages."""
    with pytest.raises(ConfigError, match=r"system\.aero\.uh60\.tail_wake_model: expected 0 or 1"):
        schema_parse({"system": {"aero": {"uh60": {"tail_wake_model": 0.5}}}})
    with pytest.raises(ConfigError, match=r"system\.aero\.load\.nope: unknown name"):
        schema_parse({"system": {"aero": {"load": {"nope": 1.0}}}})
    with pytest.raises(ConfigError, match=r"system\.sas\.gains\.authority_p: expected a number >= 0"):
        schema_parse({"system": {"sas": {"gains": {"authority_p": -1.0}}}})
    with pytest.raises(ConfigError, match=r"system\.sas\.gains\.K_x: unknown name.*valid names: K_w, K_q"):
        schema_parse({"system": {"sas": {"gains": {"K_x": 1.0}}}})
    with pytest.raises(ConfigError, match=r"system\.parameters\.m4: expected a number from 1 to 100000"):
        schema_parse({"system": {"parameters": {"m4": -1.0}}})


def schema_parse(doc):
    from twinlift import config
    return config.parse(doc, "<m>")


# ---------------------------------------------------------------- the Structure

def test_a_missions_structure_has_the_files_choices_under_the_files_names(paper_mission):
    """Each key of the file changes the field of the same name, and only it."""
    base = paper_mission.structure
    assert base == Structure(Plant.of("inelastic", paper_mission.aero))
    for path, key, values in CHOICES:
        other = values[1]
        s = paper_mission.with_overrides({key: other}).structure
        assert _get(s, path) == other, key
        assert s == base.replace(**{path[-1]: other}), key
    s = paper_mission.with_overrides({"system.aero.uh60.tail_wake_model": 1}).structure
    assert dict(s.plant.options)["tail_wake_model"] == 1.0
    assert paper_mission.with_overrides({"system.aero.uh60.mr_lift_slope": 6.1}).structure == base


def test_the_step_name_and_key():
    s = Structure()
    assert s.name() == "step_inelastic_paper_lagged_quasi_steady_paper"
    assert s.replace(rotor_model="dynamic", integrator="rk4").name() == "step_inelastic_rk4_dynamic_quasi_steady_paper"
    assert Plant().key() == "cables=inelastic"
    assert Plant(rotor_model="dynamic").key() == "cables=inelastic;rotor_model=dynamic"
    assert s.key() == ("cables=inelastic;integrator=paper;plant_flapping=lagged;controller_rotor=quasi_steady;"
                       "outputs=paper")
    # every field is in the key: another value of any choice is another cache entry
    keys = {s.key()}
    for path, _, values in [*CHOICES, (("outputs",), None, vocabulary.OUTPUT_SETS)]:
        for v in values[1:]:
            keys.add(s.replace(**{path[-1]: v}).key())
    a = system.aero_vector()
    keys.add(Structure(Plant.of("inelastic", a)).key())
    assert len(keys) == 1 + sum(len(v) - 1 for *_, v in CHOICES) + 1 + 1
    # the same options in another order are the same plant
    opts = Plant.of("inelastic", a).options
    assert Plant(options=opts[::-1]) == Plant(options=opts)
    assert Plant(options=opts[::-1]).key() == Plant(options=opts).key()


def test_the_system_functions_are_cached_by_the_plant_part_alone():
    """Another integrator, plant flapping or design model builds no system function again."""
    base = system.functions(Structure())
    for path, _, values in CHOICES[2:]:
        assert system.functions(Structure().replace(**{path[-1]: values[1]})) is base
    assert system.functions(Structure().plant) is base
    assert system.functions(Structure(Plant("elastic"))) is not base


def test_the_dynamic_rotors_quasi_steady_limit_is_written_once():
    """uh60.DYNAMIC_STEADY_OPTIONS, folded by model.system.fold_options: the dynamic plant's
    quasi-steady functions (its trim's) are the quasi-steady plant's with the steady inflow
    gradient and the moment forcing (second formulation: the data changed by hand), and the
    dynamic rotor's rest state ignores the data's options."""
    from twinlift.aero import uh60
    by_hand = {"mr_inflow_gradient": 1.0, "mr_inflow_moments": 1.0}
    assert uh60.DYNAMIC_STEADY_OPTIONS == by_hand
    a = system.aero_vector()
    a1 = a.copy()
    for n, v in by_hand.items():
        assert a[system.AERO.names.index(n)] == 0.0      # off in the data
        a1[system.AERO.names.index(n)] = v
    m = Mission.from_yaml(EX / "paper_mission.yaml")
    tr = m.trim()
    rng = np.random.default_rng(3)
    x = tr.x + rng.normal(0, 0.01, tr.x.size)
    air = rng.normal(0, 10, signals.NAIR)   # flight through the air: the gradient matters
    dyn = system.functions(Plant(rotor_model="dynamic"))["rotor_state"](x, tr.u, a, m.rho, air)
    qs1 = system.functions(Plant())["rotor_state"](x, tr.u, a1, m.rho, air)
    qs0 = system.functions(Plant())["rotor_state"](x, tr.u, a, m.rho, air)
    np.testing.assert_allclose(np.array(dyn), np.array(qs1), rtol=1e-12, atol=1e-14)
    assert np.abs(np.array(qs1) - np.array(qs0)).max() > 1e-6
    P = uh60.load_params()
    vb, om = [60.0, 2.0, 3.0], [0.01, 0.0, 0.0]
    r0 = np.array(uh60.rotor_dynamic_state(vb, om, tr.u[:4], P, m.rho)).ravel()
    r1 = np.array(uh60.rotor_dynamic_state(vb, om, tr.u[:4], {**P, **by_hand}, m.rho)).ravel()
    np.testing.assert_array_equal(r0, r1)


# ---------------------------------------------------------------- named step inputs

def test_the_setups_run_constants_are_its_fields_of_the_same_names(lift_mission):
    """Setup.constants() packs the fields named as the step's run constants (no positional
    order outside twinlift.flight.simulate), and the step takes them under those names."""
    from twinlift.flight import mission as mission_mod
    from twinlift.flight import simulate
    names = simulate.RUN_CONSTANTS.block_names
    assert simulate.STEP_INPUTS == ("s", "cmd", "air", *names)
    fields = {f.name for f in dataclasses.fields(mission_mod.Setup)}
    assert set(names) <= fields
    assert not {"P", "Pc", "p", "pc", "a", "ac", "ctrl", "plant"} & fields
    setup = lift_mission.prepare(jit=False)
    assert setup.structure == lift_mission.structure and setup.stepper.structure == setup.structure
    k = simulate.RUN_CONSTANTS.unpack(setup.constants())
    for n in names:
        np.testing.assert_array_equal(k[n], np.ravel(getattr(setup, n)), err_msg=n)
    np.testing.assert_array_equal(k["plant_parameters"], np.array([lift_mission.parameters[p] if p in
                                                                   lift_mission.parameters else np.nan
                                                                   for p in signals.PARAMS]))
    assert setup.parameter("m4") == lift_mission.parameters["m4"]
    assert setup.stepper.step.name_in() == list(simulate.STEP_INPUTS)
    # by name or packed: the same flight
    s0 = simulate.carried_state(setup.structure, setup.trim.x, setup.trim.u, setup.plant_aero, setup.rho)
    cmds = np.repeat(np.r_[setup.y_trim, np.zeros(2 * signals.NY)][:, None], 3, axis=1)
    airs = np.zeros((signals.AIR.size, 3))
    by_name = {n: getattr(setup, n) for n in names}
    a = setup.stepper.run_steps(s0, cmds, airs, setup.constants())
    b = setup.stepper.run_steps(s0, cmds, airs, by_name)
    np.testing.assert_array_equal(a[0], b[0])
    with pytest.raises(ValueError, match="the run constants: expected"):
        setup.stepper.run_steps(s0, cmds, airs, setup.constants()[:-1])
    with pytest.raises(ValueError, match="blocks missing"):
        setup.stepper.run_steps(s0, cmds, airs, {n: by_name[n] for n in names[:-1]})
