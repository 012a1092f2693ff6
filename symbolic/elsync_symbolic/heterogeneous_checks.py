"""The identities the heterogeneous design relies on (docs/heterogeneous_design.md, labels
(hd-..)), in the style of `checks`: each builder returns an `Identity` (or, for the spectral
claim, a `Verdict`) with a verdict.

The design: the repaired design's correction (rp-01…rp-04) plus a distributed observer η_i
of the leader's exosystem η̇₀ = S η₀, q₀ = C η₀ (hd-01, hd-02) and the mismatch feed-forward
ẇ_ff = z_i(q̂₀, q̂̇₀) − z₀(q̂₀, q̂̇₀) (hd-03), whose rate ẅ_ff (hd-04) the law adds to v.
"""

# ruff: noqa: E741 - `O` is the paper's name for the inertial parameter vector.
import casadi as ca
import numpy as np

from . import model
from .checks import QD, O, Q, S
from .domains import box, domain, names
from .repair_checks import N_GRAPH, O0, O_LEADER, _graph, _x_rate
from .verdict import SEED, Identity, Verdict

LEADER_QDD = ca.SX.sym("qdd0", 2)  # q̈0
QDD = box(LEADER_QDD, ("qdd01", "qdd02"), -10, 10, "q̈0")


def _z(q2, qd, O_):
    """z = T(q) q̇ (equ02) of the arm with O_."""
    return model.transform(q2, O_) @ qd


def _z_rate(q2, qd, qdd, O_):
    """ż = Ṫ q̇ + T q̈ along a motion (q2, q̇, q̈), Ṫ = ∂T/∂q2 q̇2."""
    t = model.transform(q2, O_)
    t_dot = ca.reshape(ca.jacobian(ca.vec(t), q2) * qd[1], 2, 2)
    return t_dot @ qd + t @ qdd


def _feedforward(O_i, O_0):
    """(ẇ_ff, ẅ_ff) of (hd-03), (hd-04) at the leader's motion (q0 = S.q, q̇0 = S.qd, q̈0)."""
    wd = _z(S.q2, S.qd, O_i) - _z(S.q2, S.qd, O_0)
    wdd = _z_rate(S.q2, S.qd, LEADER_QDD, O_i) - _z_rate(S.q2, S.qd, LEADER_QDD, O_0)
    return wd, wdd


def exosystem_state() -> Identity:
    """(hd-01): the chain (p, ṗ, p̈) of p = c0 + c1 t + c2 t² and the oscillator
    (A sin(ωt + φ), A cos(ωt + φ)) move by η̇ = S η, and C η = p + A sin(ωt + φ)."""
    t, a, w, phi = (ca.SX.sym(n) for n in ("t", "A", "omega", "phi"))
    c = ca.SX.sym("c", 3)
    p = c[0] + c[1] * t + c[2] * t**2
    eta = ca.vertcat(p, ca.jacobian(p, t), ca.jacobian(ca.jacobian(p, t), t))
    eta = ca.vertcat(eta, a * ca.sin(w * t + phi), a * ca.cos(w * t + phi))
    s_eta = ca.vertcat(eta[1], eta[2], 0, w * eta[4], -w * eta[3])
    lhs = ca.vertcat(ca.jacobian(eta, t), eta[0] + eta[3])
    rhs = ca.vertcat(s_eta, p + a * ca.sin(w * t + phi))
    return Identity(
        "hd-01",
        "the leader's trajectory class as an exosystem: a polynomial of degree d is a chain of "
        "d + 1 integrators (p, ṗ, …) and a sinusoid A sin(ωt + φ) an oscillator "
        "(A sin, A cos): η̇ = S η and q0 = C η (here degree 2 and one sinusoid)",
        lhs,
        rhs,
        domain(
            [
                box(ca.vertcat(t, c), ("t", "c0", "c1", "c2"), -10, 10, "(t, c)"),
                box(ca.vertcat(a, w, phi), ("A", "omega", "phi"), 0.1, 5, "(A, ω, φ)"),
            ]
        ),  # fmt: skip
    )


def _paper_exosystem(omega):
    """S of the paper's leader class: a chain of 2 (q01 = c0 + c1 t) and an oscillator."""
    s = ca.SX.zeros(4, 4)
    s[0, 1] = 1
    s[2, 3] = omega
    s[3, 2] = -omega
    return s


