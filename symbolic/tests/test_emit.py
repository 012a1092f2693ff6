"""The Rust emitter against CasADi: every supported SX operation is emitted, compiled with
rustc into one program, run on seeded inputs inside its domain, and compared with CasADi's
own numeric evaluation of the same Function. Inputs and outputs cross as IEEE bit patterns,
so nothing is lost in decimal printing.

Tolerances: operations that IEEE 754 defines exactly (+ − × ÷, sqrt, fabs, floor, ceil,
fmod, copysign, fmin, fmax, sign, comparisons, logic, if_else_zero) must agree bit for bit.
Transcendental functions must agree to 1e-15 relative (≈ 4.5 ulp): Rust takes them from the
platform libm like CasADi does (so they are bit-identical on this machine), except asinh,
acosh and atanh, which Rust's std computes itself, correctly rounded to within a few ulps.
"""

import json
import math
import re
import shutil
import struct
import subprocess
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pytest

from elsync_symbolic import emit, emit_bindings, emit_functions, golden, model
from elsync_symbolic.error_bound import evaluate
from elsync_symbolic.rust_codegen import (
    MATH_FUNCTIONS,
    Signature,
    float_literal,
    render_function,
)
from elsync_symbolic.sx_walk import OP_NAMES, UnsupportedOpError, walk

N_SAMPLES = 60
SEED = 3821  # casadi#3821 asks for a Rust code generator
TRANSCENDENTAL_TOLERANCE = 1e-15

X = ca.SX.sym("x")
Y = ca.SX.sym("y")


def uniform(lo: float, hi: float) -> Callable:
    return lambda rng: rng.uniform(lo, hi)


def discrete(*values: float) -> Callable:
    return lambda rng: float(rng.choice(values))


ANY = uniform(-10.0, 10.0)
POSITIVE = uniform(1e-3, 100.0)
UNIT = uniform(-0.999, 0.999)
AWAY_FROM_ZERO = lambda rng: rng.choice([-1.0, 1.0]) * rng.uniform(0.1, 10.0)  # noqa: E731
SMALL_INTS = discrete(-2.0, -1.0, -0.0, 0.0, 0.5, 1.0, 2.0)
#: Exact small values (ties, zeros of both signs) a third of the time, else ANY.
MIXED = lambda rng: SMALL_INTS(rng) if rng.random() < 1 / 3 else ANY(rng)  # noqa: E731


@dataclass(frozen=True)
class OpCase:
    """A tiny Function f(x, y) whose algorithm uses `op`, and where to sample it."""

    op: str
    expr: ca.SX
    x: Callable
    y: Callable = ANY
    exact: bool = True


