"""Beyond the paper's one mission (issue 13): headings and turns, routes, load-swing
damping, power, and the monitors that stop or warn.

Sideslip is computed here from the body axes (the ground velocity resolved in each
helicopter's yaw frame), not with the scorecard's formula; route timing is checked
against the quintic's closed-form peaks.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from twinlift import Mission
from twinlift.control import routes
from twinlift.aero.frames import KT
from twinlift.config import schema

from conftest import EX

SEG = "mission.segments"


def _sideslip_deg(s, i):
    """Sideslip of helicopter i (deg), |beta| <= 90 (flying rearward counts as aligned),
    and its ground speed (kt): v resolved in the yaw frame, beta = atan2(v_y, v_x)."""
    psi = np.radians(s[f"psi{i}"].to_numpy())
    vx, vy = s[f"xd{i}"].to_numpy(), s[f"yd{i}"].to_numpy()
    vbx = np.cos(psi) * vx + np.sin(psi) * vy
    vby = -np.sin(psi) * vx + np.cos(psi) * vy
    beta = np.degrees(np.arctan(vby / np.where(np.abs(vbx) > 1e-12, vbx, 1e-12)))
    return beta, np.hypot(vx, vy) / KT


@pytest.fixture(scope="module")
def lateral():
    return Mission.from_yaml(EX / "lateral_turns.yaml", ["output.figures=false"]).run()


def test_lateral_move_turns_into_its_path(lateral):
    """1000 ft sideways in 80 s: the helicopters turn about 90 deg into the path, fly with
    their sideslip below 10 deg once faster than 10 kt, and turn back when they stop."""
    s = lateral.series
    assert lateral.complete
    for i in (1, 2):
        beta, v = _sideslip_deg(s, i)
        assert v.max() > 13.0
        assert np.abs(beta[v > 10.0]).max() < 10.0
        assert 80.0 < s[f"psi{i}"].max() < 100.0
        assert abs(s[f"psi{i}"].iloc[-1]) < 5.0
    assert lateral.summary["checks"]["final_position_error"]["value"] < 2.0


def test_heading_commands_have_no_steps(lateral):
    """psi_c moves at most rate_limit * dt per step (10 deg/s default) and its rate at most
    the acceleration the second-order filter can give in a step."""
    s = lateral.series
    dt = lateral.setup.dt
    h = schema.Heading(policy="blended")
    for i in (1, 2):
        step = np.abs(np.diff(s[f"yc_psi{i}"].to_numpy()))
        assert step.max() <= h.rate_limit_dps * dt + 1e-9
        assert step.max() > 0.5 * h.rate_limit_dps * dt  # the turn does use the rate


def test_fast_lateral_move_keeps_sideslip_small_above_15_kt():
    """The same move in 45 s (peak 24.5 kt): sideslip below 10 deg above 15 kt."""
    r = Mission.from_yaml(EX / "lateral_turns.yaml", [f"{SEG}[1].duration_s=45", "output.figures=false"]).run()
    assert r.complete
    for i in (1, 2):
        beta, v = _sideslip_deg(r.series, i)
        assert v.max() > 20.0
        assert np.abs(beta[v > 15.0]).max() < 10.0
    assert r.summary["metrics"]["sideslip_peak_deg_1"] < 10.0


def test_forward_then_back_does_not_spin_the_helicopters():
    """1000 ft forward, then back: the blended policy flies the way back rearward
    (reverse: true) instead of turning 180 deg; headings stay within 20 deg."""
    r = Mission.from_yaml(EX / "paper_mission.yaml", [
        "mission.end_time_s=150", "output.figures=false", "mission.heading={policy: blended}",
        f"{SEG}=[{{channel: height, start_s: 0, duration_s: 6, target_ft: 25}}, "
        "{channel: xbar, start_s: 6, duration_s: 60, target_ft: 1000}, "
        "{channel: xbar, start_s: 70, duration_s: 60, target_ft: -1000}]"]).run()
    assert r.complete
    for i in (1, 2):
        assert np.abs(r.series[f"psi{i}"]).max() < 20.0


def test_hover_turn_of_the_formation():
    """The formation turns 90 deg about the load: the bar's heading changes by 90 deg, the
    helicopters turn with it and keep station (separation commands rotated), the load
    stays near its hover point and the cables share it evenly."""
    r = Mission.from_yaml(EX / "hover_turn.yaml", ["output.figures=false"]).run()
    s = r.series
    assert r.complete
    assert s["psi3"].iloc[-1] - s["psi3"].iloc[0] == pytest.approx(90.0, abs=1.0)
    for i in (1, 2):
        assert s[f"psi{i}"].iloc[-1] == pytest.approx(90.0, abs=2.0)
    drift = np.hypot(s["x4"] - s["x4"].iloc[0], s["y4"] - s["y4"].iloc[0])
    assert drift.max() < 5.0
    assert (s["T1"] - s["T2"]).abs().max() < 500.0
    for k in ("dx", "dy"):
        assert (s[f"y_{k}"] - s[f"yc_{k}"]).abs().max() < 1.0


def test_route_leg_timing_matches_the_quintic():
    """Each leg lasts the shortest quintic with peak speed 1.875 d / T <= speed and peak
    acceleration 5.774 d / T^2 <= max_accel; holds and heading turns add their times."""
    r = schema.Route(max_accel_fps2=2.0, waypoints=[
        {"x_ft": 0, "y_ft": 0, "height_ft": 25, "speed_kt": 5, "hold_s": 4},
        {"x_ft": 0, "y_ft": 1000, "height_ft": 25, "speed_kt": 15, "hold_s": 10, "heading_deg": 90},
        {"x_ft": 100, "y_ft": 1000, "height_ft": 25, "speed_kt": 30}])
    segs, t_end = routes.route_segments(r)
    lift = max(1.875 * 25 / (5 * KT), math.sqrt(10 / math.sqrt(3) * 25 / 2.0))
    leg1 = max(1.875 * 1000 / (15 * KT), math.sqrt(10 / math.sqrt(3) * 1000 / 2.0))
    leg2 = max(1.875 * 100 / (30 * KT), math.sqrt(10 / math.sqrt(3) * 100 / 2.0))  # acceleration-bound
    turn = 1.875 * 90 / r.heading_turn_rate_dps
    assert leg2 == pytest.approx(math.sqrt(10 / math.sqrt(3) * 100 / 2.0))
    assert t_end == pytest.approx(lift + 4 + leg1 + max(10, turn) + leg2)
    by = {(g.channel, round(g.t0, 6)): g for g in segs}
    assert by[("ybar", round(lift + 4, 6))].duration == pytest.approx(leg1)
    assert by[("heading", round(lift + 4 + leg1, 6))].change == pytest.approx(math.radians(90))


@pytest.fixture(scope="module")
def square():
    return Mission.from_yaml(EX / "route_square.yaml", ["output.figures=false"]).run()


def test_square_route_with_swing_damping(square):
    """A 1000-ft square at 15 kt with corner holds and swing damping on: the load ends within
    2 ft of the start after the final hold, |T1 - T2| stays below 2,000 lb."""
    m = square.summary["metrics"]
    assert square.complete
    assert m["final_position_error_ft"] < 2.0
    assert m["T1_minus_T2_peak_lb"] < 2000.0
    assert m["sideslip_peak_deg_1"] < 10.0 and m["sideslip_peak_deg_2"] < 10.0


def test_swing_damping_shortens_the_swing():
    """After a 100-ft move along y, the load's swing relative to the helicopters decays
    faster with the damping on than off, halving in under 15 s on both axes (half-life from
    the swing's peaks)."""
    base = ["mission.end_time_s=120", "output.figures=false", "mission.heading={policy: blended}",
            f"{SEG}=[{{channel: height, start_s: 0, duration_s: 6, target_ft: 25}}, "
            "{channel: ybar, start_s: 6, duration_s: 40, target_ft: 100}]"]
    off = Mission.from_yaml(EX / "paper_mission.yaml", base).run().summary["metrics"]
    on = Mission.from_yaml(EX / "paper_mission.yaml", [*base, "mission.swing_damping={enabled: true}"]
                           ).run().summary["metrics"]
    assert on["swing_half_life_s_y"] < 0.5 * off["swing_half_life_s_y"]
    assert on["swing_half_life_s_x"] < 15.0 and on["swing_half_life_s_y"] < 15.0   # issue 13's target


@pytest.mark.parametrize("factor", [0.7, 1.3])
def test_load_mass_error_headings_held_or_stopped(factor):
    """The plant's load 30 % lighter or heavier than the nominal controller believes: the
    blended headings stay within 10 deg, or the run stops (heading; or, +30 %, the lift
    saturates the collective and a helicopter rolls past the envelope, the stop naming the
    saturation) before any heading has drifted past the 30-deg monitor: never the silent
    100-deg drift of the issue."""
    m4 = 734.59 * factor
    r = Mission.from_yaml(EX / "paper_mission.yaml", [
        f"m4={m4:.2f}", "mission.controller_model_parameters={m4: 734.59}", "mission.heading={policy: blended}",
        "output.figures=false"]).run()
    psi = max(np.abs(r.series[f"psi{i}"] - r.series[f"yc_psi{i}"]).max() for i in (1, 2))
    if r.complete:
        assert psi < 10.0
    else:
        stop = r.summary["stopped"]
        assert stop["kind"] == "heading" or "saturated since" in stop["cause"], stop
        assert psi < 31.0


def test_heavy_load_warns_before_and_names_the_saturation():
    """m4 = 900 slug: pre-flight warnings on the trim margins (and power); the stop names
    the control that saturated first and since when."""
    m = Mission.from_yaml(EX / "heavy_load.yaml", ["output.figures=false"])
    setup = m.prepare()
    margins = [w for w in setup.warnings if "below its upper limit" in w]
    assert any("theta0_1" in w for w in margins) and any("theta0TR_1" in w for w in margins)
    assert any("hp at the trim" in w for w in setup.warnings)
    r = m.run(setup=setup)
    if not r.complete:
        cause = r.summary["stopped"]["cause"]
        assert "saturated since t = " in cause and "at its upper limit first" in cause


def test_paper_mission_warns_about_power_only():
    """The paper's own mission: no trim-margin warning (2.5 deg of collective), but the
    power warning (3,520 hp against the 2,828-hp transmission rating)."""
    setup = Mission.from_yaml(EX / "paper_mission.yaml").prepare()
    assert not [w for w in setup.warnings if "limit" in w and "hp" not in w]
    assert [w for w in setup.warnings if "hp at the trim" in w]
