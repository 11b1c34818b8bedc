"""The rotor speed as a state (system.engines.model: t700; twinlift.model.drivetrain).

Independent references:
- the governor's small-signal response to a load step against its transfer function, derived
  by hand below from Eqs. (1)-(4) of twinlift.model.drivetrain and stepped by scipy.signal;
- the torque balance's steady state at hover (one UH-60A, the project's rotor at a free rotor
  speed) against momentum theory plus profile power (T sqrt(T / 2 rho A) + rho A (Omega R)^3
  sigma delta / 8, main and tail rotor, TM-84281's profile-drag polynomial);
- the power available against the density lapse and the transmission limit done by hand;
- the option off: the compile key and the series' columns of main; the compiled runs (slow):
  the paper's loaded mission stops with kind rotor_speed, a light load holds its rotor speed.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy import integrate, signal

from twinlift import signals
from twinlift.aero import uh60
from twinlift.io import results
from twinlift.model import drivetrain
from twinlift.model.structure import Plant, Structure

HP = 550.0


def _data(**over) -> dict:
    P = {k: float(v) for k, v in uh60.load_params().items()}
    P.update(over)
    return P


def _drive_function(P, rho):
    """(d, P_rotor ft lb/s) -> d' of one helicopter, as a CasADi function of the component."""
    d, p = ca.SX.sym("d", 3), ca.SX.sym("p")
    return ca.Function("f", [d, p], [drivetrain.derivatives(d, p, P, rho)[0]])


@pytest.mark.parametrize("lagged,feedforward", [(0.0, 0.5), (0.0, 0.0), (1.0, 1.0), (1.0, 0.5)])
def test_governor_load_step_matches_its_transfer_function(lagged, feedforward):
    """A 20-hp load step at 2,000 hp (far from every limit): omega(t) of the component,
    integrated with scipy's solve_ivp, against the step response of its transfer function,
    derived by hand from J Omega0 s d_omega = 550 (d_P_eng - d_L), C(s) = Kp + Ki/s + Kd s:
      feed-forward lagged (w = 1): d_P_eng (1 + tau s) = k d_L - C d_omega
        d_omega / d_L = s (k - 1 - tau s) / D(s)
      fed as it is (w = 0): d_P_eng = k d_L - C d_omega / (1 + tau s)
        d_omega / d_L = (k - 1) s (1 + tau s) / D(s)
    D(s) = J0 s^2 (1 + tau s) + Kd s^2 + Kp s + Ki, J0 = J Omega0 / 550 (hp s^2), L the load in
    hp, k the feed-forward fraction (with w = 0 and k = 1 the load is cancelled: no response)."""
    rho = 0.0023769
    P = _data(gov_load_feedforward=feedforward, gov_feedforward_lagged=lagged)
    f = _drive_function(P, rho)
    load0, step = 2000.0, 20.0  # hp, rotors only
    d0 = drivetrain.initial_state([load0 * HP, 0.0, load0 * HP, 0.0], P, rho)[:3]
    assert np.allclose(np.array(f(d0, load0 * HP)).ravel(), 0.0, atol=1e-9)  # in balance at the trim
    t = np.linspace(0.0, 12.0, 1201)
    sol = integrate.solve_ivp(lambda _, d: np.array(f(d, (load0 + step) * HP)).ravel(), (0, t[-1]), d0, t_eval=t,
                              rtol=1e-10, atol=1e-12, method="LSODA")
    om0, tau = P["mr_omega"], P["eng_lag_s"]
    J0 = float(drivetrain.inertia(P)) * om0 / HP
    num = (np.polymul([1.0, 0.0], [-tau, feedforward - 1.0]) if lagged
           else (feedforward - 1.0) * np.polymul([1.0, 0.0], [tau, 1.0]))
    den = np.polyadd(np.polymul([J0, 0.0, 0.0], [tau, 1.0]), [P["gov_kd"], P["gov_kp"], P["gov_ki"]])
    _, y = signal.step(signal.lti(num, den), T=t)
    got = sol.y[0] - om0
    peak = np.abs(y).max()
    assert peak > 1e-4  # the step does move the rotor
    assert np.abs(got - step * y).max() < 0.02 * step * peak
    assert abs(got[-1]) < 0.02 * step * peak  # the integral action brings it back
    # the closed loop is stable: the characteristic polynomial's roots in the left half-plane
    assert np.all(np.roots(den).real < 0)