def observer_error_dynamics() -> Identity:
    """(hd-02): e_i = η_i − η0 of η̇_i = Sη_i + μ[Σ a_ij(η_j − η_i) + b_i(η0 − η_i)] obeys
    ė = (I ⊗ S − μ (L+B) ⊗ I) e for every weight."""
    adj, b, lb, block = _graph("h")
    n, k = N_GRAPH, 4
    omega, mu = ca.SX.sym("omega"), ca.SX.sym("mu")
    s = _paper_exosystem(omega)
    eta = ca.SX.sym("eta", k, n)
    eta0 = ca.SX.sym("eta0", k)
    rates = []
    for i in range(n):
        pull = sum(adj[i, j] * (eta[:, j] - eta[:, i]) for j in range(n))
        rates.append(s @ eta[:, i] + mu * (pull + b[i] * (eta0 - eta[:, i])))
    e = ca.vec(eta - ca.repmat(eta0, 1, n))  # follower-major stacking
    e_rate = ca.vertcat(*[rates[i] - s @ eta0 for i in range(n)])
    big = ca.kron(ca.SX.eye(n), s) - mu * ca.kron(lb, ca.SX.eye(k))
    return Identity(
        "hd-02",
        f"n = {n} followers, any weights, the paper's leader class (chain of 2, oscillator ω): "
        "the leader observer's error e = η − 1 ⊗ η0 obeys ė = (I ⊗ S − μ (L+B) ⊗ I) e",
        e_rate,
        big @ e,
        domain(
            [
                block,
                box(ca.vec(eta), names("eta", n * k), -10, 10, "η_i"),
                box(eta0, names("eta0_", k), -10, 10, "η0"),
                box(ca.vertcat(omega, mu), ("omega", "mu"), 0.1, 10, "(ω, μ)", positive=True),
            ]
        ),  # fmt: skip
    )


def _random_digraph(rng: np.random.Generator, n: int) -> np.ndarray:
    """L+B of a random tree from the leader plus extra edges (p = 0.2), weights U[0.1, 2]."""
    a = np.zeros((n, n))
    b = np.zeros(n)
    for k in range(1, n + 1):
        parent = int(rng.integers(0, k))
        if parent == 0:
            b[k - 1] = rng.uniform(0.1, 2)
        else:
            a[k - 1, parent - 1] = rng.uniform(0.1, 2)
    extra = (rng.random((n, n)) < 0.2) & (a == 0) & ~np.eye(n, dtype=bool)
    a[extra] = rng.uniform(0.1, 2, size=int(extra.sum()))
    return np.diag(a.sum(axis=1) + b) - a


def observer_hurwitz(cases: int = 300) -> Verdict:
    """(hd-02): max Re λ(I ⊗ S − μ (L+B) ⊗ I) = −μ min Re λ(L+B) < 0 (S's eigenvalues are
    0 and ±iω), on seeded random digraphs satisfying Assumption 2."""
    rng = np.random.default_rng(SEED)
    worst, worst_case = 0.0, None
    for _ in range(cases):
        n = int(rng.integers(2, 11))
        lb = _random_digraph(rng, n)
        mu, omega = rng.uniform(0.05, 20), rng.uniform(0.1, 5)
        s = np.array([[0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, omega], [0, 0, -omega, 0]])
        big = np.kron(np.eye(n), s) - mu * np.kron(lb, np.eye(4))
        got = np.linalg.eigvals(big).real.max()
        want = -mu * np.linalg.eigvals(lb).real.min()
        rel = abs(got - want) / abs(want)
        if want >= 0 or rel > worst:
            worst, worst_case = rel, {"n": n, "mu": mu, "omega": omega, "got": got, "want": want}
    holds = worst <= 1e-6 and worst_case is not None and worst_case["want"] < 0
    return Verdict(
        label="hd-02-hurwitz",
        statement="I ⊗ S − μ (L+B) ⊗ I is Hurwitz for every μ > 0: its largest real part is "
        "−μ min Re λ(L+B) < 0 (Assumption 2 makes L+B a nonsingular M-matrix; S's eigenvalues "
        "are 0 and ±iω)",
        verdict="numeric" if holds else "fails",
        residual={"expression": "(sampled only)", "max_relative": float(worst)},
        counterexample=None if holds else {"point": worst_case},
        method=f"{cases} seeded random digraphs (numpy seed {SEED}; 2–10 followers, a tree "
        "from the leader plus edges with p = 0.2, weights U[0.1, 2]), μ ∈ U[0.05, 20], "
        "ω ∈ U[0.1, 5]: dense eigenvalues, relative gap to −μ min Re λ(L+B) ≤ 1e-6 (the chain's "
        "Jordan block perturbs its eigenvalues by ~sqrt(ε) ≈ 1.5e-8 relative).",
    )


def _consensus_residual(O_i, O_0):
    """On q_i ≡ q0, q̇_i ≡ q̇0 with exact observers (ẑ_i = z_i): (ẋ'_i − ẋ0, ẑ'_i − z0,
    ż'_i − ż0) for ẇ_i = ẇ_ff, the disagreements being zero."""
    wd, wdd = _feedforward(O_i, O_0)
    x_rate = _x_rate(S.q2, S.qd, O_i) - wd - _x_rate(S.q2, S.qd, O0)
    z_prime = _z(S.q2, S.qd, O_i) - wd - _z(S.q2, S.qd, O_0)
    z_rate = _z_rate(S.q2, S.qd, LEADER_QDD, O_i) - wdd - _z_rate(S.q2, S.qd, LEADER_QDD, O_0)
    return ca.vertcat(x_rate, z_prime, z_rate)


