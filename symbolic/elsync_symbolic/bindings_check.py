"""Verdict row `bindings-model`: every generated Rust model function, called through the
Python bindings (`elsync.model`, the compiled toolkit/src/model/generated.rs), against
CasADi's evaluation of the same SX Function (`emit_functions.SPECS`) at `N_POINTS` seeded
random points.

`check()` returns a verdict dict in the verifier's format (label, statement, verdict,
residual, counterexample, method; `verdict.Verdict(**check())` takes it, and its `as_json`
writes a non-finite error as a string): ``numeric`` when the largest relative error over all
functions and points is at most `TOLERANCE`, else ``fails`` with the worst point.

Relative error at a point: ‖rust − casadi‖∞ / max(‖casadi‖∞, smallest normal float) over
the function's output entries, so an entry near zero is measured against the output's size
and an output that is exactly zero must be matched exactly.

Tolerance 1e-13 (≈ 450 ε): Rust and CasADi run the same operations in the same order on
the same libm, so the error measured here is 0; another platform's libm may round sin/cos
an ulp or two differently, which moves an output by a few ε of its size. A wrong
operation, operand or constant moves it by far more.

The bindings must be installed (`scripts/build-bindings`); without them `check` raises
RuntimeError, so the verifier fails loudly instead of skipping the row.
"""

import math
from types import ModuleType

import numpy as np

from . import model
from .emit_functions import INPUT_LEN, SPECS, Spec, function
from .golden import RANGES, _physical, o_and_g

LABEL = "bindings-model"
#: Points per function (at least 10^4).
N_POINTS = 10_000
SEED = 20261213
#: Largest relative error accepted (module doc).
TOLERANCE = 1e-13
#: Every `EXTREME_EVERY`-th point has angles up to ±`EXTREME_ANGLE` rad (argument reduction).
EXTREME_EVERY = 10
EXTREME_ANGLE = 1e3
#: The first `N_PAPER` points use the paper's robot, the others a random one each.
N_PAPER = 1_000

STATEMENT = (
    "every generated Rust model function (toolkit/src/model/generated.rs), called through the "
    "Python bindings elsync.model, equals CasADi's evaluation of its SX Function "
    f"to relative error ≤ {TOLERANCE:g}"
)


