"""Render a walked SX program (see `sx_walk`) as a safe, pure Rust function.

Every op is translated to the Rust expression that computes what CasADi's own numeric
evaluation computes (casadi/core/calculus.hpp), operand for operand:
sign(0) = 0 (and sign keeps -0.0 and NaN), comparisons and logic give 1.0 / 0.0 with
"true" meaning "!= 0" as in C, if_else_zero(c, x) = (c == 0 ? 0 : x), fmod is C's fmod
(Rust's `%` on f64), pow and constpow are C's pow (`powf`), fmin/fmax are C's (NaN-ignoring,
as Rust's `min`/`max`). Functions Rust takes from the platform libm (sin, exp, pow, atan2,
hypot, log1p, ...) give the same bits as CasADi; asinh and acosh are computed by Rust's
std in its own way, atanh by the formula below, and agree to a few ulps.

With `math="math"` every function-style op (the templates marked "R") is rendered as a call
of the shim module `math` instead (`math::cos(w1)` for `w1.cos()`), so that the module also
compiles in a `#![no_std]` crate: follower/src/math.rs defines each function as the std
method of the same name (identical bits) or, without std, as libm's.
"""

import re
import subprocess
from dataclasses import dataclass

from .sx_walk import Instr, Program, Value

#: op name -> Rust template over operands {0}, {1}; "R" marks a method receiver slot.
RUST_OPS: dict[str, str] = {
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
    # Not Rust's atanh, which loses ~100 ulp near -1; glibc's formula, by symmetry:
    "atanh": "R(0.5 * (2.0 * {0}.abs() / (1.0 - {0}.abs())).ln_1p()).copysign({0})",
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


#: op name -> (shim function name, arity) of the "R" templates, for `math` rendering.
MATH_FUNCTIONS: dict[str, tuple[str, int]] = {
    op: (re.match(r"R\{0\}\.(\w+)\(", t).group(1), 2 if "{1}" in t else 1)
    for op, t in RUST_OPS.items()
    if t.startswith("R{0}.")
} | {"atanh": ("atanh", 1)}


@dataclass(frozen=True)
class Signature:
    """Rust names of a Function's inputs, and its doc comment lines."""

    name: str
    inputs: tuple[str, ...]
    doc: tuple[str, ...]


#: Rust's core::f64::consts (std's, re-exported) by their documented decimal expansions (which
#: parse to the same f64 in Python and Rust); a constant equal to one is emitted by name, as
#: clippy wants; `core::` so that a `#![no_std]` crate compiles it too.
STD_CONSTS = {
    float(digits): f"core::f64::consts::{name}"
    for name, digits in (
        ("PI", "3.14159265358979323846264338327950288"),
        ("TAU", "6.28318530717958647692528676655900577"),
        ("E", "2.71828182845904523536028747135266250"),
        ("FRAC_PI_2", "1.57079632679489661923132169163975144"),
        ("FRAC_PI_3", "1.04719755119659774615421446109316763"),
        ("FRAC_PI_4", "0.785398163397448309615660845819875721"),
        ("FRAC_PI_6", "0.52359877559829887307710723054658381"),
        ("FRAC_PI_8", "0.39269908169872415480783042290993786"),
        ("FRAC_1_PI", "0.318309886183790671537767526745028724"),
        ("FRAC_2_PI", "0.636619772367581343075535053490057448"),
        ("SQRT_2", "1.41421356237309504880168872420969808"),
        ("FRAC_1_SQRT_2", "0.707106781186547524400844362104849039"),
        ("LN_2", "0.693147180559945309417232121458176568"),
        ("LN_10", "2.30258509299404568401799145468436421"),
    )
}


def float_literal(x: float) -> str:
    """Rust text that evaluates to exactly `x`: Python's repr (which round-trips), a
    std constant's name, or f64::NAN / f64::INFINITY / f64::NEG_INFINITY."""
    if x != x:
        return "f64::NAN"
    if x in (float("inf"), float("-inf")):
        return "f64::INFINITY" if x > 0 else "f64::NEG_INFINITY"
    if abs(x) in STD_CONSTS:
        return f"{'-' if x < 0 else ''}{STD_CONSTS[abs(x)]}"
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
    if ctx == "receiver" and text.lstrip("-")[0].isdigit():
        text = f"{text}_f64"  # a bare literal's type would be ambiguous
    return f"({text})" if ctx != "bare" and text.startswith("-") else text


def _expression(
    ins: Instr, names: tuple[str, ...], n_in: tuple[int, ...], math: str | None = None
) -> str:
    template = RUST_OPS[ins.op]
    if math is not None and ins.op in MATH_FUNCTIONS:
        args = ", ".join(_operand(a, names, n_in, "bare") for a in ins.args)
        return f"{math}::{MATH_FUNCTIONS[ins.op][0]}({args})"
    receiver = template.startswith("R")
    # if_else_zero's value is a block's tail, where a negative literal needs no parentheses.
    second = "bare" if ins.op == "if_else_zero" else "operand"
    ctxs = ["receiver" if receiver else "operand", second]
    ops = [_operand(a, names, n_in, ctx) for a, ctx in zip(ins.args, ctxs, strict=False)]
    return template.removeprefix("R").format(*ops)


def render_function(sig: Signature, p: Program, math: str | None = None) -> str:
    """`pub fn` source for one program; scalar inputs are `f64`, others `&[f64; n]`; with
    `math`, functions are called from that shim module (see the module doc)."""
    if len(p.outputs) != 1 or len(sig.inputs) != len(p.n_in):
        raise ValueError(f"function {p.name!r}: one output and {len(p.n_in)} input names expected")
    read = {v.ref[0] for v in p.uses() if v.kind == "input"}
    params = ", ".join(
        f"{'' if i in read else '_'}{n}: {'f64' if p.n_in[i] == 1 else f'&[f64; {p.n_in[i]}]'}"
        for i, n in enumerate(sig.inputs)
    )
    out = p.outputs[0]
    ret = "f64" if len(out) == 1 else f"[f64; {len(out)}]"
    lines = [f"let w{ins.k} = {_expression(ins, sig.inputs, p.n_in, math)};" for ins in p.instrs]
    if len(out) == 1 and p.instrs and out[0] == Value("var", p.instrs[-1].k):
        tail = _expression(p.instrs[-1], sig.inputs, p.n_in, math)  # no `let x = ..; x`
        lines.pop()
    else:
        values = [_operand(v, sig.inputs, p.n_in, "bare") for v in out]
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
