"""The closed loop of one follower as CasADi expressions: its right-hand side in
its own ODE block and in what it receives, its message, and their exact Jacobian blocks, from
which toolkit/src/sim/jacobian assembles the network's Jacobian by the chain rule over the
graph.

This is toolkit/src/sim/{controller,observer,plant,correction}.rs operation for operation (the
Rust test `sim_jacobian` evaluates both at random points). Follower i's inputs:

- `y` (9): its ODE block q, q̇, x̂, ẑ, P (toolkit/src/sim/layout.rs);
- `w` (2): its correction w_i of the repaired design (zero in the paper's design);
- `x2` (1): X₂ᵢ(q_i2) = ∫₀^{q_i2} T₂₂ᵢ, errata eq. (15), the value of its x₂ map (the Rust
  cosine series; the map itself is no CasADi expression, but its derivative is T₂₂ᵢ(q_i2),
  which is how the series enters every Jacobian below);
- `recv` (6): what it receives, summed over its in-neighbours j (weights a_ij) and the leader
  (weight b_i): X = Σ a_ij x'_j + b_i x₀ (2), Z = Σ a_ij ẑ'_j + b_i z₀ (2),
  E = Σ a_ij q_j1 + b_i q₀1 and Ξ = Σ a_ij X₂ᵢ(q_j2) + b_i X₂ᵢ(q₀2) (the angles of rp-03);
- `weight` (1): d_i = Σ_j a_ij + b_i, so x_ir = d_i x'_i − X and z_ir = d_i ẑ'_i − Z (cd-03);
- `gains` (6): k_c1, k_c2, k_c3, k_o1, k_o2, κ; `corr` (2): γ and c of (rp-02), (rp-12) (the
  paper's design is γ = 0, and no saturation is c = f64::MAX); `sw` (2), `dsw` (2): the
  switching function's values sw(s_k) and derivatives sw′(s_k) at the sliding variable
  s = z_ir + κ x_ir of (eq_r2_in) (`follower_sliding` gives s; the caller evaluates its
  switching function, tanh(s/ε), sat(s/ε) or sign(s), so one function serves all three);
  `o` (5), `g` (1): the robot.

The heterogeneous design and a model error (docs/heterogeneous_design.md) have functions of
their own (`follower_tracking_*`), so that those of the paper's and the repaired design stay
as they are; they take five more inputs:

- `beta` (1): β of the integral term (rp-10), 0 for none; `sigma` (2): its state σ_i;
- `ff` (4): the mismatch feed-forward (ẇ_ff, ẅ_ff) of (hd-03), (hd-04), a function of the
  follower's leader observer η_i that toolkit/src/sim/jacobian differentiates itself (the
  chain rule through η_i);
- `plant_o` (5), `plant_g` (1): the arm's true parameters, which differ from the controller's
  `o`, `g` under a model error (`controller_robots`).

The rhs depends on the messages only through these sums, linearly, so ∂f_i/∂(message of j)
= a_ij ∂f_i/∂recv · ∂ρᵢ/∂m, with ρᵢ(x', ẑ', q) = (x', ẑ', q₁, X₂ᵢ(q₂)) and
∂ρᵢ/∂m = diag(1, 1, 1, 1, 1, T₂₂ᵢ(q_j2)).

The Jacobians differentiate through sw(s) by the chain rule, ∂sw(s_k)/∂x = sw′(s_k) ∂s_k/∂x,
with sw′ an input: the derivative convention at the switching functions' kinks is the
caller's (toolkit/src/sim/jacobian). The correction's clamp at ±c (rp-12) has derivative 1
for |v| ≤ c and 0 outside.
"""

from dataclasses import dataclass

import casadi as ca

from . import model
from .emit_functions import Spec, gravity_by_angle_sum, plant_rates

#: Rows of the follower's rhs and columns of its own block: y (9) then w (2).
OWN = 11
#: Entries of a message (x', ẑ', q) and of the received sums (X, Z, E, Ξ).
MESSAGE = 6

#: Length of each input, by name.
INPUT_LEN = {
    "y": 9,
    "w": 2,
    "x2": 1,
    "recv": 6,
    "weight": 1,
    "gains": 6,
    "corr": 2,
    "sw": 2,
    "dsw": 2,
    "o": 5,
    "g": 1,
}
#: The further inputs of the `follower_tracking_*` functions.
TRACKING_INPUT_LEN = {"beta": 1, "sigma": 2, "ff": 4, "plant_o": 5, "plant_g": 1}
#: Rows of the tracking rhs and columns of its own block: y (9), w (2), σ (2).
TRACKING_OWN = 13


