"""An independent hover model of the UH-60A main rotor's inflow and flapping (issue 30).

Written for the tests from the sources, not from twinlift: no function or constant of the
package is used, so a wrong apparent mass, a wrong sign of the moment forcing or a wrong flap
lag in ``twinlift.aero.uh60.main_rotor_dynamics`` shows as a difference of roots.

Rotor (hub fixed, hover, no climb), rigid blades on an offset flap hinge, linear lift, uniform
plus first-harmonic induced inflow (+ down, azimuth psi from the tail in the sense of rotation,
x = r/R, ' = d/dpsi):

    flap equation about the hinge (Johnson, Helicopter Theory, 1980, 5.2 and 11.1; Padfield,
    Helicopter Flight Dynamics, 2007, 3.2.1):
        beta'' + P^2 beta = (gamma/2) int_eps^1 (x - eps) l dx
    lift per unit span over 1/2 rho a c (Omega R)^2:   l = theta x^2 + u_P x
        u_P = -lambda_0 - x (lambda_1s sin psi + lambda_1c cos psi) - (x - eps) beta'
        theta = theta_0 + theta_tw x - A1 cos psi - B1 sin psi
    flapping beta = a0 - a1 cos psi - b1 sin psi, or in multiblade form beta_1c = -a1, beta_1s = -b1.

Hand-derived pieces (integrals J1 = int (x - eps) x^2, J2 = int (x - eps)^2 x, K1 = int x^3,
K2 = int x^2 (x - eps), all from eps to 1; D = (gamma/2) J2 the aerodynamic flap damping):

* Harmonic balance of the flap equation (constant a1, b1), n = 2 (P^2 - 1)/gamma:
      n a1 + J2 b1 = J1 (A1 + lambda_1c),   -J2 a1 + n b1 = J1 (B1 + lambda_1s).
* Aerodynamic hub moments about the rotor centre (a blade at x R (-cos psi, sin psi, 0), lift
  up): C_L = -(a sigma/2) <int x l sin psi>, C_M = -(a sigma/2) <int x l cos psi>; in the
  first-order model (beta' = a1 sin psi - b1 cos psi):
      C_L = (a sigma/4) [(B1 + lambda_1s) K1 + a1 K2],  C_M = (a sigma/4) [(A1 + lambda_1c) K1 - b1 K2];
  second-order model (beta' with the coefficient rates, in multiblade coordinates):
      C_L = (a sigma/4) [(B1 + lambda_1s) K1 + (dbeta_1s/dpsi - beta_1c) K2],
      C_M = (a sigma/4) [(A1 + lambda_1c) K1 + (dbeta_1c/dpsi + beta_1s) K2].
* Thrust derivative: dC_T/dlambda_0 = -(a sigma/2) int_eps^1 x dx.
* Pitt-Peters in hover (Pitt & Peters, Vertica 5, 1981; Peters & HaQuang, JAHS 33(4), 1988):
  M dnu/dt / Omega + V L^-1 nu = (C_T, -C_L, -C_M) with L = diag(1/2, 2, 2), V = diag(lambda_0,
  2 lambda_0, 2 lambda_0) at the hover point (V_T = lambda_0, V_m = (lambda (lambda + lambda_0))/V_T
  = 2 lambda_0), so the uniform row linearizes to -(4 lambda_0 - dC_T/dlambda_0) and the cyclic
  rows to -lambda_0 lambda_1s - C_L, -lambda_0 lambda_1c - C_M.
  Apparent masses M11 = 128/(75 pi) (the "corrected" value of Pitt & Peters 1981, used by
  J-GenHel and MBDyn; 8/(3 pi) is the uncorrected one), M22 = M33 = 16/(45 pi).
* First-order tip-path plane: tau_f da/dt = a_qs - a, tau_f = 2/(D Omega) (the damping of the
  regressing flap mode, D/2 per radian of azimuth; 16/(gamma Omega) for a central hinge:
  Padfield 2007, 3.2.1).
* Second-order: the flap equation in multiblade coordinates (Johnson 1980, 12.4),
      beta_1c'' + D beta_1c' + 2 beta_1s' + (P^2 - 1) beta_1c + D beta_1s = -(gamma/2) J1 (A1 + lambda_1c)
      beta_1s'' + D beta_1s' - 2 beta_1c' + (P^2 - 1) beta_1s - D beta_1c = -(gamma/2) J1 (B1 + lambda_1s).

UH-60A data (TM-85890, Hilbert 1984, Table 1, as transcribed in coasho/DecisionDRLTest
aircraft/uh60/uh60.toml; GenHel's H60_constants.jl in terragord7/J-GenHel for the blade mass
moment): R = 26.83 ft, 4 blades, chord 1.73 ft, Omega = 27.0 rad/s, a = 5.73 /rad, Lock number
8.1936 at sea level, hinge offset 1.25 ft, no flap spring, S_beta = 86.7 slug ft; ISA sea level.
"""

