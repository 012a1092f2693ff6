"""One check per claim of the paper, keyed by its equation label (errata at the paper's end).

Each builder returns an `Identity` (lhs ≡ rhs on a stated domain; the bounds on sup δ live in
`delta_sup`). The claimed expressions are keyword arguments defaulting to the model's
(`model.py`), so a test can inject a wrong one and watch it fail.

Plant used by the ODE checks: eq. (equ01) with input u = τ − G, i.e. q̈ = M⁻¹(u − C q̇), and
z = T(q) q̇ with T of eq. (equaa-100); q̇ is recovered from z with the exact inverse of T
(adjugate formula), never with the A under test.
"""

# ruff: noqa: E741 - `O` is the paper's name for the inertial parameter vector.
import casadi as ca
import numpy as np

from . import model
from .domains import box, domain, o_block, phys_block
from .verdict import Identity

PI = np.pi
S = model.symbols()
TAU = ca.SX.sym("tau", 2)
KO = ca.SX.sym("ko", 2)  # observer gains k_{o,1}, k_{o,2}

Q = box(S.q, ("q1", "q2"), -PI, PI, "q")
QD = box(S.qd, ("qd1", "qd2"), -10, 10, "q̇")
Z = box(S.z, ("z1", "z2"), -10, 10, "z")
U = box(S.u, ("u1", "u2"), -20, 20, "u")
O = o_block(S.O)
GAINS = box(KO, ("ko1", "ko2"), 0.01, 50, "(k_o1, k_o2)", positive=True)


def vec(m: ca.SX) -> ca.SX:
    """Column-major vectorisation (matrix claims are compared entry by entry)."""
    return ca.reshape(m, m.numel(), 1)


def inverse_2x2(m: ca.SX) -> ca.SX:
    det = m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]
    return ca.blockcat([[m[1, 1], -m[0, 1]], [-m[1, 0], m[0, 0]]]) / det


def z_rate(q, qd, u, O) -> ca.SX:
    """ż = d/dt (T(q) q̇) along the plant, by AD (eqs. equ01, equ02)."""
    qdd = model.acceleration(q[1], qd, u, O)
    z = model.transform(q[1], O) @ qd
    return ca.jtimes(z, ca.vertcat(q, qd), ca.vertcat(qd, qdd))


def qd_of_z(q, z, O) -> ca.SX:
    """q̇ = T(q)⁻¹ z, exact inverse of eq. (equaa-100)."""
    return inverse_2x2(model.transform(q[1], O)) @ z


def z_rate_of_z(u, O) -> ca.SX:
    """ż as a function of (q, z, u): `z_rate` at q̇ = T⁻¹ z."""
    return ca.substitute(z_rate(S.q, S.qd, u, O), S.qd, qd_of_z(S.q, S.z, O))


# --- model ---------------------------------------------------------------------------


def against_energy(label: str, claim: str, ours, which: int) -> Identity:
    """`ours(O)` (O from the physical parameters) against entry `which` of (M, C, G) of the
    energy-derived model, entry by entry, over the arm's parameters, q and q̇."""
    phys = S.phys
    reference = model.energy_model(S.q, S.qd, phys)[which]
    return Identity(
        label,
        claim,
        vec(ours(model.o_from_physical(phys))),
        vec(reference),
        domain([phys_block(phys), Q, QD]),
    )


def model_m(mass_matrix=model.mass_matrix) -> Identity:
    return against_energy(
        "model-M",
        "M(q) of (equ01) with O(m, l, lc, J) equals ∂²K/∂q̇² of the planar two-link arm "
        "(q1 from the horizontal, q2 relative to link 1, gravity along −y)",
        lambda O: mass_matrix(S.q2, O),
        0,
    )


def model_c(coriolis_matrix=model.coriolis_matrix) -> Identity:
    return against_energy(
        "model-C",
        "C(q, q̇) of (equ01) equals the Christoffel-symbol matrix of the energy-derived M",
        lambda O: coriolis_matrix(S.q2, S.qd, O),
        1,
    )


def model_g(gravity=model.gravity) -> Identity:
    return against_energy(
        "model-G",
        "G(q) of (equ01) equals ∂P/∂q of the energy model (g = phys g)",
        lambda O: gravity(S.q, O, S.phys[8]),
        2,
    )