@dataclass(frozen=True)
class FollowerSymbols:
    """The SX symbols of one follower's inputs (see the module doc)."""

    y: ca.SX
    w: ca.SX
    x2: ca.SX
    recv: ca.SX
    weight: ca.SX
    gains: ca.SX
    corr: ca.SX
    sw: ca.SX
    dsw: ca.SX
    o: ca.SX
    g: ca.SX

    def named(self, name: str) -> ca.SX:
        """The input called `name`."""
        return getattr(self, name)


def symbols() -> FollowerSymbols:
    return FollowerSymbols(**{n: ca.SX.sym(n, k) for n, k in INPUT_LEN.items()})


@dataclass(frozen=True)
class TrackingSymbols(FollowerSymbols):
    """The SX symbols of the `follower_tracking_*` functions' inputs (see the module doc)."""

    beta: ca.SX
    sigma: ca.SX
    ff: ca.SX
    plant_o: ca.SX
    plant_g: ca.SX


def tracking_symbols() -> TrackingSymbols:
    lengths = {**INPUT_LEN, **TRACKING_INPUT_LEN}
    return TrackingSymbols(**{n: ca.SX.sym(n, k) for n, k in lengths.items()})


def clamp(v: ca.SX, c) -> ca.SX:
    """clamp(v, −c, c) as v inside and c sign(v) outside, so that its derivative is 1 on
    |v| ≤ c and 0 outside (the values equal Rust's f64::clamp)."""
    return ca.if_else(ca.fabs(v) <= c, v, c * ca.sign(v))


def _plant_symbols(q, qd, tau, o, g) -> model.Symbols:
    zero = ca.SX(0)
    return model.Symbols(
        q1=q[0],
        q2=q[1],
        qd1=qd[0],
        qd2=qd[1],
        qdd1=zero,
        qdd2=zero,
        z1=zero,
        z2=zero,
        u1=tau[0],
        u2=tau[1],
        O=o,
        g=g,
        phys=ca.SX.zeros(9),
    )


def correction_rate(s: FollowerSymbols) -> ca.SX:
    """ẇ_i of (rp-02), (rp-03), (rp-12) from the measured q_i, X₂ᵢ(q_i2) and the received
    angle sums E, Ξ: −γ [M₁₁ sat_c(d q_i1 − E), T₂₂ sat_c((d X₂ᵢ(q_i2) − Ξ)/T₂₂)]."""
    q1, q2 = s.y[0], s.y[1]
    gamma, c = s.corr[0], s.corr[1]
    m11 = model.mass_matrix(q2, s.o)[0, 0]
    t22 = model.t22(q2, s.o)
    e1 = s.weight * q1 - s.recv[4]
    zeta = s.weight * s.x2 - s.recv[5]
    return ca.vertcat(-gamma * m11 * clamp(e1, c), -gamma * t22 * clamp(zeta / t22, c))


def disagreement(s: FollowerSymbols) -> ca.SX:
    """The clamped disagreements d_i = [sat_c(d q_i1 − E), sat_c((d X₂ᵢ(q_i2) − Ξ)/T₂₂)] of
    (rp-03), (rp-12)."""
    c = s.corr[1]
    t22 = model.t22(s.y[1], s.o)
    e1 = s.weight * s.y[0] - s.recv[4]
    zeta = s.weight * s.x2 - s.recv[5]
    return ca.vertcat(clamp(e1, c), clamp(zeta / t22, c))


def tracking_correction_rate(s: TrackingSymbols) -> ca.SX:
    """ẇ_i of the heterogeneous design: −γ diag(M₁₁, T₂₂)(d_i + σ_i) (rp-10; d_i alone when
    β = 0, as the follower crate reads it) plus the feed-forward ẇ_ff (hd-03)."""
    m11 = model.mass_matrix(s.y[1], s.o)[0, 0]
    t22 = model.t22(s.y[1], s.o)
    d = disagreement(s)
    held = ca.if_else(s.beta[0] > 0, d + s.sigma, d)
    gamma = s.corr[0]
    return ca.vertcat(-gamma * m11 * held[0] + s.ff[0], -gamma * t22 * held[1] + s.ff[1])


