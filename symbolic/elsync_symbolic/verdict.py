"""Verdicts and the machinery that decides one for a claimed identity lhs ≡ rhs.

A verdict is exactly one of
- ``exact``: lhs − rhs simplifies to zero (CasADi's `simplify` first, then sympy);
- ``numeric``: not proven, but the relative residual (below) is ≤ `NUMERIC_TOL` at every one of
  `N_POINTS` seeded random points of the check's stated domain;
- ``fails``: the relative residual exceeds `NUMERIC_TOL` somewhere; the verdict then carries the
  residual expression and the worst sampled point.

Every identity is evaluated numerically whatever its verdict, so an ``exact`` verdict is also
confirmed on the domain (a simplification under sympy assumptions that the domain violates can
therefore never produce ``exact``).

Relative residual at a point: ‖lhs − rhs‖∞ / size, where the size of the terms is the largest
entry of `term_size` of either side: each side re-evaluated with every sum and difference
replaced by the sum of magnitudes (so ≥ |side|, and O(summands) where a side cancels to zero).
"""

from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import sympy as sp

from .sympy_bridge import UnsupportedOperation, simplify_to_zero, sx_to_sympy
from .term_size import term_size

#: Relative residual at or below which a sampled identity counts as holding.
NUMERIC_TOL = 1e-10
#: Number of seeded random points per numeric check (at least 10^4).
N_POINTS = 10_000
#: Seed of numpy's default_rng for every check's sample.
SEED = 20170101
#: Wall-clock bound in seconds for each sympy strategy on each residual component.
SYMPY_SECONDS = 4.0
#: Residual expressions longer than this are shortened in the verdict.
MAX_EXPRESSION_CHARS = 400

VERDICTS = ("exact", "numeric", "fails")


@dataclass(frozen=True)
class Verdict:
    """One claim's verdict, as written to verdicts.json."""

    label: str
    statement: str
    verdict: str
    residual: dict
    counterexample: dict | None
    method: str

    def as_json(self) -> dict:
        """Plain JSON data; a non-finite float (a singular sample) becomes the string
        "inf"/"-inf"/"nan", so the file stays valid JSON."""
        return _finite(
            {
                "label": self.label,
                "statement": self.statement,
                "verdict": self.verdict,
                "residual": self.residual,
                "counterexample": self.counterexample,
                "method": self.method,
            }
        )


def _finite(data):
    if isinstance(data, dict):
        return {k: _finite(v) for k, v in data.items()}
    if isinstance(data, list):
        return [_finite(v) for v in data]
    if isinstance(data, float) and not np.isfinite(data):
        return str(data)
    return data


@dataclass(frozen=True)
class Variable:
    """A block of scalar symbols, its sympy names, and how to sample it."""

    sx: ca.SX
    names: tuple[str, ...]
    positive: bool = False


@dataclass(frozen=True)
class Domain:
    """Where a claim is sampled: variables and a sampler (rng, n) -> one (size, n) array each."""

    variables: tuple[Variable, ...]
    draw: Callable[[np.random.Generator, int], list[np.ndarray]]
    text: str


@dataclass(frozen=True)
class Identity:
    """A claimed identity lhs ≡ rhs (SX column vectors of equal size) on a domain.

    With `at_most`, the claim is the bound lhs ≤ rhs instead (componentwise); only its
    violation max(0, lhs − rhs) counts, and it can be ``numeric`` or ``fails`` but never
    ``exact``. With `prove` False no symbolic proof is attempted (e.g. for a quadrature,
    which is exact only to rounding).
    """

    label: str
    statement: str
    lhs: ca.SX
    rhs: ca.SX
    domain: Domain
    note: str = field(default="")
    at_most: bool = False
    prove: bool = True


def shorten(text: str) -> str:
    if len(text) <= MAX_EXPRESSION_CHARS:
        return text
    half = MAX_EXPRESSION_CHARS // 2
    return f"{text[:half]} … [{len(text)} chars] … {text[-half:]}"


def _sample(identity: Identity, n: int):
    """Seeded sample of the domain; both sides and the size of the terms evaluated there
    (vectorised with map). Returns (values, lhs, rhs, size), arrays of shape (entries, n)
    except size, of shape (n,)."""
    rng = np.random.default_rng(SEED)
    values = identity.domain.draw(rng, n)
    symbols = [v.sx for v in identity.domain.variables]
    lhs, rhs = ca.densify(identity.lhs), ca.densify(identity.rhs)
    sizes = ca.vertcat(term_size(symbols, lhs), term_size(symbols, rhs))
    f = ca.Function("sides", symbols, [lhs, rhs, ca.mmax(sizes)])
    lhs_n, rhs_n, size_n = (np.array(x) for x in f.map(n)(*values))
    return values, lhs_n, rhs_n, size_n.ravel()


