"""The controller's numbers: the mission's gains and the control law's parameter vector.

named_gains(cfg) gives K_P, K_D, K_I of Eq. 58 (Table 3 unless the mission sets them, with
the heading and swing-damping stiffnesses of its options); control_vector(trim, ...) packs
them with the blade-angle limits, the SAS gains and authority (Eq. 44) and the trim into
the vector signals.CTRL that the compiled step takes as an input (pack_ctrl), so that a
change of any of these numbers compiles nothing.
"""

from __future__ import annotations

import numpy as np

from .. import signals
from ..aero import uh60
from . import feedback, sas, sas_gains


def pack_ctrl(**parts) -> np.ndarray:
    """The control-parameter vector (signals.CTRL); weights default to 1 (Eq. 57)."""
    parts.setdefault("weights", np.ones(signals.NY))
    parts.setdefault("swing", np.zeros(2))
    return signals.CTRL.pack(**parts)


def named_gains(cfg) -> dict:
    """K_P, K_D, K_I (Eq. 58, 14 each in the order of Eq. 50) of a mission file (a
    twinlift.config.MissionFile): the mission's, or Table 3
    (with the heading stiffness of mission.heading on psi1, psi2 under the blended policy,
    and the load-offset stiffness of mission.swing_damping on outputs 7 and 8 while it is on)."""
    g = cfg.mission.gains
    out = {k: np.array(getattr(g, k) if getattr(g, k) is not None else feedback.TABLE3[k], float)
           for k in ("K_P", "K_D", "K_I")}
    h = cfg.mission.heading
    if h.policy != "paper":
        for k, val in (("K_P", h.K_P), ("K_I", h.K_I)):
            if getattr(g, k) is None:
                out[k][list(signals.HEADINGS)] = val
    sw = cfg.mission.swing_damping
    if sw.enabled and g.K_P is None:
        out["K_P"][list(signals.LOAD_OFFSETS)] = sw.offset_K_P_per_s2
    return out



def control_vector(trim, gains: dict | None = None, limits=None, sas_g=None, sas_auth=None,
                   swing=(0.0, 0.0)) -> np.ndarray:
    """The control-law parameter vector (signals.CTRL) for flying from `trim`: gains
    {K_P, K_D, K_I} (default Table 3), limits (lo, hi) rad per helicopter (default the UH-60
    data's, paper Table 2), SAS gains and authority (default twinlift/data/sas.yaml), the
    load-swing damping gains along and across the bar (1/s; 0: the paper's controller)."""
    gains = {k: feedback.TABLE3[k] for k in ("K_P", "K_D", "K_I")} if gains is None else gains
    lo, hi = limits if limits is not None else uh60.control_limits(uh60.load_params())
    if sas_g is None or sas_auth is None:
        g0, a0 = sas_gains.load_sas()
        sas_g = g0 if sas_g is None else sas_g
        sas_auth = a0 if sas_auth is None else sas_auth
    return pack_ctrl(K_P=gains["K_P"], K_D=gains["K_D"], K_I=gains["K_I"], sas_gains=sas_g,
                     sas_authority=sas_auth, u_min=np.r_[lo, lo], u_max=np.r_[hi, hi],
                     sas_trim=sas.trim_sas_states(trim.x), u_trim=trim.u, swing=list(swing))
