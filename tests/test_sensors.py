"""mission.sensors (issue 28, twinlift.control.sensors): the controller sees the true state
plus bias plus white noise reproducible by seed; the plant and the series' state keep the
true state."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import EX

HOVER = ["mission.end_time_s=10", "mission.segments=[]"]
NOISE = {"position_ft": 0.1, "velocity_fps": 0.1, "attitude_deg": 0.05, "rate_dps": 0.1}


def _diff(a, b) -> float:
    """The largest difference of the columns both series have (a run with sensors has the
    measured_ ones too)."""
    return max(float(np.nanmax(np.abs(a[c].to_numpy() - b[c].to_numpy()))) for c in a.columns if c in b.columns)


@pytest.fixture(scope="module")
def hover():
    from twinlift import Mission
    return Mission.from_yaml(EX / "paper_mission.yaml", HOVER)


def test_the_errors_are_the_seeds_and_the_steps_alone():
    """A step's error depends on the seed and its index, not on how the flight is chunked;
    its sample standard deviation is the one asked for (4,000 draws per entry: within 5 %,
    a 4-sigma band of the chi distribution) and the bias is added as given, in radians for
    the angles."""
    from twinlift import signals
    from twinlift.control.sensors import Sensors
    s = Sensors(7, NOISE, {"attitude_deg": 1.0})
    e = s.errors(np.arange(4000))
    assert np.array_equal(np.hstack([s.errors(np.arange(0, 700)), Sensors(7, NOISE, {"attitude_deg": 1.0})
                                     .errors(np.arange(700, 4000))]), e)
    assert not np.array_equal(Sensors(8, NOISE).errors(np.arange(10)), Sensors(7, NOISE).errors(np.arange(10)))
    i_phi, i_x = signals.STATE.index("phi1"), signals.STATE.index("x4")
    assert abs(e[i_phi].mean() - np.pi / 180) < 4 * 0.05 * np.pi / 180 / np.sqrt(4000)   # bias 1 deg
    assert abs(e[i_x].std() / 0.1 - 1) < 0.05
    assert abs(e[i_phi].std() / (0.05 * np.pi / 180) - 1) < 0.05


@pytest.mark.slow  # 11 s: an identity check of the sensors with zero error (compiles a variant); the fast tier keeps the noise statistics and the measured columns
def test_sensors_without_error_fly_the_true_states_run(hover):
    """mission.sensors with zero noise and bias: the law sees x + 0 = x, the run is the
    run without sensors (bitwise: IEEE x + 0 = x)."""
    run = hover.with_overrides({"mission.sensors": {"seed": 1}}).run()
    assert run.setup.structure.sensors and run.complete
    assert _diff(run.series, hover.run().series) == 0.0
    from twinlift import signals
    s = run.series
    assert np.array_equal(s[[f"measured_{n}" for n in signals.STATE]].to_numpy(), s[list(signals.STATE)].to_numpy())


def test_noise_is_reproducible_by_seed_and_changes_the_run(hover):
    """Same seed, same run; another seed, another run; noise changes the run; and a
    change of the numbers (seed, levels) compiles nothing. The paper's law flies the noisy
    hover (10 s) to the end, the load within a foot of its trim."""
    from twinlift import compiled
    noisy = hover.with_overrides({"mission.sensors": {"seed": 1, "noise": NOISE}})
    a = noisy.run()
    misses = len(compiled.LOG.misses)
    b = noisy.run()
    c = noisy.with_overrides({"mission.sensors.seed": 2}).run()
    assert len(compiled.LOG.misses) == misses
    assert a.complete and c.complete
    assert _diff(a.series, b.series) == 0.0
    assert _diff(a.series, c.series) > 1e-6
    clean = hover.run().series
    assert _diff(a.series, clean) > 1e-6
    s = a.series
    assert float(np.hypot(s["x4"] - s["x4"].iloc[0], s["y4"] - s["y4"].iloc[0]).max()) < 1.0


@pytest.mark.slow  # compiles a sensors variant with the delay line (about 11 s fresh); the fast tier keeps the noise's reproducibility
def test_the_series_adds_the_measured_state_when_sensors_are_on(hover):
    """With mission.sensors the series keeps the true state and adds measured_<state> (its
    state's unit), the state the law saw: Eq. 50's outputs of the measured columns are the
    y_ columns the law computed (within 1e-9 ft, deg), with noise and a 2-step delay, and
    the measured columns are the true state of 2 steps before plus Sensors.errors; without
    sensors there are no such columns."""
    from twinlift import signals
    from twinlift.io import results
    from twinlift.model import equations
    from twinlift.control.sensors import Sensors
    plain = hover.run()
    assert not any(c.startswith("measured_") for c in plain.series.columns)
    dt = hover.config.mission.time_step_s
    run = hover.with_overrides({"mission.sensors": {"seed": 5, "noise": NOISE, "delay_s": 2 * dt}}).run()
    s = run.series
    meas = [f"measured_{n}" for n in signals.STATE]
    assert list(s.columns[-len(meas):]) == meas
    units = s.attrs["units"]
    assert units["measured_phi1"] == units["phi1"] == "deg" and units["measured_p4"] == "deg/s"
    assert units["measured_z4"] == "ft (z down)" and units["measured_xd2"] == "ft/s"
    xm = s[meas].to_numpy()
    x = s[list(signals.STATE)].to_numpy()
    ang = results._angle_rows()
    e = Sensors(5, NOISE).errors(np.arange(len(s))).T
    e[:, ang] *= results.RAD2DEG
    trim = run.setup.trim.x.copy()
    trim[ang] *= results.RAD2DEG
    past = np.vstack([np.tile(trim, (2, 1)), x[:-2]])
    assert np.abs(xm - (past + e)).max() < 1e-9
    xr = xm.copy()
    xr[:, ang] /= results.RAD2DEG
    y = np.array(equations.fn("outputs").map(len(s))(xr[:, :signals.NX1].T)).T
    y[:, list(signals.OUTPUT_ANGLES)] *= results.RAD2DEG
    assert np.abs(y - s[[f"y_{o}" for o in signals.OUTPUTS]].to_numpy()).max() < 1e-9