def _hover_rotor_power(P, rho, trim):
    """P_rotor(omega) (ft lb/s): main plus tail rotor of a UH-60A at the hover trim's controls,
    quasi-steady rotor at rotor speed omega (tail rotor geared)."""
    om = ca.SX.sym("omega")
    u = [trim.theta0_deg * math.pi / 180, trim.A1s_deg * math.pi / 180, trim.B1s_deg * math.pi / 180,
         trim.theta0TR_deg * math.pi / 180]
    Q = drivetrain.at_speed(P, om)
    zero = ca.DM.zeros(3)
    wind = [zero] * len(uh60.AIR_POINTS)
    z = uh60.rotor_state(zero, zero, u, Q, rho, wind)
    _, _, p_mr, p_tr = uh60.wrench_and_power(zero, zero, u, z, Q, rho, wind)
    return ca.Function("p", [om], [p_mr + p_tr])


@pytest.mark.parametrize("lagged", [0.0, 1.0])
def test_hover_torque_balance_steady_state_is_momentum_theory_power(lagged):
    """One UH-60A in hover (16,400 lb, sea level), its controls held at the trim's and the
    rotor speed free: from 3 % slow and the engines 10 % short, the drive train settles at
    the nominal speed (integral action) with the engines giving the rotors' power plus the
    accessories; that power against momentum theory plus profile power of both rotors."""
    from twinlift.flight.trim_single import trim_single
    rho = 0.0023769
    P = _data(gov_feedforward_lagged=lagged)
    trim = trim_single(0.0)
    p_rot = _hover_rotor_power(P, rho, trim)
    f = _drive_function(P, rho)

    def rhs(_, d):
        return np.array(f(d, p_rot(d[0]))).ravel()
    need = trim.power_hp_total + P["drive_accessory_hp"]
    d0 = [0.97 * P["mr_omega"], (0.9 - (1 - lagged)) * need, 0.0]  # the engines giving 0.9 of it
    sol = integrate.solve_ivp(rhs, (0, 60.0), d0, rtol=1e-9, atol=1e-9, method="LSODA")
    om, d_end = sol.y[0, -1], sol.y[:, -1]
    p_eng = float(drivetrain.engine_power(d_end, p_rot(om), P, rho))
    assert abs(om / P["mr_omega"] - 1) < 1e-5
    assert abs(rhs(0, d_end)[0]) < 1e-6
    # the torque balance: engines = rotors + accessories
    assert p_eng == pytest.approx(float(p_rot(om)) / HP + P["drive_accessory_hp"], rel=1e-5)

    def momentum(T, R, omega, sigma, a):
        A = math.pi * R**2
        ct = T / (rho * A * (omega * R) ** 2)
        delta = P["mr_delta0"] + P["mr_delta2"] * (6 * ct / (a * sigma)) ** 2
        return (T * math.sqrt(T / (2 * rho * A)) + rho * A * (omega * R) ** 3 * sigma * delta / 8) / HP
    sig_mr = P["mr_blades"] * P["mr_chord"] / (math.pi * P["mr_radius"])
    p_mr = momentum(trim.thrust_lb, P["mr_radius"], P["mr_omega"], sig_mr, P["mr_lift_slope"])
    p_tr = momentum(abs(trim.thrust_tr_lb), P["tr_radius"], P["tr_omega"], P["tr_solidity"], P["mr_lift_slope"])
    expected = p_mr + p_tr + P["drive_accessory_hp"]
    assert 1400 < p_mr < 1800  # about 1,570 hp (docs/engines.md)
    print(f"hover: engines {p_eng:.1f} hp, momentum + profile {expected:.1f} hp (main {p_mr:.1f}, tail {p_tr:.1f})")
    assert p_eng == pytest.approx(expected, rel=0.01)


def test_power_available_lapses_with_density_and_stops_at_the_transmission():
    P = _data()
    sea = float(drivetrain.power_available(P, 0.0023769))
    assert sea == pytest.approx(2828.0)  # 2 x 1,560 = 3,120 shp held at the transmission's 2,828
    high = float(drivetrain.power_available(P, 0.0017))  # about 10,000 ft, standard day
    assert high == pytest.approx(2 * 1560.0 * 0.0017 / 0.0023769)


def test_engines_off_keeps_mains_key_and_columns():
    """With engines none the compile key and the series' columns are main's (what made the
    paper's mission byte-identical, /work/baseline)."""
    s = Structure()
    assert s.plant.engines == "none" and not s.plant.drive
    assert s.key() == "cables=inelastic;integrator=paper;plant_flapping=lagged;controller_rotor=quasi_steady;outputs=paper"
    cols = results.columns()
    assert not set(results.DRIVE_COLS) & set(cols)
    assert results.columns(True) == cols + tuple(results.DRIVE_COLS)
    on = Structure(plant=Plant(engines="t700"))
    assert on.key().startswith("cables=inelastic;engines=t700")
    assert tuple(signals.CARRIED.names[-signals.ND:]) == signals.DRIVE_STATES


