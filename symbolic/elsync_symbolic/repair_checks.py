"""The identities the repaired design relies on (docs/repaired_design.md, labels
(rp-..)), in the style of `checks`: each builder returns an `Identity` with a verdict.

The repair: follower i keeps a correction w_i ∈ R² and uses x'_i = x_i − w_i (rp-01) and
ẑ'_i = ẑ_i − ẇ_i (rp-04) wherever the paper uses x_i and ẑ_i in (cd-02)…(cd-05) and in its
messages; ẇ_i = −γ [M11(q_i2) e_ir1, ζ_ir] (rp-02) from measured angles (rp-03).
"""

# ruff: noqa: E741 - `O` is the paper's name for the inertial parameter vector.
import casadi as ca

from . import model
from .checks import GAINS, KO, QD, O, Q, S, U, Z, _a_tilde, _plant_xz_rates
from .domains import box, domain, inertial, names
from .verdict import Identity, Variable

O0 = ca.SX.sym("O0", 5)  # the leader's (or a neighbour's) inertial parameters
O_LEADER = (Variable(O0, names("O0_", 5), positive=True), inertial, "leader O0 drawn like O")
WD = ca.SX.sym("wd", 2)  # ẇ_i, any signal the follower computes
LEADER_QD = ca.SX.sym("qd0", 2)  # q̇0
RATES = box(ca.vertcat(WD, LEADER_QD), ("wd1", "wd2", "qd01", "qd02"), -10, 10, "(ẇ, q̇0)")
N_GRAPH = 4  # followers in the symbolic graph of the rate claims


def _x_rate(q2, qd, O_):
    """ẋ of the errata's x (reading b for x1, the fundamental theorem for x2) at (q2, q̇)."""
    M = model.mass_matrix(q2, O_)
    return ca.vertcat(M[0, 0] * qd[0] + M[0, 1] * qd[1], model.t22(q2, O_) * qd[1])


def offset_at_consensus() -> Identity:
    """(rp-05), identical arms, joint 2 matched (q_i2 = q02, q̇_i2 = q̇02)."""
    qd_follower = ca.vertcat(S.qd1, LEADER_QD[1])
    eps_rate = _x_rate(S.q2, qd_follower, S.O)[0] - WD[0] - _x_rate(S.q2, LEADER_QD, S.O)[0]
    m11 = model.mass_matrix(S.q2, S.O)[0, 0]
    return Identity(
        "rp-05",
        "identical arms with q_i2 = q02: d/dt(x'_i1 − x01) = M11(q2)(q̇_i1 − q̇01) − ẇ_i1, so on "
        "x'_i1 ≡ x01 the offset obeys M11(q2) ė_i1 = ẇ_i1 (with the paper's w ≡ 0: ė_i1 = 0)",
        eps_rate,
        m11 * (S.qd1 - LEADER_QD[0]) - WD[0],
        domain([O, Q, QD, RATES]),
    )


def observer_with_correction(joint: int, known_term: bool = True) -> Identity:
    """(rp-04) for sub-system `joint` (0: (ob-03)/(ob-05), 1: (ob-08)/(ob-12)): the observer
    fed x' = x − w with the known −ẇ term has the paper's error dynamics exactly, and
    ẑ' = ẑ − ẇ estimates ẋ' with error z̃."""
    k = joint
    xh, zh, x, w = ca.SX.sym("xh"), ca.SX.sym("zh"), ca.SX.sym("x"), ca.SX.sym("w")
    zh1 = ca.SX.sym("zh1") if k == 1 else zh  # ẑ1 enters (ob-08) through δ ẑ1²
    x_rate, z_dot = _plant_xz_rates(S.O)
    xp, xhp = x - w, xh - w  # x' = x − w, x̂' = x̂ − w
    xhp_dot = -KO[0] * (xhp - xp) + zh - (WD[k] if known_term else 0)  # (rp-04)
    if k == 0:
        zh_dot = -KO[1] * (xhp - xp) + S.u1  # (ob-03) fed x̂' − x'
        forcing = 0
    else:
        D = model.d_matrix(S.q2, S.O)
        d = model.delta(S.q2, S.O)
        zh_dot = -KO[1] * (xhp - xp) + d * zh1**2 + D[1, 0] * S.u1 + D[1, 1] * S.u2  # (ob-08)
        forcing = d * (zh1 - S.z1 + 2 * S.z1) * (zh1 - S.z1)  # h z̃1 of (ob-12)
    xp_rate = x_rate[k] - WD[k]
    zt = zh - S.z[k]
    lhs = ca.vertcat(xhp_dot - xp_rate, zh_dot - z_dot[k], (zh - WD[k]) - xp_rate)
    rhs = ca.vertcat(_a_tilde() @ ca.vertcat(xhp - xp, zt) + ca.vertcat(0, forcing), zt)
    states = ca.vertcat(xh, zh, x, w, *([zh1] if k == 1 else []))
    state_names = ("xh", "zh", "x", "w", *(("zh1",) if k == 1 else ()))
    paper = ("(ob-03)", "(ob-05)") if k == 0 else ("(ob-08)", "(ob-12)")
    return Identity(
        f"rp-04.{k + 1}",
        f"x' = x − w, x̂' = x̂ − w with dx̂'/dt = −k_o1(x̂' − x') + ẑ − ẇ and ẑ of {paper[0]} fed "
        f"x̂' − x' (component {k + 1}): [x̃', z̃]' equals {paper[1]} exactly (x̃' = x̃), and "
        "ẑ' − ẋ' = z̃ for ẑ' = ẑ − ẇ",
        lhs,
        rhs,
        domain(
            [O, Q, Z, U, GAINS, RATES, box(states, state_names, -10, 10, "observer, x and w")]
        ),  # fmt: skip
    )


