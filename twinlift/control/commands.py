"""Command trajectories y_c, y_c', y_c'' of the 14 outputs (paper Eqs. 60-62), in numpy.

Path commands are sums of quintic segments (Eq. 62): a segment of output k starting at t0,
lasting T and moving the output by `change` adds
    change * s(tau),  s = 10 tau^3 - 15 tau^4 + 6 tau^5,  tau = clip((t - t0) / T, 0, 1),
whose velocity and acceleration vanish at both ends. Channels: xbar, ybar (ft) and the
load height (ft, up; z4_c = z4_trim - height). Separation commands hold the trim values
(Eq. 61: with vertical cables dx = L sin 45 deg, dy = L cos 45 deg, dz = 0 at the paper's
initial condition), and x4 - xbar, y4 - ybar hold their trim values too. The attitude
commands phi_c, theta_c are the trim attitudes (their K_P are 0 in Table 3, so only
their zero rate commands act). Headings (Eq. 60) point each helicopter along its commanded
ground velocity, psi_1c = atan2(ybar_c' + dy_c'/2, xbar_c' + dx_c'/2) and psi_2c with the
minus signs; below `hold_speed` (ft/s) the last heading is held (the trim heading at the
start), with zero rate, so the command is defined at zero speed too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..signals import HEADINGS

from ..signals import CHANNEL_OUTPUT as CHANNEL_INDEX  # output index (height acts on z4)
from ..signals import CHANNELS


@dataclass(frozen=True)
class Segment:
    """One quintic move of a channel: from t0 (s) for duration (s), by `change` (ft)."""

    channel: str
    t0: float
    duration: float
    change: float


def quintic(t, t0, duration, duration2=None, duration3=None):
    """(s, s', s'', s''') of the normalized quintic at times t (arrays). duration2,
    duration3: duration**2 and **3 if already known (ChannelPlan: each segment's, computed
    as here, so that arrays of durations give the same bits as each one alone)."""
    t = np.asarray(t, float)
    tau = np.clip((t - t0) / duration, 0.0, 1.0)
    inside = (t > t0) & (t < t0 + duration)
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    sd = 30 * tau**2 * (1 - tau) ** 2 / duration
    sdd = 60 * tau * (1 - tau) * (1 - 2 * tau) / (duration**2 if duration2 is None else duration2)
    sddd = np.where(inside, 60 * (1 - 6 * tau + 6 * tau**2) / (duration**3 if duration3 is None else duration3), 0.0)
    return s, sd, sdd, sddd


class ChannelPlan:
    """One channel's segments, indexed so that the commands at any times cost O(log n) per
    time for n segments (issue 27: a 10,000-waypoint route's cost grew with steps x
    waypoints). When the channel's segments are in time order and do not overlap (what the
    mission file's validation and routes give), at most one is moving at any time: the
    completed ones add their whole change (a prefix sum, added in the same order as the
    plain sum), the last one that ended and the moving one their quintic (just past its
    end, (t - t0) / duration may round below 1): the numbers are bit-identical to the plain
    sum's. Other lists are summed plainly."""

    def __init__(self, segments, channel):
        segs = [s for s in segments if s.channel == channel]
        self.segments = segs
        t0 = np.array([s.t0 for s in segs], float)
        dur = np.array([s.duration for s in segs], float)
        ends = t0 + dur
        self.indexed = bool(len(segs) == 0 or (np.all(np.diff(t0) >= 0) and np.all(ends[:-1] <= t0[1:])))
        self.t0, self.dur, self.ends = t0, dur, ends
        self.change = np.array([s.change for s in segs], float)
        self.dur2 = np.array([s.duration**2 for s in segs], float)   # as quintic computes them for one
        self.dur3 = np.array([s.duration**3 for s in segs], float)
        prefix = [0.0]
        for c in self.change:            # sequential, as the plain sum adds them
            prefix.append(prefix[-1] + float(c))
        self.prefix = np.array(prefix)

    def __call__(self, t):
        """Displacement (ft, or rad), velocity, acceleration and jerk at times t."""
        t = np.asarray(t, float)
        if not self.indexed:
            out = [np.zeros_like(t) for _ in range(4)]
            for seg in self.segments:
                for k, val in enumerate(quintic(t, seg.t0, seg.duration)):
                    out[k] += seg.change * val
            return out
        n = len(self.segments)
        t1 = np.atleast_1d(t)
        out = [np.zeros_like(t1) for _ in range(4)]
        if n > 0:
            done = np.searchsorted(self.ends, t1, side="right")     # segments ended at or before t
            # the last one that ended is evaluated too: just past its end, (t - t0) / duration
            # may round below 1, and the plain sum adds what its quintic gives there
            out[0] += self.prefix[np.maximum(done - 1, 0)]
            nxt = np.minimum(done, n - 1)
            for sel, js in ((done >= 1, done - 1),                              # the last that ended
                            ((done < n) & (t1 > self.t0[nxt]), nxt)):           # the one moving
                if np.any(sel):
                    js = js[sel]
                    for k, val in enumerate(quintic(t1[sel], self.t0[js], self.dur[js], self.dur2[js],
                                                    self.dur3[js])):
                        out[k][sel] += self.change[js] * val
        return out if np.ndim(t) else [o[0] for o in out]