def relative_residuals(
    lhs: np.ndarray, rhs: np.ndarray, size: np.ndarray, at_most: bool = False
) -> np.ndarray:
    """Per-point relative residual (module doc); a non-finite value counts as infinite."""
    gap = np.maximum(lhs - rhs, 0.0) if at_most else np.abs(lhs - rhs)
    absolute = gap.max(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(absolute == 0, 0.0, absolute / size)
    return np.where(np.isfinite(rel), rel, np.inf)


def _point(domain: Domain, values: list[np.ndarray], k: int) -> dict[str, float]:
    point = {}
    for var, block in zip(domain.variables, values, strict=True):
        for j, name in enumerate(var.names):
            point[name] = float(block[j, k])
    return point


def _sympy_residual(identity: Identity) -> list[sp.Expr]:
    variables = identity.domain.variables
    names = [
        [sp.Symbol(n, positive=True) if v.positive else sp.Symbol(n, real=True) for n in v.names]
        for v in variables
    ]
    residual = ca.densify(identity.lhs - identity.rhs)
    (components,) = sx_to_sympy([v.sx for v in variables], [residual], names)
    return components


def _prove_zero(identity: Identity) -> tuple[str | None, list[sp.Expr] | None]:
    """(method that proved lhs − rhs ≡ 0, None) or (None, best sympy forms, or None)."""
    residual = ca.simplify(identity.lhs - identity.rhs)
    if all(ca.is_equal(residual[i], 0) for i in range(residual.numel())):
        return "CasADi simplify", None
    try:
        components = _sympy_residual(identity)
    except UnsupportedOperation:
        return None, None
    methods, forms = [], []
    for component in components:
        method, form = simplify_to_zero(component, SYMPY_SECONDS)
        methods.append(method)
        forms.append(form)
    if all(m is not None for m in methods):
        return " + ".join(sorted(set(methods))), None
    return None, forms


def _expression_text(forms: list[sp.Expr] | None, identity: Identity) -> str:
    if forms is None:
        return shorten(str(ca.simplify(identity.lhs - identity.rhs)))
    text = str(forms[0]) if len(forms) == 1 else "[" + ", ".join(str(f) for f in forms) + "]"
    return shorten(text)


def judge(identity: Identity, n: int = N_POINTS) -> Verdict:
    """Decide the verdict of one identity (module doc)."""
    values, lhs, rhs, size = _sample(identity, n)
    rel = relative_residuals(lhs, rhs, size, identity.at_most)
    worst = int(np.argmax(rel))
    sampled = (
        f"sampled at {n} seeded points (seed {SEED}; max relative residual in `residual`) of "
        f"{identity.domain.text}"
    )
    symbolic = identity.prove and not identity.at_most
    method, forms = _prove_zero(identity) if symbolic else (None, None)
    if rel[worst] > NUMERIC_TOL:
        if method is not None:
            sampled += f" (sympy's {method} gives 0 only under assumptions the domain violates)"
        verdict, expression = "fails", _expression_text(forms, identity)
        example = counterexample(
            _point(identity.domain, values, worst), lhs[:, worst], rhs[:, worst], rel[worst]
        )
        how = f"{sampled}."
    else:
        verdict, expression, how = _holding(identity, method, forms, sampled)
        example = None
    return Verdict(
        label=identity.label,
        statement=identity.statement,
        verdict=verdict,
        residual={"expression": expression, "max_relative": float(rel[worst])},
        counterexample=example,
        method=how + (f" {identity.note}" if identity.note else ""),
    )


def _holding(identity: Identity, method, forms, sampled: str) -> tuple[str, str, str]:
    """(verdict, residual expression, method text) of a claim that passed its sample."""
    if method is not None:
        return "exact", "0", f"lhs − rhs ≡ 0 by {method}; also {sampled}."
    if identity.at_most:
        return (
            "numeric",
            "(sampled only)",
            f"bound lhs ≤ rhs, violation max(0, lhs − rhs); {sampled}.",
        )
    if not identity.prove:
        return "numeric", "(sampled only)", f"no symbolic proof attempted; {sampled}."
    text = f"not simplified to 0 in the time bound; {sampled}."
    return "numeric", _expression_text(forms, identity), text


def counterexample(point: dict[str, float], lhs, rhs, relative: float) -> dict:
    """The worst point of a failing check, both sides there, and the relative residual."""
    lhs, rhs = np.atleast_1d(lhs), np.atleast_1d(rhs)
    return {
        "point": point,
        "lhs": [float(x) for x in lhs],
        "rhs": [float(x) for x in rhs],
        "lhs_minus_rhs": [float(x) for x in lhs - rhs],
        "relative": float(relative),
    }
