"""trim.formation_heading_deg (issue 28): the whole Eq. 59 formation turned, or into the
mean wind."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import EX

HOVER = ["mission.end_time_s=1", "mission.segments=[]"]


def test_in_still_air_a_turned_formation_is_the_same_trim_turned():
    """Symmetry: in still air the trim of the formation turned by 30 deg (solved by the
    steady-flight trim) has the Eq. 59 trim's blade angles, attitudes and tensions, and its
    bodies' positions relative to the load are the Eq. 59 ones turned by 30 deg about the
    vertical."""
    from twinlift import Mission, signals
    m = Mission.from_yaml(EX / "paper_mission.yaml", HOVER)
    t0 = m.trim()
    t1 = m.with_overrides({"trim.formation_heading_deg": 30}).trim()
    assert np.abs(t1.u - t0.u).max() < 1e-9 and np.abs(t1.T - t0.T).max() < 1e-5
    ix = signals.STATE.index
    for n in ("phi1", "theta1", "phi2", "theta2"):
        assert abs(t1.x[ix(n)] - t0.x[ix(n)]) < 1e-9
    for n, want in (("psi1", 30.0), ("psi2", 30.0), ("psi3", -15.0)):
        assert abs(np.degrees(t1.x[ix(n)]) - want) < 1e-4
    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    for b in (1, 2, 3):
        d0 = t0.x[signals.body_position(b)] - t0.x[signals.body_position(4)]
        d1 = t1.x[signals.body_position(b)] - t1.x[signals.body_position(4)]
        assert np.allclose(d1, [c * d0[0] - s * d0[1], s * d0[0] + c * d0[1], d0[2]], atol=1e-4)


def test_into_the_wind_the_helicopters_face_it_and_the_tail_rotor_is_relieved():
    """15-kt crosswind from 90 deg: into_wind turns the helicopters to 90 deg, and their
    tail-rotor collective moves away from its 32-deg limit (the crosswind's sideslip no
    longer loads the tail rotor)."""
    from twinlift import Mission, signals
    m = Mission.from_yaml(EX / "paper_mission_crosswind.yaml")
    t0 = m.trim()
    t1 = m.with_overrides({"trim.formation_heading_deg": "into_wind"}).trim()
    assert abs(np.degrees(t1.x[signals.STATE.index("psi1")]) - 90.0) < 1e-3
    k = signals.CONTROLS.index("theta0TR_1")
    assert np.degrees(t1.u[k]) < np.degrees(t0.u[k]) - 1.0


def test_into_the_wind_without_a_wind_is_one_line(tmp_path):
    from twinlift import ConfigError, Mission
    m = Mission.from_yaml(EX / "paper_mission.yaml", {"trim.formation_heading_deg": "into_wind"})
    with pytest.raises(ConfigError, match=r"paper_mission.yaml: trim.formation_heading_deg: expected a mean wind"):
        m.trim()
    with pytest.raises(ConfigError, match=r"trim.formation_heading_deg"):
        Mission.from_yaml(EX / "paper_mission.yaml", {"trim.formation_heading_deg": "downwind"})
