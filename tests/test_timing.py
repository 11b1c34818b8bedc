"""mission.controller.rate_hz, delay_s and mission.sensors.delay_s (issue 28,
twinlift.control.timing): the law's output sampled and held, the law's output and the
measurement delayed by whole steps, as delay lines carried by the step."""

from __future__ import annotations

import numpy as np
import pytest


U = [f"u_{n}" for n in ("theta0_1", "A1s_1", "B1s_1", "theta0TR_1", "theta0_2", "A1s_2", "B1s_2", "theta0TR_2")]


@pytest.fixture(scope="module")
def plain(lift):
    return lift.run()


def _law_and_plant(run):
    """(the law's output at each step as it computed it, the plant's input), rad (K x 8).
    The law's output is u_in + u_out (Eq. 57; the series' sas_ = u_in - u_trim and out_ =
    u_out columns), reconstructed from the series independently of the delay line; the
    mission must not saturate (then the step's clipping is the identity)."""
    from twinlift import signals
    s, names = run.series, list(signals.CONTROLS)
    assert not s[[f"sat_{n}" for n in names]].to_numpy().any()
    d2r = np.pi / 180
    law = run.setup.trim.u[None, :] + (s[[f"sas_{n}" for n in names]].to_numpy()
                                         + s[[f"out_{n}" for n in names]].to_numpy()) * d2r
    return law, s[names].to_numpy() * d2r


@pytest.mark.slow  # an identity check that compiles its own variant (about 12 s fresh); the fast tier keeps the delay's shift
def test_rate_equal_to_the_step_rate_and_no_delay_fly_the_plain_run(lift, plain):
    """rate_hz = 1 / time_step_s and delay_s 0: a line of length 0 sampling every step, the
    run is the one without the setting bit for bit (another compiled step)."""
    run = lift.with_overrides({"mission.controller.rate_hz": 80, "mission.controller.delay_s": 0}).run()
    assert run.setup.structure.control_line == 0 and run.complete
    assert run.setup.structure.name() != plain.setup.structure.name()
    assert np.array_equal(run.series.to_numpy(), plain.series.to_numpy(), equal_nan=True)
    law, u = _law_and_plant(plain)
    assert np.abs(law - u).max() < 1e-12   # the reconstruction of the law's output is exact


def test_a_delay_of_k_steps_shifts_the_laws_output_by_k(lift, plain):
    """delay_s = 3 dt: the plant's input at step j is the law's output of step j - 3 of the
    same run (the trim's control before), and the run differs from the plain one; a delay
    of 4 steps is another number for the same compiled line (length 4): nothing recompiles."""
    dt = lift.config.mission.time_step_s
    run = lift.with_overrides({"mission.controller.delay_s": 3 * dt}).run()
    assert run.complete and run.setup.structure.control_line == 4
    law, u = _law_and_plant(run)
    assert np.abs(u[3:] - law[:-3]).max() < 1e-12
    assert np.array_equal(u[:3], np.tile(run.setup.trim.u, (3, 1)))
    assert np.abs(u[3:] - law[3:]).max() > 1e-6          # not the law's output of its own step
    assert np.abs(run.series["z4"].to_numpy() - plain.series["z4"].to_numpy()).max() > 1e-6
    k4 = lift.with_overrides({"mission.controller.delay_s": 4 * dt}).run()
    assert k4.setup.structure.key() == run.setup.structure.key()   # the same compiled step
    law, u = _law_and_plant(k4)
    assert np.abs(u[4:] - law[:-4]).max() < 1e-12