CASES = (
    OpCase("add", X + Y, ANY),
    OpCase("sub", X - Y, ANY),
    OpCase("mul", X * Y, ANY),
    OpCase("div", X / Y, ANY, AWAY_FROM_ZERO),
    OpCase("neg", -X, ANY),
    OpCase("sq", X * X, ANY),
    OpCase("twice", X + X, ANY),
    OpCase("inv", 1 / X, AWAY_FROM_ZERO),
    OpCase("sqrt", ca.sqrt(X), POSITIVE),
    OpCase("fabs", ca.fabs(X), ANY),
    OpCase("floor", ca.floor(X), MIXED),
    OpCase("ceil", ca.ceil(X), MIXED),
    OpCase("fmod", ca.fmod(X, Y), ANY, AWAY_FROM_ZERO),
    OpCase("copysign", ca.copysign(X, Y), ANY, MIXED),
    OpCase("fmin", ca.fmin(X, Y), MIXED, MIXED),
    OpCase("fmax", ca.fmax(X, Y), MIXED, MIXED),
    OpCase("sign", ca.sign(X), MIXED),
    OpCase("lt", X < Y, MIXED, MIXED),
    OpCase("le", X <= Y, MIXED, MIXED),
    OpCase("eq", X == Y, MIXED, MIXED),
    OpCase("ne", X != Y, MIXED, MIXED),
    OpCase("not", ca.logic_not(X), MIXED),
    OpCase("and", ca.logic_and(X, Y), MIXED, MIXED),
    OpCase("or", ca.logic_or(X, Y), MIXED, MIXED),
    OpCase("if_else_zero", ca.if_else(X, Y, 0), MIXED, ANY),
    OpCase("exp", ca.exp(X), uniform(-30.0, 30.0), exact=False),
    OpCase("log", ca.log(X), POSITIVE, exact=False),
    OpCase("pow", X**Y, uniform(0.1, 10.0), uniform(-5.0, 5.0), exact=False),
    OpCase("constpow", X**2.5, POSITIVE, exact=False),
    OpCase("sin", ca.sin(X), uniform(-1e3, 1e3), exact=False),
    OpCase("cos", ca.cos(X), uniform(-1e3, 1e3), exact=False),
    OpCase("tan", ca.tan(X), uniform(-1.5, 1.5), exact=False),
    OpCase("asin", ca.asin(X), UNIT, exact=False),
    OpCase("acos", ca.acos(X), UNIT, exact=False),
    OpCase("atan", ca.atan(X), ANY, exact=False),
    OpCase("atan2", ca.atan2(X, Y), ANY, ANY, exact=False),
    OpCase("sinh", ca.sinh(X), uniform(-20.0, 20.0), exact=False),
    OpCase("cosh", ca.cosh(X), uniform(-20.0, 20.0), exact=False),
    OpCase("tanh", ca.tanh(X), uniform(-5.0, 5.0), exact=False),
    OpCase("asinh", ca.asinh(X), ANY, exact=False),
    OpCase("acosh", ca.acosh(X), uniform(1.0, 100.0), exact=False),
    OpCase("atanh", ca.atanh(X), UNIT, exact=False),
    OpCase("hypot", ca.hypot(X, Y), ANY, ANY, exact=False),
    OpCase("log1p", ca.log1p(X), uniform(-0.9, 100.0), exact=False),
    OpCase("expm1", ca.expm1(X), uniform(-5.0, 5.0), exact=False),
)

#: Constants in every rendering position: method receiver (with the `_f64` suffix, also in
#: exponent form), operator operand (negative, parenthesised) and bare.
CONSTANT_CASES = (
    OpCase("pow", ca.power(2.0, X), uniform(-5.0, 5.0), exact=False),
    OpCase("atan2", ca.atan2(-1.5, X), ANY, exact=False),
    OpCase("hypot", ca.hypot(3e20, X), ANY, exact=False),
    OpCase("atan2", ca.atan2(-math.pi, X), ANY, exact=False),
    OpCase("add", X + math.pi, ANY),
    OpCase("mul", X * -2.5, ANY),
    OpCase("sub", X - (-0.5), ANY),
)
ALL_CASES = CASES + CONSTANT_CASES
NAMES = tuple(f"op_{k}_{c.op}" for k, c in enumerate(ALL_CASES))

#: Literals that are easy to get wrong: subnormal, extremes, exponent forms, signed zero.
SPECIAL_CONSTANTS = (
    0.1, 1 / 3, -2.5, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 1e16, 1e22,
    1.2345678901234567e-5, math.pi, -math.pi / 2, math.e, math.sqrt(2), 1 / math.sqrt(2),
    math.tau, -0.0, math.inf, -math.inf, math.nan,
)  # fmt: skip


def bits(x: float) -> str:
    return struct.pack(">d", x).hex()


def unbits(h: str) -> float:
    return struct.unpack(">d", bytes.fromhex(h))[0]


def model_constants() -> list[float]:
    """Every constant that the model functions' programs contain."""
    found = set()
    for spec in emit_functions.SPECS:
        p = walk(emit_functions.function(spec))
        found |= {v.ref for v in p.uses() if v.kind == "const"}
    return sorted(found)


