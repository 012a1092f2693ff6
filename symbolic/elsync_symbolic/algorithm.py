"""Walking a CasADi SX Function's algorithm instruction by instruction.

OP_INPUT's input is [input index, nonzero index]; OP_OUTPUT's output is [output index,
nonzero index]; every other instruction reads and writes work-vector slots.
"""

from collections.abc import Callable, Sequence
from typing import Any

import casadi as ca


def walk(
    inputs: Sequence[ca.SX],
    outputs: Sequence[ca.SX],
    on_input: Callable[[int, int], Any],
    on_const: Callable[[float], Any],
    on_op: Callable[[int, list[Any]], Any],
) -> list[list[Any]]:
    """Re-evaluate `outputs` over another algebra (sympy, or SX pairs, ...).

    Returns, per output, the list of its entries (densified, column-major).
    """
    dense = [ca.densify(o) for o in outputs]
    f = ca.Function("walk", list(inputs), dense, {"cse": False})
    work: dict[int, Any] = {}
    result: list[list[Any]] = [[on_const(0.0)] * o.nnz() for o in dense]
    for k in range(f.n_instructions()):
        op = f.instruction_id(k)
        ins = f.instruction_input(k)
        outs = f.instruction_output(k)
        if op == ca.OP_INPUT:
            work[outs[0]] = on_input(ins[0], ins[1])
        elif op == ca.OP_OUTPUT:
            result[outs[0]][outs[1]] = work[ins[0]]
        elif op == ca.OP_CONST:
            work[outs[0]] = on_const(f.instruction_constant(k))
        else:
            work[outs[0]] = on_op(op, [work[i] for i in ins])
    return result
