"""The rotor speed as a state: each helicopter's engines, governor and shaft torque balance
(system.engines.model: t700; docs/engines.md gives the equations, numbers and sources).

One component with named signals, per helicopter n = 1, 2 (signals.DRIVE_STATES):

    state   omega_mr_n (rad/s, main-rotor speed; the tail rotor is geared, tr_omega / mr_omega),
            P_lag_n (hp, the engine lag's output, Eq. 4), gov_int_n (rad, the integral of the
            speed error: the governor's integral state)
    inputs  P_rotor (ft lb/s, main- plus tail-rotor shaft power at omega, from the rotor
            aerodynamics), rho (slug/ft^3), the uh60.yaml entries eng_*, gov_*, drive_*, mr_*
    outputs omega (rad/s), P_avail (hp)

Torque balance of the drive train (main rotor, tail rotor, accessories on one shaft,
referred to main-rotor speed):

    J omega omega' = 550 (P_eng - P_acc) - P_rotor                          (1)
    J = drive_inertia_factor * b (I_beta + 2 e S_beta),  I_beta = rho_lock_ref a c R^4 / gamma

Power available through the density (temperature and altitude enter through it), and the
transmission limit:

    P_avail = min(eng_count eng_power_sl_hp (rho / eng_rho_sl)^eng_lapse_exponent,
                  drive_transmission_hp)                                   (2)

Governor (TM-85890 Table 3's gains via [DDRL-T]: fuel-flow demand proportional, integral and
derivative on the rotor-speed error, times K_E, the engine's first-order lag, and the rotors'
load fed forward, as GenHel's load demand from the collective):

    e = mr_omega - omega,  C = gov_kp e + gov_ki gov_int - gov_kd omega'     (3)
    F = gov_load_feedforward (P_rotor / 550 + P_acc)                         (the load fed forward)
    w = gov_feedforward_lagged:
    P_lag' = (w clip(F + C, 0, P_avail) + (1 - w) C - P_lag) / eng_lag_s     (4)
    P_eng = clip((1 - w) F + P_lag, 0, P_avail)
    gov_int' = e, but 0 while F + C is beyond a limit and e drives it further  (5, anti-windup)

w = 0 is [DDRL-T]'s reading of TM-85890 (the lag on the governor's correction only, the load
fed forward as it is); w = 1 lags the whole demand (the gas generator lagging whatever
demands it). A run starts in balance at the nominal speed (initial_state).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .. import signals
from ..aero.frames import HP

#: the drive states of one helicopter, in signals.DRIVE_STATES order
STATES = ("omega_mr", "P_lag", "gov_int")
N = len(STATES)


def inertia(P) -> object:
    """The drive train's polar inertia referred to main-rotor speed (slug ft^2), Eq. (1)."""
    i_beta = P["rho_lock_ref"] * P["mr_lift_slope"] * P["mr_chord"] * P["mr_radius"] ** 4 / P["mr_lock"]
    return P["drive_inertia_factor"] * P["mr_blades"] * (i_beta + 2.0 * P["mr_hinge_offset"] * P["mr_s_beta"])


def power_available(P, rho, share=None):
    """Eq. (2): the shaft power the engines can give through the transmission (hp).
    share: the fraction of the engines running (mission.events' engine_failure:
    twinlift.flight.events; None: all of them), which scales the engines' power."""
    engines = P["eng_count"] * P["eng_power_sl_hp"] * (rho / P["eng_rho_sl"]) ** P["eng_lapse_exponent"]
    if share is not None:
        engines = share * engines
    return ca.fmin(engines, P["drive_transmission_hp"])


def at_speed(P: dict, omega) -> dict:
    """The UH-60 data P with the main rotor at omega and the tail rotor geared to it."""
    q = dict(P)
    q["mr_omega"] = omega
    q["tr_omega"] = P["tr_omega"] * omega / P["mr_omega"]
    return q


def _power(P, load, p_lag, p_avail):
    """P_eng of Eq. (4): what the engines give (hp)."""
    w = P["gov_feedforward_lagged"]
    return ca.fmin(ca.fmax((1 - w) * load + p_lag, 0.0), p_avail)


