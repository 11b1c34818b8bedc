"""mission.controller kind python (twinlift.control.python_law, issue 28): a law written as a
Python function, called at the controller's rate and flown sample by sample on the compiled
step of a law whose controls are its parameters.

Checked against an independent second formulation: the paper's law in numpy
(tests/python_paper_law.py, LAPACK's solve of Eq. 57's normal equations) against the same law
in CasADi compiled into the step (tests/paper_law.py, feedback's explicit Cholesky), both at
mission.controller.rate_hz = 10; bad returns are one-line errors naming the law; another
function body or other parameters compile nothing (the compile log)."""

from __future__ import annotations

import dataclasses
import sys

import numpy as np
import pytest

from conftest import EX, LIFT

sys.path.insert(0, str(EX.parent / "tests"))
import paper_law  # noqa: E402
import python_paper_law  # noqa: E402

#: the series' columns of the controls the plant got (deg)
U = ["theta0_1", "A1s_1", "B1s_1", "theta0TR_1", "theta0_2", "A1s_2", "B1s_2", "theta0TR_2"]


def _good(c):
    return {"u": c.u_trim.vector}


# ------------------------------------------------------------------ fast: the return and the file

@pytest.mark.parametrize("out, words", [
    ([0.0] * 8, "expected a mapping of the controls"),
    ({"u": np.zeros(7)}, "'u': expected 8 numbers, got shape (7,)"),
    ({"u": np.zeros((2, 4))}, "'u': expected 8 numbers, got shape (2, 4)"),
    ({"u": [0.0] * 7 + [np.nan]}, "'u': expected finite numbers"),
    ({"u": "eight"}, "'u': expected 8 numbers, got str"),
    ({"theta0_1": 0.1}, "the controls A1s_1, B1s_1"),
    ({"u": np.zeros(8), "theta_0_1": 0.1}, "'theta_0_1': not a control"),
    ({"u": np.zeros(8), "v": np.zeros(3)}, "'v': expected 14 numbers"),
    ({**{n: 0.0 for n in ("theta0_1", "A1s_1", "B1s_1", "theta0TR_1", "theta0_2", "A1s_2", "B1s_2")},
      "theta0TR_2": float("inf")}, "'theta0TR_2': expected finite numbers"),
])
def test_a_bad_return_is_one_line_naming_the_law(out, words):
    from twinlift.control.python_law import returned
    from twinlift.errors import ConfigError
    with pytest.raises(ConfigError) as e:
        returned(out, "my_law.py:control", 0.5, np.zeros(14))
    msg = str(e.value)
    assert "\n" not in msg and "my_law.py:control (kind python) at t = 0.5 s" in msg and words in msg, msg


def test_a_good_return_by_name_or_vector():
    from twinlift import signals
    from twinlift.control.python_law import returned
    u = np.arange(8) * 0.01
    a, v = returned({n: u[i] for i, n in enumerate(signals.CONTROLS)}, "f", 0.0, np.ones(14))
    b, w = returned({"u": list(u), "v": np.full(14, 2.0)}, "f", 0.0, np.ones(14))
    assert np.array_equal(a, u) and np.array_equal(b, u) and np.array_equal(v, np.ones(14)) and w[0] == 2.0


def test_the_mission_file_names_the_law(tmp_path):
    from twinlift import Mission
    from twinlift.errors import ConfigError
    base = {"mission": {"controller": {"kind": "python"}}}
    with pytest.raises(ConfigError, match="expected the python law as 'file.py:function'"):
        Mission.from_dict(base)
    m = Mission.from_dict({"mission": {"controller": {"kind": "python", "law": "nowhere.py:control"}}},
                          base_dir=tmp_path)
    with pytest.raises(ConfigError, match="nowhere.py does not exist"):
        m.controller
    (tmp_path / "law.py").write_text("def control(c):\n    return {'u': c.u_trim.vector}\n")
    (tmp_path / "m.yaml").write_text("mission:\n  controller: {kind: python, law: law.py:control, rate_hz: 10,"
                                     " parameters: {k: 2}}\n")
    m = Mission.from_yaml(tmp_path / "m.yaml")
    c = m.controller
    assert c.kind == "python" and c.origin == "law.py:control" and c.values == {"k": 2.0}
    assert m.structure.controller.origin == "twinlift.control.python_law:held"   # one compiled law for all
    from twinlift.control import PythonController
    with pytest.raises(ConfigError, match="expected a callable"):
        PythonController(3)
    with pytest.raises(ConfigError, match="expected a function of one argument"):
        PythonController(lambda: None)


# ------------------------------------------------------------------ slow: flown (the held law is a step
# variant of its own: compiled on a fresh cache, minutes; a second or less once cached)

