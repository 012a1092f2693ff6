"""`elsync.model`: every generated function is bound, shapes broadcast like numpy, dtypes,
the row-major (..., r, c) layout of matrices, bad input, and the verdict row of
`elsync_symbolic.bindings_check` (the bindings against CasADi at 10^4 seeded points)."""

import inspect
import math
import re
from pathlib import Path
from types import SimpleNamespace

import casadi as ca
import numpy as np
import pytest

import elsync
from elsync_symbolic import bindings_check
from elsync_symbolic import model as sym

GENERATED_RS = Path(__file__).resolve().parent.parent / "follower/src/generated.rs"
PAPER_PHYS = np.array(sym.PAPER_PHYSICAL)
O = elsync.model.o_from_physical(PAPER_PHYS)  # [0.1027, 0.024, 0.012, 0.26, 0.06]
#: Hand-computed entries below are a few roundings off the generated evaluation order;
#: 4 ε relative covers them.
HAND_RTOL = 4 * np.finfo(float).eps


def test_every_generated_function_is_bound():
    rust = re.findall(r"^pub fn (\w+)\(", GENERATED_RS.read_text(), flags=re.MULTILINE)
    assert len(rust) == 21
    assert sorted(elsync.model.GENERATED) == sorted(rust)
    for name in rust:
        assert callable(getattr(elsync.model, name))
        assert getattr(elsync.model, name).__doc__


def test_paper_o():
    np.testing.assert_allclose(O, [0.1027, 0.024, 0.012, 0.26, 0.06], rtol=HAND_RTOL)
    assert O.shape == (5,) and O.dtype == np.float64


def test_matrices_are_row_major_with_m_ij_at_i_j():
    q2 = np.array([0.0, 0.3, -2.0])
    m = elsync.model.mass_matrix(q2, O)
    assert m.shape == (3, 2, 2)
    np.testing.assert_allclose(m[:, 0, 1], O[2] + O[1] * np.cos(q2), rtol=HAND_RTOL)  # M12
    np.testing.assert_allclose(m[:, 0, 0], O[0] + 2 * O[1] * np.cos(q2), rtol=HAND_RTOL)
    np.testing.assert_array_equal(m[:, 1, 1], O[2])
    # T(q) is upper triangular (T21 ≡ 0, T12 ≠ 0): a transposed layout would show here.
    t = elsync.model.T(q2, O)
    np.testing.assert_array_equal(t[:, 1, 0], 0.0)
    assert np.all(t[:, 0, 1] != 0.0)


def test_matrices_match_casadi_entry_by_entry():
    # Same expression, same libm: CasADi's DM (indexed [i, j]) equals the bindings exactly.
    q2, o = ca.SX.sym("q2"), ca.SX.sym("O", 5)
    t = ca.Function("t", [q2, o], [sym.transform(q2, o)])
    expected = np.array(t(0.7, O))
    np.testing.assert_array_equal(elsync.model.transform(0.7, O), expected)


def test_jacobian_is_2_by_4_with_row_i_the_derivative_of_qdd_i():
    q, qd, tau = np.array([0.3, -0.4]), np.array([1.0, 2.0]), np.array([0.5, -0.2])
    jac = elsync.model.forward_dynamics_jac(q, qd, tau, O, 9.8)
    assert jac.shape == (2, 4)
    # Central differences of forward_dynamics in x = (q1, q2, q̇1, q̇2); h = 1e-6 gives
    # truncation ~h² · |q⃛| ≈ 1e-10 and rounding ~ε |q̈| / h ≈ 1e-9: 1e-6 absolute is ample
    # yet catches a swapped row or column (entries differ by O(1)).
    h = 1e-6
    for j in range(4):
        dx = np.zeros(4)
        dx[j] = h

        def qdd(s, dx=dx):
            return elsync.model.forward_dynamics(q + s * dx[:2], qd + s * dx[2:], tau, O, 9.8)

        np.testing.assert_allclose(jac[:, j], (qdd(1) - qdd(-1)) / (2 * h), atol=1e-6)


def test_leading_dimensions_broadcast_like_numpy():
    q2 = np.linspace(-1, 1, 3).reshape(3, 1)
    o = np.stack([O, O * 1.1, O * 0.9, O * 1.2])  # (4, 5): scaled O stay positive definite
    m = elsync.model.mass_matrix(q2, o)
    assert m.shape == (3, 4, 2, 2)
    np.testing.assert_array_equal(m[2, 1], elsync.model.mass_matrix(q2[2, 0], o[1]))
    g = np.array([9.8, 1.6])  # (2,) against q (2, 1, 2): lead (2, 1) and (2,) → (2, 2)
    q = np.zeros((2, 1, 2))
    assert elsync.model.gravity(q, O, g).shape == (2, 2, 2)
    assert elsync.model.energy(q, q, O, g).shape == (2, 2)
    assert elsync.model.forward_dynamics_jac(q, q, q, O, g).shape == (2, 2, 2, 4)