def consensus_is_a_solution() -> Identity:
    return Identity(
        "hd-03",
        "arms that differ (follower O, leader O0): with ẇ_i = ẇ_ff = z_i(q0, q̇0) − z0(q0, q̇0) "
        "(the disagreements zero), the consensus q_i ≡ q0 keeps x'_i ≡ x0 (ẋ'_i = ẋ0), "
        "ẑ'_i = z0 and, with ẅ_ff = ż_i − ż0 added to v, ż'_i = ż0: the forcing of rp-11 is "
        "cancelled and the sliding mode needs the same equivalent control as for identical arms",
        _consensus_residual(S.O, O0),
        ca.SX.zeros(6, 1),
        domain([O, O_LEADER, Q, QD, QDD]),
    )


def feedforward_vanishes_for_identical_arms() -> Identity:
    wd, wdd = _feedforward(S.O, S.O)
    return Identity(
        "hd-06",
        "identical arms (O_i = O0): ẇ_ff ≡ 0 and ẅ_ff ≡ 0, so the heterogeneous design is the "
        "repaired design (the leader observer is then left out)",
        ca.vertcat(wd, wdd),
        ca.SX.zeros(4, 1),
        domain([O, Q, QD, QDD]),
    )


def virtual_leader_is_the_leader() -> Identity:
    """(hd-10), (hd-11): follower i's virtual leader at an exact estimate η_i = η0(t) (the
    paper's leader class) sends the leader's ẑ0 and q0, and its path rate is the leader's, so
    P̂0 − P0 is constant (a shift of x̂01 that w_i absorbs, as it absorbs the path integral's
    constant, rp-01); with the same x2⁰ map x̂02 = x02. The local law (hd-12) is then the graph
    law of the one-follower graph pinned to the leader (b = 1), and hd-03 carries over."""
    t, c0, c1, a, w, phi = (ca.SX.sym(n) for n in ("t", "c0", "c1", "A", "omega", "phi"))
    q0 = ca.vertcat(c0 + c1 * t, a * ca.sin(w * t + phi))
    qd0 = ca.jacobian(q0, t)
    eta = ca.vertcat(q0[0], c1, a * ca.sin(w * t + phi), a * ca.cos(w * t + phi))
    q_hat = ca.vertcat(eta[0], eta[2])  # C η
    qd_hat = ca.vertcat(eta[1], w * eta[3])  # C S η
    m11 = lambda q2: model.mass_matrix(q2, O0)[0, 0]  # noqa: E731
    lhs = ca.vertcat(_z(q_hat[1], qd_hat, O0), m11(q_hat[1]) * qd_hat[0], q_hat)
    rhs = ca.vertcat(_z(q0[1], qd0, O0), m11(q0[1]) * qd0[0], q0)
    return Identity(
        "hd-12",
        "the local position loop's virtual leader at an exact estimate η_i = η0(t): "
        "ẑ0 = T0(Cη_i) CSη_i = z0, dP̂0/dt = M11⁰(q̂02) q̂̇01 = dP0/dt and q̂0 = Cη_i = q0, so its "
        "message is the leader's (x̂01 up to the constant P̂0 − P0, which w_i absorbs): the "
        "local law and correction rate are the graph law of the one-follower graph pinned to "
        "the leader (b = 1), and hd-03 makes q_i ≡ q0 a solution for every O_i",
        lhs,
        rhs,
        domain(
            [
                O_LEADER,
                box(ca.vertcat(t, c0, c1), ("t", "c0", "c1"), -10, 10, "(t, c0, c1)"),
                box(ca.vertcat(a, w, phi), ("A", "omega", "phi"), 0.1, 5, "(A, ω, φ)"),
            ]
        ),  # fmt: skip
        "the local law's equality with the one-follower graph law is checked in the loop: "
        "toolkit/tests/sim_local_loop.rs (within 1e-12 relative at seeded states)",
    )


GRAVITY = ca.SX.sym("g")


def _qdd(O_, tau):
    """q̈ = M⁻¹(τ − C q̇ − G) of eq. (equ01) for the arm with O_."""
    rhs = tau - model.coriolis_matrix(S.q2, S.qd, O_) @ S.qd - model.gravity(S.q, O_, GRAVITY)
    return ca.solve(model.mass_matrix(S.q2, O_), rhs)