@pytest.fixture(scope="module")
def lift10():
    from twinlift import Mission
    return Mission.from_yaml(EX / "paper_mission.yaml", LIFT).with_overrides({"mission.controller.rate_hz": 10})


@pytest.fixture(scope="module")
def python_run(lift10):
    from twinlift.control import PythonController
    calls = []

    def counted(c):
        calls.append(c.step)
        return python_paper_law.control(c)
    run = lift10.with_controller(PythonController(counted)).run()
    return run, calls


@pytest.mark.slow
def test_the_python_law_flies_the_same_law_compiled_at_the_same_rate(lift10, python_run):
    """The paper's law at 10 Hz (sample and hold every 8 steps of 0.0125 s), compiled
    (tests/paper_law.py) and as a numpy function (tests/python_paper_law.py): the same series
    of the state, the controls the plant got and the tensions within 1e-8 relative to each
    column's range over the 10-s lift (the two least squares differ by rounding, 1e-16, which
    the closed loop carries). Not compared: out_, sas_, sat_ and v (a compiled law computes
    them every step, kind python its controls at the samples only; module python_law)."""
    from twinlift.control.interface import Controller
    run, calls = python_run
    ref = lift10.with_controller(Controller(paper_law.build)).run()
    assert run.complete and ref.complete
    assert calls == list(range(0, 801, 8)), calls[:5]   # the samples: every 8 steps from 0, the last row's too
    a, b = ref.series, run.series
    assert list(a.columns) == list(b.columns) and len(a) == len(b) == 801
    skip = ("out_", "sas_", "sat_", "v_")
    cols = [c for c in a.columns if not c.startswith(skip)]
    A, B = a[cols].to_numpy(), b[cols].to_numpy()
    scale = np.maximum(np.ptp(A, axis=0), 1.0)   # columns that hardly move (the bar's pitch): absolute
    err = np.abs(A - B).max(axis=0) / scale
    worst = cols[int(np.argmax(err))]
    assert err.max() < 1e-9, (worst, err.max())     # measured: 4e-11 (theta3, rad), 5e-13 of T's range
    # the plant's input is held: constant over each sample's 8 steps, and it moves at the samples
    u = b[U].to_numpy()[:800].reshape(100, 8, 8)
    assert np.array_equal(u, np.repeat(u[:, :1], 8, axis=1))
    assert np.abs(np.diff(u[:, 0], axis=0)).max() > 1e-6


@pytest.mark.slow
def test_a_bad_return_in_flight_stops_the_run_in_one_line(lift10, python_run):
    """A function returning a wrong name, a NaN at t = 0.5 s or raising: ConfigError in one
    line naming the law and the time (the same prepared setup, another function: fly); and
    linear.linearize_step refuses kind python in one line."""
    from twinlift.control import PythonController
    from twinlift.errors import ConfigError
    from twinlift.flight.fly import fly
    setup = python_run[0].setup

    def nan_later(c):
        return {"u": c.u_trim.vector * (np.nan if c.t >= 0.5 else 1.0)}

    def wrong(c):
        return {"theta0": 0.1}

    def raises(c):
        return {"u": c.parameters["missing"]}
    from twinlift.linear.twin import linearize_step
    with pytest.raises(ConfigError, match="kind python .* cannot be linearized"):
        linearize_step(setup)
    for f, words in ((nan_later, "at t = 0.5 s: 'u': expected finite numbers"),
                     (wrong, "'theta0': not a control"),
                     (raises, "failed at t = 0 s: KeyError: 'missing'")):
        with pytest.raises(ConfigError) as e:
            fly(dataclasses.replace(setup, python_law=PythonController(f)))
        msg = str(e.value)
        assert "\n" not in msg and f"test_python_law:{f.__name__} (kind python)" in msg and words in msg, msg


