"""The remark's bound (equ-002) on sup δ, δ(q2) of eq. (equ2a-1).

sup δ and k_m = min_q2 λ_min(M(q2)) are computed for a given robot on the 2π-periodic q2 by a
dense grid (`GRID` points on [−π, π)) and golden-section refinement of the best grid cell
(`REFINE` iterations, so the argument is located to ~1e-16 of the cell width).
"""

# ruff: noqa: E741 - `O` is the paper's name for the inertial parameter vector.
import casadi as ca
import numpy as np

from . import model
from .domains import box, domain, names, o_block
from .verdict import NUMERIC_TOL, Identity, Verdict, counterexample

GRID = 100_001
REFINE = 80
_GOLD = (np.sqrt(5) - 1) / 2


def _functions():
    q2, O = ca.SX.sym("q2"), ca.SX.sym("O", 5)
    M = model.mass_matrix(q2, O)
    trace, det = M[0, 0] + M[1, 1], model.mass_det(q2, O)
    lam_min = (trace - ca.sqrt(trace**2 - 4 * det)) / 2
    delta = ca.Function("delta", [q2, O], [model.delta(q2, O)])
    lam = ca.Function("lam_min", [q2, O], [lam_min])
    return delta, lam


def _maximise(fun, O: np.ndarray) -> tuple[float, float]:
    """(argmax, max) over q2 of a scalar Function fun(q2, O), grid + golden section."""
    grid = np.linspace(-np.pi, np.pi, GRID, endpoint=False)
    values = np.array(fun.map(GRID)(grid[None, :], np.tile(O[:, None], GRID))).ravel()
    k = int(np.argmax(values))
    step = grid[1] - grid[0]
    lo, hi = grid[k] - step, grid[k] + step

    def value(x: float) -> float:
        return float(fun(x, O))

    for _ in range(REFINE):
        a, b = hi - _GOLD * (hi - lo), lo + _GOLD * (hi - lo)
        if value(a) >= value(b):
            hi = b
        else:
            lo = a
    x = 0.5 * (lo + hi)
    best = max((value(x), x), (values[k], grid[k]))
    return best[1], best[0]


def _paper_o() -> np.ndarray:
    phys = ca.SX.sym("phys", 9)
    f = ca.Function("O", [phys], [model.o_from_physical(phys)])
    return np.array(f(np.array(model.PAPER_PHYSICAL))).ravel()


def _printed(O, k_m):
    """δ̄ of (equ-002) as printed: O2/sqrt(k_m) (O1 − 2O2)^(2/3)."""
    return O[1] / np.sqrt(k_m) * (O[0] - 2 * O[1]) ** (2 / 3)


def _reciprocal(O, k_m):
    """The reading with the exponent moved to the denominator: O2/(sqrt(k_m)(O1 − 2O2)^(3/2))."""
    return O[1] / (np.sqrt(k_m) * (O[0] - 2 * O[1]) ** 1.5)


def _claim(label, statement, formula, text, equality):
    delta, lam = _functions()
    O = _paper_o()
    q_star, sup = _maximise(delta, O)
    _, neg_k = _maximise(_negated(lam), O)
    k_m = -neg_k
    bound = formula(O, k_m)
    gap = abs(sup - bound) if equality else max(sup - bound, 0.0)
    rel = gap / max(abs(sup), abs(bound))
    point = {f"O{i + 1}": float(o) for i, o in enumerate(O)}
    point.update(q2=float(q_star), k_m=float(k_m))
    method = (
        f"paper's robot; sup δ by a {GRID}-point grid on [−π, π) plus {REFINE} golden-section "
        "steps; k_m = min_q2 λ_min(M(q2)) likewise; relative gap in `residual`"
    )
    verdict = "fails" if rel > NUMERIC_TOL else "numeric"
    return Verdict(
        label=label,
        statement=statement,
        verdict=verdict,
        residual={"expression": f"sup_q2 δ(q2) − {text}", "max_relative": float(rel)},
        counterexample=counterexample(point, [sup], [bound], rel) if verdict == "fails" else None,
        method=method,
    )


def _negated(fun: ca.Function) -> ca.Function:
    q2, O = ca.SX.sym("q2"), ca.SX.sym("O", 5)
    return ca.Function("neg", [q2, O], [-fun(q2, O)])


def equ_002() -> Verdict:
    return _claim(
        "equ-002",
        "for the paper's robot, sup_t δ(q2(t)) = δ̄ = O2/sqrt(k_m) (O1 − 2O2)^(2/3) "
        "(as printed; k_m = min λ_min(M))",
        _printed,
        "O2 (O1 − 2O2)^(2/3)/sqrt(k_m)",
        equality=True,
    )


def equ_002_reciprocal() -> Verdict:
    return _claim(
        "equ-002.reciprocal",
        "reading with the exponent in the denominator: sup δ ≤ O2/(sqrt(k_m) (O1 − 2O2)^(3/2)) "
        "for the paper's robot",
        _reciprocal,
        "O2/(sqrt(k_m) (O1 − 2O2)^(3/2))",
        equality=False,
    )


def equ_002_corrected() -> Identity:
    """A valid bound: |δ| ≤ O2/((O1 − 2O2)^(3/2) sqrt(min|M|)), from |sin q2| ≤ 1,
    M11 ≥ O1 − 2O2 and |M| ≥ O1O3 − O3² − O2² (remark-inf-M11)."""
    q2, O = ca.SX.sym("q2"), ca.SX.sym("O", 5)
    min_det = O[0] * O[2] - O[2] ** 2 - O[1] ** 2
    return Identity(
        "equ-002.corrected",
        "corrected bound: |δ(q2)| ≤ O2/((O1 − 2O2)^(3/2) sqrt(O1O3 − O3² − O2²)) for every q2 "
        "(so sup δ is at most that), from |sin q2| ≤ 1, M11 ≥ O1 − 2O2, |M| ≥ min|M|",
        ca.fabs(model.delta(q2, O)),
        O[1] / ((O[0] - 2 * O[1]) ** 1.5 * ca.sqrt(min_det)),
        domain([o_block(O), box(q2, names("q", 1, 2), -np.pi, np.pi, "q2")]),
        at_most=True,
    )
