"""Walk a CasADi SX Function's algorithm into a small single-assignment program.

CasADi reuses work-vector slots; here every computing instruction k gets its own value
`Value("var", k)`, so a consumer renders it as `w{k}` without caring about slot reuse.
Inputs and constants are not instructions of the program: they become operands
(`Value("input", (input_index, nonzero_index))`, `Value("const", float)`) that consumers
substitute directly. Structural zeros of an output become the constant 0.0, so outputs
are dense. Nothing here knows about Rust.
"""

from dataclasses import dataclass

import casadi as ca

#: CasADi operation code -> our op name, for every operation the walker accepts.
OP_NAMES = {
    getattr(ca, f"OP_{name.upper()}"): name
    for name in (
        "add sub mul div neg exp log pow constpow sqrt sq twice sin cos tan asin acos "
        "atan lt le eq ne not and or floor ceil fmod fabs sign copysign if_else_zero fmin fmax "
        "inv sinh cosh tanh asinh acosh atanh atan2 log1p expm1 hypot"
    ).split()
}

#: our op name -> CasADi operation code.
OP_CODES = {name: code for code, name in OP_NAMES.items()}


class UnsupportedOpError(ValueError):
    """The Function uses a CasADi operation the emitter cannot translate."""

    def __init__(self, function: str, op_code: int):
        names = {getattr(ca, n): n for n in dir(ca) if n.startswith("OP_")}
        self.op_name = names.get(op_code, f"opcode {op_code}")
        super().__init__(
            f"function {function!r}: unsupported CasADi operation {self.op_name} "
            f"(supported: {', '.join(sorted(OP_NAMES.values()))})"
        )


@dataclass(frozen=True)
class Value:
    """An operand: a computed value ("var", instruction index), a function input
    ("input", (input index, nonzero index)) or a constant ("const", float)."""

    kind: str
    ref: object


@dataclass(frozen=True)
class Instr:
    """One computing instruction: `var k = op(args)` (k: its CasADi instruction index
    while walking, its position in the program once walked)."""

    k: int
    op: str
    args: tuple[Value, ...]


@dataclass(frozen=True)
class Program:
    """A Function as straight-line code: `instrs`, then `outputs[i][j]` is the value of
    dense (column-major) entry j of output i."""

    name: str
    instrs: tuple[Instr, ...]
    outputs: tuple[tuple[Value, ...], ...]
    n_in: tuple[int, ...]

    def uses(self) -> set[Value]:
        """Every operand that some instruction or output reads."""
        used = {a for ins in self.instrs for a in ins.args}
        return used | {v for out in self.outputs for v in out}


ZERO = Value("const", 0.0)


def program_of(inputs, outputs, name: str = "expr") -> Program:
    """The program computing the SX `outputs` from the SX symbols `inputs`."""
    return walk(ca.Function(name, list(inputs), list(outputs), {"cse": False}))


def fold(p: Program, on_input, on_const, on_op) -> list[list]:
    """Re-evaluates `p` over another algebra (sympy, SX pairs, floats with error bounds).

    `on_input(input_index, nonzero_index)` and `on_const(float)` make operands,
    `on_op(op_name, operands)` combines them. Returns, per output, its dense entries.
    """
    value: dict[Value, object] = {}

    def get(v: Value):
        if v.kind == "var":
            return value[v]
        return on_input(*v.ref) if v.kind == "input" else on_const(v.ref)

    for ins in p.instrs:
        value[Value("var", ins.k)] = on_op(ins.op, [get(a) for a in ins.args])
    return [[get(v) for v in out] for out in p.outputs]


def walk(f: ca.Function) -> Program:
    """The program of an SX Function; raises UnsupportedOpError for unknown ops."""
    for i in range(f.n_in()):
        if not f.sparsity_in(i).is_dense():
            raise ValueError(f"function {f.name()!r}: input {i} must be dense")
    slot: dict[int, Value] = {}  # CasADi work slot -> the value currently in it
    instrs: list[Instr] = []
    outputs = [[ZERO] * f.sparsity_out(i).numel() for i in range(f.n_out())]
    dense_index = [_dense_positions(f.sparsity_out(i)) for i in range(f.n_out())]
    for k in range(f.n_instructions()):
        op = f.instruction_id(k)
        ins, outs = f.instruction_input(k), f.instruction_output(k)
        if op == ca.OP_INPUT:
            slot[outs[0]] = Value("input", (ins[0], ins[1]))
        elif op == ca.OP_CONST:
            slot[outs[0]] = Value("const", float(f.instruction_constant(k)))
        elif op == ca.OP_OUTPUT:
            outputs[outs[0]][dense_index[outs[0]][outs[1]]] = slot[ins[0]]
        elif op in OP_NAMES:
            args = tuple(slot[a] for a in ins)
            instrs.append(Instr(k, OP_NAMES[op], args))
            slot[outs[0]] = Value("var", k)
        else:
            raise UnsupportedOpError(f.name(), op)
    program = Program(
        f.name(),
        tuple(instrs),
        tuple(map(tuple, outputs)),
        tuple(f.nnz_in(i) for i in range(f.n_in())),
    )
    return _without_dead_code(program)


def _dense_positions(sp: ca.Sparsity) -> list[int]:
    """Column-major dense index of each nonzero of `sp`."""
    rows, cols = sp.get_triplet()
    return [r + c * sp.size1() for r, c in zip(rows, cols, strict=True)]


def _without_dead_code(p: Program) -> Program:
    """Drops instructions whose value nothing reads (CasADi's CSE rarely leaves any) and
    numbers the remaining values 0, 1, 2, ... in program order."""
    live = {v for out in p.outputs for v in out}
    kept = []
    for ins in reversed(p.instrs):
        if Value("var", ins.k) in live:
            kept.append(ins)
            live.update(ins.args)
    number = {Value("var", ins.k): Value("var", n) for n, ins in enumerate(reversed(kept))}

    def renumber(v: Value) -> Value:
        return number.get(v, v)

    instrs = tuple(
        Instr(n, ins.op, tuple(map(renumber, ins.args))) for n, ins in enumerate(reversed(kept))
    )
    outputs = tuple(tuple(map(renumber, out)) for out in p.outputs)
    return Program(p.name, instrs, outputs, p.n_in)
