"""UH-60A empennage: stabilator and vertical fin (``uh60-model.md`` 5).

Each surface uses TM-84281 Appendix E's lift and drag through 360 deg (as transcribed identically
by coasho/DecisionDRLTest ``heli.py`` and Fsessini/hermes), with its local flow

    V_S = V + omega x r_S - v_air,S,
    stabilator: v_air = (0, 0, k_HS w_HS v_i)                     main-rotor downwash in its wake
    fin:        v_air = (0, -k_TR cos(Gamma) v_iTR, k_VF w_VF v_i) tail-rotor wash to the left and
                                                                  main-rotor downwash

``w`` in [0, 1] is the downwash factor of :func:`wake_factor` (a skewed wake column of radius R,
after coasho/DecisionDRLTest's simplification of TM-84281's wake charts; 0 in hover, 1 once the
skewed wake reaches the surface).

Stabilator: ``alpha = atan2(w_S, u_S) + i_HS`` (incidence + trailing edge down, wrapped to
(-pi, pi]), ``beta = asin(v_S/|V_S|)``; fin: ``alpha = atan2(v_S, u_S)``, ``beta = asin(w_S/|V_S|)``
(``beta`` evaluated as ``atan2(spanwise, in-plane speed)``, the same angle).
Lift slope ``2 pi/(1 + 2/A) cos^2(beta + sweep)``. Forces with ``f = 1/2 rho |V_S|^2 S eta``:

    chordwise  X = f (-C_D cos(beta) cos(alpha_r) + C_L sin(alpha_r))
    normal     N = f (-C_L cos(alpha_r) - C_D cos(beta) sin(alpha_r))   (stabilator z, fin y)
    spanwise   S = -f C_D sin(beta)                                      (stabilator y, fin z)

with ``alpha_r = alpha - emp_resolution * incidence``: ``emp_resolution = 1`` resolves lift normal
to the local wind (physical; [REF] 5.4 recommendation), 0 resolves with the incidence-including
angle as both transcriptions do. Moments ``r_S x F``.

Option ``hs_surface_tables = 1`` (issue 17, ``docs/uh60.md`` 11.9) gives the stabilator GenHel's
lift and drag tables instead (:func:`table_coefficients`); the fin keeps Appendix E.
"""

from __future__ import annotations

import math

import casadi as ca

from . import frames as fr

_PI = math.pi


def wake_factor(l_aft, h_below, mux, lam, P):
    """Main-rotor downwash factor in [0, 1] at a point ``l_aft`` ft aft of and ``h_below`` ft below the hub.

    The wake below the disk is a column of radius R skewed aft by ``h tan(chi)``, ``tan(chi) =
    mu_x/|lambda|`` (``mux`` forward in-plane advance ratio of the hub, ``lam`` inflow ratio,
    ``|lambda|`` floored smoothly at ``wake_lambda_min``), with linear edges ``wake_edge`` ft:

        reached = clip((R + h tan(chi) - l)/edge, 0, 1)      the wake's rear edge is aft of the point
        passed  = clip((l - h tan(chi) + R)/edge, 0, 1)      its front edge is still forward of it

    ``wake_far_field = 0`` returns ``reached * passed``, the wake column of coasho/DecisionDRLTest
    ``heli.py`` ``_wake``: the downwash vanishes again at high speed when the column has been
    blown past the surface. ``wake_far_field = 1`` (default, engineering choice) returns
    ``reached``: once the skewed wake reaches the surface its downwash stays, as in GenHel's
    tail interference factor (k_zt = 1.8 to 2.1 v_i for wake skew 20 to 80 deg, [REF] 5.6) and
    in TM-84281's wake charts that the column simplifies. Hover: 0 for the UH-60 stabilator.
    """
    R, edge = P["mr_radius"], P["wake_edge"]
    tan_chi = mux / ca.sqrt(lam * lam + P["wake_lambda_min"] ** 2)
    shift = h_below * tan_chi
    reached = fr.clip((R + shift - l_aft) / edge, 0.0, 1.0)
    passed = fr.clip((l_aft - shift + R) / edge, 0.0, 1.0)
    return reached * (P["wake_far_field"] + (1.0 - P["wake_far_field"]) * passed)


