"""`python -m elsync_symbolic classify ARM.urdf [--json]`: does the paper's method apply to
this arm?

The paper's partial linearisation z = T(q) q̇ with T upper triangular, its first row the
first row of M, asks for ż1 = u1 and, for n = 2, ż2 = δ(q) z1² + (D u)2; for n = 3,
ż2 = f2(q, z1) + (D u)2 and ż3 = f3(q, z1, z2) + (D u)3 (D = T M⁻¹, u = τ − G). For the
arm's own inertial parameters this module decides, each as a verdict (`verdict.judge`,
sampled at `POINTS` seeded points of the joints' ranges; no symbolic proof is attempted, so
a condition that holds is ``numeric`` and one that does not is ``fails`` with its worst
point):

- which coordinates are cyclic (∂M/∂q_k ≡ 0); the method needs q1 to be;
- n = 2: T22 = sqrt(h22) = sqrt(|M|/M11) (the PDE (equ11) forces it up to a constant) and
  the structure f = [0, δ z1²] with δ = ∂2M11 / (2 M11² sqrt(h22)) (the paper's (equ2a-1)
  for its robot);
- n = 3: (1) W ≡ 0 (`arm_geometry.curvature_w`); (2) a Killing 1-form b = T22 dq2 + T23 dq3
  of the reduced metric h, among the candidates `ROW2_CANDIDATES`; (3) for the row
  a3 = T33 dq3, the algebraic condition Γ³(∂1, Y3) ≡ 0 and the integrability of
  d log T33 = g2 dq2 + g3 dq3 (`_row3_gradient`), with T33 among `ROW3_CANDIDATES`;
  then the structure itself (the forbidden z-dependence of f vanishes).

Where the structure holds, a spot check compares ż from the true dynamics (q̈ by recursive
Newton–Euler, `newton_euler`) with f + D u of the claimed structure at `SPOT_POINTS`
random (q, q̇, u), relative to the size of Ṫq̇ and T q̈, tolerance `verdict.NUMERIC_TOL`.
Exit codes: 0 classified (whatever the verdict), 2 a URDF it cannot read or usage, 1 internal.
"""

import argparse
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from . import arm_geometry, model, newton_euler
from .domains import domain, uniform
from .rigid_body import STANDARD_GRAVITY, ArmModel, build
from .urdf_chain import Chain, UrdfError, read
from .verdict import NUMERIC_TOL, Identity, Variable, Verdict, judge

#: Seeded sample points per condition (each a CasADi map evaluation; a few ms each).
POINTS = 2000
#: Random (q, q̇, u) of the spot check; q̇ ∈ ±`SPEED`, u ∈ ±`INPUT` (SI units).
SPOT_POINTS = 200
SPEED, INPUT = 5.0, 20.0
SPOT_SEED = 20260131


@dataclass
class Classification:
    """The verdicts for one arm and, where the method applies, T, A, D, f."""

    arm: str
    joints: list[str]
    kinds: list[str]
    cyclic: list[int]  # 1-based coordinates q_k with ∂M/∂q_k ≡ 0
    verdicts: list[Verdict] = field(default_factory=list)
    applies: bool = False
    summary: str = ""
    T_text: list[list[str]] | None = None
    T: ca.SX | None = None
    f: ca.SX | None = None
    D: ca.SX | None = None
    A: ca.SX | None = None
    symbols: "_Arm | None" = None  # the symbols T, f, D are expressions of
    obstruction: dict | None = None
    spot_check: dict | None = None
    extra: dict = field(default_factory=dict)

    def as_json(self) -> dict:
        return {
            "arm": self.arm,
            "joints": self.joints,
            "kinds": self.kinds,
            "cyclic": self.cyclic,
            "applies": self.applies,
            "summary": self.summary,
            "T": self.T_text,
            "obstruction": self.obstruction,
            "spot_check": self.spot_check,
            **self.extra,
            "verdicts": [v.as_json() for v in self.verdicts],
        }