def _rust_program(functions: list[tuple[str, ca.Function]], constants: ca.Function) -> str:
    sources = [
        render_function(Signature(n, ("x", "y"), (f"CasADi op {n}.",)), walk(f))
        for n, f in functions
    ]
    sources.append(render_function(Signature("constants", ("x",), ()), walk(constants)))
    arms = "".join(f'            "{n}" => {n}(x, y),\n' for n, _ in functions)
    main = f"""
fn main() {{
    use std::io::{{BufRead, Write}};
    let mut out = std::io::stdout().lock();
    let c: Vec<String> = constants(0.0).iter().map(|v| format!("{{:016x}}", v.to_bits())).collect();
    writeln!(out, "{{}}", c.join(" ")).unwrap();
    for line in std::io::stdin().lock().lines() {{
        let line = line.unwrap();
        let f: Vec<&str> = line.split(' ').collect();
        let x = f64::from_bits(u64::from_str_radix(f[1], 16).unwrap());
        let y = f64::from_bits(u64::from_str_radix(f[2], 16).unwrap());
        let r = match f[0] {{
{arms}            other => panic!("unknown function {{other}}"),
        }};
        writeln!(out, "{{:016x}}", r.to_bits()).unwrap();
    }}
}}
"""
    return "\n".join(sources) + main


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> dict:
    """Compile every op case into one Rust program, run it once; returns per function name
    the (x, y, casadi, rust) samples, plus the constants as Rust parsed them."""
    if shutil.which("rustc") is None:
        pytest.fail("rustc is required to test the emitter")
    functions = [
        (n, ca.Function(n, [X, Y], [c.expr])) for n, c in zip(NAMES, ALL_CASES, strict=True)
    ]
    consts = list(SPECIAL_CONSTANTS) + model_constants()
    constants = ca.Function("constants", [X], [ca.vertcat(*[ca.SX(c) for c in consts])])
    tmp = tmp_path_factory.mktemp("rust")
    (tmp / "ops.rs").write_text(_rust_program(functions, constants), encoding="utf-8")
    exe = tmp / "ops"
    compiled = subprocess.run(
        ["rustc", "--edition", "2021", "-O", "-D", "warnings", "-o", str(exe), "ops.rs"],
        cwd=tmp,
        capture_output=True,
        text=True,
        check=False,
    )
    assert compiled.returncode == 0, compiled.stderr
    rng = np.random.default_rng(SEED)
    samples = [
        (name, float(c.x(rng)), float(c.y(rng)))
        for name, c in zip(NAMES, ALL_CASES, strict=True)
        for _ in range(N_SAMPLES)
    ]
    stdin = "".join(f"{n} {bits(x)} {bits(y)}\n" for n, x, y in samples)
    done = subprocess.run([str(exe)], input=stdin, capture_output=True, text=True, check=True)
    lines = done.stdout.splitlines()
    casadi_consts = [float(c) for c in np.asarray(constants(0.0)).ravel()]
    result: dict = {"constants": (casadi_consts, [unbits(h) for h in lines[0].split()])}
    f_of = dict(functions)
    for (n, x, y), h in zip(samples, lines[1:], strict=True):
        result.setdefault(n, []).append((x, y, float(f_of[n](x, y)), unbits(h)))
    return result


def test_every_supported_op_has_a_case():
    assert {c.op for c in CASES} == set(OP_NAMES.values())
    for c in ALL_CASES:
        ops = {ins.op for ins in walk(ca.Function("f", [X, Y], [c.expr])).instrs}
        assert c.op in ops, f"the {c.op} case compiles to {ops}"


def _agree(case: OpCase, want: float, got: float) -> bool:
    if case.exact:
        return bits(want) == bits(got) or (math.isnan(want) and math.isnan(got))
    scale = max(abs(want), 2.2250738585072014e-308)
    return abs(got - want) <= TRANSCENDENTAL_TOLERANCE * scale


@pytest.mark.parametrize(("name", "case"), tuple(zip(NAMES, ALL_CASES, strict=True)), ids=NAMES)
def test_emitted_op_matches_casadi(run, name, case):
    bad = [(x, y, w, g) for x, y, w, g in run[name] if not _agree(case, w, g)]
    assert not bad, f"{name}: (x, y, casadi, rust) disagree: {bad[:3]}"
    assert len(run[name]) == N_SAMPLES


