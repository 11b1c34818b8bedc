"""SAS gains and authority of paper Eq. 44 (``twinlift/data/sas.yaml``) and the rule that chose them.

The paper's gains (its Ref. 14) are not public; ``sas.yaml`` holds an engineering choice made
by the single-axis pole-placement rule of :func:`design_gains` on the hover linearization of
one free UH-60A (:func:`twinlift.linear.linearize_helicopter`); ``scripts/sas_design.py`` applies the
rule, prints the gains and the hover eigenvalues with and without the SAS (``docs/sas.md``).

Gains, order :data:`twinlift.control.sas.GAIN_NAMES` = ``(K_w, K_q, K_theta, K_p, K_phi, K_r)``:
``K_w`` in/(ft/s), ``K_q, K_p, K_r`` in/(rad/s), ``K_theta, K_phi`` in/rad (cockpit inches,
TM-85890 senses: collective + up, longitudinal + aft, lateral + right, pedal + right; ``w`` + down).
Authority, order ``(delta_c, delta_e, delta_a, delta_p)``: +- inches of SAS output per channel.
"""

from __future__ import annotations

import functools

import numpy as np

from .. import vocabulary
from ..io import tables
from ..errors import UnknownNameError, suggest
from .sas import GAIN_NAMES

RESOURCE = vocabulary.TABLES["sas"]
AUTHORITY_NAMES = ("authority_c", "authority_e", "authority_a", "authority_p")
"""Authority entries of ``sas.yaml`` (+- in), channels ``(delta_c, delta_e, delta_a, delta_p)``."""
TARGET_NAMES = ("tau_w", "tau_q", "omega_theta", "tau_p", "omega_phi", "tau_r")
"""Design targets of ``sas.yaml``: heave, pitch-rate, roll-rate, yaw-rate time constants (s) and
pitch, roll attitude poles (rad/s)."""


@functools.lru_cache(maxsize=1)
def _table() -> dict:
    table = tables.read(RESOURCE)
    for section, names in (("gains", GAIN_NAMES), ("authority", AUTHORITY_NAMES), ("design", TARGET_NAMES)):
        entries = table.get(section)
        if not isinstance(entries, dict):
            raise ValueError(f"sas.yaml: section {section!r} missing")
        for name in names:
            entry = entries.get(name)
            if not isinstance(entry, dict) or not {"value", "unit", "source"} <= set(entry):
                raise ValueError(f"sas.yaml: {section}.{name} needs value, unit and source")
        extra = set(entries) - set(names)
        if extra:
            raise ValueError(f"sas.yaml: unexpected entries in {section!r}: {sorted(extra)}")
    return table


def describe_sas() -> dict:
    """``{section: {name: {"value", "unit", "source"}}}`` of ``sas.yaml`` (a copy)."""
    return {sec: {k: dict(v) for k, v in entries.items()} for sec, entries in _table().items()}