def test_sample_and_hold_is_piecewise_constant(lift):
    """rate_hz = 20 at 80 steps a second: the plant's input is the law's output of step
    4 m held over steps 4 m ... 4 m + 3; with delay_s = 2 dt too, shifted by two steps."""
    run = lift.with_overrides({"mission.controller.rate_hz": 20}).run()
    law, u = _law_and_plant(run)
    n = u.shape[0]
    j = np.arange(n)
    assert np.array_equal(u, u[4 * (j // 4)])
    assert np.abs(u[::4] - law[::4]).max() < 1e-12
    assert np.abs(np.diff(u[::4], axis=0)).max() > 1e-6   # it does move between samples
    from twinlift import compiled
    misses = len(compiled.LOG.misses)
    r10 = lift.with_overrides({"mission.controller.rate_hz": 10}).run()   # another rate: nothing compiles
    assert len(compiled.LOG.misses) == misses
    law, u = _law_and_plant(r10)
    assert np.array_equal(u, u[8 * (j // 8)]) and np.abs(u[::8] - law[::8]).max() < 1e-12
    dt = lift.config.mission.time_step_s
    both = lift.with_overrides({"mission.controller.rate_hz": 20, "mission.controller.delay_s": 2 * dt}).run()
    law, u = _law_and_plant(both)
    j = np.arange(2, u.shape[0])
    assert np.abs(u[2:] - law[4 * ((j - 2) // 4)]).max() < 1e-12


@pytest.mark.parametrize("key, value, words", [
    ("mission.controller.rate_hz", 30, "expected a rate that divides the step rate 80 Hz"),
    ("mission.controller.rate_hz", 160, "expected a rate that divides the step rate 80 Hz"),
    ("mission.controller.delay_s", 0.02, "expected a whole number of time steps (0.0125 s), got 0.02 s"),
    ("mission.controller.delay_s", 4.0, "expected a delay of at most 256 time steps, got 320"),
    ("mission.sensors", {"delay_s": 0.03}, "expected a whole number of time steps (0.0125 s), got 0.03 s"),
])
def test_refused_with_one_line(lift, key, value, words):
    from twinlift.errors import ConfigError
    with pytest.raises(ConfigError) as e:
        lift.with_overrides({key: value})
    msg = str(e.value)
    where = key.split(".", 1)[1] + (".delay_s" if key == "mission.sensors" else "")
    assert "\n" not in msg and where in msg and words in msg, msg


def _state(run) -> np.ndarray:
    """The series' true state (K x 48), internal units (rad, rad/s)."""
    from twinlift import signals
    from twinlift.io import results
    x = run.series[list(signals.STATE)].to_numpy().copy()
    x[:, results._angle_rows()] /= results.RAD2DEG
    return x


def _outputs(x) -> np.ndarray:
    """Eq. 50's outputs (K x 14) of states (K x 48), the generated function, in the series'
    units (deg for the angles)."""
    from twinlift import signals
    from twinlift.model import equations
    y = np.array(equations.fn("outputs").map(x.shape[0])(x[:, :signals.NX1].T)).T
    y[:, list(signals.OUTPUT_ANGLES)] *= 180 / np.pi
    return y


def test_a_sensor_delay_of_k_steps_shows_the_law_the_state_of_k_steps_before(lift):
    """mission.sensors.delay_s = 3 dt with noise: the outputs the law computed (the series'
    y_ columns) at step j are Eq. 50's outputs of the true state of step j - 3 (the trim's
    before) plus the measurement error of step j (Sensors.errors), recomputed here from the
    series' state columns; a delay of 4 steps is the same compiled step."""
    from twinlift import signals
    from twinlift.control.sensors import Sensors
    dt = lift.config.mission.time_step_s
    noise = {"position_ft": 0.01, "attitude_deg": 0.01}
    runs = {k: lift.with_overrides({"mission.sensors": {"seed": 3, "noise": noise, "delay_s": k * dt}}).run()
            for k in (3, 4)}
    assert runs[3].setup.structure.sensor_line == 4 and runs[3].setup.structure.key() == runs[4].setup.structure.key()
    for k, run in runs.items():
        assert run.complete
        x = _state(run)
        n = x.shape[0]
        past = np.vstack([np.tile(run.setup.trim.x, (k, 1)), x[:n - k]])
        e = Sensors(3, noise).errors(np.arange(n)).T
        y = run.series[[f"y_{o}" for o in signals.OUTPUTS]].to_numpy()
        assert np.abs(y - _outputs(past + e)).max() < 1e-9
        assert np.abs(y - _outputs(x + e)).max() > 1e-4   # not the state of its own step


def test_sensor_delay_zero_is_the_sensors_run(lift):
    """mission.sensors.delay_s 0 adds no line: the run is the one with the same sensors."""
    noise = {"position_ft": 0.01}
    a = lift.with_overrides({"mission.sensors": {"seed": 1, "noise": noise}}).run()
    b = lift.with_overrides({"mission.sensors": {"seed": 1, "noise": noise, "delay_s": 0}}).run()
    assert b.setup.structure.sensor_line == 0 and b.setup.structure.key() == a.setup.structure.key()
    assert np.array_equal(a.series.to_numpy(), b.series.to_numpy(), equal_nan=True)


@pytest.mark.slow  # 12 s: compiles a step variant (a law with states behind the delay line); the fast tier keeps the delay shift and the hold
def test_a_law_with_states_of_its_own_behind_the_lines(lift):
    """examples/custom_law.py (a law with an integral state of its own) at 40 Hz with a
    2-step computation delay and a 1-step sensor delay: its states and both lines share the
    carried state; the plant's input at step j is the law's output held at the last sample
    at or before j - 2, rebuilt from the series as above."""
    import sys
    from conftest import ROOT
    sys.path.insert(0, str(ROOT / "examples"))
    import custom_law
    from twinlift.control.interface import Controller
    dt = lift.config.mission.time_step_s
    m = lift.with_overrides({"mission.controller.rate_hz": 40, "mission.controller.delay_s": 2 * dt,
                             "mission.sensors": {"seed": 0, "delay_s": dt}})
    run = m.run(controller=Controller(custom_law.build))
    st = run.setup.structure
    assert run.complete and st.controller.n_states > 0 and st.control_line == 4 and st.sensor_line == 4
    law, u = _law_and_plant(run)
    j = np.arange(2, u.shape[0])
    assert np.abs(u[2:] - law[2 * ((j - 2) // 2)]).max() < 1e-12