def test_every_constant_parses_back_bit_identically(run):
    want, got = run["constants"]  # CasADi's own values (it stores -0.0 as 0.0), Rust's
    assert len(want) == len(SPECIAL_CONSTANTS) + len(model_constants())

    def pattern(c: float) -> str:
        return "nan" if math.isnan(c) else bits(c)  # NaN payloads may differ

    assert [pattern(c) for c in got] == [pattern(c) for c in want]
    named = [c for c in want if "consts::" in float_literal(c)]
    # pi, -pi/2, e, sqrt 2, tau; 1 / math.sqrt(2) is 1 ulp below FRAC_1_SQRT_2: a literal
    assert len(named) == 5, named


def test_unsupported_op_raises_a_named_error():
    f = ca.Function("uses_erf", [X], [ca.erf(X) * X])
    with pytest.raises(UnsupportedOpError, match="'uses_erf'.*OP_ERF"):
        walk(f)


def test_math_rendering_calls_the_shim_instead_of_methods():
    f = ca.Function("f", [X, Y], [ca.cos(X) + ca.atan2(X, Y) + ca.atanh(X) + ca.fabs(-3.0 * Y)])
    source = render_function(Signature("f", ("x", "y"), ()), walk(f), math="math")
    assert "math::cos(x)" in source and "math::atan2(x, y)" in source
    assert "math::atanh(x)" in source and "math::abs(" in source
    assert ".cos()" not in source and ".abs()" not in source


def test_every_shim_function_is_defined_in_the_follower_crate():
    text = (emit.ROOT / "follower/src/math.rs").read_text(encoding="utf-8")
    defined = set(re.findall(r"^\s*(?:pub fn )?(\w+)(?: =>|\()", text, flags=re.MULTILINE))
    missing = {name for name, _ in MATH_FUNCTIONS.values()} - defined
    assert not missing, f"follower/src/math.rs lacks {sorted(missing)}"


def test_emission_is_deterministic():
    assert emit.rust_module() == emit.rust_module()