class _Arm:
    """The numeric model of one chain (the URDF's parameters, standard gravity) and the
    symbols and sampling domains the conditions are stated on."""

    def __init__(self, chain: Chain):
        self.chain = chain
        self.model: ArmModel = build(chain)
        self.n = chain.n
        self.q = self.model.q
        self.z, self.u = ca.SX.sym("z", self.n), ca.SX.sym("u", self.n)
        self.M_full = self.model.numeric(self.model.M)
        # with q1 cyclic, M at q1 = 0 is M everywhere (and a shorter expression)
        self.M = ca.substitute(self.M_full, self.q[0], 0)

    def q_block(self):
        names = tuple(f"q{k + 1}" for k in range(self.n))
        ranges = [(j.lower, j.upper) for j in self.chain.joints]
        pairs = zip(names, ranges, strict=True)
        text = ", ".join(f"{n} ∈ [{lo:.4g}, {hi:.4g}]" for n, (lo, hi) in pairs)

        def draw(rng, n):
            return np.vstack([rng.uniform(lo, hi, n) for lo, hi in ranges])

        return Variable(self.q, names), draw, text

    def block(self, sx, prefix, bound, text):
        names = tuple(f"{prefix}{k + 1}" for k in range(self.n))
        text = f"{text} ∈ [±{bound:g}]^{self.n}"
        return Variable(sx, names), uniform(-bound, bound, self.n), text

    def identity(self, label, statement, lhs, with_z=False) -> Identity:
        blocks = [self.q_block()]
        if with_z:
            blocks.append(self.block(self.z, "z", SPEED, "z"))
        return Identity(
            label=label,
            statement=statement,
            lhs=ca.densify(ca.vec(lhs)),
            rhs=ca.DM.zeros(lhs.numel(), 1),
            domain=domain(blocks),
            prove=False,
        )

    def check(self, label, statement, lhs, **kw) -> Verdict:
        return judge(self.identity(label, statement, lhs, **kw), POINTS)


def holds(v: Verdict) -> bool:
    return v.verdict in ("exact", "numeric")


def classify(path: Path) -> Classification:
    """Classify the arm of the URDF at `path` (module doc); UrdfError if unreadable."""
    return classify_chain(read(path), Path(path).stem)


def classify_chain(chain: Chain, name: str) -> Classification:
    arm = _Arm(chain)
    result = Classification(
        arm=name,
        joints=[j.name for j in chain.joints],
        kinds=[j.kind for j in chain.joints],
        cyclic=[],
        symbols=arm,
    )
    for k in range(arm.n):
        v = arm.check(
            f"cyclic-q{k + 1}",
            f"q{k + 1} is cyclic: ∂M/∂q{k + 1} ≡ 0",
            ca.jacobian(ca.vec(arm.M_full), arm.q[k]),
        )
        result.verdicts.append(v)
        if holds(v):
            result.cyclic.append(k + 1)
    if 1 not in result.cyclic:
        result.summary = "does not apply: q1 is not cyclic (row 1 of T needs ∂M/∂q1 ≡ 0)"
        return result
    if arm.n == 1:
        return _finish(arm, result, ca.SX(arm.M[0, 0]), [["M11"]], "z1 = M11 q̇1, ż1 = u1")
    if arm.n == 2:
        return _two(arm, result)
    if arm.n == 3:
        return _three(arm, result)
    result.summary = f"not decided: the classifier treats n ≤ 3 joints, this arm has {arm.n}"
    return result


def _two(arm: _Arm, result: Classification) -> Classification:
    """n = 2: T = [[M11, M12], [0, sqrt(h22)]] and δ (module doc)."""
    M, q = arm.M, arm.q
    h22 = arm_geometry.reduced_metric(M)[0, 0]
    T = ca.blockcat([[M[0, 0], M[0, 1]], [0, ca.sqrt(h22)]])
    delta = ca.jacobian(M[0, 0], q[1]) / (2 * M[0, 0] ** 2 * ca.sqrt(h22))
    claimed = ca.vertcat(0, delta * arm.z[0] ** 2)
    result.extra["delta"] = {"formula": "∂2M11/(2 M11² sqrt(h22))", **_delta_range(arm, delta)}
    result.extra["paper_form"] = _paper_form(arm)
    text = [["M11", "M12"], ["0", "sqrt(|M|/M11)"]]
    return _finish(arm, result, T, text, "ż = [0, δ z1²] + D u", claimed)


def _three(arm: _Arm, result: Classification) -> Classification:
    """n = 3: conditions (1)–(3) and the structure (module doc)."""
    M, q = arm.M, arm.q
    W = arm_geometry.curvature_w(M, q)
    w = arm.check("W", "(1) W = −M11²[∂3(M12/M11) − ∂2(M13/M11)] ≡ 0", W)
    result.verdicts.append(w)
    if not holds(w):
        result.obstruction = {
            "W": str(ca.simplify(W)),
            "at": w.counterexample["point"],
            "W_there": w.counterexample["lhs"][0],
        }
        result.summary = "does not apply: W ≢ 0 (condition (1)), so f2 has a z1·z3 term"
        return result
    row2 = _row2(arm, result)
    if row2 is None:
        result.summary = "not decided: no Killing 1-form of h among the candidates (condition (2))"
        return result
    b, b_text = row2
    row3 = _row3(arm, result, b)
    if row3 is None:
        return result
    t, t_text = row3
    T = ca.vertcat(M[0, :], ca.horzcat(0, b.T), ca.horzcat(0, 0, t))
    text = [["M11", "M12", "M13"], ["0", *b_text], ["0", "0", t_text]]
    return _finish(arm, result, T, text, "ż2 = f2(q, z1) + (Du)2, ż3 = f3(q, z1, z2) + (Du)3")