def load_sas(overrides: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(gains (6), authority (4))`` from ``sas.yaml``, with ``overrides`` applied.

    ``gains`` in the order :data:`twinlift.control.sas.GAIN_NAMES` (in/(ft/s), in/(rad/s), in/rad,
    in/(rad/s), in/rad, in/(rad/s)); ``authority`` +- in for ``(delta_c, delta_e, delta_a,
    delta_p)``. ``overrides``: ``{name: value}`` with names from :data:`GAIN_NAMES` and
    :data:`AUTHORITY_NAMES`; an unknown name raises ``KeyError`` naming it (and the closest
    known name); a negative authority raises ``ValueError``.
    """
    t = _table()
    values = {k: float(v["value"]) for k, v in t["gains"].items()}
    values.update({k: float(v["value"]) for k, v in t["authority"].items()})
    for name, value in (overrides or {}).items():
        if name not in values:
            raise UnknownNameError(f"unknown SAS name {name!r}{suggest(name, values)} in twinlift/data/sas.yaml "
                                   f"(known: {', '.join(list(GAIN_NAMES) + list(AUTHORITY_NAMES))})")
        values[name] = float(value)
    authority = np.array([values[k] for k in AUTHORITY_NAMES])
    if np.any(authority < 0):
        raise ValueError(f"SAS authority must be >= 0 in, got {dict(zip(AUTHORITY_NAMES, authority))}")
    return np.array([values[k] for k in GAIN_NAMES]), authority


def design_targets() -> dict:
    """Design targets of ``sas.yaml``: ``{tau_w, tau_q, omega_theta, tau_p, omega_phi, tau_r}`` (s, rad/s)."""
    return {k: float(v["value"]) for k, v in _table()["design"].items()}


def design_gains(A, B_stick, targets: dict | None = None) -> np.ndarray:
    """Gains ``(K_w, K_q, K_theta, K_p, K_phi, K_r)`` by single-axis pole placement.

    ``A`` (9x9) and ``B_stick`` (9x4, per inch) of :func:`twinlift.linear.linearize_helicopter`
    (states ``u, v, w, p, q, r, phi, theta, psi``; inputs ``delta_c, delta_e, delta_a,
    delta_p``). Each SAS loop is closed on its own axis, keeping only the on-axis damping
    derivative and control power (``Z_w = A[w,w]``, ``Z_c = B[w,c]``, ``M_q = A[q,q]``,
    ``M_e = B[q,e]``, ``L_p = A[p,p]``, ``L_a = B[p,a]``, ``N_r = A[r,r]``, ``N_p = B[r,p]``,
    the Ixz-coupled values of ``A``):

    * heave ``dw/dt = Z_w w + Z_c d_c``, ``d_c = -K_w w``: pole at ``-1/tau_w``,
      ``K_w = (Z_w + 1/tau_w) / Z_c`` (``Z_c < 0``: collective up pushes up, so ``K_w < 0``);
    * pitch ``dq/dt = M_q q + M_e d_e``, ``d_e = -K_q q - K_theta theta``: poles at
      ``-1/tau_q`` (rate) and ``-omega_theta`` (attitude), ``K_q = (1/tau_q + omega_theta + M_q)/M_e``,
      ``K_theta = omega_theta / (tau_q M_e)``;
    * roll likewise with ``L_p, L_a, tau_p, omega_phi``;
    * yaw ``dr/dt = N_r r + N_p d_p``, ``d_p = -K_r r``: pole at ``-1/tau_r``, ``K_r = (1/tau_r + N_r)/N_p``.

    The coupled poles of ``A + B_stick K`` differ from these targets (hover cross-coupling
    is strong); :mod:`twinlift.linear.single` computes them.
    """
    t = design_targets() if targets is None else dict(targets)
    A = np.asarray(A, float)
    B = np.asarray(B_stick, float)
    iw, ip, iq, ir = 2, 3, 4, 5
    K_w = (A[iw, iw] + 1.0 / t["tau_w"]) / B[iw, 0]
    K_q = (1.0 / t["tau_q"] + t["omega_theta"] + A[iq, iq]) / B[iq, 1]
    K_th = t["omega_theta"] / t["tau_q"] / B[iq, 1]
    K_p = (1.0 / t["tau_p"] + t["omega_phi"] + A[ip, ip]) / B[ip, 2]
    K_ph = t["omega_phi"] / t["tau_p"] / B[ip, 2]
    K_r = (1.0 / t["tau_r"] + A[ir, ir]) / B[ir, 3]
    return np.array([K_w, K_q, K_th, K_p, K_ph, K_r])


def target_poles(targets: dict | None = None) -> dict:
    """The single-axis closed-loop poles the rule places (1/s), per loop."""
    t = design_targets() if targets is None else dict(targets)
    return {"heave": (-1.0 / t["tau_w"],), "pitch": (-1.0 / t["tau_q"], -t["omega_theta"]),
            "roll": (-1.0 / t["tau_p"], -t["omega_phi"]), "yaw": (-1.0 / t["tau_r"],)}


def saturation_levels(gains, authority) -> dict:
    """Perturbation that alone drives each SAS term to its authority (ft/s, rad/s, rad).

    ``{"w": authority_c/|K_w|, "q": authority_e/|K_q|, "theta": authority_e/|K_theta|,
    "p": ..., "phi": ..., "r": authority_p/|K_r|}``.
    """
    g = dict(zip(GAIN_NAMES, np.asarray(gains, float)))
    a = dict(zip(AUTHORITY_NAMES, np.asarray(authority, float)))

    def lvl(auth, k):
        return float("inf") if k == 0 else auth / abs(k)

    return {"w": lvl(a["authority_c"], g["K_w"]), "q": lvl(a["authority_e"], g["K_q"]),
            "theta": lvl(a["authority_e"], g["K_theta"]), "p": lvl(a["authority_a"], g["K_p"]),
            "phi": lvl(a["authority_a"], g["K_phi"]), "r": lvl(a["authority_p"], g["K_r"])}