def channel_commands(t, segments, channel):
    """Displacement (ft), velocity, acceleration and jerk of one channel at times t."""
    return ChannelPlan(segments, channel)(t)


def headings(vx, vy, ax, ay, jx, jy, psi0, hold_speed=1.0):
    """psi_c (unwrapped), psi_c', psi_c'' along a commanded ground velocity (Eq. 60)."""
    speed2 = vx**2 + vy**2
    moving = speed2 > hold_speed**2
    raw = np.arctan2(vy, vx)
    psi = np.empty_like(raw)
    last = psi0
    for k in range(raw.size):
        if moving[k]:
            # the branch nearest the previous command, so the heading does not jump by 2 pi
            last = last + (raw[k] - last + np.pi) % (2 * np.pi) - np.pi
        psi[k] = last
    v2 = np.where(moving, speed2, 1.0)
    cross = vx * ay - vy * ax
    rate = np.where(moving, cross / v2, 0.0)
    acc = np.where(moving, (vx * jy - vy * jx) / v2 - 2 * cross * (vx * ax + vy * ay) / v2**2, 0.0)
    return psi, rate, acc


def output_commands(t, segments, y_trim, psi_prev=None, velocity=None):
    """(yc, yc', yc'') as arrays of shape (14, len(t)), the paper's policy (Eq. 60).

    y_trim: the 14 outputs at the trim (Eq. 50 order). psi_prev: heading commands of the
    two helicopters just before t[0] (defaults to the trim headings), for continuity
    between chunks of a long run. velocity: the trim's steady ground velocity (ft/s; a
    mission that starts in forward flight), added to xbar and ybar. See Commands for the
    formation's heading channel and the blended heading policy.
    """
    gen = Commands(segments, y_trim, velocity)
    if psi_prev is not None:
        gen.psi_prev = tuple(psi_prev)
    return gen(t)


def _rot(a):
    c, s = np.cos(a), np.sin(a)
    return c, s