@pytest.mark.slow
def test_another_body_or_other_parameters_compile_nothing(tmp_path, lift10, python_run):
    """After a kind python run, a mission file naming another function (a new file, another
    body) with parameters, and the same with other parameters, compile nothing (compiled.LOG)
    and fly different runs: the parameters reach the function. The function scales the
    paper's law's correction by its parameter `gain`: 1 flies python_run's series."""
    from twinlift import Mission, compiled
    (tmp_path / "scaled.py").write_text(
        "import sys\nsys.path.insert(0, %r)\nimport python_paper_law\n\n\n"
        "def control(c):\n"
        "    out = python_paper_law.control(c)\n"
        "    c.state['n'] = c.state.get('n', 0) + 1\n"
        "    return {'u': c.u_sas.vector + c.parameters['gain'] * (out['u'] - c.u_sas.vector), 'v': out['v']}\n"
        % str(EX.parent / "tests"))
    (tmp_path / "m.yaml").write_text((EX / "paper_mission.yaml").read_text())
    misses = len(compiled.LOG.misses)
    m = Mission.from_yaml(tmp_path / "m.yaml", [*LIFT, "mission.controller.kind=python",
                                                "mission.controller.law=scaled.py:control",
                                                "mission.controller.rate_hz=10"])
    one = m.with_overrides({"mission.controller.parameters.gain": 1.0}).run()
    half = m.with_overrides({"mission.controller.parameters.gain": 0.5}).run()
    assert len(compiled.LOG.misses) == misses, compiled.LOG.misses[misses:]
    ref = python_run[0].series
    assert np.array_equal(one.series["z4"].to_numpy(), ref["z4"].to_numpy())
    assert np.abs(half.series["z4"].to_numpy() - ref["z4"].to_numpy()).max() > 0.01



@pytest.mark.slow
def test_with_sensors_and_delays_it_sees_what_the_compiled_law_sees(lift10):
    """With sensor noise, a sensor delay of 2 steps and a computation delay of 2 steps, the
    numpy law at 10 Hz flies the compiled one's series (as above): its c.x is the
    measurement the step's law sees (the same noise of the same step, the state of 2 steps
    before) and its held controls pass through the same delay line. Without the same
    measurement the runs differ by far more (the noise alone moves the tensions by pounds)."""
    from twinlift.control import PythonController
    from twinlift.control.interface import Controller
    dt = lift10.config.mission.time_step_s
    m = lift10.with_overrides({"mission.sensors": {"seed": 3, "noise": {"position_ft": 0.05, "attitude_deg": 0.05},
                                                   "delay_s": 2 * dt},
                               "mission.controller.delay_s": 2 * dt})
    ref = m.with_controller(Controller(paper_law.build)).run()
    run = m.with_controller(PythonController(python_paper_law.control)).run()
    assert ref.complete and run.complete
    skip = ("out_", "sas_", "sat_", "v_")
    cols = [c for c in ref.series.columns if not c.startswith(skip)]
    assert any(c.startswith("measured_") for c in cols)
    A, B = ref.series[cols].to_numpy(), run.series[cols].to_numpy()
    err = np.abs(A - B).max(axis=0) / np.maximum(np.ptp(A, axis=0), 1.0)
    assert err.max() < 1e-9, (cols[int(np.argmax(err))], err.max())
    quiet = lift10.with_overrides({"mission.controller.delay_s": 2 * dt}).with_controller(
        PythonController(python_paper_law.control)).run()
    assert np.abs(quiet.series["T1"].to_numpy() - run.series["T1"].to_numpy()).max() > 1.0


@pytest.mark.slow
def test_a_sample_held_across_flys_chunks(lift10):
    """At 2.5 Hz a sample holds 32 steps and fly's chunks are 400 (400 = 12 x 32 + 16): the
    held controls carry across the chunk boundary (they are not the law's parameters'
    defaults there) and the series is the compiled law's at 2.5 Hz, as above."""
    from twinlift.control import PythonController
    from twinlift.control.interface import Controller
    m = lift10.with_overrides({"mission.controller.rate_hz": 2.5})
    ref = m.with_controller(Controller(paper_law.build)).run()
    run = m.with_controller(PythonController(python_paper_law.control)).run()
    assert ref.complete and run.complete and run.setup.stepper.chunk % 32 != 0
    cols = [c for c in ref.series.columns if not c.startswith(("out_", "sas_", "sat_", "v_"))]
    A, B = ref.series[cols].to_numpy(), run.series[cols].to_numpy()
    err = np.abs(A - B).max(axis=0) / np.maximum(np.ptp(A, axis=0), 1.0)
    assert err.max() < 1e-9, (cols[int(np.argmax(err))], err.max())   # measured: 7e-11 (theta3)
    # what the step's law part output at every step (u_trim + sas_ + out_, the held controls,
    # rebuilt from the series as tests/test_timing.py does) is what the plant got: the held
    # controls at every step, the 16 steps after the boundary at 400 too (the plant's input
    # alone would not show it: the delay line holds it between samples)
    s = run.series
    free = s[[f"sat_{n}" for n in U]].to_numpy() == 0          # where the step did not clip it
    law = (np.degrees(run.setup.trim.u)[None, :] + s[[f"sas_{n}" for n in U]].to_numpy()
           + s[[f"out_{n}" for n in U]].to_numpy())
    assert free[400:416].all() and np.abs(law - s[U].to_numpy())[free].max() < 1e-9