def own_x(s: FollowerSymbols) -> ca.SX:
    """x_i of errata eq. (15) from P, ∫₀^{q2} M₁₂ and X₂ᵢ(q_i2)."""
    return ca.vertcat(s.y[8] + model.int_m12(s.y[1], s.o), s.x2)


def message(s: FollowerSymbols) -> ca.SX:
    """What follower i sends, (x'_i, ẑ'_i, q_i) = (x_i − w_i, ẑ_i − ẇ_i, q_i), (rp-01), (rp-04)."""
    return ca.vertcat(own_x(s) - s.w, s.y[6:8] - correction_rate(s), s.y[0:2])


def tracking_message(s: TrackingSymbols) -> ca.SX:
    """(x'_i, ẑ'_i, q_i) of the heterogeneous design, ẇ_i = `tracking_correction_rate`."""
    return ca.vertcat(own_x(s) - s.w, s.y[6:8] - tracking_correction_rate(s), s.y[0:2])


def sliding(s: FollowerSymbols, sent: ca.SX) -> ca.SX:
    """The sliding variable s = z_ir + κ x_ir of (eq_r2_in), with x_ir = d_i x'_i − X and
    z_ir = d_i ẑ'_i − Z (cd-03) from follower i's message `sent`."""
    x_ir = s.weight * sent[0:2] - s.recv[0:2]
    z_ir = s.weight * sent[2:4] - s.recv[2:4]
    return z_ir + s.gains[5] * x_ir


def rhs(s: FollowerSymbols) -> ca.SX:
    """Follower i's rates [q̇, q̈, dx̂/dt, dẑ/dt, Ṗ, ẇ] (11): the controller's output
    (cd-03), (cd-04), (eq_r2_in), the observer (ob-03)/(ob-08) and the plant (equ01) under
    τ = u + G(q), as in ClosedLoop::rhs."""
    return _rates(s, correction_rate(s))


def tracking_rhs(s: TrackingSymbols) -> ca.SX:
    """The heterogeneous design's rates [q̇, q̈, dx̂/dt, dẑ/dt, Ṗ, ẇ, σ̇] (13): `rhs` with ẇ_i
    of `tracking_correction_rate`, ẅ_ff added to v (hd-04), the plant's own parameters in q̈
    (a model error) and σ̇_i = β d_i (rp-10); Ṗ = M̂₁₁(q₂) q̇₁ of the controller's model, as
    the continuous sensor of a model error integrates it."""
    wdot = tracking_correction_rate(s)
    rates = _rates(s, wdot, s.ff[2:4], (s.plant_o, s.plant_g))
    path = model.mass_matrix(s.y[1], s.o)[0, 0] * s.y[2]
    return ca.vertcat(rates[0:8], path, wdot, s.beta[0] * disagreement(s))


def _rates(s: FollowerSymbols, wdot, wdd=None, plant_model=None) -> ca.SX:
    """The rates of `rhs` with ẇ_i = `wdot`, `wdd` (or nothing) added to v, and the plant's
    (O, g) = `plant_model` (the controller's when None); sw(s) is the input `sw`."""
    q, qd, xhat, zhat = s.y[0:2], s.y[2:4], s.y[4:6], s.y[6:8]
    kc1, kc2, kc3, ko1, ko2 = (s.gains[k] for k in range(5))
    d = model.d_matrix(q[1], s.o)
    d21, d22 = d[1, 0], d[1, 1]
    delta = model.delta(q[1], s.o)
    x = own_x(s)
    sent = ca.vertcat(x - s.w, s.y[6:8] - wdot)
    s_i = sliding(s, sent)
    f = [0, delta * zhat[0] * zhat[0]]
    v = [kc1 * (xhat[k] - x[k]) - kc2 * s_i[k] - kc3 * s.sw[k] - f[k] for k in range(2)]
    if wdd is not None:
        v = [v[k] + wdd[k] for k in range(2)]
    u = ca.vertcat(v[0], (v[1] - d21 * v[0]) / d22)
    tau = u + gravity_by_angle_sum(_plant_symbols(q, qd, u, s.o, s.g))
    xt = xhat - x
    observer = ca.vertcat(
        -ko1 * xt[0] + zhat[0],
        -ko1 * xt[1] + zhat[1],
        -ko2 * xt[0] + u[0],
        -ko2 * xt[1] + delta * zhat[0] * zhat[0] + d21 * u[0] + d22 * u[1],
    )
    plant_o, plant_g = (s.o, s.g) if plant_model is None else plant_model
    plant = plant_rates(_plant_symbols(q, qd, tau, plant_o, plant_g))
    return ca.vertcat(qd, plant[0:2], observer, plant[2], wdot)