def engine_power(d, p_rotor, P, rho):
    """P_eng (hp) of Eq. (4): what the engines of one helicopter give in the drive state d."""
    load = P["gov_load_feedforward"] * (p_rotor / HP + P["drive_accessory_hp"])
    return _power(P, load, d[1], power_available(P, rho))


def derivatives(d, p_rotor, P, rho, share=None):
    """(d', omega, P_avail) of one helicopter's drive states d = (omega_mr, P_lag, gov_int)
    for the rotors' shaft power p_rotor (ft lb/s), Eqs. (1)-(5); share: the fraction of its
    engines running (power_available)."""
    omega, p_lag, g = d[0], d[1], d[2]
    p_avail = power_available(P, rho, share)
    load = P["gov_load_feedforward"] * (p_rotor / HP + P["drive_accessory_hp"])
    p_eng = _power(P, load, p_lag, p_avail)
    omega_dot = (HP * (p_eng - P["drive_accessory_hp"]) - p_rotor) / (inertia(P) * omega)
    e = P["mr_omega"] - omega
    corr = P["gov_kp"] * e + P["gov_ki"] * g - P["gov_kd"] * omega_dot
    p_dem = load + corr
    w = P["gov_feedforward_lagged"]
    lag_in = w * ca.fmin(ca.fmax(p_dem, 0.0), p_avail) + (1 - w) * corr
    held = ca.logic_or(ca.logic_and(p_dem >= p_avail, e > 0), ca.logic_and(p_dem <= 0, e < 0))
    g_dot = ca.if_else(held, 0.0, e)
    return ca.vertcat(omega_dot, (lag_in - p_lag) / P["eng_lag_s"], g_dot), omega, p_avail


def omega_of(d) -> list:
    """The main-rotor speeds (symbols) of both helicopters' drive states (signals.DRIVE_STATES)."""
    return [d[N * n] for n in range(2)]


def system_derivatives(d, power, P, rho, shares=None):
    """(d' (2 N), out (4): omega_mr_1, omega_mr_2, P_avail_1, P_avail_2) of both helicopters;
    power: the step's rotor powers (P_mr_1, P_tr_1, P_mr_2, P_tr_2; ft lb/s); shares: None
    or each helicopter's fraction of its engines running (twinlift.flight.events)."""
    dd, om, pa = [], [], []
    for n in range(2):
        dn, o, p = derivatives(d[N * n:N * (n + 1)], power[2 * n] + power[2 * n + 1], P, rho,
                               None if shares is None else shares[n])
        dd.append(dn)
        om.append(o)
        pa.append(p)
    return ca.vertcat(*dd), ca.vertcat(*om, *pa)


def initial_state(power, P: dict, rho: float) -> np.ndarray:
    """The drive states at a trim (signals.DRIVE_STATES): nominal speed, the engines giving
    the trim's power plus the accessories (at most what is available: beyond it the rotor
    droops from the start), the governor's integral state holding what the feed-forward
    does not.
    power: (P_mr_1, P_tr_1, P_mr_2, P_tr_2) at the trim (ft lb/s); P: numeric UH-60 data."""
    p = np.asarray(power, float).ravel()
    avail = float(power_available({k: float(v) for k, v in P.items()}, float(rho)))
    out = []
    for n in range(2):
        need = (p[2 * n] + p[2 * n + 1]) / HP + float(P["drive_accessory_hp"])
        p_eng = min(max(need, 0.0), avail)
        rest = p_eng - float(P["gov_load_feedforward"]) * need  # what the integral state holds
        p_lag = p_eng - (1 - float(P["gov_feedforward_lagged"])) * float(P["gov_load_feedforward"]) * need
        out += [float(P["mr_omega"]), p_lag, rest / float(P["gov_ki"])]
    return np.array(out)


assert signals.DRIVE_STATES == tuple(f"{s}_{n}" for n in (1, 2) for s in STATES)
