"""Tests of the verifier: wrong claims fail, true ones hold, counterexamples are real, and
`verify --check` notices a tampered verdicts file."""

# ruff: noqa: E741 - `O` is the paper's name for the inertial parameter vector.
import json

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from elsync_symbolic import checks, model, verdict, verify
from elsync_symbolic.domains import box, domain
from elsync_symbolic.sympy_bridge import simplify_to_zero, sx_to_sympy
from elsync_symbolic.term_size import term_size

REQUIRED_LABELS = {
    "model-M", "model-C", "model-G", "skew", "equ03", "equ10", "equ11", "equaa-100",
    "equ14-A", "errata-A", "equ14-D", "equ14-f", "equ-002", "equ3-14", "ob-05", "ob-12",
}  # fmt: skip


def flipped_f(q2, z, O):
    return -model.f_vector(q2, z, O)


def m22_instead_of_t22(q2, O):
    return model.mass_matrix(q2, O)[1, 1]


@pytest.mark.parametrize(
    "identity",
    [
        checks.equ14_f(f_vector=flipped_f),
        checks.equ11(t22=m22_instead_of_t22),
        checks.errata_a(a_matrix=model.a_matrix_paper),
        checks.equ14_d(d_matrix=lambda q2, O: model.d_matrix(q2, O).T),
        checks.ob_12(delta=lambda q2, O: 2 * model.delta(q2, O)),
    ],
    ids=["f-flipped", "T22-is-M22", "paper-A-as-errata", "D-transposed", "ob08-2delta"],
)
def test_wrong_claim_fails_with_real_counterexample(identity):
    v = verdict.judge(identity)
    assert v.verdict == "fails"
    # Re-evaluate both sides at the recorded point, independently of the judge's sampling.
    point = v.counterexample["point"]
    symbols = [var.sx for var in identity.domain.variables]
    args = [np.array([point[name] for name in var.names]) for var in identity.domain.variables]
    f = ca.Function("sides", symbols, [ca.densify(identity.lhs), ca.densify(identity.rhs)])
    lhs, rhs = (np.array(x).ravel() for x in f(*args))
    gap = np.abs(lhs - rhs).max()
    # The violation is gross, not rounding: ≥ 1e-6 of the sides (NUMERIC_TOL is 1e-10).
    assert gap > 1e-6 * max(np.abs(lhs).max(), np.abs(rhs).max())
    np.testing.assert_allclose(lhs - rhs, v.counterexample["lhs_minus_rhs"], rtol=1e-12)


@pytest.mark.parametrize(
    "identity", [checks.equ14_f(), checks.equ11(), checks.errata_a(), checks.skew()]
)
def test_true_identity_is_exact(identity):
    v = verdict.judge(identity)
    assert v.verdict == "exact"
    assert v.residual["expression"] == "0"
    assert v.residual["max_relative"] <= verdict.NUMERIC_TOL
    assert v.counterexample is None


def test_quadrature_identity_is_numeric():
    v = verdict.judge(checks.errata_15_x2())
    assert v.verdict == "numeric"
    assert v.residual["max_relative"] <= verdict.NUMERIC_TOL


def test_symbolic_proof_under_assumptions_the_domain_violates_is_not_exact():
    # sympy proves sqrt(x²) = x for positive x, but the domain samples x < 0 as well.
    x = ca.SX.sym("x")
    identity = verdict.Identity(
        "sqrt-sq",
        "sqrt(x²) = x",
        ca.sqrt(x**2),
        x,
        domain([box(x, ("x",), -1, 1, "x", positive=True)]),
    )
    v = verdict.judge(identity, n=1000)
    assert v.verdict == "fails"
    assert v.counterexample["point"]["x"] < 0


def test_sympy_bridge_translates_every_operation_used():
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    expr = ca.vertcat(
        ca.sin(x) * ca.cos(y) / (1 + x**2),
        ca.sqrt(2 + y) - ca.exp(-x) + ca.log(3 + y) + ca.tan(x) + x**3 + 0.1 * y,
    )
    sx, sy = sp.symbols("x y", real=True)
    (entries,) = sx_to_sympy([x, y], [expr], [[sx], [sy]])
    f = ca.Function("f", [x, y], [expr])
    for xv, yv in [(0.3, -0.7), (-1.2, 0.4)]:
        want = np.array(f(xv, yv)).ravel()
        got = [float(e.subs({sx: xv, sy: yv})) for e in entries]
        np.testing.assert_allclose(got, want, rtol=1e-14)  # same formula, rounding only