def surface_coefficients(alpha, beta, aspect, sweep, cl_max, P):
    """TM-84281 Appendix E lift and drag coefficients for any angle of attack (rad).

    ``alpha_s = min(C_Lmax/a_S, pi/4)``; linear to ``alpha_s``, falling with slope ``-a_S`` to
    ``1.2 alpha_s``, then ``0.8 C_Lm (1 - ((alpha_i - alpha_1)/(pi/2 - alpha_1))^2)``; reversed flow
    (|alpha| > 90 deg) uses the folded angle and ``-0.8``. ``C_D`` = 0.009 + 0.11 alpha_i^2 to 0.35
    rad, ``-0.1254 + 0.9415 alpha_i + 0.977525 sin^2 alpha_i`` beyond, plus ``C_L^2/(0.8 pi A)``.
    In the attached forward-flow range ``C_L = a_S alpha`` is written without |.| (smooth at 0).
    """
    a_s = 2 * _PI / (1 + 2 / aspect) * ca.cos(beta + sweep) ** 2
    alpha_s = ca.fmin(cl_max / a_s, P["emp_alpha_stall_max"])
    clm = a_s * alpha_s
    alpha_1 = P["emp_stall_ratio"] * alpha_s
    absa = ca.fabs(alpha)
    ai = ca.if_else(absa <= _PI / 2, absa, _PI - absa)
    sgn = ca.sign(alpha)
    cl_stall = clm - a_s * (ai - alpha_s)
    cl_post = P["emp_poststall"] * clm * (1 - ((ai - alpha_1) / (_PI / 2 - alpha_1)) ** 2)
    cl0 = ca.if_else(ai < alpha_s, a_s * ai, ca.if_else(ai < alpha_1, cl_stall, cl_post))
    cl_fwd = ca.if_else(ai < alpha_s, a_s * alpha, sgn * cl0)
    cl = ca.if_else(absa <= _PI / 2, cl_fwd, -P["emp_reverse"] * sgn * cl0)
    cd_prof = ca.if_else(ai <= P["emp_cd_break"], P["emp_cd0"] + P["emp_cd2"] * ai * ai,
                         P["emp_cd_hi0"] + P["emp_cd_hi1"] * ai + P["emp_cd_hi2"] * ca.sin(ai) ** 2)
    cd = cd_prof + cl * cl / (P["emp_oswald"] * _PI * aspect)
    return cl, cd


#: angle-of-attack grid (deg) of GenHel's surface tables ([JGH] H60_constants.jl ALTAIL)
TABLE_ALPHA_DEG = tuple(range(-90, -39, 10)) + tuple(range(-30, 31, 5)) + tuple(range(40, 91, 10))


def table_key(prefix, coefficient, alpha_deg):
    """The uh60.yaml name of a table entry: ``hs_tab_cl_m05`` is the stabilator's C_L at -5 deg."""
    sign = "m" if alpha_deg < 0 else "p" if alpha_deg > 0 else ""
    return f"{prefix}_tab_{coefficient}_{sign}{abs(alpha_deg):02d}"


def table_weights(x, grid):
    """The weight of each node of the ascending (possibly uneven) ``grid`` in the piecewise-linear
    interpolation at ``x``, held at the end nodes beyond the grid (they sum to 1)."""
    xc = fr.clip(x, float(grid[0]), float(grid[-1]))
    out = []
    for k, g in enumerate(grid):
        up = (xc - grid[k - 1]) / (g - grid[k - 1]) if k > 0 else 1.0
        down = (grid[k + 1] - xc) / (grid[k + 1] - g) if k + 1 < len(grid) else 1.0
        out.append(ca.fmax(ca.fmin(up, down), 0.0))
    return out


def table1(x, grid, values):
    """Piecewise-linear ``y(x)`` through ``values`` at the ascending (possibly uneven) ``grid``, held
    at the end values beyond it, as GenHel's ``table_lookup`` ([JGH] table_lookup.jl)."""
    y = 0.0
    for w, v in zip(table_weights(x, grid), values):
        y = y + w * v
    return y


def table_coefficients(alpha, P, prefix="hs"):
    """GenHel's ``(C_L, C_D)`` of a surface at the angle of attack ``alpha`` (rad, incidence
    included), from the tables ``<prefix>_tab_cl_*``, ``<prefix>_tab_cd_*`` of uh60.yaml over
    :data:`TABLE_ALPHA_DEG` ([JGH] GenHel.jl: ``CLt = table_lookup(ALTAIL, CLTAIL, alphat)``, the
    same for ``C_D``; drag includes the induced part; beyond +-90 deg the end values hold)."""
    a = alpha / fr.DEG
    return tuple(table1(a, TABLE_ALPHA_DEG, [P[table_key(prefix, c, g)] for g in TABLE_ALPHA_DEG])
                 for c in ("cl", "cd"))


def _coefficients(alpha, beta, aspect, sweep, cl_max, P, tables):
    """Appendix E's coefficients, or the ``tables`` prefix's GenHel tables where its option
    ``<tables>_surface_tables`` is 1 (symbolic: selected with ``if_else``)."""
    m = P[f"{tables}_surface_tables"] if tables else 0.0
    numeric = isinstance(m, (int, float))
    if numeric and float(m) == 0.0:
        return surface_coefficients(alpha, beta, aspect, sweep, cl_max, P)
    cl_t, cd_t = table_coefficients(alpha, P, tables)
    if numeric:
        return cl_t, cd_t
    cl, cd = surface_coefficients(alpha, beta, aspect, sweep, cl_max, P)
    return ca.if_else(m, cl_t, cl), ca.if_else(m, cd_t, cd)