def _own_jacobian(expr: ca.SX, s: FollowerSymbols, own: ca.SX | None = None) -> ca.SX:
    """∂expr/∂own, own = (y, w) by default, with X₂ᵢ(q_i2) differentiated through:
    ∂X₂ᵢ/∂q_i2 = T₂₂ᵢ(q_i2)."""
    own = ca.vertcat(s.y, s.w) if own is None else own
    dx2 = ca.SX.zeros(1, own.numel())
    dx2[0, 1] = model.t22(s.y[1], s.o)
    return ca.jacobian(expr, own) + ca.jacobian(expr, s.x2) @ dx2


def _tracking_columns(expr: ca.SX, s: TrackingSymbols) -> ca.SX:
    """[∂expr/∂(y, w, σ) | ∂expr/∂ff | ∂expr/∂recv]."""
    own = _own_jacobian(expr, s, ca.vertcat(s.y, s.w, s.sigma))
    return ca.horzcat(own, ca.jacobian(expr, s.ff), ca.jacobian(expr, s.recv))


def _columns(expr: ca.SX, s: FollowerSymbols) -> ca.SX:
    """[∂expr/∂(y, w) | ∂expr/∂recv]."""
    return ca.horzcat(_own_jacobian(expr, s), ca.jacobian(expr, s.recv))


def _through_switching(columns, expr: ca.SX, s: FollowerSymbols, sent: ca.SX) -> ca.SX:
    """`columns(expr)` with sw(s) differentiated through: + ∂expr/∂sw · diag(sw′) ·
    `columns`(s) of the sliding variable of the message `sent` (the chain rule
    ∂sw(s_k)/∂x = sw′(s_k) ∂s_k/∂x)."""
    chain = ca.jacobian(expr, s.sw) @ ca.diag(s.dsw) @ columns(sliding(s, sent), s)
    return columns(expr, s) + chain


def tracking_rhs_jacobian(s: TrackingSymbols) -> ca.SX:
    """[∂f_i/∂(y, w, σ) | ∂f_i/∂ff | ∂f_i/∂recv] (13 × 23) of `tracking_rhs`."""
    return _through_switching(_tracking_columns, tracking_rhs(s), s, tracking_message(s))


def tracking_message_jacobian(s: TrackingSymbols) -> ca.SX:
    """[∂m_i/∂(y, w, σ) | ∂m_i/∂ff | ∂m_i/∂recv] (6 × 23) of `tracking_message`."""
    return _tracking_columns(tracking_message(s), s)


def rhs_jacobian(s: FollowerSymbols) -> ca.SX:
    """[∂f_i/∂(y_i, w_i) | ∂f_i/∂recv_i] (11 × 17)."""
    return _through_switching(_columns, rhs(s), s, message(s))


def message_jacobian(s: FollowerSymbols) -> ca.SX:
    """[∂m_i/∂(y_i, w_i) | ∂m_i/∂recv_i] (6 × 17): only the angle sums E, Ξ of recv enter
    (through ẇ_i in ẑ'_i)."""
    return _columns(message(s), s)


#: Golden cases per closed-loop function: fewer than the model's (each case of a Jacobian
#: holds 100–190 outputs), enough to reach both sides of every kink (see `golden`).
GOLDEN_CASES = 60

_INPUTS = ("y", "w", "x2", "recv", "weight", "gains", "corr", "sw", "dsw", "o", "g")
_TRACKING_INPUTS = (*_INPUTS, *TRACKING_INPUT_LEN)
#: The sliding variable's inputs: those of the rates but sw(s) and sw′(s).
_SLIDING_INPUTS = tuple(n for n in _INPUTS if n not in ("sw", "dsw"))
_TRACKING_SLIDING_INPUTS = tuple(n for n in _TRACKING_INPUTS if n not in ("sw", "dsw"))