def test_the_rotor_speed_scales_both_rotors():
    P = _data()
    Q = drivetrain.at_speed(P, 0.9 * P["mr_omega"])
    assert Q["mr_omega"] == pytest.approx(0.9 * P["mr_omega"])
    assert Q["tr_omega"] / Q["mr_omega"] == pytest.approx(P["tr_omega"] / P["mr_omega"])
    # J = 1.1 x 4 (I_beta + 2 e S_beta): 1.1 x 4 x (1,490 + 2 x 1.25 x 86.7) = 7,510 slug ft^2
    assert float(drivetrain.inertia(P)) == pytest.approx(7510.0, rel=2e-3)


@pytest.mark.slow
def test_paper_mission_with_t700_stops_on_rotor_speed_and_light_load_holds(tmp_path):
    """The compiled closed loop: the paper's loaded hover needs more than the transmission
    gives, the rotors droop and the run stops with kind rotor_speed; with m4 = 250 slug the
    rotors stay within 1 % of nominal over the whole mission."""
    from twinlift import Mission
    from twinlift.errors import FailureKind
    m = Mission.from_yaml("examples/paper_mission.yaml").with_overrides({"system.engines.model": "t700"})
    setup = m.prepare()
    assert any("droop" in w for w in setup.warnings)
    run = m.run(setup=setup)
    assert run.flight.failure is not None and run.flight.failure.kind == FailureKind.ROTOR_SPEED
    om = run.series["omega_mr_1"].to_numpy()
    assert om[-1] < 0.9 * 27.0 and np.all(np.diff(om[:40]) < 0)
    assert 1.1 < run.series["t"].iloc[-1] < 1.4  # docs/engines.md: t = 1.225 s
    light = m.with_overrides({"m4": 250.0}).run()
    assert light.complete
    s = light.series
    assert s.attrs["units"]["omega_mr_1"] == "rad/s" and s.attrs["units"]["P_avail_2"] == "hp"
    light.save(tmp_path / "light", figures=False)
    import pandas as pd
    assert pd.read_parquet(tmp_path / "light" / "timeseries.parquet").attrs["units"] == s.attrs["units"]
    assert list(pd.read_csv(tmp_path / "light" / "timeseries.csv", nrows=1).columns)[-4:] == list(signals.DRIVE_OUT)
    for n in (1, 2):
        assert np.abs(s[f"omega_mr_{n}"] / 27.0 - 1).max() < 1e-4  # 0.0035 % (docs/engines.md); asked: 1 %
        assert (s[f"P_avail_{n}"] == 2828.0).all()


def test_the_rotor_speed_check_stops_below_its_fraction_and_names_when():
    """The monitor's rotor_speed check on a hand-made chunk: nothing without engines; with
    them, the first step below failure.min_rotor_speed_fraction of mr_omega stops it."""
    from types import SimpleNamespace

    from twinlift.config.schema import Failure
    from twinlift.flight.monitor import Monitor
    from twinlift.model import system
    n = 10
    for engines in ("none", "t700"):
        setup = SimpleNamespace(cfg=SimpleNamespace(mission=SimpleNamespace(failure=Failure())),
                                gains={"K_P": np.ones(signals.NY)}, trim=SimpleNamespace(x=np.zeros(signals.NX)),
                                structure=Structure(Plant(engines=engines)), dt=0.0125,
                                plant_aero=system.aero_vector())
        om = np.full((2, n), 27.0)
        om[1, 6:] = 27.0 * 0.899
        om[1, 5] = 27.0 * 0.901
        out = {"u": np.zeros((signals.NU, n)), "sigma_min": np.ones(n), "length_error": np.zeros((4, n)),
               "T": np.full((4, n), 5000.0), "power": np.full((4, n), 550.0 * 100),
               "saturated": np.zeros((signals.NU, n)), "drive": np.vstack([om, np.full((2, n), 2828.0)])}
        k, cause, kind = Monitor(setup).check(np.arange(n) * 0.0125, np.zeros((signals.NX, n)), out,
                                              np.zeros((signals.NY, n)))
        if engines == "none":
            assert k is None
        else:
            assert (k, kind) == (6, "rotor_speed")
            assert cause.startswith("helicopter 2's main rotor at 24.3 rad/s, 89.9 % of nominal (27 rad/s)")
