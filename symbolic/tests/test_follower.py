"""The closed-loop follower's clamp and its derivative convention (follower.py's module doc):
exact values, since each is one IEEE operation. The switching functions' derivative
conventions are the Jacobian's (toolkit/src/sim/jacobian, its unit tests)."""

import casadi as ca
import numpy as np

from elsync_symbolic import follower

S = ca.SX.sym("s")


def test_clamp_without_saturation_is_the_identity():
    f = ca.Function("c", [S], [follower.clamp(S, float(np.finfo(float).max))])
    for v in (-1e300, -2.5, 0.0, 7.0, 1e300):
        assert float(f(v)) == v


def test_clamp_has_slope_one_inside_and_zero_outside():
    expr = follower.clamp(S, 2.0)
    f = ca.Function("c", [S], [expr, ca.jacobian(expr, S)])
    for v, value, slope in ((1.5, 1.5, 1.0), (2.0, 2.0, 1.0), (-3.0, -2.0, 0.0)):
        out = f(v)
        assert (float(out[0]), float(out[1])) == (value, slope)