def skew(coriolis_matrix=model.coriolis_matrix) -> Identity:
    M = model.mass_matrix(S.q2, S.O)
    C = coriolis_matrix(S.q2, S.qd, S.O)
    m_dot = ca.jtimes(vec(M), S.q, S.qd)
    return Identity(
        "skew",
        "Ṁ − 2C is skew-symmetric, i.e. (Ṁ symmetric) Ṁ = C + Cᵀ",
        m_dot,
        vec(C + C.T),
        domain([O, Q, QD]),
    )


def remark_inf_m11() -> Identity:
    phys = S.phys
    Ov = model.o_from_physical(phys)
    M = model.mass_matrix(S.q2, Ov)
    m1, m2, l1, _l2, lc1, lc2, J1, J2 = (phys[k] for k in range(8))
    return Identity(
        "remark-inf-M11",
        "M11 = (O1 − 2O2) + 2O2(1 + cos q2) and |M| = (O1O3 − O3² − O2²) + O2² sin² q2, so "
        "inf M11 = O1 − 2O2 (at q2 = π, remark 1) and min |M| = O1O3 − O3² − O2²; for physical "
        "parameters O1 − 2O2 = m1lc1² + m2(l1 − lc2)² + J1 + J2 > 0 and O1O3 − O3² − O2² = "
        "(m1lc1² + J1)(m2lc2² + J2) + m2l1²J2 > 0, hence M ≻ 0 for every q",
        ca.vertcat(M[0, 0], model.mass_det(S.q2, Ov), Ov[0] - 2 * Ov[1], _min_det(Ov)),
        ca.vertcat(
            Ov[0] - 2 * Ov[1] + 2 * Ov[1] * (1 + ca.cos(S.q2)),
            _min_det(Ov) + Ov[1] ** 2 * ca.sin(S.q2) ** 2,
            m1 * lc1**2 + m2 * (l1 - lc2) ** 2 + J1 + J2,
            (m1 * lc1**2 + J1) * (m2 * lc2**2 + J2) + m2 * l1**2 * J2,
        ),
        domain([phys_block(phys), Q]),
    )


def _min_det(Ov) -> ca.SX:
    """min over q2 of |M| = O1O3 − O3² − O2²."""
    return Ov[0] * Ov[2] - Ov[2] ** 2 - Ov[1] ** 2


# --- coordinate transformation ---------------------------------------------------------


def equ03() -> Identity:
    T = model.transform(S.q2, S.O)
    M_inv = inverse_2x2(model.mass_matrix(S.q2, S.O))
    C = model.coriolis_matrix(S.q2, S.qd, S.O)
    G = model.gravity(S.q, S.O, S.g)
    t_dot = ca.reshape(ca.jtimes(vec(T), S.q, S.qd), 2, 2)
    return Identity(
        "equ03",
        "ż = (Ṫ q̇ − T M⁻¹ C q̇) + T M⁻¹ (τ − G) along (equ01), T of (equaa-100)",
        z_rate(S.q, S.qd, TAU - G, S.O),
        t_dot @ S.qd - T @ M_inv @ C @ S.qd + T @ M_inv @ (TAU - G),
        domain([O, Q, QD, box(TAU, ("tau1", "tau2"), -20, 20, "τ"), box(S.g, ("g",), 1, 25, "g")]),
    )


def equ10() -> Identity:
    """Generic T22(q): its value and partials at the point are free symbols."""
    t, t1, t2 = ca.SX.sym("t"), ca.SX.sym("t_q1"), ca.SX.sym("t_q2")
    M = model.mass_matrix(S.q2, S.O)
    det = model.mass_det(S.q2, S.O)
    m_inv = inverse_2x2(M)
    qdd = model.acceleration(S.q2, S.qd, S.u, S.O)
    h = S.O[1] * ca.sin(S.q2)
    qd1, qd2 = S.qd1, S.qd2
    rhs = (
        t1 * qd1 * qd2
        + t2 * qd2**2
        - t * h / (det * M[0, 0]) * (M[0, 0] * qd1 + M[0, 1] * qd2) ** 2
        + t / det * h * M[0, 1] * (M[0, 1] - M[0, 0]) / M[0, 0] * qd2**2
        + t * m_inv[1, 0] * S.u1
        + t * m_inv[1, 1] * S.u2
    )
    return Identity(
        "equ10",
        "ż2 = d/dt (T22 q̇2) takes the form (equ10) for any T22(q) (value t, partials t_q1, "
        "t_q2 free)",
        (t1 * qd1 + t2 * qd2) * qd2 + t * qdd[1],
        rhs,
        domain(
            [
                O, Q, QD, U,
                box(t, ("t",), 0.01, 10, "t", positive=True),
                box(ca.vertcat(t1, t2), ("t_q1", "t_q2"), -10, 10, "(t_q1, t_q2)"),
            ]
        ),
    )  # fmt: skip


