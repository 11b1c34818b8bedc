"""Twin-lift trim: the paper's Eq. 59 hover (Table 2) and steady flight in a steady wind.

**Eq. 59 (still air, at rest).** x2 = 0 and x2' = 0. Fixed by Eq. 59: the load at (x4, y4,
z4), psi1 = psi2 = 0, cables c1 and c2 vertical, phi3 = theta3 = theta_t = phi4 = theta4 = 0,
psi3 = psi4 = -45 deg. Free directions that no force holds at rest are fixed there too: the
load's yaw about its ball joint (psi4) and the bar's spin about its own axis (theta3). Given
the helicopter attitudes, the helicopter c.g.s follow from the vertical cables and r_{i* i} =
h_i k_i (twinlift.model.geometry.hover_state_expr). Solved: phi_i, theta_i and the four
controls of each helicopter (12 unknowns) from the 12 acceleration components of the two
helicopters, with CasADi's Newton rootfinder. With the helicopters at rest the bar and load
hang at rest under them (the configuration is their static equilibrium), which the residual
over all 48 state derivatives checks. The rotor state is the physical one (u(t - dt) = u(t)
at rest).

**Steady flight (any steady wind, any steady velocity).** Every body moves with the same
inertial velocity V (zero rates) through a steady air field (the wind at each aerodynamic
point, twinlift.signals.AIR_POINTS); only V minus the wind matters, so hovering in a 20 kt
wind and flying 20 kt in still air are the same trim (tested). The unknowns are all the
configuration's free angles: the direction of the helicopter cables c1, c2 (pitch and roll
of the cable, as in Eq. 59; the two cables are taken PARALLEL, which fixes the formation's
two free directions: the helicopters could otherwise hold the bar with any pair of
tensions pulling along it), the bar's roll phi3 and pitch theta3 = theta_t (the bridle
triangle), the load's attitude phi4, theta4, psi4, the helicopter attitudes phi_i, theta_i
and the eight controls: 19 unknowns. Fixed: the load position, the helicopter headings
psi_i (the track when flying, else 0) and the bar heading psi3. Equations: all 24
accelerations vanish (19 independent: the 4 cable constraints hold by construction and the
bar's spin about its own axis is neutral), solved by Gauss-Newton from the Eq. 59 trim,
stepping the air-relative velocity up in stages. The load yaw settles where the load's yaw
moment vanishes and is restoring (a stable weathervane).

A trim is refused (TrimError, exit status 3) when it does not converge, is not finite,
needs a slack cable (negative tension) or needs controls beyond the limits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..model import geometry, params as mb_params, system
from ..model.structure import Structure
from .. import signals
from ..aero import uh60
from ..errors import ConfigError, TrimError

DEG = math.pi / 180
CONTROL_NAMES = signals.CONTROL_NAMES
#: the twelve Eq. 59 equations (helicopter accelerations)
EQ59_EQUATIONS = tuple(f"{a}{i}" for i in (1, 2) for a in ("xdd", "ydd", "zdd", "pd", "qd", "rd"))
#: the unknowns of the steady-flight trim (rad)
GENERAL_UNKNOWNS = ("theta_c", "phi_c", "phi3", "theta3", "phi4", "theta4", "psi4",
                    "phi1", "theta1", "phi2", "theta2", *signals.CONTROLS)

TwinTrimError = TrimError  # the name of earlier versions


@dataclass
class TwinTrim:
    """A trim: the state, the controls, the rotor state and what is reported.

    attitudes (phi1, theta1, phi2, theta2) rad; u the eight blade angles (rad, Eq. 36); x
    the state (48, internal units); z the rotor states (2 NZ); T the tensions (lb);
    residual max |x'| over all 48 entries; velocity the common inertial velocity (ft/s);
    air the steady air input it was trimmed in (36, ft/s)."""

    attitudes: np.ndarray
    u: np.ndarray
    x: np.ndarray
    z: np.ndarray
    T: np.ndarray
    residual: float
    residual_equations: float
    sticks: list
    limits_hit: list
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    air: np.ndarray = field(default_factory=system.still_air)
    method: str = "eq59"

    def helicopter(self, i: int) -> dict:
        phi, theta = self.attitudes[2 * i:2 * i + 2]
        ui = self.u[4 * i:4 * i + 4]
        d = {"phi_deg": phi / DEG, "theta_deg": theta / DEG}
        for name, val in zip(CONTROL_NAMES, ui):
            d[f"{name}_deg"] = val / DEG
        d.update(self.sticks[i])
        return d

    def geometry(self) -> dict:
        """Cable inclinations (deg from vertical) and how far the load trails the
        helicopters (ft, horizontal, from the midpoint of their hooks)."""
        x1 = self.x[:signals.NX1]
        r = {n: self.x[signals.body_position(n)] for n in (1, 2, 3, 4)}
        R = [np.array(m) for m in system.body_rotations(ca.DM(x1))]
        return {"load_horizontal_offset_ft": float(np.hypot(*(r[4][:2] - 0.5 * (r[1][:2] + r[2][:2])))),
                "load_below_helicopters_ft": float(r[4][2] - 0.5 * (r[1][2] + r[2][2])),
                "load_attitude_deg": [float(v / DEG) for v in self.x[signals.body_angles(4)]],
                "bar_attitude_deg": [float(v / DEG) for v in self.x[signals.body_angles(3)]],
                "helicopter_tilt_deg": [float(math.degrees(math.acos(min(1.0, R[i][2, 2])))) for i in (0, 1)]}

    def as_dict(self) -> dict:
        d = {
            "helicopters": [self.helicopter(0), self.helicopter(1)],
            "tensions_lb": [float(t) for t in self.T],
            "residual": float(self.residual),
            "residual_equations": float(self.residual_equations),
            "limits_hit": self.limits_hit,
            "method": self.method,
        }
        if self.method != "eq59":
            d["velocity_fps"] = [float(v) for v in self.velocity]
            d["geometry"] = self.geometry()
        return d

    to_dict = as_dict

    def check_limits(self, lo, hi) -> None:
        """TrimError if a control lies beyond its limit (lo, hi rad, per helicopter)."""
        outside = limit_report(self.u, lo, hi, margin=-1e-12)
        if outside:
            raise TrimError("the trim needs controls outside the limits: " + "; ".join(outside),
                            controls_deg=_controls_deg(self.u), at_limits=outside,
                            hints=_hints(outside))


def _controls_deg(u) -> dict:
    return {f"{n}{i + 1}_deg": float(u[4 * i + k] / DEG) for i in range(2) for k, n in enumerate(CONTROL_NAMES)}


def _hints(at_limits, P: dict | None = None) -> list:
    tries = []
    if any(a.startswith("theta0") and not a.startswith("theta0TR") for a in at_limits):
        load = f" (m3 + m4 = {(P['m3'] + P['m4']) * P['g']:,.0f} lb)" if P is not None else ""
        tries.append(f"a lighter load{load} or denser air (system.air_density_slug_ft3): the rotors "
                     "cannot carry it within the collective limits")
    elif any(a.startswith("theta0TR") for a in at_limits):
        tries.append("less torque (a lighter load) or wider system.limits_deg.theta0TR")
    elif any(a.startswith(("A1s", "B1s")) for a in at_limits):
        tries.append("the c.g. offsets and attachment heights (system.parameters h1, h2) or wider "
                     "cyclic limits (system.limits_deg.A1s, B1s)")
    return tries


def loaded_lengths(mb: dict, cables: str) -> dict:
    """Parameters whose l1..l4 are the cable lengths in the Eq. 59 configuration.

    Inelastic cables: the parameters themselves. Elastic cables: each unstretched length
    plus its static stretch T_i / k_i (Eq. 29), with the statics of the hanging bar and load
    (a fixed point: the bridle tensions depend on the stretched geometry)."""
    if cables != "elastic":
        return dict(mb)
    from ..vocabulary import PARAM_RANGES
    for i in (1, 2, 3, 4):  # issue 27 item 16: k = 0 was reported as "l1 ... got inf"
        if not mb[f"k{i}"] > 0:
            raise ConfigError(f"system.parameters.k{i}: expected a positive stiffness (lb/ft) with elastic "
                              f"cables (system.cables: elastic; Eq. 29 divides the tension by it), got {mb[f'k{i}']:g}")
    geo = dict(mb)
    top = PARAM_RANGES["lc"][1]
    for _ in range(8):
        try:
            T = geometry.static_tensions(geo)
        except ValueError as exc:  # the stretched bridle no longer closes (geometry's message)
            soft = min((1, 2, 3, 4), key=lambda i: mb[f"k{i}"])
            raise ConfigError(f"system.parameters.k{soft}: the cables' static stretch (T / k, Eq. 29) leaves "
                              f"no hanging configuration ({exc}); expected stiffer cables") from None
        new = {f"l{i}": mb[f"l{i}"] + T[i - 1] / mb[f"k{i}"] for i in (1, 2, 3, 4)}
        for i in (1, 2, 3, 4):
            if not new[f"l{i}"] <= top:
                raise ConfigError(f"system.parameters.k{i}: {mb[f'k{i}']:g} lb/ft stretches cable {i} "
                                  f"({mb[f'l{i}']:g} ft unstretched) by {T[i - 1] / mb[f'k{i}']:.4g} ft under "
                                  f"its static tension of {T[i - 1]:,.0f} lb, beyond a cable's {top:g} ft; "
                                  "expected a stiffer cable")
        done = max(abs(new[k] - geo[k]) for k in new) < 1e-12
        geo.update(new)
        if done:
            break
    return geo


def _equations(plant):
    """g(y; p, pg, a, rho, r4, psi_bar) = helicopter accelerations, y = (phi1, theta1, phi2,
    theta2, u); pg: the parameters with the loaded cable lengths, for the geometry; r4 the
    load position (ft), psi_bar the bar heading (rad). Kept in the compile cache as a
    serialized function (built once: about 0.6 s)."""
    from .. import compiled

    def build():
        f = system.functions(plant)
        y = ca.SX.sym("y", 12)
        p = ca.SX.sym("p", system.NP)
        pg = ca.SX.sym("pg", system.NP)
        a = ca.SX.sym("a", system.NA)
        rho = ca.SX.sym("rho")
        r4 = ca.SX.sym("r4", 3)
        psi_bar = ca.SX.sym("psi_bar")
        air = ca.DM.zeros(signals.NAIR)
        x = geometry.hover_state_expr(y[:4], pg, (r4[0], r4[1], r4[2]), psi_bar)
        u = y[4:]
        z = f["rotor_state"](x, u, a, rho, air)
        x2dot, T = f["accel"](x, u, z, p, a, rho, air)
        g = ca.vertcat(x2dot[0:6], x2dot[6:12])
        G = ca.Function("twin_trim_g", [y, ca.vertcat(p, pg, a, rho, r4, psi_bar)], [g])
        out = ca.Function("twin_trim_state", [y, p, pg, a, rho, r4, psi_bar], [x, z, T])
        yy = ca.SX.sym("yy", 12)
        par = ca.SX.sym("par", 2 * system.NP + system.NA + 5)
        both = ca.Function("twin_trim", [yy, par], [G(yy, par), *out(yy, par[:system.NP],
                           par[system.NP:2 * system.NP], par[2 * system.NP:2 * system.NP + system.NA],
                           par[-5], par[-4:-1], par[-1])])
        return both
    both = compiled.cached_function(f"twin_trim_{plant.cables}", plant.key(), build)
    y = ca.SX.sym("y", 12)
    par = ca.SX.sym("par", both.size1_in(1))
    res = both(y, par)
    G = ca.Function("twin_trim_g", [y, par], [res[0]])
    out = ca.Function("twin_trim_state", [y, par], res[1:])
    return G, out


def default_guess() -> np.ndarray:
    """Start of the Newton iteration: near a loaded UH-60 hover (deg: phi -2, theta 5,
    theta0 26, A1s -2, B1s 1.5, theta0TR 29)."""
    one = [-2.0, 5.0]
    u = [26.0, -2.0, 1.5, 29.0]
    return np.radians(one + one + u + u)


def _finite_params(mb: dict, rho: float) -> None:
    bad = [k for k, v in mb.items() if not (isinstance(v, (int, float)) and math.isfinite(v))]
    if bad or not math.isfinite(rho):
        raise TrimError(f"the parameters are not finite: {', '.join(bad) or 'rho'}")


def trim(structure: Structure, mb: dict, rho: float, load_position=(0.0, 0.0, 0.0),
         psi_bar=-math.pi / 4, guess=None, tol: float = 1e-9, limits=None, aero=None,
         wind=None, velocity=(0.0, 0.0, 0.0), psi_heli=None) -> TwinTrim:
    """The twin-lift trim of a structure (twinlift.model.structure.Structure: its plant part;
    the trim does not fly, so the other choices do not matter). mb: multibody parameters (names of twinlift.model.params); rho
    slug/ft^3; aero: the aerodynamic data vector (default: the tables'); wind: the steady
    air input (system.still_air() layout, 36, ft/s); velocity: the common inertial velocity
    (ft/s). In still air at rest it is the Eq. 59 trim; otherwise the steady-flight trim.

    limits: (lo, hi) blade-angle limits (rad, 4 each) the report checks the controls
    against (default: the helicopter data's, paper Table 2). psi_heli: helicopter headings
    (rad; default 0, or the track when flying)."""
    _finite_params(mb, rho)
    plant = structure.plant  # its functions are the plant's (cached by the plant part alone)
    a = system.aero_vector() if aero is None else np.asarray(aero, float)
    system.check_options(plant, a)
    wind = system.still_air() if wind is None else np.asarray(wind, float)
    velocity = np.asarray(velocity, float)
    base = _trim_eq59(plant, mb, rho, load_position, psi_bar, guess, tol, limits, a)
    if not np.any(wind) and not np.any(velocity) and psi_heli is None:
        return base
    if psi_heli is None:
        speed = float(np.hypot(*velocity[:2]))
        track = math.atan2(velocity[1], velocity[0]) if speed > 1.0 else 0.0
        psi_heli = (track, track)
    return _trim_steady(plant, mb, rho, load_position, psi_bar, limits, a, wind, velocity, psi_heli, base)


def _solve_eq59(plant, name: str, pr, guess, limits, a):
    """Eq. 59 solved by Newton (CasADi rootfinder `name`) for the parameters pr (_equations'
    order): the unknowns y (attitudes, then controls), the residuals g, the state x, z, the
    tensions T (lb), the controls u (rad) and the limits they are at (limit_report)."""
    G, out = _equations(plant)
    solver = ca.rootfinder(name, "newton", G,
                           {"abstol": 1e-10, "max_iter": 60, "error_on_fail": False, "show_eval_warnings": False})
    y0 = default_guess() if guess is None else np.asarray(guess, float)
    with np.errstate(all="ignore"):
        y = np.array(solver(y0, pr)).ravel()
        g = np.array(G(y, pr)).ravel()
        x, z, T = (np.array(v).ravel() for v in out(y, pr))
    u = y[4:]
    lo, hi = limits if limits is not None else uh60.control_limits(system.aero_tables(a)[0])
    return y, g, x, z, T, u, limit_report(u, lo, hi, margin=1e-9)


def _solved_trim(plant, mb, a, rho, y, g, x, z, T, u, at_limits, **extra) -> TwinTrim:
    """The TwinTrim of a converged Eq. 59 solve: its residual over all state derivatives and
    the sticks (in) of its controls."""
    xdot, _, _ = system.evaluate(plant, x, u, mb, a, rho, z=z)
    P_heli = system.aero_tables(a)[0]
    sticks = [_sticks(P_heli, u[4 * i:4 * i + 4], y[2 * i + 1]) for i in range(2)]
    return TwinTrim(attitudes=y[:4], u=u, x=x, z=z, T=T, residual=float(np.abs(xdot).max()),
                    residual_equations=float(np.abs(g).max()), sticks=sticks, limits_hit=at_limits, **extra)


def _trim_eq59(plant, mb, rho, load_position, psi_bar, guess, tol, limits, a) -> TwinTrim:
    p = mb_params.vector(mb, plant.cables)
    pg = mb_params.vector(loaded_lengths(mb, plant.cables), plant.cables)
    pr = np.r_[p, pg, a, rho, np.asarray(load_position, float), psi_bar]
    y, g, x, z, T, u, at_limits = _solve_eq59(plant, "twin_trim", pr, guess, limits, a)
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(g))) or np.abs(g).max() > tol:
        res = dict(zip(EQ59_EQUATIONS, g.tolist()))
        finite = {k: v for k, v in res.items() if math.isfinite(v)}
        if len(finite) < len(res) or not np.all(np.isfinite(y)):
            msg = "twin-lift trim did not converge: the equations are not finite (NaN) for these parameters"
        else:
            worst = max(res, key=lambda k: abs(res[k]))
            msg = f"twin-lift trim did not converge: largest residual {worst} = {res[worst]:.3g} (tolerance {tol:g})"
        if at_limits:
            msg += f"; controls at limits: {', '.join(at_limits)}"
        raise TrimError(msg, res, _controls_deg(u), at_limits, _hints(at_limits, mb) or [
            "check the masses, lengths and inertias of system.parameters and trim.load_height_ft "
            "(the Newton iteration did not converge)"])
    _check_tensions(T)
    return _solved_trim(plant, mb, a, rho, y, g, x, z, T, u, at_limits)


def _check_tensions(T) -> None:
    if not np.all(np.isfinite(T)) or np.any(T <= 0):
        k = int(np.argmin(T)) if np.all(np.isfinite(T)) else 0
        raise TrimError(f"the trim needs a slack cable: T{k + 1} = {T[k]:.4g} lb (cables carry tension only; "
                        f"tensions {', '.join(f'{t:.4g}' for t in T)} lb)")


def _steady_state_expr(q, p, load_position, psi_bar, psi_heli, velocity):
    """The state x (48) of the steady-flight configuration with free angles q (the first
    seven GENERAL_UNKNOWNS and the helicopter attitudes), all bodies moving at velocity."""
    get = {n: p[i] for i, n in enumerate(signals.PARAMS)}
    th_c, ph_c, phi3, th3, phi4, th4, psi4, a1, t1, a2, t2 = (q[i] for i in range(11))
    L, l3, l4 = get["L"], get["l3"], get["l4"]
    ly = (l4 ** 2 - l3 ** 2) / (2 * L)
    lz = ca.sqrt(l3 ** 2 - (L / 2 - ly) ** 2)
    x4, y4, z4 = load_position
    r4 = ca.vertcat(x4, y4, z4)
    x1 = ca.SX.zeros(24)
    x1[signals.body_angles(3)] = ca.vertcat(phi3, th3, psi_bar)
    x1[signals.body_angles(4)] = ca.vertcat(phi4, th4, psi4)
    x1[signals.body_angles(1)] = ca.vertcat(a1, t1, psi_heli[0])
    x1[signals.body_angles(2)] = ca.vertcat(a2, t2, psi_heli[1])
    R = system.body_rotations(x1)
    p5 = r4 - get["l"] * R[3][:, 2]
    bar = p5 - ly * R[2][:, 1] - lz * R[2][:, 2]
    ends = (bar + L / 2 * R[2][:, 1], bar - L / 2 * R[2][:, 1])
    up = ca.vertcat(-ca.cos(ph_c) * ca.sin(th_c), ca.sin(ph_c), -ca.cos(ph_c) * ca.cos(th_c))
    x1[signals.body_position(3)] = bar
    x1[signals.body_position(4)] = r4
    for i in range(2):
        hook = ends[i] + get[f"l{i + 1}"] * up
        x1[signals.body_position(i + 1)] = hook - get[f"h{i + 1}"] * R[i][:, 2]
    x2 = ca.SX.zeros(24)
    for n in (1, 2, 3, 4):
        x2[6 * (n - 1):6 * (n - 1) + 3] = velocity
    return ca.vertcat(x1, x2)


def _steady_functions(plant):
    """(G, out) of the steady-flight trim: G(q, p, pg, a, rho, air, v, geo) -> (x2', dx2'/dq),
    out(...) -> (x, z, T, x2'); geo = (x4, y4, z4, psi3, psi1, psi2). Kept in the compile
    cache as serialized functions (structure only)."""
    from .. import compiled

    def build():
        f = system.functions(plant)
        q = ca.SX.sym("q", len(GENERAL_UNKNOWNS))
        pg = ca.SX.sym("pg", system.NP)
        p = ca.SX.sym("p", system.NP)
        asym = ca.SX.sym("a", system.NA)
        rho_s = ca.SX.sym("rho")
        air = ca.SX.sym("air", signals.NAIR)
        vel = ca.SX.sym("v", 3)
        geo = ca.SX.sym("geo", 6)
        x = _steady_state_expr(q[:11], pg, (geo[0], geo[1], geo[2]), geo[3], (geo[4], geo[5]), vel)
        u = q[11:]
        z = f["rotor_state"](x, u, asym, rho_s, air)
        x2dot, T = f["accel"](x, u, z, p, asym, rho_s, air)
        args = [q, p, pg, asym, rho_s, air, vel, geo]
        return ca.Function("steady_trim", args, [x2dot, ca.jacobian(x2dot, q), x, z, T])
    both = compiled.cached_function(f"steady_trim_{plant.cables}", plant.key(), build)

    def G(*args):
        r = both(*args)
        return r[0], r[1]

    def out(*args):
        r = both(*args)
        return r[2], r[3], r[4], r[0]
    return G, out


def _trim_steady(plant, mb, rho, load_position, psi_bar, limits, a, wind, velocity, psi_heli,
                 base: TwinTrim, stages: int = 6, tol: float = 1e-9) -> TwinTrim:
    G, out = _steady_functions(plant)
    geo = np.r_[np.asarray(load_position, float), psi_bar, np.asarray(psi_heli, float)]
    pv = mb_params.vector(mb, plant.cables)
    pgv = mb_params.vector(loaded_lengths(mb, plant.cables), plant.cables)
    # start: the Eq. 59 trim (cables vertical, bar level, load below point 5)
    y = np.r_[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, psi_bar, base.attitudes, base.u]
    iters = 0
    for k in range(1, stages + 1):
        frac = k / stages
        y, ok, iters_k = _gauss_newton(G, y, [pv, pgv, a, rho, frac * wind, frac * velocity, geo], tol)
        iters += iters_k
        if not ok and k == stages:
            break
    g = np.array(G(y, pv, pgv, a, rho, wind, velocity, geo)[0]).ravel()
    if not (np.all(np.isfinite(g)) and np.abs(g).max() <= tol):
        res = {f"{n}dot": float(v) for n, v in zip(signals.X2, g)}
        worst = max(res, key=lambda n: abs(res[n]) if math.isfinite(res[n]) else math.inf)
        raise TrimError(f"the steady-flight trim did not converge: largest residual {worst} = {res[worst]:.3g} "
                        f"(tolerance {tol:g}) after {iters} Gauss-Newton steps", res, _controls_deg(y[11:]),
                        limit_report(y[11:], *(limits or uh60.control_limits(system.aero_tables(a)[0])), 1e-9),
                        ["less wind or airspeed (atmosphere.wind.speed_kt, trim.airspeed_kt)"])
    y = _stable_load_yaw(G, y, [pv, pgv, a, rho, wind, velocity, geo], tol)
    xs, zs, Ts, _ = (np.array(v).ravel() for v in out(y, pv, pgv, a, rho, wind, velocity, geo))
    _check_tensions(Ts)
    uu = y[11:]
    lo, hi = limits if limits is not None else uh60.control_limits(system.aero_tables(a)[0])
    xdot, _, _ = system.evaluate(plant, xs, uu, mb, a, rho, z=zs, air=wind)
    P_heli = system.aero_tables(a)[0]
    att = y[7:11]
    sticks = [_sticks(P_heli, uu[4 * i:4 * i + 4], att[2 * i + 1]) for i in range(2)]
    xd = xdot.copy()
    xd[:signals.NX1] -= np.tile(np.r_[velocity, 0.0, 0.0, 0.0], 4)  # positions move at V: not a residual
    return TwinTrim(attitudes=att, u=uu, x=xs, z=zs, T=Ts, residual=float(np.abs(xd).max()),
                    residual_equations=float(np.abs(g).max()), sticks=sticks,
                    limits_hit=limit_report(uu, lo, hi, margin=1e-9), velocity=velocity.copy(),
                    air=wind.copy(), method="steady")


def _gauss_newton(G, y, args, tol, max_iter: int = 40):
    """Gauss-Newton on g(y) = 0 (24 equations, 19 unknowns, consistent): (y, converged, steps)."""
    with np.errstate(all="ignore"):
        for k in range(max_iter):
            g, J = (np.array(v) for v in G(y, *args))
            g = g.ravel()
            if not np.all(np.isfinite(g)) or not np.all(np.isfinite(J)):
                return y, False, k
            if np.abs(g).max() <= tol:
                return y, True, k
            step = np.linalg.lstsq(J, -g, rcond=None)[0]
            limit = 0.2  # rad: a step this large would leave the region the model holds in
            big = np.abs(step).max()
            y = y + (step * (limit / big) if big > limit else step)
    return y, False, max_iter


def _stable_load_yaw(G, y, args, tol):
    """If the load hangs where its yaw moment vanishes but pushes it away (an unstable
    weathervane), the trim a quarter turn away, where the moment restores it."""
    ipsi = GENERAL_UNKNOWNS.index("psi4")
    ir = signals.X2.index("r4")
    J = np.array(G(y, *args)[1])
    if J[ir, ipsi] < 0:  # d(r4')/d(psi4) < 0: a yaw perturbation is pushed back
        return y
    for turn in (math.pi / 2, -math.pi / 2):
        y2 = y.copy()
        y2[ipsi] += turn
        y2, ok, _ = _gauss_newton(G, y2, args, tol)
        if ok and np.array(G(y2, *args)[1])[ir, ipsi] < 0:
            return y2
    return y


def _sticks(P, ui, theta) -> dict:
    """Stick inches of the blade angles, without and with the pitch-bias actuator."""
    plain = uh60.blade_to_stick(ui, P)
    pba = float(uh60.pba_steady(theta, 0.0, 0.0, P))
    with_pba = uh60.blade_to_stick(ui, P, pba_in=pba)
    names = ("delta_c_in", "delta_e_in", "delta_a_in", "delta_p_in")
    d = {k: float(v) for k, v in zip(names, plain)}
    d.update({k.replace("_in", "_pba_in"): float(v) for k, v in zip(names, with_pba)})
    return d


def limit_report(u, lo, hi, margin: float = 0.0) -> list:
    """The controls of both helicopters at or beyond their limits (within `margin` rad of
    them), each as "theta01 = 29.00 deg (limits 13, 29)"."""
    hit = []
    for i in range(2):
        for k, name in enumerate(CONTROL_NAMES):
            val = u[4 * i + k]
            if not math.isfinite(val) or val <= lo[k] + margin or val >= hi[k] - margin:
                hit.append(f"{name}{i + 1} = {val / DEG:.2f} deg (limits {lo[k] / DEG:g}, {hi[k] / DEG:g})")
    return hit


def trim_on_ground(structure: Structure, mb: dict, rho: float, load_xy=(0.0, 0.0), slack_ft: float = 1.0,
                   psi_bar=-math.pi / 4, guess=None, tol: float = 1e-9, limits=None, aero=None) -> TwinTrim:
    """The trim of a load resting on the ground (trim.load_on_ground): the two helicopters in
    hover above it, the bar hanging on c1, c2, the bridle cables c3, c4 slack by slack_ft.

    The load is level at (x4, y4) = load_xy, yawed with the bar (psi4 = psi_bar), its c.g. at
    z4 = -(h + d) + m4 g / (4 k) (the ground's height h, the bottom d below the c.g., its static
    set on the four corners: twinlift.model.contact). The bar and the helicopters take Eq. 59's
    configuration for the cables c1, c2 stretched by half the bar's weight each (T = m3 g / 2,
    Eq. 29) and the bridle closed with l3 - slack_ft, l4 - slack_ft: point 5 then lies slack_ft
    short of both cables' unstretched lengths. Solved as Eq. 59 (the helicopters' attitudes
    and controls from their 12 accelerations); the residual over all 48 state derivatives
    checks that the load rests (contact = weight) and the bar hangs at rest."""
    plant = structure.plant
    if plant.cables != "elastic" or not plant.ground:
        raise ConfigError("trim.load_on_ground: expected system.cables: elastic and system.ground "
                          f"(got cables {plant.cables}, ground {'on' if plant.ground else 'off'})")
    _finite_params(mb, rho)
    a = system.aero_vector() if aero is None else np.asarray(aero, float)
    system.check_options(plant, a)
    from ..model import contact
    G = system.aero_tables(a)[3]
    g = mb["g"]
    z4 = -(G["height"] + G["bottom"]) + contact.static_set(mb["m4"], g, G)
    geo = dict(mb)
    for i in (1, 2):
        geo[f"l{i}"] = mb[f"l{i}"] + mb["m3"] * g / 2 / mb[f"k{i}"]
    for i in (3, 4):
        geo[f"l{i}"] = mb[f"l{i}"] - slack_ft
    try:
        geometry.bridle_offsets(geo)
    except ValueError as exc:
        raise ConfigError(f"trim.cable_slack_ft: {slack_ft:g} ft leaves no bridle ({exc})") from None
    p = mb_params.vector(mb, plant.cables)
    pg = mb_params.vector(geo, plant.cables)
    pr = np.r_[p, pg, a, rho, float(load_xy[0]), float(load_xy[1]), z4, psi_bar]
    y, res, x, z, T, u, at_limits = _solve_eq59(plant, "twin_trim_ground", pr, guess, limits, a)
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(res))) or np.abs(res).max() > tol:
        raise TrimError(f"the trim of the load on the ground did not converge: largest residual "
                        f"{np.nanmax(np.abs(res)):.3g} (tolerance {tol:g})", dict(zip(EQ59_EQUATIONS, res.tolist())),
                        _controls_deg(u), at_limits, _hints(at_limits, mb))
    if not (T[0] > 0 and T[1] > 0 and T[2] == 0 and T[3] == 0):
        raise TrimError(f"the trim of the load on the ground expected taut c1, c2 and slack c3, c4, got tensions "
                        f"{', '.join(f'{t:.4g}' for t in T)} lb")
    return _solved_trim(plant, mb, a, rho, y, res, x, z, T, u, at_limits, method="on_ground")
