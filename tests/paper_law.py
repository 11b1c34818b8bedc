"""The paper's law (Eqs. 50-58, twinlift.flight.simulate.control_law) written again through
the controller interface: tests/test_controllers.py flies it against kind paper."""

from twinlift.control import feedback


def build(c):
    g = c.gains
    v = feedback.outer_loop(c.y.vector, c.ydot.vector, c.xi.vector, c.yc.vector, c.ycd.vector, c.ycdd.vector,
                            g["K_P"].vector, g["K_D"].vector, g["K_I"].vector, c.swing, c.x["psi3"])
    u_out = feedback.least_squares(c.D, v - c.fstar, c.weights.vector)
    return {"u": c.u_sas.vector + u_out, "v": v}