def inner_loop_decoupled() -> Identity:
    """(rp-06): with ξ'_i = ẑ'_i − z0 + κ(x'_i − x0), ε = x' − x0 obeys ε̇ = −κ ε + ξ' − z̃."""
    kappa, eps, zh, z0 = (
        ca.SX.sym("kappa"),
        ca.SX.sym("eps", 2),
        ca.SX.sym("zh", 2),
        ca.SX.sym("z0", 2),
    )
    x_rate, _ = _plant_xz_rates(S.O)
    eps_rate = x_rate - WD - z0  # ẋ' − ẋ0, ẋ0 = z0
    xi = (zh - WD) - z0 + kappa * eps
    return Identity(
        "rp-06",
        "ε = x' − x0 and ξ' = ẑ' − z0 + κ ε (cd-02 on the corrected signals): ε̇ = −κ ε + ξ' − z̃; "
        "on the sliding set ξ' = 0 with z̃ = 0 the correction does not enter ε",
        eps_rate,
        -kappa * eps + xi - (zh - S.z),
        domain(
            [
                O,
                Q,
                Z,
                RATES,
                box(kappa, ("kappa",), 1, 10, "κ", positive=True),
                box(
                    ca.vertcat(eps, zh, z0),
                    ("eps1", "eps2", "zh1", "zh2", "z01", "z02"),
                    -10,
                    10,
                    "(ε, ẑ, z0)",
                ),
            ]
        ),  # fmt: skip
    )


def _graph(prefix: str):
    n = N_GRAPH
    a = ca.SX.sym(f"{prefix}a", n, n)
    b = ca.SX.sym(f"{prefix}b", n)
    adj = ca.SX(n, n)
    for i in range(n):
        for j in range(n):
            if i != j:
                adj[i, j] = a[i, j]
    lb = ca.diag(ca.sum2(adj) + b) - adj
    off = [a[i, j] for i in range(n) for j in range(n) if i != j]
    names_ = tuple(f"a{i + 1}{j + 1}" for i in range(n) for j in range(n) if i != j)
    block = box(ca.vertcat(*off, b), (*names_, *names("b", n)), 0, 1, "graph weights a_ij, b_i")
    return adj, b, lb, block


def outer_rate_joint1(sign: float = -1.0) -> Identity:
    """(rp-07): on (rp-05) with ε ≡ 0, ė1 = −γ (L+B) e1 for the stacked followers."""
    adj, b, lb, block = _graph("r1")
    n = N_GRAPH
    q1, m11 = ca.SX.sym("q1i", n), ca.SX.sym("m11i", n)
    q01, gamma = ca.SX.sym("q01"), ca.SX.sym("gamma")
    e_r = ca.vertcat(
        *[
            sum(adj[i, j] * (q1[i] - q1[j]) for j in range(n)) + b[i] * (q1[i] - q01)
            for i in range(n)
        ]
    )  # (rp-03) from the messages
    wd = sign * gamma * m11 * e_r  # (rp-02), per follower (sign −1)
    e_rate = wd / m11  # (rp-05) with ε̇ = 0
    return Identity(
        "rp-07",
        f"n = {n} followers, any weights: e_ir1 of (rp-03) from sent angles with "
        "ẇ_i1 = −γ M11 e_ir1 and M11 ė_i1 = ẇ_i1 (rp-05) stack to ė1 = −γ (L+B) e1",
        e_rate,
        -gamma * (lb @ (q1 - q01)),
        domain(
            [
                block,
                box(ca.vertcat(q1, q01), (*names("q1_", n), "q01"), -10, 10, "angles"),
                box(m11, names("m11_", n), 0.01, 5, "M11 values", positive=True),
                box(gamma, ("gamma",), 0.01, 10, "γ", positive=True),
            ]
        ),  # fmt: skip
    )