def equ11(t22=model.t22) -> Identity:
    M = model.mass_matrix(S.q2, S.O)
    det = model.mass_det(S.q2, S.O)
    T22 = t22(S.q2, S.O)
    grad = ca.jacobian(T22, S.q)
    h = S.O[1] * ca.sin(S.q2)
    return Identity(
        "equ11",
        "T22 = sqrt(|M|/M11) of (equ12) solves the PDE (equ11): ∂T22/∂q1 q̇1q̇2 + ∂T22/∂q2 q̇2² "
        "= T22/|M| O2 sin q2 M12(M11 − M12)/M11 q̇2²",
        grad[0] * S.qd1 * S.qd2 + grad[1] * S.qd2**2,
        T22 / det * h * M[0, 1] * (M[0, 0] - M[0, 1]) / M[0, 0] * S.qd2**2,
        domain([O, Q, QD]),
    )


def equbb_01() -> Identity:
    M = model.mass_matrix(S.q2, S.O)
    det = model.mass_det(S.q2, S.O)
    T22 = model.t22(S.q2, S.O)
    m_inv = inverse_2x2(M)
    h = S.O[1] * ca.sin(S.q2)
    return Identity(
        "equbb-01",
        "with T22 of (equ12), ż2 = −T22 O2 sin q2/(|M| M11) (M11q̇1 + M12q̇2)² + T22 (M⁻¹)21 u1 "
        "+ T22 (M⁻¹)22 u2",
        z_rate(S.q, S.qd, S.u, S.O)[1],
        -T22 * h / (det * M[0, 0]) * (M[0, 0] * S.qd1 + M[0, 1] * S.qd2) ** 2
        + T22 * (m_inv[1, 0] * S.u1 + m_inv[1, 1] * S.u2),
        domain([O, Q, QD, U]),
    )


def equaa_100() -> Identity:
    T = model.transform(S.q2, S.O)
    M = model.mass_matrix(S.q2, S.O)
    return Identity(
        "equaa-100",
        "T(q) is globally nonsingular: |T| = M11 T22 = sqrt(M11 |M|), which is > 0 wherever "
        "M ≻ 0 (for every q, see remark-inf-M11)",
        T[0, 0] * T[1, 1] - T[0, 1] * T[1, 0],
        ca.sqrt(M[0, 0] * model.mass_det(S.q2, S.O)),
        domain([O, Q]),
    )


# --- partially linearised system (equ14) ----------------------------------------------


def _a_identity(label: str, statement: str, a_matrix) -> Identity:
    T = model.transform(S.q2, S.O)
    return Identity(
        label,
        statement,
        a_matrix(S.q2, S.O) @ T @ S.qd,
        S.qd,
        domain([O, Q, QD]),
    )


def equ14_a(a_matrix=model.a_matrix_paper) -> Identity:
    return _a_identity(
        "equ14-A", "q̇ = A(q) z with A as printed in (equ14) (A22 = sqrt(|M|/M11))", a_matrix
    )


def errata_a(a_matrix=model.a_matrix_errata) -> Identity:
    return _a_identity(
        "errata-A", "q̇ = A(q) z with A as printed in the errata's (10) (A22 = sqrt(M11/|M|))",
        a_matrix,
    )  # fmt: skip


def equ14_d(d_matrix=model.d_matrix) -> Identity:
    return Identity(
        "equ14-D",
        "the input matrix of ż is D(q) of (equ14): ∂ż/∂u = D",
        vec(ca.jacobian(z_rate(S.q, S.qd, S.u, S.O), S.u)),
        vec(d_matrix(S.q2, S.O)),
        domain([O, Q, QD, U]),
    )


def equ14_f(f_vector=model.f_vector) -> Identity:
    return Identity(
        "equ14-f",
        "the drift of ż is f(q, z) = [0, δ(q2) z1²] of (equ14), first component included",
        z_rate_of_z(ca.DM.zeros(2), S.O),
        f_vector(S.q2, S.z, S.O),
        domain([O, Q, Z]),
    )


# --- x-maps: (equ3-14) as printed and the errata's (15) ----------------------------------


