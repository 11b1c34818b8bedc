"""Bad mission files and --set items: one line naming the file, the key path and what was
expected; exit status 2; no traceback (twinlift.config, twinlift.cli.sim).

Most cases run in-process through twinlift.cli.sim.main (fast); a few run the installed
console scripts to show the real commands behave the same.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from twinlift.model import params
from twinlift.cli import sim

ROOT = Path(__file__).resolve().parents[1]

BIN = Path(sys.executable).parent
SEG3 = """\
mission:
  end_time_s: 20
  segments:
    - {channel: height, start_s: 0, duration_s: 5, target_ft: 10}
    - {channel: xbar, start_s: 5, duration_s: 10, target_ft: 100}
    - {channel: height, start_s: 15, duration_s: 5, target_ft: 0}
"""
NAMES = ", ".join(params.defaults())  # the parameter names, as the message lists them
F = "twinlift-sim: mission.yaml"      # every message starts with the program and the file

# (id, mission file text, --set items, the exact line on stderr)
CASES = [
    # ---- unknown keys, with the closest valid name, at several depths
    ("unknown-top", "sytem: {}\n", [],
     f"{F}: sytem: unknown key (did you mean 'system'?); valid keys here: system, trim, atmosphere, mission, output"),
    ("unknown-system", "system:\n  cabels: elastic\n", [],
     f"{F}: system.cabels: unknown key (did you mean 'cables'?); valid keys here: cables, "
     "rotor_model, engines, air_density_slug_ft3, parameters, aero, sas, limits_deg, ground"),
    # ---- system.engines (issue 30)
    ("engines-model", "system:\n  engines: {model: t701}\n", [],
     f"{F}: system.engines.model: expected one of 'none' or 't700', got 't701'"),
    ("engines-dynamic", "system:\n  rotor_model: dynamic\n  engines: {model: t700}\n", [],
     f"{F}: system.engines.model: expected none with system.rotor_model: dynamic (the rotor-speed state is "
     "built for the quasi-steady rotor), got t700"),
    ("engines-key", "system:\n  engines: {modle: t700}\n", [],
     f"{F}: system.engines.modle: unknown key (did you mean 'model'?); valid keys here: model"),
    ("engines-scalar", "", ["system.engines=t700"],
     "twinlift-sim: mission.yaml (--set system.engines=t700): system.engines: expected a mapping (key: value), "
     "got 't700'"),
    ("rotor-speed-fraction", "mission:\n  failure: {min_rotor_speed_fraction: 1.5}\n", [],
     f"{F}: mission.failure.min_rotor_speed_fraction: expected a number < 1, got 1.5"),
    # ---- mission.events (issue 31)
    ("event-kind", "mission:\n  events: [{kind: engine_fire, time_s: 4}]\n", [],
     f"{F}: mission.events[0].kind: expected one of 'engine_failure', 'cable_break' or 'release', got 'engine_fire'"),
    ("event-helicopter-3", "system: {engines: {model: t700}}\n"
     "mission:\n  events: [{kind: engine_failure, time_s: 4, helicopter: 3, engine: 1}]\n", [],
     f"{F}: mission.events[0].helicopter: expected 1 or 2, got 3"),
    ("event-no-engine", "system: {engines: {model: t700}}\n"
     "mission:\n  events: [{kind: engine_failure, time_s: 4, helicopter: 1}]\n", [],
     f"{F}: mission.events[0].engine: expected 1 or 2 (which engine the engine_failure is of), got nothing"),
    ("event-past-the-end", "system: {engines: {model: t700}}\n"
     "mission:\n  end_time_s: 10\n  events: [{kind: engine_failure, time_s: 40, helicopter: 1, engine: 1}]\n", [],
     f"{F}: mission.events[0].time_s: expected a time before mission.end_time_s = 10 s, got 40"),
    ("event-without-engines", "mission:\n  events: [{kind: engine_failure, time_s: 4, helicopter: 1, engine: 1}]\n",
     [], f"{F}: mission.events[0].kind: expected system.engines.model: t700 for an engine_failure (the rotor speed "
         "a state: docs/engines.md), got system.engines.model: none"),
    ("event-break-inelastic", "mission:\n  events: [{kind: cable_break, time_s: 4, cable: 1}]\n", [],
     f"{F}: mission.events[0].kind: expected system.cables: elastic for a cable_break (the inelastic model's "
     "cables are constraints that cannot go slack or break), got system.cables: inelastic"),
    ("event-cable-5", "system: {cables: elastic}\nmission:\n  events: [{kind: cable_break, time_s: 4, cable: 5}]\n",
     [], f"{F}: mission.events[0].cable: expected 1, 2, 3 or 4, got 5"),
    ("event-release-cable", "system: {cables: elastic}\nmission:\n  events: [{kind: release, time_s: 4, cable: 1}]\n",
     [], f"{F}: mission.events[0].cable: expected no cable with kind: release (it cuts cables 3 and 4, the load "
         "cables), got 1"),
    ("event-twice", "system: {cables: elastic}\n"
     "mission:\n  events: [{kind: release, time_s: 4}, {kind: cable_break, time_s: 5, cable: 3}]\n", [],
     f"{F}: mission.events[1]: expected each engine to fail and each cable to break once, got cable_3 again "
     "(events[0] has it)"),
    ("event-key", "system: {cables: elastic}\nmission:\n  events: [{kind: release, tme_s: 4}]\n", [],
     f"{F}: mission.events[0].tme_s: unknown key (did you mean 'time_s'?); valid keys here: kind, time_s, "
     "helicopter, engine, cable"),
    ("rotor-model", "system:\n  rotor_model: dynamical\n", [],
     f"{F}: system.rotor_model: expected one of 'quasi_steady' or 'dynamic', got 'dynamical'"),
    ("flapping-of-the-dynamic-rotor", "system:\n  rotor_model: dynamic\n", ["mission.plant_flapping=physical"],
     f"{F} (--set mission.plant_flapping=physical): mission.plant_flapping: expected the default 'lagged' with "
     "system.rotor_model: dynamic (that plant's flapping is a state; the key chooses the quasi-steady plant's, "
     "Eq. 41 or 39), got 'physical'"),
    ("moments-without-gradient", "system:\n  aero:\n    uh60: {mr_inflow_moments: 1}\n", [],
     f"{F}: system.aero.uh60.mr_inflow_moments: 1 needs mr_inflow_gradient: 1 (the moment forcing is part of the "
     "steady Pitt-Peters inflow that mr_inflow_gradient switches on; docs/uh60.md 11.7)"),
    ("dynamic-rotor-without-moments", "system:\n  rotor_model: dynamic\n  aero:\n    uh60: {mr_inflow_moments: 0}\n",
     [], f"{F}: system.aero.uh60.mr_inflow_moments: expected 1 or no entry with system.rotor_model: dynamic (its "
     "Pitt-Peters inflow has the skew and the moment forcing, and its trim their steady state; docs/uh60.md 11.7), "
     "got 0"),
    ("turbulence-model", "atmosphere:\n  turbulence: {model: dryden_field}\n", [],
     f"{F}: atmosphere.turbulence.model: expected one of 'dryden' or 'dryden_line', got 'dryden_field'"),
    ("turbulence-lines-of-the-line-model", "atmosphere:\n  turbulence: {model: dryden_line, lines: 32}\n", [],
     f"{F}: atmosphere.turbulence.lines: expected no lines with model dryden_line (the turning-bands lines "
     "belong to model dryden, the field), got 32"),
    ("turbulence-lines", "atmosphere:\n  turbulence: {lines: 4}\n", [],
     f"{F}: atmosphere.turbulence.lines: expected a number >= 8, got 4"),
    ("unknown-segment", SEG3.replace("{channel: xbar, start_s: 5, duration_s",
                                     "{channel: xbar, start_s: 5, duraton_s"), [],
     f"{F}: mission.segments[1].duraton_s: unknown key (did you mean 'duration_s'?); valid keys here: "
     "channel, start_s, duration_s, target_ft, target_deg"),
    ("unknown-parameter", "system:\n  parameters: {m5: 300}\n", [],
     f"{F}: system.parameters.m5: unknown parameter (did you mean 'm4'?); valid names: {NAMES}"),
    ("unknown-failure", "mission:\n  failure: {max_lenght_error_ft: 1.0e-3}\n", [],
     f"{F}: mission.failure.max_lenght_error_ft: unknown key (did you mean 'max_length_error_ft'?); "
     "valid keys here: max_length_error_ft, max_saturation_s, min_singular_value, max_attitude_deg, "
     "max_airspeed_kt, min_tension_lb, max_heading_error_deg, max_power_hp, min_rotor_speed_fraction, min_trim_margin_deg"),
    ("unknown-trim", "trim:\n  load_heigth_ft: 3\n", [],
     f"{F}: trim.load_heigth_ft: unknown key (did you mean 'load_height_ft'?); valid keys here: "
     "load_position_ft, load_height_ft, bar_heading_deg, airspeed_kt, track_deg, formation_heading_deg, "
     "load_on_ground, cable_slack_ft"),
    ("unknown-aero", "system:\n  aero:\n    uh60: {rhoo: 0.002}\n", [],
     f"{F}: system.aero.uh60.rhoo: unknown name (did you mean 'rho'?); the names are those of "
     "twinlift/aero/data/uh60.yaml"),
    ("unknown-case", "system:\n  parameters: {M4: 700}\n", [],
     f"{F}: system.parameters.M4: unknown parameter (did you mean 'm4'?); valid names: {NAMES}"),
    # ---- wrong types
    ("string-for-number", "mission:\n  time_step_s: fast\n", [],
     f"{F}: mission.time_step_s: expected a number, got 'fast'"),
    ("quoted-number", "system:\n  parameters: {m4: '700'}\n", [],
     f"{F}: system.parameters.m4: expected a number, got '700'"),
    ("bool-for-number", "mission:\n  end_time_s: true\n", [],
     f"{F}: mission.end_time_s: expected a number, got true"),
    ("list-for-mapping", "system: [1, 2]\n", [],
     f"{F}: system: expected a mapping (key: value), got [1, 2]"),
    ("null-section", "mission:\n", [],
     f"{F}: mission: expected a mapping (key: value), got null"),
    ("mapping-for-list", "mission:\n  segments: {channel: xbar}\n", [],
     f"{F}: mission.segments: expected a list, got {{'channel': 'xbar'}}"),
    ("number-for-segment", "mission:\n  segments: [3]\n", [],
     f"{F}: mission.segments[0]: expected a mapping (key: value), got 3"),
    ("word-for-flag", "output:\n  figures: maybe\n", [],
     f"{F}: output.figures: expected true or false, got 'maybe'"),
    ("not-a-number", "mission:\n  end_time_s: .nan\n", [],
     f"{F}: mission.end_time_s: expected a finite number, got nan"),
    ("gain-element", "mission:\n  gains:\n    K_D: [a, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n", [],
     f"{F}: mission.gains.K_D[0]: expected a number, got 'a'"),
    # ---- missing required keys
    ("missing-channel", "mission:\n  segments:\n    - {start_s: 0, duration_s: 5, target_ft: 10}\n", [],
     f"{F}: mission.segments[0].channel: missing (required); expected one of 'xbar', 'ybar', 'height' or 'heading'"),
    ("missing-duration", "mission:\n  segments:\n    - {channel: xbar, start_s: 0, target_ft: 10}\n", [],
     f"{F}: mission.segments[0].duration_s: missing (required); expected a number > 0"),
    # ---- values out of physical range
    ("negative-mass", "system:\n  parameters: {m4: -1}\n", [],
     f"{F}: system.parameters.m4: expected a number from 1 to 100000 (slug: a 32-lb to a 3.2-million-lb body), got -1"),
    ("negative-length", "system:\n  parameters: {l1: -50}\n", [],
     f"{F}: system.parameters.l1: expected a number from 1 to 1000 (ft: a cable), got -50"),
    ("zero-time-step", "mission:\n  time_step_s: 0\n", [],
     f"{F}: mission.time_step_s: expected a number > 0, got 0"),
    ("big-time-step", "mission:\n  time_step_s: 0.5\n", [],
     f"{F}: mission.time_step_s: expected a number <= 0.1, got 0.5"),
    ("negative-end-time", "mission:\n  end_time_s: -5\n", [],
     f"{F}: mission.end_time_s: expected a number > 0, got -5"),
    ("zero-air-density", "system:\n  air_density_slug_ft3: 0\n", [],
     f"{F}: system.air_density_slug_ft3: expected an air density from 0.0005 (about 40,000 ft) to 0.003 "
     "slug/ft^3 (cold air at sea level; standard: 0.0023769), got 0"),
    ("negative-authority", "system:\n  sas:\n    gains: {authority_c: -1}\n", [],
     f"{F}: system.sas.gains.authority_c: expected a number >= 0 (in), got -1"),
    ("bridle-cannot-reach", "system:\n  parameters: {l3: 40, l4: 40}\n", [],
     f"{F}: system.parameters: expected l3 + l4 > L (the bridle must reach across the bar), "
     "got l3 + l4 = 40 + 40 = 80 ft <= L = 107.32 ft"),
    ("controller-model-mass", "mission:\n  controller_model_parameters: {m4: 0}\n", [],
     f"{F}: mission.controller_model_parameters.m4: expected a number from 1 to 100000 (slug: a 32-lb to a 3.2-million-lb body), got 0"),
    # ---- segments
    ("overlap-same-channel", "mission:\n  segments:\n    - {channel: xbar, start_s: 0, duration_s: 10, target_ft: 5}\n"
     "    - {channel: xbar, start_s: 5, duration_s: 2, target_ft: 9}\n", [],
     f"{F}: mission.segments[1]: expected to start when segments[0] ('xbar') ends, at 10 s or later, "
     "got start_s = 5 s (segments overlap)"),
    ("backwards-segments", "mission:\n  segments:\n    - {channel: ybar, start_s: 10, duration_s: 10, target_ft: 5}\n"
     "    - {channel: ybar, start_s: 2, duration_s: 2, target_ft: 9}\n", [],
     f"{F}: mission.segments[1]: expected the 'ybar' segments in time order, got start_s = 2 s, "
     "before segments[0] (start_s = 10 s)"),
    ("negative-duration", "mission:\n  segments:\n    - {channel: ybar, start_s: 10, duration_s: -3, target_ft: 5}\n", [],
     f"{F}: mission.segments[0].duration_s: expected a number > 0, got -3"),
    ("segment-after-end", "mission:\n  end_time_s: 10\n  segments:\n"
     "    - {channel: xbar, start_s: 5, duration_s: 10, target_ft: 5}\n", [],
     f"{F}: mission.segments[0]: expected to end by mission.end_time_s = 10 s, got start_s + duration_s = 15 s"),
    ("unknown-channel", "mission:\n  segments:\n    - {channel: z, start_s: 0, duration_s: 2, target_ft: 5}\n", [],
     f"{F}: mission.segments[0].channel: expected one of 'xbar', 'ybar', 'height' or 'heading', got 'z'"),
    # ---- gains, limits, models
    ("gains-length", "mission:\n  gains: {K_P: [1, 2, 3]}\n", [],
     f"{F}: mission.gains.K_P: expected 14 numbers (one per output of Eq. 50), got 3"),
    ("limits-order", "system:\n  limits_deg: {theta0: [29, 13]}\n", [],
     f"{F}: system.limits_deg.theta0: expected [min, max] with min < max, got [29, 13]"),
    ("limits-length", "system:\n  limits_deg: {B1s: [-10, 0, 10]}\n", [],
     f"{F}: system.limits_deg.B1s: expected [min, max] (2 numbers, deg), got 3 items"),
    ("unknown-cables", "system:\n  cables: rubber\n", [],
     f"{F}: system.cables: expected one of 'inelastic' or 'elastic', got 'rubber'"),
    ("unknown-integrator", "mission:\n  integrator: euler\n", [],
     f"{F}: mission.integrator: expected one of 'paper' or 'rk4', got 'euler'"),
    # ---- YAML itself
    ("yaml-syntax", "mission:\n  end_time_s: 20\n  segments: [1, 2\n  time_step_s: 0.01\n", [],
     f"{F}: line 4, column 14: YAML syntax error: expected ',' or ']', but got ':' "
     "(while parsing a flow sequence at line 3)"),
    ("yaml-tab", "mission:\n\tend_time_s: 3\n", [],
     f"{F}: line 2, column 1: YAML syntax error: found character '\\t' that cannot start any token"),
    ("yaml-duplicate-key", "mission:\n  end_time_s: 20\nsystem: {}\nmission: {}\n", [],
     f"{F}: line 4, column 1: YAML error: duplicate key 'mission' (first given at line 1)"),
    ("top-level-list", "- system\n- mission\n", [],
     f"{F}: expected a mapping at the top level (system, trim, atmosphere, mission, output), got list"),
    ("top-level-word", "paper\n", [],
     f"{F}: expected a mapping at the top level (system, trim, atmosphere, mission, output), got str"),
    # ---- --set items, validated like the file
    ("set-unknown-name", "", ["m5=300"],
     f"{F}: --set m5=300: unknown name 'm5' (did you mean 'm4'?); expected a parameter (m1 ... g), rho, "
     "or a key path such as mission.time_step_s"),
    ("set-bad-value", "", ["m4=heavy"],
     f"{F} (--set m4=heavy): system.parameters.m4: expected a number, got 'heavy'"),
    ("set-negative", "", ["m4=-1"],
     f"{F} (--set m4=-1): system.parameters.m4: expected a number from 1 to 100000 (slug: a 32-lb to a 3.2-million-lb body), got -1"),
    ("set-empty-value", "", ["rho="],
     f"{F} (--set rho=): system.air_density_slug_ft3: expected a number, got null"),
    ("set-malformed", "", ["m4"],
     f"{F}: --set m4: expected NAME=VALUE (a parameter such as m4=800, rho=0.002, or a key path such as "
     "mission.time_step_s=0.01)"),
    ("set-no-name", "", ["=3"],
     f"{F}: --set =3: expected NAME=VALUE (a parameter such as m4=800, rho=0.002, or a key path such as "
     "mission.time_step_s=0.01)"),
    ("set-unknown-key", "", ["mission.tim_step_s=0.01"],
     f"{F} (--set mission.tim_step_s=0.01): mission.tim_step_s: unknown key (did you mean 'time_step_s'?); "
     "valid keys here: end_time_s, time_step_s, integrator, plant_flapping, controller_rotor, controller, sensors, gains, "
     "controller_model_parameters, segments, route, commands, heading, swing_damping, failure, events"),
    ("set-zero-step", "", ["mission.time_step_s=0"],
     f"{F} (--set mission.time_step_s=0): mission.time_step_s: expected a number > 0, got 0"),
    ("set-bridle", "", ["l3=40", "l4=40"],
     f"{F} (--set l3=40, --set l4=40): system.parameters: expected l3 + l4 > L (the bridle must reach "
     "across the bar), got l3 + l4 = 40 + 40 = 80 ft <= L = 107.32 ft"),
    ("set-segment-index", SEG3, ["mission.segments[5].target_ft=1"],
     f"{F}: --set mission.segments[5].target_ft=1: expected an index below 3 (mission.segments has 3 "
     "items), got 5"),
    ("set-segment-value", SEG3, ["mission.segments[1].target_ft=far"],
     f"{F} (--set mission.segments[1].target_ft=far): mission.segments[1].target_ft: expected a number, "
     "got 'far'"),
    ("set-model-option-not-0-or-1", "", ["system.aero.uh60.tail_wake_model=0.5"],
     f"{F} (--set system.aero.uh60.tail_wake_model=0.5): system.aero.uh60.tail_wake_model: expected 0 or 1 "
     "(a model option: it chooses between equations; twinlift/aero/data/uh60.yaml), got 0.5"),
    ("set-makes-segment-late", SEG3, ["mission.end_time_s=12"],
     f"{F}: mission.segments[1]: expected to end by mission.end_time_s = 12 s, got start_s + duration_s = 15 s"),
    # ---- the ground and a load resting on it (issue 31)
    ("ground-no-ground", "system: {cables: elastic}\ntrim: {load_on_ground: true}\n", [],
     f"{F}: trim.load_on_ground: expected system.ground (the ground the load rests on, e.g. system: "
     "{ground: {height_ft: 0}}) with load_on_ground: true, got no system.ground"),
    ("ground-inelastic", "system: {ground: {height_ft: 0}}\ntrim: {load_on_ground: true}\n", [],
     f"{F}: trim.load_on_ground: expected system.cables: elastic with load_on_ground: true (slack cables "
     "need Eq. 29's T = max(0, ...)), got system.cables: inelastic"),
    ("ground-slack-alone", "trim: {cable_slack_ft: 2}\n", [],
     f"{F}: trim.cable_slack_ft: expected trim.load_on_ground: true with cable_slack_ft (the slack of a load "
     "resting on the ground), got load_on_ground: false"),
    ("ground-contact-name", "system: {ground: {contact: {stifness: 1000}}}\n", [],
     f"{F}: system.ground.contact.stifness: unknown name (did you mean 'stiffness'?); the names are those of "
     "twinlift/aero/data/ground.yaml (but height: system.ground.height_ft)"),
    ("ground-load-below", "system: {ground: {height_ft: 10}}\n", [],
     f"{F}: trim.load_height_ft: expected the hanging load's bottom (4 ft below its c.g.) above "
     "system.ground.height_ft = 10 ft, got a c.g. height of 0 ft (or trim.load_on_ground: true)"),
]


def _run(tmp_path, monkeypatch, capsys, text, sets, extra=()):
    monkeypatch.chdir(tmp_path)
    Path("mission.yaml").write_text(text)
    argv = ["mission.yaml", "--out", "out", "--quiet", "--no-figures", *extra]
    for s in sets:
        argv += ["--set", s]
    rc = sim.main(argv)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


@pytest.mark.parametrize("text,sets,expected", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_one_line(tmp_path, monkeypatch, capsys, text, sets, expected):
    rc, out, err = _run(tmp_path, monkeypatch, capsys, text, sets)
    assert "Traceback" not in err
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert err.rstrip("\n") == expected
    assert rc == 2
    assert out == ""
    assert not (tmp_path / "out").exists()  # nothing written for a refused input


def test_enough_cases():
    assert len(CASES) >= 30
    assert len({c[0] for c in CASES}) == len(CASES)


def test_set_into_a_number(tmp_path, monkeypatch, capsys):
    rc, _, err = _run(tmp_path, monkeypatch, capsys, "mission:\n  end_time_s: 20\n",
                      ["mission.end_time_s.x=1"])
    assert rc == 2
    assert err == f"{F}: --set mission.end_time_s.x=1: expected a mapping at mission.end_time_s, got 20\n"


def test_missing_file(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    rc = sim.main(["nowhere.yaml", "--out", "out"])
    err = capsys.readouterr().err
    assert rc == 2
    assert err == "twinlift-sim: nowhere.yaml: no such file\n"


def test_mission_is_a_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    Path("m.yaml").mkdir()
    rc = sim.main(["m.yaml", "--out", "out"])
    assert rc == 2
    assert capsys.readouterr().err == "twinlift-sim: m.yaml: is a folder, expected a mission file (YAML)\n"


def test_existing_output_folder_is_kept(tmp_path, monkeypatch, capsys):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "notes.txt").write_text("mine\n")
    rc, out, err = _run(tmp_path, monkeypatch, capsys, "mission:\n  end_time_s: 1\n", [])
    assert rc == 2
    assert err == ("twinlift-sim: --out out exists and is not empty; use --overwrite to replace "
                   "twinlift's files in it or --out to choose another\n")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["notes.txt"]


def test_output_path_is_a_file(tmp_path, monkeypatch, capsys):
    (tmp_path / "out").write_text("not a folder\n")
    rc, out, err = _run(tmp_path, monkeypatch, capsys, "mission:\n  end_time_s: 1\n", [])
    assert rc == 2
    assert err == "twinlift-sim: --out out: exists and is not a folder\n"


def test_good_file_with_exponent_numbers_loads(tmp_path):
    """1e6-style numbers are numbers (plain YAML 1.1 would read them as strings)."""
    from twinlift import config
    p = tmp_path / "m.yaml"
    p.write_text("mission:\n  failure: {max_length_error_ft: 1e-3, min_singular_value: 2E-9}\n")
    cfg = config.load(p, ["mission.failure.max_airspeed_kt=1e2"])
    assert cfg.mission.failure.max_length_error_ft == 1e-3
    assert cfg.mission.failure.min_singular_value == 2e-9
    assert cfg.mission.failure.max_airspeed_kt == 100.0


def test_examples_load():
    """Every example mission file loads (campaign files are tested in test_campaign.py)."""
    from twinlift import config
    files = [p for p in sorted(Path(__file__).resolve().parents[1].glob("examples/*.yaml"))
             if not p.name.startswith(("campaign_", "optimize_"))]  # optimizer specs: tests/test_optimize.py
    assert len(files) >= 12
    for p in files:
        config.load(p)


# ---- the real console scripts

SUBPROCESS_CASES = [
    ("yaml-syntax", "mission:\n  end_time_s: [1, 2\n  x: 3\n", [],
     "twinlift-sim: mission.yaml: line 3, column 4: YAML syntax error: expected ',' or ']', but got ':' "
     "(while parsing a flow sequence at line 2)"),
    ("unknown-key", "mission:\n  segments:\n    - {channel: xbar, start_s: 0, duraton_s: 5, target_ft: 1}\n", [],
     "twinlift-sim: mission.yaml: mission.segments[0].duraton_s: unknown key (did you mean 'duration_s'?); "
     "valid keys here: channel, start_s, duration_s, target_ft, target_deg"),
    ("set-malformed", "", ["mission.time_step_s"],
     "twinlift-sim: mission.yaml: --set mission.time_step_s: expected NAME=VALUE (a parameter such as "
     "m4=800, rho=0.002, or a key path such as mission.time_step_s=0.01)"),
]


@pytest.mark.parametrize("text,sets,expected", [c[1:] for c in SUBPROCESS_CASES],
                         ids=[c[0] for c in SUBPROCESS_CASES])
def test_console_script(tmp_path, text, sets, expected):
    (tmp_path / "mission.yaml").write_text(text)
    cmd = [str(BIN / "twinlift-sim"), "mission.yaml", "--out", "out"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert r.stderr == expected + "\n"
    assert r.stdout == ""


def test_console_script_missing_file_and_trim(tmp_path):
    r = subprocess.run([str(BIN / "twinlift-sim"), "absent.yaml"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    assert (r.returncode, r.stderr) == (2, "twinlift-sim: absent.yaml: no such file\n")
    (tmp_path / "m.yaml").write_text("system:\n  parameters: {m4: -1}\n")
    r = subprocess.run([str(BIN / "twinlift-trim"), "m.yaml"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr == "twinlift-trim: m.yaml: system.parameters.m4: expected a number from 1 to 100000 (slug: a 32-lb to a 3.2-million-lb body), got -1\n"


def test_debug_shows_the_traceback(tmp_path, monkeypatch, capsys):
    """--debug adds the traceback above the same one-line message and exit status."""
    code = sim.main([str(ROOT / "examples" / "paper_mission.yaml"), "--out", str(tmp_path / "o"),
                     "--set", "m4=-1", "--debug"])
    err = capsys.readouterr().err
    assert code == 2
    assert "Traceback (most recent call last)" in err
    assert err.strip().splitlines()[-1] == (
        "twinlift-sim: " + str(ROOT / "examples" / "paper_mission.yaml")
        + " (--set m4=-1): system.parameters.m4: expected a number from 1 to 100000 (slug: a 32-lb to a 3.2-million-lb body), got -1")


def test_the_documented_choices_of_each_key_are_the_ones_accepted():
    """docs/mission.md's table names, in backticks, the choices of each key that takes one of
    a few words (it once said `nothing` where the schema takes `none`): the same set as the
    schema's Literal."""
    import re
    import typing

    from twinlift.config import schema
    rows = {m.group(1): m.group(2) for m in re.finditer(r"^\| `([\w.]+)` \| (.*?) \|[^|]*\|$",
                                                        (ROOT / "docs" / "mission.md").read_text(), re.M)}
    checked = 0
    for section, model in (("system", schema.System), ("atmosphere", schema.Atmosphere),
                           ("mission", schema.FlightPlan), ("system.engines", schema.EngineSystem)):
        for name, field in model.model_fields.items():
            if typing.get_origin(field.annotation) is not typing.Literal:
                continue
            key = f"{section}.{name}"
            assert key in rows, f"docs/mission.md has no row for {key}"
            words = set(re.findall(r"`([a-z][a-z0-9_]*)`", rows[key]))
            assert words == set(typing.get_args(field.annotation)), (key, words)
            checked += 1
    assert checked >= 6   # cables, rotor_model, controller_knows, integrator, plant_flapping, controller_rotor


