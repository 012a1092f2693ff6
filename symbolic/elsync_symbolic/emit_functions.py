"""The model functions emitted to Rust (the contract in toolkit/src/model/), as CasADi
Functions built from `model`'s expressions, plus the few compositions the toolkit needs."""

from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca

from . import model
from .model import Symbols

#: Length of each input the Rust functions take, by name.
INPUT_LEN = {"phys": 9, "q2": 1, "q": 2, "qd": 2, "qdd": 2, "tau": 2, "z": 2, "o": 5, "g": 1}


@dataclass(frozen=True)
class Spec:
    """One emitted function: its Rust name, input names, doc lines and expression, and the
    paper's symbol for it (an alias in the Python module `elsync.model`), if any."""

    name: str
    inputs: tuple[str, ...]
    doc: tuple[str, ...]
    build: Callable[[Symbols], ca.SX]
    symbol: str | None = None
    #: The symbols `build` takes, with a `named(input)` method (the model's by default).
    symbols: Callable[[], object] = model.symbols
    #: Golden cases of this function (`golden.N_CASES` if None).
    cases: int | None = None


def inv2(a: ca.SX) -> ca.SX:
    """The inverse of a 2x2 matrix by its adjugate."""
    det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
    return ca.blockcat([[a[1, 1], -a[0, 1]], [-a[1, 0], a[0, 0]]]) / det


def forward_dynamics(s: Symbols, gravity: ca.SX | None = None) -> ca.SX:
    """q̈ = M⁻¹ (τ − C q̇ − G), eq. (equ01) solved for q̈ (G = `model.gravity` by default)."""
    g = model.gravity(s.q, s.O, s.g) if gravity is None else gravity
    rhs = s.u - model.coriolis_matrix(s.q2, s.qd, s.O) @ s.qd - g
    return inv2(model.mass_matrix(s.q2, s.O)) @ rhs


def gravity_by_angle_sum(s: Symbols) -> ca.SX:
    """G(q) of eq. (equ01) with cos(q1 + q2) = cos q1 cos q2 − sin q1 sin q2, for the fused
    functions: their sin and cos of q1 and q2 are then one `sin_cos` each (the printed form
    costs two more cosines). It differs from `model.gravity` by rounding only (it avoids
    rounding q1 + q2; tests/test_emit.py compares the two)."""
    c12 = ca.cos(s.q1) * ca.cos(s.q2) - ca.sin(s.q1) * ca.sin(s.q2)
    return ca.vertcat(s.O[3] * s.g * ca.cos(s.q1) + s.O[4] * s.g * c12, s.O[4] * s.g * c12)


def z_dot(s: Symbols) -> ca.SX:
    """ż = Ṫ q̇ + T q̈ with Ṫ = ∂T/∂q2 q̇2 (z = T q̇, eq. (equ02))."""
    t = model.transform(s.q2, s.O)
    t_dot = ca.reshape(ca.jacobian(ca.vec(t), s.q2) * s.qd2, 2, 2)
    return t_dot @ s.qd + t @ s.qdd


def plant_rates(s: Symbols) -> ca.SX:
    """[q̈; M11(q2) q̇1]: `forward_dynamics` and the path rate at one (q, q̇, τ)."""
    qdd = forward_dynamics(s, gravity_by_angle_sum(s))
    return ca.vertcat(qdd, model.mass_matrix(s.q2, s.O)[0, 0] * s.qd1)


def controller_terms(s: Symbols) -> ca.SX:
    """[∫₀^q2 M12, δ(q2), D21(q2), D22(q2), G1(q), G2(q)] at one q."""
    d = model.d_matrix(s.q2, s.O)
    return ca.vertcat(
        model.int_m12(s.q2, s.O),
        model.delta(s.q2, s.O),
        d[1, 0],
        d[1, 1],
        gravity_by_angle_sum(s),
    )


def energy(s: Symbols) -> ca.SX:
    """½ q̇ᵀ M q̇ + g (O4 sin q1 + O5 sin(q1 + q2))."""
    kinetic = 0.5 * ca.dot(s.qd, model.mass_matrix(s.q2, s.O) @ s.qd)
    return kinetic + s.g * (s.O[3] * ca.sin(s.q1) + s.O[4] * ca.sin(s.q1 + s.q2))