def test_single_point_gives_0d_and_vector_shapes():
    det = elsync.model.mass_det(0.3, O)
    assert det.shape == () and det.dtype == np.float64
    m = elsync.model.mass_matrix(0.3, O)
    assert math.isclose(float(det), m[0, 0] * m[1, 1] - m[0, 1] ** 2, rel_tol=1e-14)
    assert elsync.model.gravity([0.1, 0.2], O, 9.8).shape == (2,)
    assert elsync.model.o_from_physical(np.tile(PAPER_PHYS, (3, 1))).shape == (3, 5)
    empty = elsync.model.mass_matrix(np.zeros(0), O)
    assert empty.shape == (0, 2, 2)


def test_inputs_of_other_dtypes_and_layouts_are_converted():
    q2 = np.array([0.0, 1.0, 2.0])
    reference = elsync.model.mass_matrix(q2, O)
    np.testing.assert_array_equal(elsync.model.mass_matrix([0, 1, 2], list(O)), reference)
    np.testing.assert_array_equal(elsync.model.mass_matrix(q2.astype(np.int64), O), reference)
    as32 = elsync.model.mass_matrix(q2.astype(np.float32), O.astype(np.float32))
    assert as32.dtype == np.float64
    np.testing.assert_allclose(as32, reference, rtol=1e-6)  # float32 inputs: ~6e-8 relative
    strided = np.array([0.0, 9.0, 1.0, 9.0, 2.0])[::2]
    np.testing.assert_array_equal(elsync.model.mass_matrix(strided, O), reference)
    o_rows = np.asfortranarray(np.stack([O, O * 1.1]))
    np.testing.assert_array_equal(
        elsync.model.mass_matrix(0.5, o_rows)[1], elsync.model.mass_matrix(0.5, O * 1.1)
    )


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: elsync.model.mass_matrix(0.3, O[:4]),
            r"^O must have shape \(\.\.\., 5\), got \[4\]$",
        ),
        (
            lambda: elsync.model.mass_matrix(np.zeros(3), np.stack([O, O])),
            r"^the leading dimensions of q2, O do not broadcast together: \[\[3\], \[2\]\]$",
        ),
        (
            lambda: elsync.model.mass_matrix([0.1, np.nan], O),
            r"^q2 is not finite at index \[1\]: NaN$",
        ),
        (
            lambda: elsync.model.mass_matrix(0.3, np.stack([O, [1.0, 0.6, 0.25, 0.1, 0.1]])),
            r"^O at index \[1\]: M\(q\) is not positive definite for every q2: "
            r"O3 \(O1 - O3\) > O2\^2 fails",
        ),
        (
            lambda: elsync.model.gravity([0.0, 0.0], O, 0.0),
            r"^g: parameter g = 0 must be positive$",
        ),
        (
            lambda: elsync.model.o_from_physical(np.where(np.arange(9) == 1, -0.4, PAPER_PHYS)),
            r"^phys: parameter m2 = -0.4 must be positive$",
        ),
        (
            lambda: elsync.model.energy([0.0, 0.0], [np.inf, 0.0], O, 9.8),
            r"^qd is not finite at index \[0\]: inf$",
        ),
        (  # 31 point dimensions and the matrix's 2: numpy's limit (a PanicException before)
            lambda: elsync.model.mass_matrix(np.zeros((1,) * 31), O),
            r"^the result would have 33 dimensions \(the points' 31 and the value's\); "
            r"a model function returns at most 32$",
        ),
        (  # 10^12 points of a broadcast view: refused before any work (minutes of it before)
            lambda: elsync.model.mass_matrix(np.broadcast_to(0.0, (10**6, 10**6)), O),
            r"^\[1000000, 1000000\] points would hold more than 134217728 numbers \(1 GiB\)",
        ),
    ],
)
def test_bad_input_raises_input_error(call, message):
    with pytest.raises(elsync.InputError, match=message) as info:
        call()
    assert isinstance(info.value, ValueError)


#: The core length of every argument of the model functions (0: a scalar).
CORE = {"q2": 0, "g": 0, "q": 2, "qd": 2, "qdd": 2, "tau": 2, "z": 2, "O": 5, "phys": 9}
#: A valid value of each argument at one point.
POINT = {"q2": 0.3, "g": 9.8, "O": O, "phys": PAPER_PHYS}