def test_a_python_override_is_named_as_the_python_call_not_as_set(tmp_path):
    """An error caused by an override given from Python names the call that gave it (the
    user typed no --set); the command-line tools, which pass config.CLI, keep --set."""
    from twinlift import ConfigError, Mission, config
    path = tmp_path / "m.yaml"
    path.write_text("mission:\n  end_time_s: 2\n")
    m = Mission.from_yaml(path)
    with pytest.raises(ConfigError) as e:
        m.with_overrides({"m44": 1})
    assert str(e.value) == (f"{path}: with_overrides({{'m44': 1}}): unknown name 'm44' (did you mean 'm4'?); "
                            "expected a parameter (m1 ... g), rho, or a key path such as mission.time_step_s")
    with pytest.raises(ConfigError) as e:
        m.with_overrides({"m4": -1.0})
    assert str(e.value).startswith(f"{path} (with_overrides({{'m4': -1.0}})): system.parameters.m4: expected a "
                                   "number from 1 to 100000")
    with pytest.raises(ConfigError) as e:
        Mission.from_yaml(path, ["mission.time_step_s=0"])
    assert str(e.value) == (f"{path} (Mission.from_yaml(..., overrides=['mission.time_step_s=0'])): "
                            "mission.time_step_s: expected a number > 0, got 0")
    with pytest.raises(ConfigError) as e:
        Mission.from_dict({}, "<dict>", {"rho": None})
    assert str(e.value).startswith("<dict> (Mission.from_dict(..., overrides={'rho': None})): "
                                   "system.air_density_slug_ft3: expected a number")
    with pytest.raises(ConfigError) as e:
        Mission.from_yaml(path, ["m4=-1"], given=config.CLI)
    assert str(e.value).startswith(f"{path} (--set m4=-1): system.parameters.m4: expected a number")
