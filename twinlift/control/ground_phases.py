"""The paper's law on the ground: the design model and the vertical output of a plant with a
ground (structure.Plant.ground; docs/mission.md "Pick-up and set-down").

The paper's design model hangs the load on rigid cables (Eq. 38 with inelastic cables), and
its vertical output is the load's height z4 (Eq. 50). While the load rests on the ground on
slack cables both are wrong: the model believes the helicopters carry the load's weight (the
law would command that much thrust, and the helicopters would climb into a snatch), and z4
does not move whatever the helicopters do (the integral of its error would wind up). With a
ground, two changes, both functions of the state the law already sees:

1. **The weight the hooks feel** (a load cell at the hook): the design model's load has the
   mass and inertias m4 (eps + (1 - eps) sigma), sigma the fraction of the load's weight the
   bridle carries, from the bridle cables' stretch with Eq. 29 and the law's parameters:
       T_i = max(0, k_i (|r_i5| - l_i)),  sigma = clip(-(T3 n35_z + T4 n45_z) / (m4 g), 0, 1)
   (i = 3, 4; n the unit vectors from point 5 to the bar ends, z down). eps = EPS keeps M
   regular on slack cables. Hanging at rest sigma = 1: the paper's model.
2. **The vertical output** y3 = the mean height of the two helicopter hooks plus the
   hanging geometry's drop (l1 + l2) / 2 + l_z + l (the load's z4 if it hung on taut,
   unstretched cables below them): it moves with the helicopters whatever the cables do, so
   the law holds the helicopters' height on the ground, takes up the slack at the commanded
   rate and lifts the load; hanging, the load sits below it by the cables' stretch. The
   mission's height commands move this output (commands relative to the trim).

Everything else is the paper's law (Eqs. 51-58, its gains).
"""

from __future__ import annotations

import casadi as ca

from .. import signals
from ..model import equations

#: the design model's smallest load-mass fraction (engineering choice: keeps M regular when the
#: bridle is slack; the light load then barely loads the helicopters' rows)
EPS = 0.02
#: the entries of the multibody parameters scaled by the supported fraction
SCALED = ("m4", "Ixx4", "Iyy4", "Izz4")


def _get(p, name):
    return p[signals.PARAMS.index(name)]


def supported_fraction(x1, p):
    """sigma: the fraction of the load's weight the bridle cables carry (module docstring, 1),
    from the positions x1 and the multibody parameters p (elastic: k3, k4, l3, l4 unstretched)."""
    pts = equations.fn("points")(x1, p)
    p3, p4, p5 = pts[:, 2], pts[:, 3], pts[:, 4]
    up = 0
    for pb, i in ((p3, 3), (p4, 4)):
        d = pb - p5
        n = ca.sqrt(ca.sumsqr(d))
        T = ca.fmax(0, _get(p, f"k{i}") * (n - _get(p, f"l{i}")))
        up += -T * d[2] / n
    return ca.fmin(1, ca.fmax(0, up / (_get(p, "m4") * _get(p, "g"))))


def design_parameters(x1, p):
    """p with the load's mass and inertias scaled by EPS + (1 - EPS) sigma (module docstring, 1)."""
    s = EPS + (1 - EPS) * supported_fraction(x1, p)
    q = ca.SX(p)
    for n in SCALED:
        q[signals.PARAMS.index(n)] = s * _get(p, n)
    return q


def hanging_drop(p):
    """(l1 + l2) / 2 + l_z + l (ft): the load's c.g. below the mean of the helicopter hooks when it
    hangs at rest on taut, unstretched cables (Eq. 59's geometry; l_z of Eq. 19)."""
    L, l3, l4 = _get(p, "L"), _get(p, "l3"), _get(p, "l4")
    ly = (l4 ** 2 - l3 ** 2) / (2 * L)
    lz = ca.sqrt(l3 ** 2 - (L / 2 - ly) ** 2)
    return (_get(p, "l1") + _get(p, "l2")) / 2 + lz + _get(p, "l")


def outputs(x1, p):
    """The Eq. 50 outputs with y3 (z4) replaced by the hooks' hanging-equivalent z (module
    docstring, 2; z down, ft)."""
    y = ca.mtimes(equations.fn("C1")()["C1"], x1)
    pts = equations.fn("points")(x1, p)
    z_hooks = (pts[2, 0] + pts[2, 1]) / 2
    k = signals.OUTPUTS.index("z4")
    return ca.vertcat(y[:k], z_hooks + hanging_drop(p), y[k + 1:])


def outputs_function() -> ca.Function:
    """(x1, p) -> y: :func:`outputs` as a function (the trim's y, the commands' origin)."""
    x1 = ca.SX.sym("x1", signals.NX1)
    p = ca.SX.sym("p", len(signals.PARAMS))
    return ca.Function("ground_outputs", [x1, p], [outputs(x1, p)], ["x1", "p"], ["y"])