def test_trig_identity_is_proven_and_wrong_one_is_not():
    a, b = sp.symbols("a b", real=True)
    method, _ = simplify_to_zero(sp.cos(a + b) - sp.cos(a) * sp.cos(b) + sp.sin(a) * sp.sin(b), 2)
    assert method is not None
    method, residual = simplify_to_zero(sp.cos(a + b) - sp.cos(a) * sp.cos(b), 2)
    assert method is None and residual != 0


def test_term_size_keeps_the_scale_of_cancelling_summands():
    x = ca.SX.sym("x")
    expr = (x + 1) ** 2 - x**2 - 2 * x  # ≡ 1, by cancellation of O(x²) summands
    f = ca.Function("f", [x], [expr, term_size([x], expr)])
    value, size = (float(v) for v in f(1e4))
    assert value == pytest.approx(1.0, abs=1e-7)
    assert size == pytest.approx((1e4 + 1) ** 2 + 1e8 + 2e4, rel=1e-15)


def _fast_run():
    return [verdict.judge(checks.errata_15_x1_potential()), verdict.judge(checks.model_g())]


def test_check_detects_a_tampered_file(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(verify, "run_all", _fast_run)
    monkeypatch.setattr(verify, "arms_table", lambda: [])
    path, md = tmp_path / "v.json", tmp_path / "v.md"
    assert (
        verify.main(["--json", str(path), "--md", str(md), "--arms", str(tmp_path / "a.json")]) == 0
    )
    assert verify.main(["--check", "--json", str(path), "--arms", str(tmp_path / "a.json")]) == 0

    data = json.loads(path.read_text())
    data[1]["verdict"] = "fails"
    path.write_text(json.dumps(data))
    assert verify.main(["--check", "--json", str(path), "--arms", str(tmp_path / "a.json")]) == 1
    assert "model-G: verdict differs" in capsys.readouterr().err


def test_check_float_tolerance(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(verify, "run_all", _fast_run)
    monkeypatch.setattr(verify, "arms_table", lambda: [])
    path = tmp_path / "v.json"
    assert (
        verify.main(
            [
                "--json",
                str(path),
                "--md",
                str(tmp_path / "v.md"),
                "--arms",
                str(tmp_path / "a.json"),
            ]
        )
        == 0
    )
    data = json.loads(path.read_text())
    value = data[0]["counterexample"]["lhs_minus_rhs"][0]
    data[0]["counterexample"]["lhs_minus_rhs"][0] = value * (1 + 1e-9)  # last-bits noise
    path.write_text(json.dumps(data))
    assert verify.main(["--check", "--json", str(path), "--arms", str(tmp_path / "a.json")]) == 0
    data[0]["counterexample"]["lhs_minus_rhs"][0] = value * 1.01  # a real change
    path.write_text(json.dumps(data))
    assert verify.main(["--check", "--json", str(path), "--arms", str(tmp_path / "a.json")]) == 1
    assert "errata-15.x1-potential: counterexample differs" in capsys.readouterr().err


def test_check_accepts_another_form_of_a_failing_residual_but_not_another_size(
    tmp_path, monkeypatch, capsys
):
    monkeypatch.setattr(verify, "run_all", _fast_run)
    monkeypatch.setattr(verify, "arms_table", lambda: [])
    path = tmp_path / "v.json"
    assert (
        verify.main(
            [
                "--json",
                str(path),
                "--md",
                str(tmp_path / "v.md"),
                "--arms",
                str(tmp_path / "a.json"),
            ]
        )
        == 0
    )
    data = json.loads(path.read_text())
    assert data[0]["verdict"] == "fails"
    residual = data[0]["residual"]
    residual["expression"] = "another form of the same residual (a sympy timeout)"
    path.write_text(json.dumps(data))
    assert verify.main(["--check", "--json", str(path), "--arms", str(tmp_path / "a.json")]) == 0
    residual["max_relative"] *= 1.01
    path.write_text(json.dumps(data))
    assert verify.main(["--check", "--json", str(path), "--arms", str(tmp_path / "a.json")]) == 1
    assert "errata-15.x1-potential: residual differs" in capsys.readouterr().err


def test_usage_and_input_errors_exit_2(tmp_path):
    assert verify.main(["--bogus"]) == 2
    assert verify.main(["--check", "--print"]) == 2
    assert verify.main(["--check", "--json", str(tmp_path / "missing.json")]) == 2
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert verify.main(["--check", "--json", str(bad)]) == 2


def test_committed_verdicts_cover_the_issue_labels():
    committed = json.loads(verify.JSON_PATH.read_text())
    labels = {v["label"] for v in committed}
    assert REQUIRED_LABELS <= labels
    assert any(label.startswith("errata-15.") for label in labels)
    for v in committed:
        assert v["verdict"] in verdict.VERDICTS
        assert (v["counterexample"] is None) == (v["verdict"] != "fails")


def _gauss_legendre(integrand, upper: float, order: int = 40) -> float:
    nodes, weights = np.polynomial.legendre.leggauss(order)
    s = 0.5 * upper * (nodes + 1)
    return 0.5 * upper * float(np.dot(weights, integrand(s)))


def test_printed_x_map_closed_form_matches_its_integrals():
    # x1 = ∫_0^{q1} M11(q2) e^{-(q1-s)} ds + ∫_0^{q1} M12(s) ds, x2 = ∫_0^{q2} M12(s) ds,
    # against 40-node Gauss–Legendre on smooth integrands (error ≪ the 1e-12 tolerance).
    q, O = ca.SX.sym("q", 2), ca.SX.sym("O", 5)
    closed = ca.Function("x", [q, O], [model.x_map_printed(q, O)])
    o = np.array([0.1027, 0.024, 0.012, 0.26, 0.06])
    rng = np.random.default_rng(5)
    for q1, q2 in rng.uniform(-np.pi, np.pi, (20, 2)):
        m11 = o[0] + 2 * o[1] * np.cos(q2)
        x1 = _gauss_legendre(lambda s, q1=q1, m11=m11: m11 * np.exp(-(q1 - s)), q1)
        x1 += _gauss_legendre(lambda s: o[2] + o[1] * np.cos(s), q1)
        x2 = _gauss_legendre(lambda s: o[2] + o[1] * np.cos(s), q2)
        np.testing.assert_allclose(np.array(closed([q1, q2], o)).ravel(), [x1, x2], atol=1e-12)


def test_non_finite_numbers_stay_valid_json():
    v = verdict.Verdict("x", "s", "fails", {"expression": "e", "max_relative": np.inf}, None, "m")
    assert json.loads(json.dumps(v.as_json(), allow_nan=False))["residual"]["max_relative"] == "inf"


def test_print_writes_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(verify, "run_all", _fast_run)
    monkeypatch.setattr(verify, "arms_table", lambda: [])
    path = tmp_path / "v.json"
    assert verify.main(["--print", "--json", str(path), "--md", str(tmp_path / "v.md")]) == 0
    assert not path.exists() and not (tmp_path / "v.md").exists()
    out = capsys.readouterr().out
    assert "| errata-15.x1-potential | **fails** |" in out and "| model-G | **exact** |" in out


def test_check_detects_a_tampered_arms_table(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(verify, "run_all", _fast_run)
    monkeypatch.setattr(verify, "arms_table", lambda: [{"arm": "planar_2r", "applies": True}])
    path, arms = tmp_path / "v.json", tmp_path / "a.json"
    argv = ["--json", str(path), "--arms", str(arms)]
    assert verify.main([*argv, "--md", str(tmp_path / "v.md")]) == 0
    assert verify.main(["--check", *argv]) == 0
    arms.write_text(arms.read_text().replace("true", "false"))
    assert verify.main(["--check", *argv]) == 1
    assert "differs from a fresh classification of the arms" in capsys.readouterr().err