def _surface(u, n, s, incidence, aspect, sweep, cl_max, area, eta, P, rho, tables=None):
    """Chordwise, normal and spanwise force (lb) of a surface from its local velocity components.

    ``u`` chordwise (body x), ``n`` normal (angle of attack), ``s`` spanwise (ft/s); ``tables``:
    the prefix of the surface's GenHel tables (:func:`_coefficients`), None for Appendix E. Returns
    ``(X, N, S, alpha, beta)``. The angle of attack is undefined when the flow is purely spanwise
    or zero; below ``eps_speed`` of in-plane speed it is evaluated at safe arguments (any value
    serves: the lift slope is then ``cos^2(beta) ~ 0`` or the force is ~0), and
    ``beta = atan2(s, sqrt(u^2 + n^2 + eps^2))``, so derivatives stay finite everywhere.
    """
    eps = P["eps_speed"]
    v2 = u * u + n * n + s * s
    planar = u * u + n * n > eps * eps
    alpha_w = ca.atan2(ca.if_else(planar, n, 0.0), ca.if_else(planar, u, 1.0))
    raw = alpha_w + incidence
    alpha = ca.atan2(ca.sin(raw), ca.cos(raw))
    beta = ca.atan2(s, ca.sqrt(u * u + n * n + eps * eps))
    cl, cd = _coefficients(alpha, beta, aspect, sweep, cl_max, P, tables)
    alpha_r = alpha - P["emp_resolution"] * incidence
    f = 0.5 * rho * v2 * area * eta
    X = f * (-cd * ca.cos(beta) * ca.cos(alpha_r) + cl * ca.sin(alpha_r))
    N = f * (-cl * ca.cos(alpha_r) - cd * ca.cos(beta) * ca.sin(alpha_r))
    S = -f * cd * ca.sin(beta)
    return X, N, S, alpha, beta


def _hub_offsets(P, prefix):
    """(aft, below) distances (ft) of a surface from the main-rotor hub, body axes."""
    return ((P[prefix + "_sta_in"] - P["mr_hub_sta_in"]) / 12.0, (P["mr_hub_wl_in"] - P[prefix + "_wl_in"]) / 12.0)


def stabilator_loads(vb, om, vi, i_hs, mux, lam, P, rho):
    """Horizontal stabilator force (lb) and moment about the c.g. (ft lb), body axes.

    ``vi`` main-rotor induced velocity (ft/s), ``i_hs`` incidence (rad, + trailing edge down),
    ``mux, lam`` main-rotor advance and inflow ratios (wake skew). Returns ``(F, M, info)``.
    """
    r = fr.arm(P, "hs")
    wf = wake_factor(*_hub_offsets(P, "hs"), mux, lam, P)
    u, v, w = fr.sub(fr.point_velocity(vb, om, r), [0.0, 0.0, P["hs_k_mr"] * wf * vi])
    X, N, S, alpha, beta = _surface(u, w, v, i_hs, P["hs_aspect"], P["hs_sweep_deg"] * fr.DEG, P["hs_cl_max"],
                                    P["hs_area"], P["hs_eta"], P, rho, tables="hs")
    F = [X, S, N]
    return F, fr.cross(r, F), {"alpha": alpha, "beta": beta, "wake": wf}


def fin_loads(vb, om, vi, vi_tr, mux, lam, P, rho):
    """Vertical fin force (lb) and moment about the c.g. (ft lb), body axes.

    ``vi_tr`` tail-rotor induced velocity (ft/s, + along the rotor's wake direction z_T, i.e. to
    the left for positive thrust). Returns ``(F, M, info)``.
    """
    r = fr.arm(P, "vf")
    wf = wake_factor(*_hub_offsets(P, "vf"), mux, lam, P)
    cant = P["tr_cant_deg"] * fr.DEG
    air = [0.0, -P["vf_k_tr"] * ca.cos(cant) * vi_tr, P["vf_k_mr"] * wf * vi]
    u, v, w = fr.sub(fr.point_velocity(vb, om, r), air)
    X, N, S, alpha, beta = _surface(u, v, w, 0.0, P["vf_aspect"], P["vf_sweep_deg"] * fr.DEG, P["vf_cl_max"],
                                    P["vf_area"], P["vf_eta"], P, rho)
    F = [X, N, S]
    return F, fr.cross(r, F), {"alpha": alpha, "beta": beta, "wake": wf}