def _reduced(arm: _Arm):
    x = arm.q[1:]
    return arm_geometry.reduced_metric(arm.M), x


#: Row-2 candidates b = T22 dq2 + T23 dq3, with their text: (name, builder of (b, text)).
ROW2_CANDIDATES = (
    ("∂q2 a symmetry of h", lambda h: (h[:, 0], ["h22", "h23"])),
    ("h a product metric", lambda h: (ca.vertcat(ca.sqrt(h[0, 0]), 0), ["sqrt(h22)", "0"])),
    ("∂q3 a symmetry of h", lambda h: (h[:, 1], ["h23", "h33"])),
)


def _row2(arm: _Arm, result: Classification):
    """Condition (2): the first candidate that is a Killing 1-form of h with T22 ≠ 0."""
    h, x = _reduced(arm)
    for name, candidate in ROW2_CANDIDATES:
        b, text = candidate(h)
        v = arm.check(
            "killing",
            f"(2) b = {text[0]} dq2 + {text[1]} dq3 ({name}) is a Killing 1-form of h: Sym∇b ≡ 0",
            arm_geometry.killing_residual(h, x, b),
        )
        if holds(v) and _nonzero(arm, b[0]):
            result.verdicts.append(v)
            return b, text
    result.verdicts.append(v)
    return None


def _nonzero(arm: _Arm, expr: ca.SX) -> bool:
    """|expr| > 0 at every sampled point of q (T22 ≠ 0 where T must be nonsingular)."""
    variable, draw, _ = arm.q_block()
    values = draw(np.random.default_rng(SPOT_SEED), POINTS)
    sampled = np.array(ca.Function("e", [variable.sx], [expr]).map(POINTS)(values))
    return bool(np.all(np.isfinite(sampled)) and np.min(np.abs(sampled)) > 0)


def _row3_gradient(arm: _Arm, b: ca.SX):
    """(algebraic residual Γ³(∂1, Y3), g2, g3) with d log T33 = g2 dq2 + g3 dq3 forced by
    f3 not depending on z3; Y3 is dual to dq3 in the frame of (a1, a2, dq3)."""
    M, q = arm.M, arm.q
    y2 = -b[1] / b[0]
    y3 = ca.vertcat(-(M[0, 1] * y2 + M[0, 2]) / M[0, 0], y2, 1)
    x2 = ca.vertcat(-M[0, 1] / M[0, 0], 1, 0)
    e1 = ca.DM([1, 0, 0])
    algebraic = arm_geometry.connection(M, q, 2, e1, y3)
    g2 = 2 * arm_geometry.connection(M, q, 2, x2, y3)
    g3 = arm_geometry.connection(M, q, 2, y3, y3) - y2 * g2
    return algebraic, g2, g3


#: Row-3 candidates T33 with their text (checked against d log T33 = g2 dq2 + g3 dq3).
ROW3_CANDIDATES = (
    ("1", lambda h, b: ca.SX(1)),
    ("sqrt(|h|/h22)", lambda h, b: ca.sqrt(ca.det(h) / h[0, 0])),
    ("sqrt(|h|)/|b|_h", lambda h, b: ca.sqrt(ca.det(h) / (b.T @ ca.solve(h, b)))),
)


def _row3(arm: _Arm, result: Classification, b: ca.SX):
    """Condition (3) and a closed-form T33 among `ROW3_CANDIDATES`."""
    h, x = _reduced(arm)
    algebraic, g2, g3 = _row3_gradient(arm, b)
    checks = [
        ("row3-algebraic", "(3a) Γ³(∂1, Y3) ≡ 0 (the z1·z3 term of f3 vanishes)", algebraic),
        (
            "row3-integrable",
            "(3b) d log T33 = g2 dq2 + g3 dq3 is integrable: ∂3 g2 ≡ ∂2 g3",
            ca.jacobian(g2, arm.q[2]) - ca.jacobian(g3, arm.q[1]),
        ),
    ]
    for label, statement, lhs in checks:
        v = arm.check(label, statement, lhs)
        result.verdicts.append(v)
        if not holds(v):
            result.summary = f"does not apply: condition {statement.split()[0]} fails"
            return None
    for text, candidate in ROW3_CANDIDATES:
        t = candidate(h, b)
        grad = ca.jacobian(ca.log(t), x).T - ca.vertcat(g2, g3)
        v = arm.check("row3-T33", f"T33 = {text} solves d log T33 = g2 dq2 + g3 dq3", grad)
        if holds(v):
            result.verdicts.append(v)
            return t, text
    result.verdicts.append(v)
    result.summary = (
        "the conditions hold but T33 = exp ∫(g2 dq2 + g3 dq3) has no closed form among the "
        "candidates; T not given"
    )
    return None