def _spec(name: str, inputs: tuple[str, ...], doc: tuple[str, ...], build, symbols) -> Spec:
    return Spec(name, inputs, doc, build, symbols=symbols, cases=GOLDEN_CASES)


def _plain_specs() -> list[Spec]:
    return [
        _spec(
            "follower_sliding",
            _SLIDING_INPUTS,
            (
                "The sliding variable s = z_ir + κ x_ir of (eq_r2_in), (cd-03) of follower i, at",
                "which the caller evaluates sw(s) and sw′(s) for `follower_rhs` and",
                "`follower_jacobian` (symbolic/elsync_symbolic/follower.py).",
            ),
            lambda s: sliding(s, message(s)),
            symbols,
        ),
        _spec(
            "follower_rhs",
            _INPUTS,
            (
                "rhs of follower i's closed loop, [q̇, q̈, dx̂/dt, dẑ/dt, Ṗ, ẇ]: eqs. (cd-03),",
                "(cd-04), (eq_r2_in), (ob-03)/(ob-08), (equ01), (rp-01)…(rp-04), (rp-12), in its",
                "block `y` = (q, q̇, x̂, ẑ, P), `w`, `x2` = X₂ᵢ(q₂), the received sums `recv` =",
                "(X, Z, E, Ξ) with `weight` = Σ a_ij + b_i and `sw` = sw(s) of its switching",
                "function (symbolic/elsync_symbolic/follower.py).",
            ),
            rhs,
            symbols,
        ),
        _spec(
            "follower_jacobian",
            _INPUTS,
            (
                "[∂f_i/∂(y, w) | ∂f_i/∂recv] of `follower_rhs` (11 × 17, column-major; X₂ᵢ",
                "differentiated through, ∂X₂ᵢ/∂q₂ = T₂₂ᵢ(q₂), and sw(s) through `dsw` = sw′(s)).",
            ),
            rhs_jacobian,
            symbols,
        ),
        _spec(
            "follower_message_jacobian",
            _INPUTS,
            (
                "[∂m_i/∂(y, w) | ∂m_i/∂recv] of follower i's message m_i = (x'_i, ẑ'_i, q_i),",
                "(rp-01), (rp-04) (6 × 17, column-major; X₂ᵢ differentiated through).",
            ),
            message_jacobian,
            symbols,
        ),
    ]


def _tracking_specs() -> list[Spec]:
    return [
        _spec(
            "follower_tracking_sliding",
            _TRACKING_SLIDING_INPUTS,
            (
                "`follower_sliding` in the heterogeneous design or under a model error (its",
                "message's ẇ_i of (rp-10), (hd-03)).",
            ),
            lambda s: sliding(s, tracking_message(s)),
            tracking_symbols,
        ),
        _spec(
            "follower_tracking_rhs",
            _TRACKING_INPUTS,
            (
                "rhs of follower i's closed loop in the heterogeneous design or under a model",
                "error, [q̇, q̈, dx̂/dt, dẑ/dt, Ṗ, ẇ, σ̇]: `follower_rhs` with (rp-10), (hd-03),",
                "(hd-04), β, σ, the feed-forward `ff` = (ẇ_ff, ẅ_ff) and the plant's own",
                "`plant_o`, `plant_g` (symbolic/elsync_symbolic/follower.py).",
            ),
            tracking_rhs,
            tracking_symbols,
        ),
        _spec(
            "follower_tracking_jacobian",
            _TRACKING_INPUTS,
            (
                "[∂f_i/∂(y, w, σ) | ∂f_i/∂ff | ∂f_i/∂recv] of `follower_tracking_rhs` (13 × 23,",
                "column-major; X₂ᵢ and sw(s) differentiated through).",
            ),
            tracking_rhs_jacobian,
            tracking_symbols,
        ),
        _spec(
            "follower_tracking_message_jacobian",
            _TRACKING_INPUTS,
            (
                "[∂m_i/∂(y, w, σ) | ∂m_i/∂ff | ∂m_i/∂recv] of follower i's message in the",
                "heterogeneous design (rp-01), (rp-04), (rp-10), (hd-03) (6 × 23, column-major).",
            ),
            tracking_message_jacobian,
            tracking_symbols,
        ),
    ]


#: The closed-loop functions emitted to toolkit/src/sim/jacobian/generated.rs.
LOOP_SPECS: tuple[Spec, ...] = (*_plain_specs(), *_tracking_specs())