def _z_of_qd() -> ca.SX:
    return model.transform(S.q2, S.O) @ S.qd


def equ3_14(x_map=model.x_map_printed) -> Identity:
    return Identity(
        "equ3-14",
        "ẋ = z for the x-maps of (equ3-14) as printed (both components)",
        ca.jtimes(x_map(S.q, S.O), S.q, S.qd),
        _z_of_qd(),
        domain([O, Q, QD]),
    )


def errata_15_x1_frozen() -> Identity:
    m11 = model.mass_matrix(S.q2, S.O)[0, 0]
    x1 = m11 * S.q1 + model.int_m12(S.q2, S.O)
    return Identity(
        "errata-15.x1-frozen",
        "reading (a): ∫M11(q2)dq1 with q2 held fixed, x1(q) = M11(q2) q1 + ∫_0^{q2} M12; "
        "claim ẋ1 = z1",
        ca.jtimes(x1, S.q, S.qd),
        _z_of_qd()[0],
        domain([O, Q, QD]),
    )


def errata_15_x1_path() -> Identity:
    m11 = model.mass_matrix(S.q2, S.O)[0, 0]
    return Identity(
        "errata-15.x1-path",
        "reading (b): ∫M11(q2)dq1 as a path integral along the trajectory, "
        "x1(t) = ∫_0^t M11(q2(τ)) q̇1(τ) dτ + ∫_0^{q2} M12 (computable from measured positions "
        "only as a running integral, not as a function of q); claim ẋ1 = z1",
        m11 * S.qd1 + ca.jtimes(model.int_m12(S.q2, S.O), S.q, S.qd),
        _z_of_qd()[0],
        domain([O, Q, QD]),
        note="ẋ1 = M11(q2) q̇1 (the running integral's integrand) + d/dt of the closed-form "
        "∫_0^{q2} M12 by AD.",
    )


def errata_15_x1_potential() -> Identity:
    M = model.mass_matrix(S.q2, S.O)
    return Identity(
        "errata-15.x1-potential",
        "reading (c): x1 a function of q alone with ẋ1 = z1 = M11 q̇1 + M12 q̇2, i.e. "
        "M11 dq1 + M12 dq2 exact on R²: requires ∂M11/∂q2 = ∂M12/∂q1",
        ca.jacobian(M[0, 0], S.q2),
        ca.jacobian(M[0, 1], S.q1),
        domain([O, Q]),
    )


def errata_15_x2(int_t22=model.int_t22) -> Identity:
    return Identity(
        "errata-15.x2",
        "x2 = ∫_0^{q2} T22(s) ds of the errata's (15); claim ẋ2 = z2",
        ca.jtimes(int_t22(S.q2, S.O), S.q, S.qd),
        _z_of_qd()[1],
        domain([O, Q, QD]),
        note="x2 by composite Gauss–Legendre quadrature (model.int_t22: 8 panels × 16 nodes), "
        "differentiated by AD; its quadrature error is part of the residual.",
        prove=False,
    )


# --- observer (ob-03), (ob-08) and its error dynamics ------------------------------------


def _a_tilde() -> ca.SX:
    return ca.blockcat([[-KO[0], 1], [-KO[1], 0]])


def _plant_xz_rates(O_):
    """(ẋ, ż) of the plant in (q, z) coordinates, x from the errata's (15) under reading (b)
    for x1 and the fundamental theorem of calculus for x2 (ẋ2 = T22(q2) q̇2)."""
    qd = qd_of_z(S.q, S.z, O_)
    m11 = model.mass_matrix(S.q2, O_)[0, 0]
    x_rate = ca.vertcat(
        m11 * qd[0] + ca.jtimes(model.int_m12(S.q2, O_), S.q, qd),
        model.t22(S.q2, O_) * qd[1],
    )
    return x_rate, z_rate_of_z(S.u, O_)


OBSERVER_STATES = (-10, 10)


def _observer_domain(extra_names: tuple[str, ...], extra: ca.SX):
    return domain([O, Q, Z, U, GAINS, box(extra, extra_names, *OBSERVER_STATES, "observer and x")])


