"""Routes: waypoints turned into the quintic segments the command generator flies; and
all the segments of a flight plan (its own segments and its route's legs).

Each leg between two waypoints is a straight line flown as one quintic in time (Eq. 62's
shape) on xbar and ybar together, and on the load height, so the velocity and
acceleration are zero at each waypoint (the formation stops there: it holds, and turns to
the waypoint's heading during the hold). A quintic over a distance d in a time T has peak
speed 1.875 d / T, peak acceleration 10 / sqrt(3) d / T^2 = 5.774 d / T^2 and peak jerk
60 d / T^3; the leg's duration is the smallest that keeps the speed at the waypoint's
speed_kt and the acceleration below the route's max_accel_fps2 (so the jerk is bounded
too). Heading turns at a waypoint are quintics at the route's heading_turn_rate_dps (peak
rate 1.875 turn / T), inside the hold (a hold too short for the turn is lengthened).

Positions are the load's (x_ft, y_ft relative to the trim's load position; height up,
relative to the trim's); internally the channels are xbar, ybar (the helicopters' mean
position moves with the load) and height.
"""

from __future__ import annotations

import math

from ..aero.frames import DEG, KT
from ..signals import CHANNELS
from .commands import Segment

#: peak speed, acceleration and jerk of the normalized quintic (per unit distance and time)
QUINTIC_PEAK_SPEED = 1.875
QUINTIC_PEAK_ACCEL = 10.0 / math.sqrt(3.0)
QUINTIC_PEAK_JERK = 60.0


def leg_duration(distance_ft: float, speed_fps: float, max_accel_fps2: float) -> float:
    """The shortest quintic leg with peak speed <= speed and peak acceleration <= max_accel."""
    if distance_ft <= 0:
        return 0.0
    return max(QUINTIC_PEAK_SPEED * distance_ft / speed_fps, math.sqrt(QUINTIC_PEAK_ACCEL * distance_ft / max_accel_fps2))


def route_segments(route) -> tuple[list[Segment], float]:
    """(segments, end time s) of a config.schema.Route."""
    segs: list[Segment] = []
    t = route.start_s
    x = y = h = 0.0
    heading = 0.0  # the formation's heading change so far (deg)
    turn_rate = route.heading_turn_rate_dps
    for wp in route.waypoints:
        dx, dy, dh = wp.x_ft - x, wp.y_ft - y, wp.height_ft - h
        dist = math.hypot(dx, dy)
        T = max(leg_duration(dist, wp.speed_kt * KT, route.max_accel_fps2),
                leg_duration(abs(dh), wp.speed_kt * KT, route.max_accel_fps2))
        if T > 0:
            for ch, change in (("xbar", dx), ("ybar", dy), ("height", dh)):
                if change != 0:
                    segs.append(Segment(ch, t, T, change))
            t += T
        x, y, h = wp.x_ft, wp.y_ft, wp.height_ft
        hold = wp.hold_s
        if wp.heading_deg is not None and wp.heading_deg != heading:
            turn = wp.heading_deg - heading
            Tt = QUINTIC_PEAK_SPEED * abs(turn) / turn_rate
            segs.append(Segment("heading", t, Tt, turn * DEG))
            heading = wp.heading_deg
            hold = max(hold, Tt)
        t += hold
    return segs, t


def plan_segments(plan) -> list[Segment]:
    """The segments of a flight plan (a mission file's ``mission`` section,
    config.schema.FlightPlan) as quintic moves: its segments, whose targets are relative to
    the start, as changes (ft, and rad for the heading channel), then the route's legs."""
    last = {ch: 0.0 for ch in (*CHANNELS, "heading")}
    out = []
    for s in sorted(plan.segments, key=lambda s: s.start_s):
        scale = DEG if s.channel == "heading" else 1.0
        out.append(Segment(s.channel, s.start_s, s.duration_s, (s.target - last[s.channel]) * scale))
        last[s.channel] = s.target
    if plan.route is not None:
        out += route_segments(plan.route)[0]
    return out