def _finish(arm: _Arm, result, T, text, structure, claimed_f=None) -> Classification:
    """Structure verdicts for f = ż(u = 0), D = T M⁻¹, and the spot check."""
    zd = arm_geometry.z_rate(arm.M, arm.q, T, arm.z, arm.u)
    f = ca.substitute(zd, arm.u, ca.DM.zeros(arm.n))
    D = ca.jacobian(zd, arm.u)
    # f_k may depend on z1 … z_{k−1} only
    forbidden = ca.vertcat(*[ca.jacobian(f[k], arm.z[k:]).T for k in range(arm.n)])
    checks = [arm.check("structure", f"structure {structure}", forbidden, with_z=True)]
    if claimed_f is not None:
        closed = f - claimed_f
        checks.append(arm.check("f-closed-form", "f equals its closed form", closed, with_z=True))
    result.verdicts.extend(checks)
    if not all(holds(v) for v in checks):
        result.summary = "does not apply: the structure check fails (see the verdicts)"
        return result
    if claimed_f is None:
        claimed_f = ca.vertcat(
            *[ca.substitute(f[k], arm.z[k:], ca.DM.zeros(arm.n - k)) for k in range(arm.n)]
        )
    result.T, result.f, result.D, result.T_text = T, claimed_f, D, text
    result.A = ca.solve(T, ca.SX.eye(arm.n))  # q̇ = A z, eq. (equ14)
    result.extra["at_q0"] = _at_zero(arm, {"T": T, "A": result.A, "D": D})
    result.spot_check = spot_check(arm, T, claimed_f, D)
    result.applies = result.spot_check["max_relative"] <= NUMERIC_TOL
    result.summary = (
        f"applies: {structure}" if result.applies else "spot check against the dynamics fails"
    )
    return result


def _at_zero(arm: _Arm, matrices: dict) -> dict:
    """The matrices' numbers at q = 0 (rows), an example of what the formulas give."""
    zero = ca.DM.zeros(arm.n)
    return {
        name: np.array(ca.evalf(ca.substitute(m, arm.q, zero))).tolist()
        for name, m in matrices.items()
    }


def spot_check(arm: _Arm, T, f, D) -> dict:
    """ż = Ṫq̇ + T q̈ with q̈ by Newton–Euler against f(q, z) + D u (module doc)."""
    qd = ca.SX.sym("qd_", arm.n)
    funcs = ca.Function(
        "spot",
        [arm.q, qd, arm.z, arm.u],
        [ca.jtimes(T @ qd, arm.q, qd), T, ca.densify(f), ca.densify(D)],
    )
    variable, draw, _ = arm.q_block()
    rng = np.random.default_rng(SPOT_SEED)
    chain, values = arm.chain, arm.model.values
    worst = 0.0
    for _ in range(SPOT_POINTS):
        q = draw(rng, 1).ravel()
        qd_v = rng.uniform(-SPEED, SPEED, arm.n)
        u = rng.uniform(-INPUT, INPUT, arm.n)
        qdd = newton_euler.acceleration(chain, values, q, qd_v, u, STANDARD_GRAVITY)
        tdot_qd, T_v, _, _ = (np.array(x) for x in funcs(q, qd_v, 0, 0))
        z = T_v @ qd_v
        _, _, f_v, D_v = (np.array(x) for x in funcs(q, qd_v, z, u))
        true = tdot_qd.ravel() + T_v @ qdd
        size = np.max(np.abs(tdot_qd.ravel()) + np.abs(T_v @ qdd))
        worst = max(worst, float(np.max(np.abs(true - f_v.ravel() - D_v @ u)) / size))
    return {"points": SPOT_POINTS, "seed": SPOT_SEED, "max_relative": worst}


def _delta_range(arm: _Arm, delta: ca.SX) -> dict:
    """sup |δ| over a grid of q2 in its range (q1 is cyclic)."""
    lo, hi = arm.chain.joints[1].lower, arm.chain.joints[1].upper
    grid = np.linspace(lo, hi, 20001)
    values = np.array(ca.Function("d", [arm.q[1]], [delta]).map(grid.size)(grid)).ravel()
    k = int(np.argmax(np.abs(values)))
    return {"sup_abs": float(abs(values[k])), "at_q2": float(grid[k])}


