"""CasADi SX → sympy, by walking an SX Function's algorithm, and bounded-time simplification.

CasADi's own `simplify` does not expand polynomials or trigonometric functions, so it rarely
reduces a model identity to zero; sympy is the second opinion. Every sympy step runs under a
wall-clock bound (`bounded`), so a hard expression costs at most that bound.
"""

import signal
from collections.abc import Callable, Sequence
from contextlib import contextmanager

import casadi as ca
import sympy as sp

from .sx_walk import fold, program_of

_UNARY: dict[str, Callable[[sp.Expr], sp.Expr]] = {
    "neg": lambda a: -a,
    "sq": lambda a: a**2,
    "twice": lambda a: 2 * a,
    "inv": lambda a: 1 / a,
    "sqrt": sp.sqrt,
    "sin": sp.sin,
    "cos": sp.cos,
    "tan": sp.tan,
    "exp": sp.exp,
    "log": sp.log,
    "fabs": sp.Abs,
    "asin": sp.asin,
    "acos": sp.acos,
    "atan": sp.atan,
    "sinh": sp.sinh,
    "cosh": sp.cosh,
    "tanh": sp.tanh,
    "sign": sp.sign,
}
_BINARY: dict[str, Callable[[sp.Expr, sp.Expr], sp.Expr]] = {
    "add": lambda a, b: a + b,
    "sub": lambda a, b: a - b,
    "mul": lambda a, b: a * b,
    "div": lambda a, b: a / b,
    "pow": lambda a, b: a**b,
    "constpow": lambda a, b: a**b,
    "atan2": sp.atan2,
}


class UnsupportedOperation(ValueError):
    """An SX instruction whose operation code has no sympy counterpart here."""

    def __init__(self, op: str):
        super().__init__(f"CasADi operation {op} has no sympy translation")
        self.op = op


def _constant(value: float) -> sp.Expr:
    """Exact rational for binary-exact small constants (2, 0.5, ...), else a Float."""
    if value == int(value) and abs(value) < 2**53:
        return sp.Integer(int(value))
    rational = sp.Rational(value)
    return rational if rational.q <= 1024 else sp.Float(value, 17)


def _op(op: str, args: list[sp.Expr]) -> sp.Expr:
    if len(args) == 1 and op in _UNARY:
        return _UNARY[op](args[0])
    if len(args) == 2 and op in _BINARY:
        return _BINARY[op](*args)
    raise UnsupportedOperation(op)


def sx_to_sympy(
    inputs: Sequence[ca.SX], outputs: Sequence[ca.SX], names: Sequence[Sequence[sp.Symbol]]
) -> list[list[sp.Expr]]:
    """Translate `outputs` (functions of the SX `inputs`) into sympy.

    `names[i][j]` is the sympy symbol of nonzero j of input i. Returns, per output, the list
    of its entries (densified, column-major).
    """
    return fold(program_of(inputs, outputs), lambda i, j: names[i][j], _constant, _op)


class SimplificationTimeout(Exception):
    """A sympy step exceeded its wall-clock bound."""