def test_emit_check_detects_a_modified_and_an_extra_file(tmp_path, capsys):
    assert emit.main(["--root", str(tmp_path)]) == 0
    assert emit.main(["--check", "--root", str(tmp_path)]) == 0
    generated = tmp_path / emit.GENERATED
    generated.write_text(generated.read_text().replace("w1", "w2", 1), encoding="utf-8")
    table = tmp_path / emit.BINDINGS_TABLE
    table.write_text(table.read_text().replace("p[0][0]", "p[1][0]", 1), encoding="utf-8")
    stray = tmp_path / emit.GOLDEN_DIR / "removed_function.json"
    stray.write_text("{}", encoding="utf-8")
    capsys.readouterr()
    assert emit.main(["--check", "--root", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert str(emit.GENERATED) in err and "removed_function.json" in err
    assert str(emit.BINDINGS_TABLE) in err and str(emit.BINDINGS_STUBS) not in err
    assert "mass_matrix.json" not in err


def test_every_spec_has_a_wrapper_a_table_entry_and_a_stub():
    table = emit_bindings.rust_table(emit.COMMAND)
    stubs = emit_bindings.python_stub(emit.COMMAND, emit.ROOT)
    for spec in emit_functions.SPECS:
        assert f"    {spec.name}(" in table and f"wrap_pyfunction!({spec.name}, &m)" in table
        assert f"def {spec.name}(" in stubs
        if spec.symbol:
            assert f'("{spec.symbol}", "{spec.name}")' in table
            assert f"{spec.symbol} = {spec.name}\n" in stubs
    by_name = {s.name: emit_bindings.binding(s) for s in emit_functions.SPECS}
    mass = by_name["mass_matrix"]
    assert (mass.args, mass.output()) == ((("q2", 0), ("O", 5)), "Output::Matrix(2, 2)")
    assert by_name["forward_dynamics_jac"].output() == "Output::Matrix(2, 4)"
    assert by_name["controller_terms"].output() == "Output::Vector(6)"
    assert by_name["delta"].output() == "Output::Scalar"
    assert by_name["o_from_physical"].args == (("phys", 9),)


def test_golden_cases_cover_extreme_angles_and_random_robots():
    spec = next(s for s in emit_functions.SPECS if s.name == "forward_dynamics")
    cases = golden.cases(spec)
    assert len(cases) >= 200
    q = [x for c in cases for x in c["in"][0]]
    assert 1e3 in q and -1e3 in q
    assert sum(abs(x) > 10 for x in q) >= len(cases) // 5
    o_paper = golden.o_and_g(list(model.PAPER_PHYSICAL))[0]
    robots = {tuple(c["in"][3]) for c in cases}
    assert tuple(o_paper) in robots and len(robots) == len(cases) - golden.N_PAPER + 1


def test_error_bound_keeps_the_size_of_cancelled_terms():
    # (x + y) - 1e8 at x = 1e8, y = 1: the result is 1, its rounding error up to ~ε 1e8.
    f = ca.Function("cancel", [X, Y], [(X + Y) - 1e8])
    values, bound = evaluate(walk(f), [[1e8], [1.0]])
    assert values == [1.0]
    assert bound == [1e8 + 2]  # |x + y| + |(x + y) - 1e8|
    g = ca.Function("sine", [X, Y], [ca.sin(X + Y)])
    _, bound = evaluate(walk(g), [[1e3], [0.25]])
    assert bound[0] >= abs(math.cos(1e3 + 0.25)) * 1e3  # carries the argument's rounding


def test_golden_comparison_tolerates_last_ulps_only():
    spec = next(s for s in emit_functions.SPECS if s.name == "delta")
    fresh = golden.vectors(spec)
    data = json.loads(fresh)
    case = data["cases"][7]

    def variant(key: str, factor: float) -> str:
        scaled = [[x * factor for x in v] for v in case[key]] if key == "in" else None
        new = dict(case, **{key: scaled or [x * factor for x in case[key]]})
        return json.dumps(dict(data, cases=[*data["cases"][:7], new, *data["cases"][8:]]))

    assert golden.same_vectors(variant("out", 1 + 2.2e-16), fresh)  # another libm's last bit
    assert not golden.same_vectors(variant("out", 1 + 1e-12), fresh)  # a stale value
    assert golden.same_vectors(variant("scale", 1 + 1e-12), fresh)
    assert not golden.same_vectors(variant("scale", 2.0), fresh)
    assert not golden.same_vectors(variant("in", 1 + 2.2e-16), fresh)  # inputs are exact
    assert not golden.same_vectors(fresh[:-5], fresh)


def _evaluate(name: str, args: list[list[float]]) -> np.ndarray:
    spec = next(s for s in emit_functions.SPECS if s.name == name)
    return np.asarray(emit_functions.function(spec)(*args)).ravel(order="F")


def test_fused_functions_equal_the_functions_they_combine():
    # plant_rates = [forward_dynamics, M11 q̇1], controller_terms = [int_m12, delta, D21, D22,
    # gravity], at golden's points (random robots, angles up to ±1e3 rad). The fused G takes
    # cos(q1 + q2) by the angle sum, which avoids rounding q1 + q2: at |q| = 1e3 that moves
    # G by ~ulp(1e3) ≈ 1e-13 of its terms; everything else is the same operations.
    for name in ("plant_rates", "controller_terms"):
        spec = next(s for s in emit_functions.SPECS if s.name == name)
        for case in golden.cases(spec):
            args = case["in"]
            if name == "plant_rates":
                q, qd, _tau, o, g = args
                parts = [
                    _evaluate("forward_dynamics", args),
                    _evaluate("mass_matrix", [[q[1]], o])[:1] * qd[0],
                ]
            else:
                q, o, g = args
                d = _evaluate("d_matrix", [[q[1]], o])
                parts = [
                    _evaluate("int_m12", [[q[1]], o]),
                    _evaluate("delta", [[q[1]], o]),
                    d[[1, 3]],
                    _evaluate("gravity", args),
                ]
            expected = np.concatenate(parts)
            size = np.maximum(np.abs(expected), np.asarray(case["scale"]))
            np.testing.assert_array_less(np.abs(case["out"] - expected), 1e-12 * size + 1e-300)