def model_error_no_forcing() -> Identity:
    """(hd-07), expected to fail: the design's consensus identities (hd-03) are kinematic,
    but its observer and law predict ż from the controller's model."""
    tau = ca.SX.sym("tau", 2)
    t_hat = model.transform(S.q2, O0)
    return Identity(
        "hd-07",
        "claim: a controller whose model Ô of its arm differs from the true O still predicts "
        "its ż = d/dt(T̂ q̇) exactly (T̂ M̂⁻¹(τ − Ĉq̇ − Ĝ) = T̂ M⁻¹(τ − Cq̇ − G) for every τ), so "
        "a model error leaves consensus an exact solution",
        t_hat @ _qdd(S.O, tau),
        t_hat @ _qdd(O0, tau),
        domain(
            [
                O,
                O_LEADER,
                Q,
                QD,
                box(tau, ("tau1", "tau2"), -20, 20, "τ"),
                box(GRAVITY, ("g",), 1, 10, "g", positive=True),
            ]
        ),  # fmt: skip
        prove=False,
        note="expected to fail: the observer (ob-03)/(ob-08) is biased by the error of the "
        "model's ż; the toolkit measures the resulting residual (tests/sim_heterogeneous.rs: "
        "±5 % leaves 0.4–2.4 rad, a faster observer shrinks it, the integral term does not). "
        "O0 is sampled as the controller's model Ô here.",
    )


def extended_state_error_dynamics() -> Identity:
    """(hd-09): the extended-state observer dx̂ = −k1 x̃ + ẑ, dẑ = −k2 x̃ + f + D u + d̂,
    dd̂ = −k3 x̃ with the applied u = u_nom − D⁻¹ d̂ (so dẑ = −k2 x̃ + f + D u_nom: the
    follower crate drives its observer with the law's u_nom), on a plant
    whose ż = f + D u + Δ (Δ what the model misses, here constant): the errors
    (x̃, z̃, d̃ = d̂ − Δ) of each joint obey a linear system with the characteristic polynomial
    s³ + k1 s² + k2 s + k3, so they vanish when k1 k2 > k3 > 0 (Routh–Hurwitz)."""
    sym = ca.SX.sym
    x, z, xh, zh, dh, delta, f, u = (
        sym(n, 2) for n in ("x", "z", "xh", "zh", "dh", "Delta", "f", "u")
    )
    k1, k2, k3, d21, d22 = (sym(n) for n in ("k1", "k2", "k3", "D21", "D22"))
    d = ca.vertcat(ca.horzcat(1, 0), ca.horzcat(d21, d22))
    applied = u - ca.solve(d, dh)
    xt = xh - x
    lhs = ca.vertcat(
        -k1 * xt + zh - z,
        (-k2 * xt + f + d @ applied + dh) - (f + d @ applied + delta),
        -k3 * xt,
    )
    zt, dt = zh - z, dh - delta
    rhs = ca.vertcat(-k1 * xt + zt, -k2 * xt + dt, -k3 * xt)
    return Identity(
        "hd-09",
        "the extended-state observer (d̂ with dd̂ = −k_o3 x̃, the observer driven by the law's "
        "u before the cancellation u = u_nom − D⁻¹ d̂) on a plant with a constant model error Δ "
        "in ż: the errors (x̃, z̃, d̂ − Δ) obey (ė1, ė2, ė3) = (−k1 e1 + e2, −k2 e1 + e3, "
        "−k3 e1) per joint, Hurwitz iff k1 k2 > k3 > 0",
        lhs,
        rhs,
        domain(
            [
                box(
                    ca.vertcat(x, z, xh, zh, dh, delta, f, u),
                    names("v", 16),
                    -10,
                    10,
                    "(x, z, x̂, ẑ, d̂, Δ, f, u)",
                ),
                box(ca.vertcat(k1, k2, k3), ("k1", "k2", "k3"), 0.1, 50, "k_o", positive=True),
                box(d21, ("D21",), -2, 2, "D21"),
                box(d22, ("D22",), 0.5, 5, "D22", positive=True),
            ]
        ),  # fmt: skip
        note="a model error that varies in time is removed only up to the observer's lag; "
        "measured in toolkit/tests/sim_heterogeneous.rs (±5 %: 2.4 rad with the paper's "
        "observer, 0.011 rad with the poles at −40)",
    )


ORDER = ["hd-01", "hd-02", "hd-02-hurwitz", "hd-03", "hd-06", "hd-07", "hd-09", "hd-12"]


def identities() -> list[Identity]:
    """Every identity of the heterogeneous design (`verify.run_all` appends them in `ORDER`;
    hd-02-hurwitz is a `Verdict` of `observer_hurwitz`)."""
    return [
        exosystem_state(), observer_error_dynamics(), consensus_is_a_solution(),
        feedforward_vanishes_for_identical_arms(), model_error_no_forcing(),
        extended_state_error_dynamics(), virtual_leader_is_the_leader(),
    ]  # fmt: skip