@contextmanager
def bounded(seconds: float):
    """Raise `SimplificationTimeout` inside the block after `seconds` of wall-clock time.

    Uses SIGALRM, so it must run in the main thread (as the CLI and pytest do).
    """

    def _expire(_signum, _frame):
        raise SimplificationTimeout

    previous = signal.signal(signal.SIGALRM, _expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _positive_factors(radicand: sp.Expr) -> list[tuple[sp.Expr, int]] | None:
    """Irreducible factors (with multiplicity) of a rational radicand, signs normalised so
    that the constant is positive; None if that is impossible."""
    numerator, denominator = sp.fraction(sp.together(radicand))
    factors = []
    coefficient = sp.Integer(1)
    for part, sign in ((numerator, 1), (denominator, -1)):
        c, items = sp.factor_list(sp.expand(part))
        coefficient *= c**sign
        factors += [(f, k * sign) for f, k in items]
    if coefficient < 0:
        odd = next((i for i, (_, k) in enumerate(factors) if k % 2), None)
        if odd is None:
            return None
        f, k = factors[odd]
        factors[odd] = (-f, k)
        coefficient = -coefficient
    return [(coefficient, 1)] + factors if coefficient != 1 else factors


def _algebraic_zero(expr: sp.Expr) -> bool:
    """True if `expr` vanishes as an algebraic function of its angles' sines and cosines and
    of its square roots.

    Sum-of-angle terms are expanded; sin a, cos a become symbols s, c; each sqrt(X) (also
    inside X**(k/2)) is split over the irreducible factors f of the rational X, assuming each
    factor positive (on this model's domains they are M11, |M| and positive constants; the
    numeric sample confirms every proven identity), and sqrt(f) becomes a symbol r. The
    numerator of the resulting rational function must lie in the ideal of
    {s² + c² − 1, r² − f}, checked by reduction modulo its Groebner basis.
    """
    expanded = sp.expand_trig(expr)
    angles = sorted({a.args[0] for a in expanded.atoms(sp.sin, sp.cos)}, key=sp.default_sort_key)
    relations = []
    replace = {}
    for a in angles:
        s, c = sp.Dummy("s"), sp.Dummy("c")
        replace[sp.sin(a)], replace[sp.cos(a)] = s, c
        relations.append(s**2 + c**2 - 1)
    roots: dict[sp.Expr, sp.Dummy] = {}

    def root(f: sp.Expr) -> sp.Dummy:
        if f not in roots:
            roots[f] = sp.Dummy("r")
            relations.append(roots[f] ** 2 - f)
        return roots[f]

    def is_half_power(e):
        return e.is_Pow and e.exp.is_Rational and e.exp.q == 2

    def split(e):
        factors = _positive_factors(e.base)
        if factors is None:
            raise sp.PolynomialError("negative radicand")
        return sp.Mul(*(root(f) ** (k * e.exp.p) for f, k in factors))

    algebraic = expanded.xreplace(replace).replace(is_half_power, split)
    numerator, _ = sp.fraction(sp.together(algebraic))
    numerator = sp.expand(numerator)
    if numerator == 0:
        return True
    if not relations:
        return False
    symbols = numerator.free_symbols.union(*(r.free_symbols for r in relations))
    basis = sp.groebner(relations, *sorted(symbols, key=str), order="grevlex")
    _, remainder = basis.reduce(numerator)
    return sp.expand(remainder) == 0


#: sympy's general `simplify` is tried only on residuals of at most this many operations
#: (a size rule rather than a timeout, so the chosen form does not depend on machine speed).
SIMPLIFY_MAX_OPS = 150


def _numerator(e: sp.Expr) -> sp.Expr:
    """0 if the numerator of expand_trig(e) over a common denominator expands to 0, else e."""
    numerator, _ = sp.fraction(sp.together(sp.expand_trig(e)))
    return sp.Integer(0) if sp.expand(numerator) == 0 else e


def _small_simplify(e: sp.Expr) -> sp.Expr:
    return sp.simplify(e) if sp.count_ops(e) <= SIMPLIFY_MAX_OPS else e


def _strategies() -> list[tuple[str, Callable[[sp.Expr], sp.Expr]]]:
    """Simplification strategies tried in order; each returns an expression (0 when proven)."""
    return [
        ("sympy expand_trig + together (numerator expands to 0)", _numerator),
        (
            "sympy reduction modulo sin²+cos²=1 and r²=f for each sqrt(f) over positive factors f",
            lambda e: sp.Integer(0) if _algebraic_zero(e) else e,
        ),
        ("sympy cancel(expand_trig)", lambda e: sp.cancel(sp.expand_trig(e))),
        ("sympy simplify", _small_simplify),
    ]


def simplify_to_zero(expr: sp.Expr, seconds: float) -> tuple[str | None, sp.Expr]:
    """Try to prove `expr` ≡ 0 within `seconds` per strategy.

    Returns (name of the strategy that proved it, 0) or (None, the shortest form seen).
    """
    best = expr
    for name, strategy in _strategies():
        try:
            with bounded(seconds):
                candidate = strategy(expr)
        except (SimplificationTimeout, sp.PolynomialError):
            continue
        if candidate == 0:
            return name, sp.Integer(0)
        if sp.count_ops(candidate) < sp.count_ops(best):
            best = candidate
    return None, best
