"""Render a walked SX program (see `sx_walk`) as a safe, pure Rust function.

Every op is translated to the Rust expression that computes what CasADi's own numeric
evaluation computes (casadi/core/calculus.hpp), operand for operand:
sign(0) = 0 (and sign keeps -0.0 and NaN), comparisons and logic give 1.0 / 0.0 with
"true" meaning "!= 0" as in C, if_else_zero(c, x) = (c == 0 ? 0 : x), fmod is C's fmod
(Rust's `%` on f64), pow and constpow are C's pow (`powf`), fmin/fmax are C's (NaN-ignoring,
as Rust's `min`/`max`). Functions Rust takes from the platform libm (sin, exp, pow, atan2,
hypot, log1p, ...) give the same bits as CasADi; asinh, acosh and atanh are computed by
Rust's std in its own way and agree to a few ulps.
"""

import subprocess
from dataclasses import dataclass

from .sx_walk import Instr, Program, Value

#: op name -> Rust template over operands {0}, {1}; "R" marks a method receiver slot.
RUST_OPS: dict[str, str] = {
    "assign": "{0}",
    "add": "{0} + {1}",
    "sub": "{0} - {1}",
    "mul": "{0} * {1}",
    "div": "{0} / {1}",
    "neg": "-{0}",
    "sq": "{0} * {0}",
    "twice": "2.0 * {0}",
    "inv": "1.0 / {0}",
    "fmod": "{0} % {1}",
    "lt": "if {0} < {1} {{ 1.0 }} else {{ 0.0 }}",
    "le": "if {0} <= {1} {{ 1.0 }} else {{ 0.0 }}",
    "eq": "if {0} == {1} {{ 1.0 }} else {{ 0.0 }}",
    "ne": "if {0} != {1} {{ 1.0 }} else {{ 0.0 }}",
    "not": "if {0} == 0.0 {{ 1.0 }} else {{ 0.0 }}",
    "and": "if {0} != 0.0 && {1} != 0.0 {{ 1.0 }} else {{ 0.0 }}",
    "or": "if {0} != 0.0 || {1} != 0.0 {{ 1.0 }} else {{ 0.0 }}",
    "if_else_zero": "if {0} == 0.0 {{ 0.0 }} else {{ {1} }}",
    "sign": "if {0} < 0.0 {{ -1.0 }} else if {0} > 0.0 {{ 1.0 }} else {{ {0} }}",
    "exp": "R{0}.exp()",
    "log": "R{0}.ln()",
    "sqrt": "R{0}.sqrt()",
    "sin": "R{0}.sin()",
    "cos": "R{0}.cos()",
    "tan": "R{0}.tan()",
    "asin": "R{0}.asin()",
    "acos": "R{0}.acos()",
    "atan": "R{0}.atan()",
    "sinh": "R{0}.sinh()",
    "cosh": "R{0}.cosh()",
    "tanh": "R{0}.tanh()",
    "asinh": "R{0}.asinh()",
    "acosh": "R{0}.acosh()",
    "atanh": "R{0}.atanh()",
    "floor": "R{0}.floor()",
    "ceil": "R{0}.ceil()",
    "fabs": "R{0}.abs()",
    "log1p": "R{0}.ln_1p()",
    "expm1": "R{0}.exp_m1()",
    "pow": "R{0}.powf({1})",
    "constpow": "R{0}.powf({1})",
    "fmin": "R{0}.min({1})",
    "fmax": "R{0}.max({1})",
    "copysign": "R{0}.copysign({1})",
    "atan2": "R{0}.atan2({1})",
    "hypot": "R{0}.hypot({1})",
}


@dataclass(frozen=True)
class Signature:
    """Rust names of a Function's inputs, and its doc comment lines."""

    name: str
    inputs: tuple[str, ...]
    doc: tuple[str, ...]


def float_literal(x: float) -> str:
    """A Rust f64 literal that parses back to exactly `x` (Python's repr round-trips)."""
    if x != x:
        return "f64::NAN"
    if x in (float("inf"), float("-inf")):
        return "f64::INFINITY" if x > 0 else "f64::NEG_INFINITY"
    return repr(x)


def _operand(v: Value, names: tuple[str, ...], n_in: tuple[int, ...], ctx: str) -> str:
    """`v` as Rust text in context `ctx`: "receiver" (of a method call), "operand" (of an
    operator) or "bare" (an array element or the returned value)."""
    if v.kind == "var":
        return f"w{v.ref}"
    if v.kind == "input":
        i, nz = v.ref
        return names[i] if n_in[i] == 1 else f"{names[i]}[{nz}]"
    text = float_literal(v.ref)
    if ctx == "receiver" and not text.startswith("f64::"):
        text = f"{text}_f64"
    return f"({text})" if ctx != "bare" and text.startswith("-") else text


def _expression(ins: Instr, names: tuple[str, ...], n_in: tuple[int, ...]) -> str:
    template = RUST_OPS[ins.op]
    receiver = template.startswith("R")
    ctxs = ["receiver" if receiver else "operand", "operand"]
    ops = [_operand(a, names, n_in, ctx) for a, ctx in zip(ins.args, ctxs, strict=False)]
    return template.removeprefix("R").format(*ops)


def render_function(sig: Signature, p: Program) -> str:
    """`pub fn` source for one program; scalar inputs are `f64`, others `&[f64; n]`."""
    if len(p.outputs) != 1:
        raise ValueError(f"function {p.name!r}: exactly one output expected")
    read = {v.ref[0] for v in p.uses() if v.kind == "input"}
    params = ", ".join(
        f"{'' if i in read else '_'}{n}: {'f64' if p.n_in[i] == 1 else f'&[f64; {p.n_in[i]}]'}"
        for i, n in enumerate(sig.inputs)
    )
    out = p.outputs[0]
    ret = "f64" if len(out) == 1 else f"[f64; {len(out)}]"
    lines = [f"let w{ins.k} = {_expression(ins, sig.inputs, p.n_in)};" for ins in p.instrs]
    values = [_operand(v, sig.inputs, p.n_in, "bare") for v in out]
    if len(out) == 1 and p.instrs and out[0] == Value("var", p.instrs[-1].k):
        tail = _expression(p.instrs[-1], sig.inputs, p.n_in)  # no `let x = ..; x`
        lines.pop()
    else:
        tail = values[0] if len(out) == 1 else f"[{', '.join(values)}]"
    doc = "".join(f"/// {d}\n" if d else "///\n" for d in sig.doc)
    body = "".join(f"    {line}\n" for line in lines)
    return f"{doc}pub fn {sig.name}({params}) -> {ret} {{\n{body}    {tail}\n}}\n"


def rustfmt(source: str, cwd: str | None = None) -> str:
    """`source` formatted by rustfmt (edition 2021), so the file passes `cargo fmt --check`."""
    done = subprocess.run(
        ["rustfmt", "--edition", "2021", "--emit", "stdout"],
        input=source,
        capture_output=True,
        text=True,
        cwd=cwd,
        check=False,
    )
    if done.returncode != 0:
        raise RuntimeError(f"rustfmt failed on generated code:\n{done.stderr}")
    return done.stdout