def _arguments(function):
    names = list(inspect.signature(function).parameters)
    assert set(names) <= set(CORE), f"{function.__name__}: {names}"
    return names


@pytest.mark.parametrize("name", sorted(elsync.model.GENERATED))
def test_every_number_of_dimensions_is_a_result_or_an_input_error(name):
    """numpy 2 allows 64 dimensions; 33 to 64 raised a PanicException with a Rust backtrace
    (rust-numpy's view asserts 32). Each argument in turn gets 0…64 leading dimensions of
    size 1, up to numpy's 64 dimensions in all: a result of at most 32 dimensions comes out,
    anything else is an InputError."""
    function = getattr(elsync.model, name)
    names = _arguments(function)
    point = {a: np.asarray(POINT.get(a, np.full(CORE[a], 0.1) if CORE[a] else 0.1)) for a in names}
    trailing = np.asarray(function(*point.values())).ndim
    for varied in names:
        for lead in range(65 - point[varied].ndim):
            args = dict(point)
            args[varied] = point[varied].reshape((1,) * lead + point[varied].shape)
            result_ndim = lead + trailing
            if lead + point[varied].ndim <= 32 and result_ndim <= 32:
                out = function(*args.values())
                assert out.ndim == result_ndim, (varied, lead)
                assert np.isfinite(out).all()
            else:
                with pytest.raises(elsync.InputError, match=r"dimensions"):
                    function(*args.values())


def test_odd_strides_and_unaligned_data_are_read_as_numpy_shows_them():
    """Strides that are no multiple of 8 bytes (as_strided) were divided by 8 by the view, so
    other numbers were read than numpy shows; unaligned data (frombuffer at an odd offset)
    likewise. Both are copied first."""
    raw = np.arange(40, dtype=np.float64)
    odd = np.lib.stride_tricks.as_strided(raw, shape=(3,), strides=(12,))
    buffer = bytes(1) + np.array([0.0, 1.0, 2.0]).tobytes()
    unaligned = np.frombuffer(buffer, dtype=np.float64, offset=1)
    reversed_odd = np.lib.stride_tricks.as_strided(raw[10:], shape=(3,), strides=(-12,))
    for q2 in [odd, unaligned, reversed_odd, odd[::-1]]:
        expected = elsync.model.mass_matrix(np.array(q2), O)  # an ordinary copy
        np.testing.assert_array_equal(elsync.model.mass_matrix(q2, O), expected)


def test_a_result_that_is_not_finite_is_an_input_error():
    """Finite inputs whose value overflows (|q| of 1e200 in the potential energy) gave inf;
    now the point is named."""
    with pytest.raises(elsync.InputError, match=r"^the result is not finite at point \[1\]"):
        elsync.model.energy([[0.0, 0.0], [0.0, 0.0]], [[0.0, 0.0], [1e200, 0.0]], O, 9.8)


def test_bindings_equal_casadi_at_ten_thousand_points():
    verdict = bindings_check.check()
    assert bindings_check.N_POINTS >= 10_000
    assert set(verdict) == {"label", "statement", "verdict", "residual", "counterexample", "method"}
    assert verdict["verdict"] == "numeric", verdict["counterexample"]
    assert verdict["residual"]["max_relative"] <= bindings_check.TOLERANCE
    assert verdict["counterexample"] is None


def _with(name, replacement):
    functions = {n: getattr(elsync.model, n) for n in elsync.model.GENERATED}
    functions[name] = replacement
    return SimpleNamespace(**functions)


def test_check_fails_on_an_error_just_above_tolerance():
    def off(q2, o):  # 1e-12 relative: ten times the tolerance
        return elsync.model.delta(q2, o) * (1 + 1e-12)

    verdict = bindings_check.check(_with("delta", off), n=500)
    assert verdict["verdict"] == "fails"
    c = verdict["counterexample"]
    assert set(c["point"]) == {"q2", "o1", "o2", "o3", "o4", "o5"}
    assert 5e-13 < c["relative"] < 2e-12
    assert "delta" in verdict["residual"]["expression"]


def test_check_fails_on_a_transposed_matrix():
    def transposed(q2, o):
        return np.swapaxes(elsync.model.transform(q2, o), -1, -2)

    verdict = bindings_check.check(_with("transform", transposed), n=100)
    assert verdict["verdict"] == "fails"
    assert verdict["counterexample"]["relative"] > 1e-3


def test_check_counts_a_nan_as_an_infinite_error():
    def nan(q2, o):
        return elsync.model.t22(q2, o) * np.nan

    verdict = bindings_check.check(_with("t22", nan), n=50)
    assert verdict["verdict"] == "fails"
    assert verdict["residual"]["max_relative"] == math.inf