def _robots(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(phys (9, n), O (5, n), g (1, n)): the paper's robot, then golden's random robots."""
    phys = [list(model.PAPER_PHYSICAL) if k < N_PAPER else _physical(rng) for k in range(n)]
    og = [o_and_g(p) for p in phys]
    o = np.array([o for o, _ in og]).T
    g = np.array([[g for _, g in og]])
    return np.array(phys).T, o, g


def _angles(rng: np.random.Generator, rows: int, n: int) -> np.ndarray:
    angles = rng.uniform(-math.pi, math.pi, (rows, n))
    extreme = np.arange(n) % EXTREME_EVERY == 0
    angles[:, extreme] = rng.uniform(-EXTREME_ANGLE, EXTREME_ANGLE, (rows, int(extreme.sum())))
    return angles


def sample(n: int = N_POINTS, seed: int = SEED) -> dict[str, np.ndarray]:
    """Seeded values of every input name, each of shape (length, n)."""
    rng = np.random.default_rng(seed)
    phys, o, g = _robots(rng, n)
    values = {"phys": phys, "o": o, "g": g}
    for name in ("q2", "q"):
        values[name] = _angles(rng, INPUT_LEN[name], n)
    for name, r in RANGES.items():
        values[name] = rng.uniform(-r, r, (INPUT_LEN[name], n))
    return values


def casadi_entries(spec: Spec, values: dict[str, np.ndarray]) -> np.ndarray:
    """CasADi's outputs, shape (n, entries), each row column-major (CasADi's order)."""
    f = function(spec)
    n = values["o"].shape[1]
    rows, cols = f.size_out(0)
    out = np.array(f.map(n)(*(values[name] for name in spec.inputs)))  # (rows, cols * n)
    return out.reshape(rows, n, cols).transpose(1, 2, 0).reshape(n, rows * cols)


def binding_entries(spec: Spec, values: dict[str, np.ndarray], module: ModuleType) -> np.ndarray:
    """The bindings' outputs, shape (n, entries), each row column-major like CasADi's.

    Inputs go in as (n,) for scalars and (n, length) for vectors; matrices come out as
    (n, r, c) with out[k, i, j] = M_ij, so column-major is the transpose of the last two axes.
    """
    args = [values[name][0] if INPUT_LEN[name] == 1 else values[name].T for name in spec.inputs]
    out = np.asarray(getattr(module, spec.name)(*args))
    n = out.shape[0]
    if out.ndim == 3:
        out = out.transpose(0, 2, 1)
    return out.reshape(n, -1)


def relative_errors(rust: np.ndarray, casadi: np.ndarray) -> np.ndarray:
    """Per point ‖rust − casadi‖∞ / max(‖casadi‖∞, tiny); non-finite counts as infinite."""
    size = np.maximum(np.abs(casadi).max(axis=1), np.finfo(float).tiny)
    with np.errstate(invalid="ignore"):
        rel = np.abs(rust - casadi).max(axis=1) / size
    return np.where(np.isfinite(rel), rel, np.inf)


def _point(spec: Spec, values: dict[str, np.ndarray], k: int) -> dict[str, float]:
    point = {}
    for name in spec.inputs:
        column = values[name][:, k]
        labels = [name] if len(column) == 1 else [f"{name}{i + 1}" for i in range(len(column))]
        point.update({label: float(v) for label, v in zip(labels, column, strict=True)})
    return point


def _bindings() -> ModuleType:
    try:
        import elsync.model
    except ImportError as e:
        raise RuntimeError(
            f"the elsync Python bindings are not installed ({e}); run scripts/build-bindings"
        ) from e
    return elsync.model


def check(module: ModuleType | None = None, n: int = N_POINTS) -> dict:
    """The verdict dict of this row (module doc); `module` defaults to `elsync.model`."""
    module = module or _bindings()
    values = sample(n)
    worst = (-1.0, None, 0, None, None)  # (error, spec, point, rust row, casadi row)
    for spec in SPECS:
        casadi = casadi_entries(spec, values)
        rust = binding_entries(spec, values, module)
        rel = relative_errors(rust, casadi)
        k = int(np.argmax(rel))
        if rel[k] > worst[0]:
            worst = (float(rel[k]), spec, k, rust[k], casadi[k])
    error, spec, k, rust_row, casadi_row = worst
    counterexample = None
    if error > TOLERANCE:
        counterexample = {
            "point": _point(spec, values, k),
            "lhs": [float(x) for x in rust_row],
            "rhs": [float(x) for x in casadi_row],
            "lhs_minus_rhs": [float(x) for x in rust_row - casadi_row],
            "relative": error,
        }
    return {
        "label": LABEL,
        "statement": STATEMENT,
        "verdict": "fails" if counterexample else "numeric",
        "residual": {
            "expression": "max over the functions of ‖elsync.model.f(x) − casadi f(x)‖∞ "
            + "/ ‖casadi f(x)‖∞"
            + (f" (worst: {spec.name})" if counterexample else ""),
            "max_relative": error,
        },
        "counterexample": counterexample,
        "method": (
            f"{len(SPECS)} functions, each at {n} seeded points (seed {SEED}): the paper's robot "
            f"for the first {N_PAPER}, then random physical robots (golden's ranges); angles "
            f"uniform in [−π, π], every {EXTREME_EVERY}th point in [−{EXTREME_ANGLE:g}, "
            f"{EXTREME_ANGLE:g}] rad; q̇, q̈, τ, z uniform in ±{RANGES['qd']:g}, "
            f"±{RANGES['qdd']:g}, ±{RANGES['tau']:g}, ±{RANGES['z']:g}; relative error per "
            f"point ‖rust − casadi‖∞ / ‖casadi‖∞, tolerance {TOLERANCE:g}."
        ),
    }
