"""The size of an expression's terms: a running bound on its rounding error's scale.

term_size(e) is e re-evaluated with every sum and difference replaced by the sum of the
magnitudes of its operands (|a| + |b|), products and quotients by the products and quotients
of magnitudes, and other functions by the magnitude of their value. Where e vanishes by
cancellation of O(1) summands, term_size(e) stays O(1), so a residual of rounding size is
measured against the summands it came from rather than against zero.
"""

from collections.abc import Sequence

import casadi as ca

from .sx_walk import OP_CODES, fold, program_of

_SUMS = {"add", "sub"}


def _op(op: str, args: list[tuple[ca.SX, ca.SX]]) -> tuple[ca.SX, ca.SX]:
    """(value, size) of one instruction from its operands' (value, size)."""
    values = [v for v, _ in args]
    code = OP_CODES[op]
    value = ca.SX.binary(code, *values) if len(values) == 2 else ca.SX.unary(code, values[0])
    if op in _SUMS:
        return value, args[0][1] + args[1][1]
    if op == "mul":
        return value, args[0][1] * args[1][1]
    if op == "div":
        return value, args[0][1] / ca.fabs(args[1][0])
    if op == "neg":
        return value, args[0][1]
    if op == "twice":
        return value, 2 * args[0][1]
    if op == "sq":
        return value, args[0][1] ** 2
    return value, ca.fabs(value)


def term_size(inputs: Sequence[ca.SX], expr: ca.SX) -> ca.SX:
    """Entry-wise term size of `expr` (a column), as SX in the same `inputs`."""
    (entries,) = fold(
        program_of(inputs, [expr]),
        on_input=lambda i, j: (inputs[i][j], ca.fabs(inputs[i][j])),
        on_const=lambda c: (ca.SX(c), ca.SX(abs(c))),
        on_op=_op,
    )
    return ca.vertcat(*(size for _, size in entries))