def outer_rate_joint2() -> Identity:
    """(rp-08): ζ_i = X2_i(q_i2) − X2_i(q02); ζ_ir of (rp-03) equals [(L+B) ζ]_i, so with
    ζ̇ = ε̇2 + ẇ2 and ε ≡ 0, ζ̇ = −γ (L+B) ζ (identical arms: one x2-map X2)."""
    adj, b, lb, block = _graph("r2")
    n = N_GRAPH
    X, X0, gamma = ca.SX.sym("X2i", n), ca.SX.sym("X20"), ca.SX.sym("gamma")
    zeta_r = ca.vertcat(*[sum(adj[i, j] * (X[i] - X[j]) for j in range(n)) + b[i] * (X[i] - X0)
                          for i in range(n)])  # fmt: skip
    return Identity(
        "rp-08",
        f"n = {n}: ζ_ir = Σ a_ij (X2(q_i2) − X2(q_j2)) + b_i (X2(q_i2) − X2(q02)) (received angles "
        "through the own x2-map) equals [(L+B) ζ]_i, so ẇ_i2 = −γ ζ_ir gives ζ̇ = −γ (L+B) ζ "
        "on ε ≡ 0",
        -gamma * zeta_r,
        -gamma * (lb @ (X - X0)),
        domain(
            [
                block,
                box(ca.vertcat(X, X0), (*names("X2_", n), "X20"), -10, 10, "x2 values"),
                box(gamma, ("gamma",), 0.01, 10, "γ", positive=True),
            ]
        ),  # fmt: skip
    )


def _heterogeneous_residuals():
    """(ε̇1 − (M11_i ė1 − ẇ1), ζ̇ − (ε̇2 + ẇ2)) for follower parameters O, leader O0, on
    q_i2 = q02 for joint 1 (general q_i2 for joint 2)."""
    q02 = ca.SX.sym("q02")
    qd_follower = ca.vertcat(S.qd1, LEADER_QD[1])
    eps1 = _x_rate(S.q2, qd_follower, S.O)[0] - WD[0] - _x_rate(S.q2, LEADER_QD, O0)[0]
    m11 = model.mass_matrix(S.q2, S.O)[0, 0]
    eps2 = model.t22(S.q2, S.O) * S.qd2 - WD[1] - model.t22(q02, O0) * LEADER_QD[1]
    zeta_rate = model.t22(S.q2, S.O) * S.qd2 - model.t22(q02, S.O) * LEADER_QD[1]
    return q02, ca.vertcat(
        eps1 - (m11 * (S.qd1 - LEADER_QD[0]) - WD[0]), zeta_rate - (eps2 + WD[1])
    )


def _het_domain(q02):
    return domain([O, O_LEADER, Q, QD, RATES, box(q02, ("q02",), -3.14159, 3.14159, "q02")])


def heterogeneous_forcing() -> Identity:
    q02, residual = _heterogeneous_residuals()
    M, M0 = model.mass_matrix(S.q2, S.O), model.mass_matrix(S.q2, O0)
    d1 = -((M0[0, 0] - M[0, 0]) * LEADER_QD[0] + (M0[0, 1] - M[0, 1]) * LEADER_QD[1])
    d2 = (model.t22(q02, O0) - model.t22(q02, S.O)) * LEADER_QD[1]
    return Identity(
        "rp-11",
        "heterogeneous arms (follower O, leader O0): M11_i ė_i1 = ε̇_i1 + ẇ_i1 + d_i1 "
        "(on q_i2 = q02) and ζ̇_i = ε̇_i2 + ẇ_i2 + d_i2 with "
        "d_i1 = (M11_0 − M11_i) q̇01 + (M12_0 − M12_i) q̇02, "
        "d_i2 = (T22_0 − T22_i)(q02) q̇02: a forcing ∝ the leader's velocity",
        residual,
        ca.vertcat(d1, d2),
        _het_domain(q02),
    )


def heterogeneous_no_forcing() -> Identity:
    q02, residual = _heterogeneous_residuals()
    return Identity(
        "rp-11.none",
        "claim: for heterogeneous arms the consensus x' = x0 still gives M11 ė1 = ẇ1 and "
        "ζ̇ = ẇ2 (no forcing), as for identical arms",
        residual,
        ca.SX.zeros(2, 1),
        _het_domain(q02),
        note="expected to fail: the forcing of rp-11 is why the proportional correction leaves a "
        "residual for heterogeneous arms (see docs/repaired_design.md).",
    )


ORDER = ["rp-04.1", "rp-04.2", "rp-05", "rp-06", "rp-07", "rp-08", "rp-11", "rp-11.none"]


def identities() -> list[Identity]:
    """Every identity of the repaired design (`verify.run_all` appends them in `ORDER`)."""
    return [
        observer_with_correction(0), observer_with_correction(1), offset_at_consensus(),
        inner_loop_decoupled(), outer_rate_joint1(), outer_rate_joint2(), heterogeneous_forcing(),
        heterogeneous_no_forcing(),
    ]  # fmt: skip