class Commands:
    """The command generator of a run: (yc, yc', yc'') chunk by chunk (Eqs. 58, 60-62).

    Channels: xbar, ybar, the load height (quintic segments, plus the trim's steady
    velocity) and the formation's heading (quintic segments of psi_f, rad), each plus a
    command table's history (mission.commands; twinlift.control.command_table) when there is
    one: the formation
    turns about its centre, so the separation commands (dx, dy) and the load's offset
    (x4 - xbar, y4 - ybar) are their trim values rotated by psi_f (with the rotation's rates).

    Helicopter headings: heading=None or policy "paper": Eq. 60 along each helicopter's
    commanded velocity, held below hold_speed; policy "blended" (config.schema.Heading):
    a target that is the formation's heading (trim heading + psi_f) when slow and the
    velocity's direction (or its reverse, whichever is nearer) when faster than v_on,
    blended by a smoothstep of the speed in between, followed by a critically damped
    second-order filter with a rate limit, carried across chunks: no steps in psi_c.
    """

    def __init__(self, segments, y_trim, velocity=None, heading=None, dt: float = 0.0125, table=None):
        self.segments = list(segments)
        self.table = table  # a control.command_table.CommandTable (mission.commands) or None
        self.y_trim = np.asarray(y_trim, float)
        self.velocity = None if velocity is None or not np.any(velocity[:2]) else np.asarray(velocity, float)
        self.heading = heading if heading is not None and heading.policy != "paper" else None
        self.dt = dt
        self.psi_prev = None
        psi0 = self.y_trim[list(HEADINGS)]
        self._filter = [np.array([psi0[i], 0.0]) for i in range(2)]  # (psi, psi') per helicopter

    def _plan(self, channel) -> ChannelPlan:
        plans = self.__dict__.setdefault("_plans", {})
        if channel not in plans:
            plans[channel] = ChannelPlan(self.segments, channel)
        return plans[channel]

    def channel(self, t, channel):
        """(change, rate, acceleration, jerk) of a channel at times t: its segments' (the moving
        leg found by binary search, ChannelPlan) and, with a command table, the table's (ft or
        rad)."""
        out = self._plan(channel)(t)
        if self.table is not None and channel in self.table.channels:
            out = [a + b for a, b in zip(out, self.table.channel(t, channel))]
        return out

    def formation_heading(self, t):
        """(psi_f, psi_f', psi_f'') of the heading channel (rad)."""
        d, v, a, _ = self.channel(t, "heading")
        return d, v, a

    def _translation(self, t):
        """(yc, yc', yc'', jerk, psi_f) without the helicopters' headings, and each
        helicopter's commanded ground velocity and acceleration (Eq. 60: xbar' +- dx'/2,
        ybar' +- dy'/2)."""
        n = t.size
        y0 = self.y_trim
        yc = np.repeat(y0[:, None], n, axis=1)
        ycd = np.zeros((14, n))
        ycdd = np.zeros((14, n))
        jerk = {}
        for ch in CHANNELS:
            d, v, a, jerk[ch] = self.channel(t, ch)
            k = CHANNEL_INDEX[ch]
            sign = -1.0 if ch == "height" else 1.0  # height up, z4 down
            yc[k] += sign * d
            ycd[k] = sign * v
            ycdd[k] = sign * a
        if self.velocity is not None:
            for k, ch in enumerate(("xbar", "ybar")):
                i = CHANNEL_INDEX[ch]
                yc[i] += self.velocity[k] * t
                ycd[i] += self.velocity[k]
        pf, pfd, pfdd = self.formation_heading(t)
        if np.any(pf) or np.any(pfd):
            c, s = _rot(pf)
            for i, j in ((3, 4), (6, 7)):  # (dx, dy) and (x4 - xbar, y4 - ybar)
                a0, b0 = y0[i], y0[j]
                rx, ry = c * a0 - s * b0, s * a0 + c * b0          # R(psi_f) v0
                yc[i], yc[j] = rx, ry
                ycd[i], ycd[j] = -pfd * ry, pfd * rx              # psi_f' J R v0
                ycdd[i] = -pfdd * ry - pfd ** 2 * rx
                ycdd[j] = pfdd * rx - pfd ** 2 * ry
        vel = [(ycd[0] + sgn * ycd[3] / 2, ycd[1] + sgn * ycd[4] / 2, ycdd[0] + sgn * ycdd[3] / 2,
                ycdd[1] + sgn * ycdd[4] / 2) for sgn in (1.0, -1.0)]
        return yc, ycd, ycdd, jerk, (pf, pfd, pfdd), vel

    def __call__(self, t):
        t = np.atleast_1d(np.asarray(t, float))
        y0 = self.y_trim
        yc, ycd, ycdd, jerk, (pf, pfd, pfdd), vel = self._translation(t)
        ahead = None
        if self.heading is not None:  # the commanded velocity one filter delay ahead
            ahead = self._translation(t + 2.0 / self.heading.omega_rad_s)[-1]
        for i, k in enumerate(HEADINGS):
            if self.heading is None:
                psi0 = y0[k] if self.psi_prev is None else self.psi_prev[i]
                vx, vy, ax, ay = vel[i]
                jx = jerk["xbar"]
                jy = jerk["ybar"]
                yc[k], ycd[k], ycdd[k] = headings(vx, vy, ax, ay, jx, jy, psi0)
                if np.any(pf) or np.any(pfd):  # a formation turn at low speed: turn with it
                    slow = vx ** 2 + vy ** 2 <= 1.0
                    yc[k] = np.where(slow, y0[k] + pf, yc[k])
                    ycd[k] = np.where(slow, pfd, ycd[k])
                    ycdd[k] = np.where(slow, pfdd, ycdd[k])
            else:
                yc[k], ycd[k], ycdd[k] = self._blended(i, vel[i][:2], ahead[i][:2], y0[k] + pf)
        self.psi_prev = (yc[HEADINGS[0], -1], yc[HEADINGS[1], -1])
        return yc, ycd, ycdd

    def _blended(self, i, now, ahead, hold):
        """The blended policy's filtered heading command of helicopter i over a chunk.

        now, ahead: the commanded ground velocity (vx, vy) at t and one filter delay
        (2 / omega) later: the target follows whichever is faster, so the turn into the
        path starts before the speed builds up (the filter's lag taken out) and the turn
        back waits until the speed has gone."""
        from ..aero.frames import DEG, KT
        h = self.heading
        s_now, s_ahead = np.hypot(*now), np.hypot(*ahead)
        use_ahead = s_ahead > s_now
        vx = np.where(use_ahead, ahead[0], now[0])
        vy = np.where(use_ahead, ahead[1], now[1])
        speed = np.maximum(s_now, s_ahead)
        lo, hi = h.v_off_kt * KT, h.v_on_kt * KT
        w = np.clip((speed - lo) / (hi - lo), 0.0, 1.0)
        w = w * w * (3 - 2 * w)  # smoothstep: no corner in the target
        along = np.arctan2(vy, vx)
        off = (along - hold + np.pi) % (2 * np.pi) - np.pi          # velocity direction from the hold heading
        if h.reverse:                                              # fly rearward rather than turn > 90 deg
            off = np.where(off > np.pi / 2, off - np.pi, np.where(off < -np.pi / 2, off + np.pi, off))
        target = hold + w * off
        om, rmax, dt = h.omega_rad_s, h.rate_limit_dps * DEG, self.dt
        psi, r = self._filter[i]
        out = np.empty((3, target.size))
        for k in range(target.size):
            acc = om * om * (target[k] - psi) - 2.0 * om * r
            r_new = min(max(r + dt * acc, -rmax), rmax)
            acc = (r_new - r) / dt
            out[:, k] = psi, r, acc
            psi, r = psi + dt * r_new, r_new
        self._filter[i] = np.array([psi, r])
        return out[0], out[1], out[2]
