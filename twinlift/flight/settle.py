"""The paper's trim method for h != 0: fly the closed loop from another trim until it rests.

settle() places the helicopters of a starting trim (the paper's: its h = 0 trim) on the
actual geometry with their attitudes and flies the closed loop (the SAS and the paper's
outer loop as a hold loop) on the compiled step until the attitudes and controls stop
changing. twinlift.flight.trim finds the same state directly (Eq. 59 with a rootfinder);
tests/test_twin_trim.py checks that the two agree. This module flies; the trim does not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import signals
from ..control import feedback, gains
from ..errors import TrimError
from ..model import equations, geometry, params as mb_params, system
from ..model.structure import Structure
from . import simulate
from .trim import TwinTrim


@dataclass
class Settled:
    """Result of the paper's trim method: the closed loop left to settle."""

    attitudes: np.ndarray
    u: np.ndarray
    x: np.ndarray
    time_s: float
    max_rate: float        # largest |x2| at the end (ft/s, rad/s)
    max_du_deg: float      # largest control change over the last chunk (deg)
    history: dict          # t, attitudes (deg) and controls (deg) per chunk


def settle_control_vector():
    """The settle method's control vector, as a function of the trim: Table 3 with integral
    action on x4 - xbar, y4 - ybar (K_I 0.005) and the headings (K_P 0.25, K_I 0.01), so the
    rest state has no steady error (engineering choice: the smallest gains that settle the
    h = 3.6 ft case of Table 2 within 1500 s)."""
    KP = np.array(feedback.TABLE3["K_P"], float)
    KD = np.array(feedback.TABLE3["K_D"], float)
    KI = np.array(feedback.TABLE3["K_I"], float)
    KI[list(signals.LOAD_OFFSETS)] = 0.005
    KP[list(signals.HEADINGS)] = 0.25
    KI[list(signals.HEADINGS)] = 0.01

    def make(tr):
        return gains.control_vector(tr, {"K_P": KP, "K_D": KD, "K_I": KI})
    return make


def settle(structure: Structure, mb: dict, rho: float, start: TwinTrim, ctrl_vector_fn,
           duration: float = 600.0, dt: float = 0.0125, tol_deg: float = 1e-3, phase_s: float = 60.0,
           load_position=(0.0, 0.0, 0.0), psi_bar=-math.pi / 4, jit: bool = True, aero=None) -> Settled:
    """The paper's trim method for h != 0: start from another trim (its h = 0 trim), place
    the helicopters with those attitudes on the actual geometry (cables vertical), and fly
    the closed loop (SAS and the paper's outer loop as a hold loop) until it comes to rest.

    The hold loop holds the outputs of Eq. 50 at their Eq. 59 values. Those depend a little
    on the helicopter attitudes (the c.g. sits h_i above the attachment point along the
    body axis), which are what the trim is looking for; so the commands are taken from the
    Eq. 59 configuration at the attitudes reached at the end of each phase of `phase_s`
    seconds (the paper ran one phase with the commands of its starting point). Commanding
    them continuously from the current attitudes feeds the attitudes back into the
    position loops and is unstable. ctrl_vector_fn(trim) gives the control vector: the
    paper's gains with integral action added on x4 - xbar, y4 - ybar and the headings, so
    that the rest state has no steady error. Stops when, over a phase, the attitudes and
    controls change by less than tol_deg. structure: what the loop is built from
    (twinlift.model.structure.Structure; the paper's: ``Structure()``).
    """
    stepper = simulate.Stepper(structure, jit=jit)
    p = mb_params.vector(mb, structure.plant.cables)
    a = system.aero_vector() if aero is None else np.asarray(aero, float)
    system.check_options(structure.plant, a)
    att0 = start.attitudes
    x0 = geometry.hover_state(mb, attitudes=((att0[0], att0[1]), (att0[2], att0[3])),
                                   load_position=load_position, psi_bar=psi_bar)
    s = simulate.carried_state(structure, x0, start.u, a, rho)
    ref = TwinTrim(attitudes=start.attitudes, u=start.u, x=x0, z=start.z, T=start.T,
                   residual=np.nan, residual_equations=np.nan, sticks=start.sticks, limits_hit=[])
    c = ctrl_vector_fn(ref)
    # the plant and the controller's model are the same here
    constants = simulate.RUN_CONSTANTS.pack(plant_parameters=p, controller_parameters=p, plant_aero=a,
                                            controller_aero=a, rho=rho, control_vector=c, dt=dt)
    K = stepper.chunk
    airs = np.zeros((signals.AIR.size, K))
    per_phase = max(1, int(round(phase_s / (K * dt))))
    hist = {"t": [], "attitudes_deg": [], "u_deg": []}
    t = 0.0
    change = np.inf
    iatt = list(signals.ATTITUDES)
    iu = signals.CARRIED.slice("u_prev")
    for _ in iter(int, 1):
        if t >= duration:
            break
        att = s[iatt]
        target = geometry.hover_state(mb, attitudes=((att[0], att[1]), (att[2], att[3])),
                                           load_position=load_position, psi_bar=psi_bar)
        y_hold = np.array(equations.fn("outputs")(target[:signals.NX1])).ravel()
        y_hold[list(signals.HEADINGS)] = 0.0  # headings of Eq. 59
        cmds = np.vstack([np.repeat(y_hold[:, None], K, axis=1), np.zeros((2 * signals.NY, K))])
        before = np.r_[s[iatt], s[iu]]
        for _ in range(per_phase):
            S, _out = stepper.run_fused(s, cmds, airs, constants)
            s = S[:, -1]
            t += K * dt
            if not np.all(np.isfinite(s)):
                raise TrimError(f"the closed loop diverged while settling (t = {t:.1f} s)")
        hist["t"].append(t)
        hist["attitudes_deg"].append(np.degrees(s[iatt]))
        hist["u_deg"].append(np.degrees(s[iu]))
        change = float(np.degrees(np.abs(np.r_[s[iatt], s[iu]] - before)).max())
        if change < tol_deg:
            break
    return Settled(attitudes=s[iatt].copy(), u=s[iu].copy(), x=s[:signals.NX].copy(), time_s=t,
                   max_rate=float(np.abs(s[signals.NX1:signals.NX]).max()), max_du_deg=change,
                   history={k: np.array(v) for k, v in hist.items()})