def ob_05(a_tilde=_a_tilde) -> Identity:
    xh, zh, x = ca.SX.sym("xh1"), ca.SX.sym("zh1"), ca.SX.sym("x1")
    x_rate, z_dot = _plant_xz_rates(S.O)
    xh_dot = -KO[0] * (xh - x) + zh  # (ob-03)
    zh_dot = -KO[1] * (xh - x) + S.u1
    return Identity(
        "ob-05",
        "with (ob-03) and the plant in the errata's x (reading b), [x̃1, z̃1]' = Ã [x̃1, z̃1], "
        "Ã = [[−k_o1, 1], [−k_o2, 0]]",
        ca.vertcat(xh_dot - x_rate[0], zh_dot - z_dot[0]),
        a_tilde() @ ca.vertcat(xh - x, zh - S.z1),
        _observer_domain(("xh1", "zh1", "x1"), ca.vertcat(xh, zh, x)),
    )


def ob_12(delta=model.delta) -> Identity:
    xh, zh, x, zh1 = ca.SX.sym("xh2"), ca.SX.sym("zh2"), ca.SX.sym("x2"), ca.SX.sym("zh1")
    x_rate, z_dot = _plant_xz_rates(S.O)
    D = model.d_matrix(S.q2, S.O)
    d = delta(S.q2, S.O)
    xh_dot = -KO[0] * (xh - x) + zh  # (ob-08)
    zh_dot = -KO[1] * (xh - x) + d * zh1**2 + D[1, 0] * S.u1 + D[1, 1] * S.u2
    zt1 = zh1 - S.z1
    h = model.delta(S.q2, S.O) * (zt1 + 2 * S.z1)
    return Identity(
        "ob-12",
        "with (ob-08) and the plant in the errata's x, [x̃2, z̃2]' = Ã [x̃2, z̃2] + [0, h z̃1], "
        "h = δ(q2)(z̃1 + 2z1)",
        ca.vertcat(xh_dot - x_rate[1], zh_dot - z_dot[1]),
        _a_tilde() @ ca.vertcat(xh - x, zh - S.z2) + ca.vertcat(0, h * zt1),
        _observer_domain(("xh2", "zh2", "x2", "zh1"), ca.vertcat(xh, zh, x, zh1)),
        note="ẋ2 = T22(q2) q̇2 by the fundamental theorem of calculus (checked in errata-15.x2).",
    )


def ob_05_hurwitz() -> Identity:
    s = ca.SX.sym("s")
    a = _a_tilde()
    char = (s - a[0, 0]) * (s - a[1, 1]) - a[0, 1] * a[1, 0]
    return Identity(
        "ob-05-hurwitz",
        "det(sI − Ã) = s² + k_o1 s + k_o2, so Ã is Hurwitz for all k_o1, k_o2 > 0 (a monic "
        "quadratic is Hurwitz iff both coefficients are positive)",
        char,
        s**2 + KO[0] * s + KO[1],
        domain([GAINS, box(s, ("s",), -10, 10, "s")]),
    )


def eq_r2_02(f_vector=model.f_vector) -> Identity:
    xt, zh = ca.SX.sym("xt", 2), ca.SX.sym("zh", 2)  # x̃ = x̂ − x and ẑ, per robot
    D = model.d_matrix(S.q2, S.O)
    d = model.delta(S.q2, S.O)
    zh_dot = ca.vertcat(  # second rows of (ob-03) and (ob-08)
        -KO[1] * xt[0] + S.u1,
        -KO[1] * xt[1] + d * zh[0] ** 2 + D[1, 0] * S.u1 + D[1, 1] * S.u2,
    )
    return Identity(
        "eq_r2_02",
        "the observers (ob-03), (ob-08) stack to d/dt ẑ = −k_o2 x̃ + f(q, ẑ) + D(q) u",
        zh_dot,
        -KO[1] * xt + f_vector(S.q2, zh, S.O) + D @ S.u,
        domain(
            [
                O,
                Q,
                U,
                GAINS,
                box(ca.vertcat(xt, zh), ("xt1", "xt2", "zh1", "zh2"), -10, 10, "(x̃, ẑ)"),
            ]
        ),
    )


def identities() -> list[Identity]:
    """Every identity-type check (`verify.run_all` fixes the report order)."""
    return [
        model_m(), model_c(), model_g(), skew(), remark_inf_m11(),
        equ03(), equ10(), equ11(), equbb_01(), equaa_100(),
        equ14_a(), errata_a(), equ14_d(), equ14_f(),
        equ3_14(), errata_15_x1_frozen(), errata_15_x1_path(), errata_15_x1_potential(),
        errata_15_x2(),
        ob_05(), ob_05_hurwitz(), ob_12(), eq_r2_02(),
    ]  # fmt: skip
