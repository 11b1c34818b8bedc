"""Spreader-bar aerodynamics (body B3), paper Eq. 32.

The bar is a non-lifting body described by equivalent flat-plate areas per face. With the bar
body axes (i3, j3, k3), j3 along the bar, and (u3, v3, w3) the velocity of the bar c.g.
relative to the air in bar axes, the drag acting at the bar c.g. is

    D3 = -1/2 rho ( S_x3 C_Dx3 u3|u3| i3 + S_y3 C_Dy3 v3|v3| j3 + S_z3 C_Dz3 w3|w3| k3 )

and the moment about the c.g. is zero (L3 = M3 = N3 = 0, as the paper states). The printed
equation squares the components (u3^2 ...), which would not oppose negative components;
u3|u3| is used. |s| is regularised as sqrt(s^2 + eps^2) so that the force is smooth at hover
and exactly zero at zero airspeed. Parameters: ``data/bar.yaml`` (paper Table 1).
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca

from .. import vocabulary
from ..io import tables
from .load import _components

BAR_YAML = Path(__file__).resolve().parent / "data" / "bar.yaml"
RESOURCE = vocabulary.TABLES["bar"]

__all__ = ["bar_params", "force", "wrench", "BAR_YAML"]


def bar_params(overrides=None):
    """Spreader-bar parameters from ``data/bar.yaml`` (S_x3, C_Dx3, ..., eps).

    ``overrides`` (dict) replaces values by name; an unknown name raises
    ``twinlift.errors.UnknownNameError`` (a KeyError).
    """
    return tables.values(RESOURCE, overrides, what="spreader-bar parameter")


def force(va_bar, PB, rho):
    """Spreader-bar drag D3 (paper Eq. 32 with s|s|), lb, in bar body axes (3x1 CasADi).

    ``va_bar``: velocity of the bar c.g. relative to the air in bar axes (ft/s);
    ``PB``: :func:`bar_params` (values may be symbols); ``rho``: air density (slug/ft^3).
    """
    u, v, w = _components(va_bar, "va_bar")
    eps = PB["eps"]

    def s_abs_s(s):
        return s * ca.sqrt(s * s + eps * eps)

    half_rho = 0.5 * rho
    return ca.vertcat(
        -half_rho * PB["S_x3"] * PB["C_Dx3"] * s_abs_s(u),
        -half_rho * PB["S_y3"] * PB["C_Dy3"] * s_abs_s(v),
        -half_rho * PB["S_z3"] * PB["C_Dz3"] * s_abs_s(w),
    )


def wrench(va_bar, PB, rho):
    """(D3, M3): the drag of :func:`force` and the zero moment of the paper, both 3x1, bar axes."""
    F = force(va_bar, PB, rho)
    return F, ca.DM.zeros(3, 1) if isinstance(F, ca.DM) else type(F).zeros(3, 1)
