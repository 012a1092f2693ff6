"""First-order running error analysis of a walked SX program (Wilkinson's method).

Evaluating the program in floating point, each value v also gets a bound e(v) on its
rounding error in units of the unit roundoff ε: inputs and constants are exact (e = 0);
an operation y = op(a, b) adds its own rounding |y| to the propagated errors,
    e(y) = |∂op/∂a| e(a) + |∂op/∂b| e(b) + |y|,
so e(y) ≥ |y|, and e measures the size of the terms a result is made of, weighted by how
strongly the result depends on them: a sum that cancels keeps the size of its addends,
sin(1000 + q2) carries the rounding of its argument, |cos| times ulp(1000). Discrete ops
(comparisons, floor, sign, ...) contribute their own value only. Libm functions round
within an ulp or two, not ε, which is why the consumer's tolerance is a multiple of ε·e.
"""

import numpy as np

from .sx_walk import Program, fold


def _zero(*args):
    return (0.0,) * len(args)


#: op name -> (value, partial derivatives with respect to each argument).
OPS = {
    "add": (np.add, lambda a, b: (1.0, 1.0)),
    "sub": (np.subtract, lambda a, b: (1.0, -1.0)),
    "mul": (np.multiply, lambda a, b: (b, a)),
    "div": (np.divide, lambda a, b: (1.0 / b, -a / (b * b))),
    "neg": (np.negative, lambda a: (-1.0,)),
    "sq": (np.square, lambda a: (2.0 * a,)),
    "twice": (lambda a: 2.0 * a, lambda a: (2.0,)),
    "inv": (lambda a: 1.0 / a, lambda a: (-1.0 / (a * a),)),
    "fmod": (np.fmod, lambda a, b: (1.0, -np.trunc(a / b))),
    "lt": (lambda a, b: float(a < b), _zero),
    "le": (lambda a, b: float(a <= b), _zero),
    "eq": (lambda a, b: float(a == b), _zero),
    "ne": (lambda a, b: float(a != b), _zero),
    "not": (lambda a: float(a == 0), _zero),
    "and": (lambda a, b: float(a != 0 and b != 0), _zero),
    "or": (lambda a, b: float(a != 0 or b != 0), _zero),
    "if_else_zero": (lambda c, x: 0.0 if c == 0 else x, lambda c, x: (0.0, float(c != 0))),
    "sign": (np.sign, _zero),
    "floor": (np.floor, _zero),
    "ceil": (np.ceil, _zero),
    "fabs": (np.fabs, lambda a: (1.0,)),
    "copysign": (np.copysign, lambda a, b: (1.0, 0.0)),
    "fmin": (np.fmin, lambda a, b: (float(a <= b), float(b < a))),
    "fmax": (np.fmax, lambda a, b: (float(a >= b), float(b > a))),
    "exp": (np.exp, lambda a: (np.exp(a),)),
    "expm1": (np.expm1, lambda a: (np.exp(a),)),
    "log": (np.log, lambda a: (1.0 / a,)),
    "log1p": (np.log1p, lambda a: (1.0 / (1.0 + a),)),
    "sqrt": (np.sqrt, lambda a: (0.5 / np.sqrt(a),)),
    "sin": (np.sin, lambda a: (np.cos(a),)),
    "cos": (np.cos, lambda a: (np.sin(a),)),
    "tan": (np.tan, lambda a: (1.0 + np.tan(a) ** 2,)),
    "asin": (np.arcsin, lambda a: (1.0 / np.sqrt(1.0 - a * a),)),
    "acos": (np.arccos, lambda a: (1.0 / np.sqrt(1.0 - a * a),)),
    "atan": (np.arctan, lambda a: (1.0 / (1.0 + a * a),)),
    "sinh": (np.sinh, lambda a: (np.cosh(a),)),
    "cosh": (np.cosh, lambda a: (np.sinh(a),)),
    "tanh": (np.tanh, lambda a: (1.0 - np.tanh(a) ** 2,)),
    "asinh": (np.arcsinh, lambda a: (1.0 / np.sqrt(a * a + 1.0),)),
    "acosh": (np.arccosh, lambda a: (1.0 / np.sqrt(a * a - 1.0),)),
    "atanh": (np.arctanh, lambda a: (1.0 / (1.0 - a * a),)),
    "pow": (np.power, lambda a, b: (b * np.power(a, b - 1.0), np.power(a, b) * np.log(a))),
    "constpow": (np.power, lambda a, b: (b * np.power(a, b - 1.0), 0.0)),
    "atan2": (np.arctan2, lambda a, b: (b / (a * a + b * b), -a / (a * a + b * b))),
    "hypot": (np.hypot, lambda a, b: (a / np.hypot(a, b), b / np.hypot(a, b))),
}


def evaluate(p: Program, inputs: list[list[float]]) -> tuple[list[float], list[float]]:
    """(values, e) of the first output of `p` at `inputs`, in numpy floating point
    (close to, not bit-identical with, CasADi)."""

    def on_op(op: str, args: list[tuple[float, float]]) -> tuple[float, float]:
        f, partials = OPS[op]
        xs = [x for x, _ in args]
        y = float(f(*xs))
        propagated = sum(
            abs(float(d)) * e for d, (_, e) in zip(partials(*xs), args, strict=True) if e > 0.0
        )
        return y, propagated + abs(y)

    with np.errstate(all="ignore"):
        out = fold(p, lambda i, j: (inputs[i][j], 0.0), lambda c: (c, 0.0), on_op)[0]
    return [y for y, _ in out], [e for _, e in out]
