"""The closed-loop follower's switching functions and their derivative conventions
(follower.py's module doc): exact values, since each is one or two IEEE operations."""

import casadi as ca
import numpy as np
import pytest

from elsync_symbolic import follower

S = ca.SX.sym("s")
EPS = ca.SX.sym("eps")


def value_and_slope(kind: str, s: float, eps: float) -> tuple[float, float]:
    expr = follower.switching(kind, S, EPS)
    f = ca.Function("f", [S, EPS], [expr, ca.jacobian(expr, S)])
    v, d = f(s, eps)
    return float(v), float(d)


@pytest.mark.parametrize(
    ("s", "value", "slope"),
    [(0.25, 0.5, 2.0), (-0.5, -1.0, 2.0), (0.5, 1.0, 2.0), (0.75, 1.0, 0.0), (-3.0, -1.0, 0.0)],
)
def test_sat_is_clamp_with_slope_one_over_eps_on_the_closed_interval(s, value, slope):
    assert value_and_slope("sat", s, 0.5) == (value, slope)


@pytest.mark.parametrize(("s", "value"), [(0.25, 1.0), (-2.0, -1.0), (0.0, 0.0)])
def test_sign_has_slope_zero_everywhere(s, value):
    assert value_and_slope("sign", s, 0.5) == (value, 0.0)


def test_tanh_slope_is_the_analytic_one():
    v, d = value_and_slope("tanh", 0.003, 0.01)
    assert v == np.tanh(0.3)
    assert abs(d - (1 - np.tanh(0.3) ** 2) / 0.01) <= 1e-13 * d


def test_clamp_without_saturation_is_the_identity():
    f = ca.Function("c", [S], [follower.clamp(S, float(np.finfo(float).max))])
    for v in (-1e300, -2.5, 0.0, 7.0, 1e300):
        assert float(f(v)) == v


def test_an_unknown_switching_function_is_named():
    with pytest.raises(ValueError, match="'cubic'"):
        follower.switching("cubic", S, EPS)