SPECS: tuple[Spec, ...] = (
    Spec(
        "o_from_physical",
        ("phys",),
        ("O = [O1..O5] from [m1, m2, l1, l2, lc1, lc2, J1, J2, g] (Sec. II-A; g unused).",),
        lambda s: model.o_from_physical(s.phys),
    ),
    Spec(
        "mass_matrix",
        ("q2", "o"),
        ("M(q), eq. (equ01).",),
        lambda s: model.mass_matrix(s.q2, s.O),
        symbol="M",
    ),
    Spec(
        "mass_matrix_inv",
        ("q2", "o"),
        ("M(q)⁻¹ (eq. (equ01)), by the adjugate.",),
        lambda s: inv2(model.mass_matrix(s.q2, s.O)),
    ),
    Spec("mass_det", ("q2", "o"), ("|M(q)|, eq. (equ01).",), lambda s: model.mass_det(s.q2, s.O)),
    Spec(
        "gravity",
        ("q", "o", "g"),
        ("G(q), eq. (equ01).",),
        lambda s: model.gravity(s.q, s.O, s.g),
        symbol="G",
    ),
    Spec(
        "coriolis_qd",
        ("q2", "qd", "o"),
        ("C(q, q̇) q̇, eq. (equ01).",),
        lambda s: model.coriolis_matrix(s.q2, s.qd, s.O) @ s.qd,
    ),
    Spec(
        "transform",
        ("q2", "o"),
        ("T(q), eq. (equaa-100).",),
        lambda s: model.transform(s.q2, s.O),
        symbol="T",
    ),
    Spec(
        "a_matrix",
        ("q2", "o"),
        ("A(q) = T(q)⁻¹ as printed in the errata's eq. (10).",),
        lambda s: model.a_matrix_errata(s.q2, s.O),
        symbol="A",
    ),
    Spec(
        "d_matrix",
        ("q2", "o"),
        ("D(q), eq. (equ14).",),
        lambda s: model.d_matrix(s.q2, s.O),
        symbol="D",
    ),
    Spec(
        "d_matrix_inv",
        ("q2", "o"),
        ("D(q)⁻¹ (eq. (equ14)), by the adjugate.",),
        lambda s: inv2(model.d_matrix(s.q2, s.O)),
    ),
    Spec("delta", ("q2", "o"), ("δ(q2), eq. (equ2a-1).",), lambda s: model.delta(s.q2, s.O)),
    Spec(
        "f_vector",
        ("q2", "z", "o"),
        ("f(q, z) = [0, δ(q2) z1²], eq. (equ14).",),
        lambda s: model.f_vector(s.q2, s.z, s.O),
        symbol="f",
    ),
    Spec("t22", ("q2", "o"), ("T22 = √(|M| / M11), eq. (equ12).",), lambda s: model.t22(s.q2, s.O)),
    Spec(
        "int_m12",
        ("q2", "o"),
        ("∫₀^q2 M12(s) ds = O3 q2 + O2 sin q2.",),
        lambda s: model.int_m12(s.q2, s.O),
    ),
    Spec(
        "forward_dynamics",
        ("q", "qd", "tau", "o", "g"),
        ("q̈ = M⁻¹ (τ − C q̇ − G), eq. (equ01) solved for q̈.",),
        forward_dynamics,
    ),
    Spec(
        "forward_dynamics_jac",
        ("q", "qd", "tau", "o", "g"),
        (
            "∂q̈/∂(q, q̇) of `forward_dynamics`: 2x4, entry (i, j) = ∂q̈_i/∂x_j with",
            "x = (q1, q2, q̇1, q̇2) (for implicit integrators).",
        ),
        lambda s: ca.jacobian(forward_dynamics(s), ca.vertcat(s.q, s.qd)),
    ),
    Spec(
        "z_from_qd",
        ("q2", "qd", "o"),
        ("z = T(q) q̇, eq. (equ02).",),
        lambda s: model.transform(s.q2, s.O) @ s.qd,
    ),
    Spec("z_dot", ("q2", "qd", "qdd", "o"), ("ż = Ṫ q̇ + T q̈ (z = T q̇, eq. (equ02)).",), z_dot),
    Spec(
        "plant_rates",
        ("q", "qd", "tau", "o", "g"),
        (
            "[q̈₁, q̈₂, M11(q2) q̇₁]: q̈ of `forward_dynamics` (eq. (equ01)) and the rate of the",
            "path integral P = ∫ M11(q2) dq1 (errata eq. (15)), sharing one evaluation of the",
            "trigonometric terms (the plant's side of the closed loop); G with cos(q1 + q2) by",
            "the angle sum, so the same up to rounding.",
        ),
        plant_rates,
    ),
    Spec(
        "controller_terms",
        ("q", "o", "g"),
        (
            "[∫₀^q2 M12, δ(q2), D21(q2), D22(q2), G1(q), G2(q)]: `int_m12`, `delta`, the second",
            "row of `d_matrix` and `gravity` (eqs. (15), (equ2a-1), (equ14), (equ01)), sharing one",
            "evaluation of the trigonometric terms (the controller's side, at its measured q); G",
            "with cos(q1 + q2) by the angle sum, so the same up to rounding.",
        ),
        controller_terms,
    ),
    Spec(
        "energy",
        ("q", "qd", "o", "g"),
        ("½ q̇ᵀ M q̇ + g (O4 sin q1 + O5 sin(q1 + q2)): kinetic plus potential energy.",),
        energy,
    ),
)


def function(spec: Spec) -> ca.Function:
    """The CasADi Function of `spec`, after common-subexpression elimination."""
    s = spec.symbols()
    expr = ca.cse(spec.build(s))
    args = [s.named(n) for n in spec.inputs]
    return ca.Function(spec.name, args, [expr], list(spec.inputs), ["out"], {"cse": True})