from __future__ import annotations

import math

import numpy as np

RHO = 0.002377        # slug/ft^3, ISA sea level
WEIGHT = 16400.0      # lb, TM-85890 Table 1 gross weight
CABLE_FORCE = 12300.0  # lb per helicopter in the paper's loaded hover (its Table 2)
R = 26.83             # ft
BLADES = 4
CHORD = 1.73          # ft
OMEGA = 27.0          # rad/s
A_LIFT = 5.73         # 1/rad
LOCK = 8.1936         # at RHO
HINGE = 1.25          # ft
S_BETA = 86.7         # slug ft
M11 = 128.0 / (75.0 * math.pi)
M11_UNCORRECTED = 8.0 / (3.0 * math.pi)
M22 = 16.0 / (45.0 * math.pi)

EPS = HINGE / R
I_BETA = RHO * A_LIFT * CHORD * R**4 / LOCK
P2 = 1.0 + HINGE * S_BETA / I_BETA
A_SIGMA = A_LIFT * BLADES * CHORD / (math.pi * R)


def _integral(f):
    x, w = np.polynomial.legendre.leggauss(12)
    x, w = EPS + (1 - EPS) / 2 * (x + 1), (1 - EPS) / 2 * w
    return float(np.sum(w * f(x)))


J1 = _integral(lambda x: (x - EPS) * x**2)
J2 = _integral(lambda x: (x - EPS) ** 2 * x)
K1 = _integral(lambda x: x**3)
K2 = _integral(lambda x: x**2 * (x - EPS))
I1 = _integral(lambda x: x)
D = LOCK / 2 * J2
TAU_F = 2.0 / (D * OMEGA)


def hover_inflow(thrust_lb: float) -> float:
    """lambda_0 = sqrt(C_T/2) of momentum theory for a thrust (lb)."""
    ct = thrust_lb / (RHO * math.pi * R**2 * (OMEGA * R) ** 2)
    return math.sqrt(ct / 2)


def first_order(thrust_lb: float, moments: bool = True, m11: float = M11):
    """(lambda_0, A): states (lambda_0, lambda_1s, lambda_1c, a1, b1), per second, the rotor's
    stated model form (first-order tip-path plane). moments=False: the thrust forcing only."""
    lam0 = hover_inflow(thrust_lb)
    k = 1.0 if moments else 0.0
    n = 2 * (P2 - 1) / LOCK
    G = J1 * np.linalg.inv(np.array([[n, J2], [-J2, n]]))  # (a1, b1) = G (lambda_1c, lambda_1s)
    A = np.zeros((5, 5))
    A[0, 0] = OMEGA / m11 * (-A_SIGMA / 2 * I1 - 4 * lam0)
    c = OMEGA / M22
    A[1, 1] = c * (-lam0 - k * A_SIGMA / 4 * K1)
    A[1, 3] = -c * k * A_SIGMA / 4 * K2
    A[2, 2] = c * (-lam0 - k * A_SIGMA / 4 * K1)
    A[2, 4] = c * k * A_SIGMA / 4 * K2
    for row, g in ((3, G[0]), (4, G[1])):
        A[row, 2] += g[0] / TAU_F
        A[row, 1] += g[1] / TAU_F
        A[row, row] -= 1 / TAU_F
    return lam0, A


def second_order(thrust_lb: float, moments: bool = True):
    """(lambda_0, A): states (beta_1c, beta_1s, dbeta_1c/dt, dbeta_1s/dt, lambda_1s, lambda_1c),
    per second: second-order multiblade flapping with the cyclic inflow (the uniform inflow and
    the coning decouple in hover)."""
    lam0 = hover_inflow(thrust_lb)
    k = 1.0 if moments else 0.0
    w2, g = OMEGA**2, LOCK / 2 * J1
    A = np.zeros((6, 6))
    A[0, 2] = A[1, 3] = 1.0
    A[2, [0, 1, 2, 3, 5]] = [-(P2 - 1) * w2, -D * w2, -D * OMEGA, -2 * OMEGA, -g * w2]
    A[3, [0, 1, 2, 3, 4]] = [D * w2, -(P2 - 1) * w2, 2 * OMEGA, -D * OMEGA, -g * w2]
    c, q = OMEGA / M22, k * A_SIGMA / 4
    A[4, [0, 3, 4]] = [c * q * K2, -c * q * K2 / OMEGA, c * (-lam0 - q * K1)]
    A[5, [1, 2, 5]] = [-c * q * K2, -c * q * K2 / OMEGA, c * (-lam0 - q * K1)]
    return lam0, A


def roots(A) -> np.ndarray:
    return np.sort_complex(np.linalg.eigvals(A))