def _paper_form(arm: _Arm) -> dict:
    """O = [O1..O5] fitted to M and G at three points, and whether M, G are then exactly the
    paper's (equ01) (a verdict): O1 = M11(π/2), O2 = (M11(0) − M11(π))/4, O3 = M22,
    O5 g = G2(0, 0), (O4 + O5) g = G1(0, 0)."""
    m = ca.Function("m", [arm.q], [arm.M_full, arm.model.numeric(arm.model.G)])
    at = lambda q2: [np.array(x) for x in m(ca.DM([0, q2]))]  # noqa: E731
    (M0, G0), (M90, _), (M180, _) = at(0.0), at(np.pi / 2), at(np.pi)
    g = STANDARD_GRAVITY
    O = [M90[0, 0], (M0[0, 0] - M180[0, 0]) / 4, M0[1, 1], (G0[0, 0] - G0[1, 0]) / g, G0[1, 0] / g]
    Od = ca.DM(O)
    mine = ca.vertcat(ca.vec(arm.M_full), arm.model.numeric(arm.model.G))
    paper = ca.vertcat(ca.vec(model.mass_matrix(arm.q[1], Od)), model.gravity(arm.q, Od, g))
    ident = arm.identity(
        "paper-form",
        "M and G are the paper's (equ01) with the fitted O (a planar 2R arm of the paper's form)",
        mine - paper,
    )
    v = judge(ident, POINTS)
    form = {"O": [float(x) for x in O], "holds": holds(v), "verdict": v.as_json()}
    if holds(v):
        form["physical"] = paper_physical(arm.chain)
    return form


def paper_physical(chain: Chain) -> dict:
    """The paper's m1, m2, l1, lc1, lc2, J1, J2 of a two-joint chain of its form, read off
    the joints and bodies at q = 0: l1 the distance between the axes, lc_i the centres of
    mass along the arm, J_i = a·I_i·a (what the toolkit's Rust reader computes; their O is
    checked against the fitted one by tests/test_urdf_cross.py)."""
    frame1 = chain.joints[0].origin
    frame2 = frame1 @ chain.joints[1].origin
    axis = frame1[:3, :3] @ chain.joints[0].axis

    def along(v):
        return v - (v @ axis) * axis

    link1 = along(frame2[:3, 3] - frame1[:3, 3])
    l1 = float(np.linalg.norm(link1))
    frames = (frame1, frame2)
    lc = [
        float(along(f[:3, :3] @ b.com) @ link1 / l1)
        for f, b in zip(frames, chain.bodies, strict=True)
    ]
    J = [
        float(j.axis @ b.inertia @ j.axis) for j, b in zip(chain.joints, chain.bodies, strict=True)
    ]
    masses = [b.mass for b in chain.bodies]
    names = ("m1", "m2", "l1", "lc1", "lc2", "j1", "j2")
    return dict(zip(names, (*masses, l1, *lc, *J), strict=True))


def _text(c: Classification) -> str:
    lines = [f"arm {c.arm}: {len(c.joints)} joints {', '.join(c.kinds)}", f"  {c.summary}"]
    lines.append(f"  cyclic coordinates: {', '.join(f'q{k}' for k in c.cyclic) or 'none'}")
    for v in c.verdicts:
        worst = v.residual["max_relative"]
        lines.append(f"  [{v.verdict}] {v.statement} (max relative {worst:.3g})")
    if c.T_text:
        lines.append("  T = " + "; ".join(", ".join(row) for row in c.T_text))
    if c.obstruction:
        at = ", ".join(f"{k}={x:.6g}" for k, x in c.obstruction["at"].items())
        lines.append(f"  obstruction: W = {c.obstruction['W_there']:.6g} at {at}")
    if c.spot_check:
        lines.append(f"  spot check: max relative {c.spot_check['max_relative']:.3g}")
    return "\n".join(lines) + "\n"


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m elsync_symbolic classify", description=__doc__)
    parser.add_argument("urdf", type=Path, help="the arm's URDF file")
    parser.add_argument("--json", action="store_true", help="print the classification as JSON")
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return 0 if e.code == 0 else 2
    try:
        result = classify(args.urdf)
    except UrdfError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001 - anything else is an internal failure
        print(f"internal error while classifying: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    if args.json:
        sys.stdout.write(json.dumps(result.as_json(), ensure_ascii=False, indent=2) + "\n")
    else:
        sys.stdout.write(_text(result))
    return 0
