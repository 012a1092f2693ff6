//! Golden vectors: every generated model function against CasADi's own numeric evaluation
//! of the same SX Function, at the seeded points of `toolkit/tests/golden/*.json` (written
//! by `python -m elsync_symbolic emit`, which also checks them with `emit --check`), and
//! likewise the closed loop's per-follower functions of `elsync::sim::jacobian::generated`
//! (rhs and Jacobian blocks) at those of `toolkit/tests/golden_loop/*.json`.
//!
//! Tolerance: an entry passes when |rust − casadi| ≤ 1e-13 · max(|casadi|, scale, MIN_POSITIVE).
//! `scale` (stored per entry by the emitter, symbolic/elsync_symbolic/error_bound.py) is a
//! first-order running error bound in units of ε = 2.2e-16: every operation adds its own
//! result's magnitude to the propagated bounds of its operands, weighted by the partial
//! derivatives (Wilkinson). So scale ≥ |result|, and it keeps the size of the terms where a
//! result cancels (q̈ = M⁻¹(τ − C q̇ − G) with τ ≈ G) or is ill-conditioned (sin(1000 + q2),
//! whose argument is only known to ulp(1000) ≈ 1.1e-13). A correct evaluation errs by at
//! most about ε · scale; 1e-13 ≈ 450 ε leaves room for another platform's libm (an ulp or
//! two per call instead of ½) while still catching a wrong operation or operand, or a
//! constant off by more than ~1e-13 relative (test_emit.py checks constants bit for bit). Rust and CasADi run the same
//! operations in the same order on the same libm here, so the measured error is 0 (printed
//! with `--nocapture`). A scale of 0 means the entry is a constant (emitted as a literal,
//! e.g. the structural zero of T21): the floor f64::MIN_POSITIVE (the smallest normal) then
//! demands the exact constant without dividing by 0.

use elsync::model::generated as model;
use serde::Deserialize;
use std::path::PathBuf;

/// Relative tolerance, justified in the module documentation.
const RELATIVE_TOLERANCE: f64 = 1e-13;
/// The issue asks for at least this many golden points per function.
const MIN_CASES: usize = 200;
/// The closed-loop functions have 60 (`follower.GOLDEN_CASES`: a Jacobian case holds up to
/// 187 outputs), sampled so that both sides of every kink of sat and of the clamp are hit.
const MIN_LOOP_CASES: usize = 60;

#[derive(Deserialize)]
struct Golden {
    function: String,
    inputs: Vec<String>,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    #[serde(rename = "in")]
    inputs: Vec<Vec<f64>>,
    out: Vec<f64>,
    scale: Vec<f64>,
}

/// A generated function called on the inputs of one golden case.
type Eval = fn(&[Vec<f64>]) -> Vec<f64>;

fn a<const N: usize>(v: &[f64]) -> [f64; N] {
    v.try_into()
        .expect("golden input has the length of the Rust argument")
}

/// Every generated function, with the contract's signature spelled out.
const FUNCTIONS: &[(&str, Eval)] = &[
    ("o_from_physical", |x| {
        model::o_from_physical(&a(&x[0])).to_vec()
    }),
    ("mass_matrix", |x| {
        model::mass_matrix(x[0][0], &a(&x[1])).to_vec()
    }),
    ("mass_matrix_inv", |x| {
        model::mass_matrix_inv(x[0][0], &a(&x[1])).to_vec()
    }),
    ("mass_det", |x| vec![model::mass_det(x[0][0], &a(&x[1]))]),
    ("gravity", |x| {
        model::gravity(&a(&x[0]), &a(&x[1]), x[2][0]).to_vec()
    }),
    ("coriolis_qd", |x| {
        model::coriolis_qd(x[0][0], &a(&x[1]), &a(&x[2])).to_vec()
    }),
    ("transform", |x| {
        model::transform(x[0][0], &a(&x[1])).to_vec()
    }),
    ("a_matrix", |x| model::a_matrix(x[0][0], &a(&x[1])).to_vec()),
    ("d_matrix", |x| model::d_matrix(x[0][0], &a(&x[1])).to_vec()),
    ("d_matrix_inv", |x| {
        model::d_matrix_inv(x[0][0], &a(&x[1])).to_vec()
    }),
    ("delta", |x| vec![model::delta(x[0][0], &a(&x[1]))]),
    ("f_vector", |x| {
        model::f_vector(x[0][0], &a(&x[1]), &a(&x[2])).to_vec()
    }),
    ("t22", |x| vec![model::t22(x[0][0], &a(&x[1]))]),
    ("int_m12", |x| vec![model::int_m12(x[0][0], &a(&x[1]))]),
    ("forward_dynamics", |x| {
        model::forward_dynamics(&a(&x[0]), &a(&x[1]), &a(&x[2]), &a(&x[3]), x[4][0]).to_vec()
    }),
    ("forward_dynamics_jac", |x| {
        model::forward_dynamics_jac(&a(&x[0]), &a(&x[1]), &a(&x[2]), &a(&x[3]), x[4][0]).to_vec()
    }),
    ("z_from_qd", |x| {
        model::z_from_qd(x[0][0], &a(&x[1]), &a(&x[2])).to_vec()
    }),
    ("z_dot", |x| {
        model::z_dot(x[0][0], &a(&x[1]), &a(&x[2]), &a(&x[3])).to_vec()
    }),
    ("plant_rates", |x| {
        model::plant_rates(&a(&x[0]), &a(&x[1]), &a(&x[2]), &a(&x[3]), x[4][0]).to_vec()
    }),
    ("controller_terms", |x| {
        model::controller_terms(&a(&x[0]), &a(&x[1]), x[2][0]).to_vec()
    }),
    ("energy", |x| {
        vec![model::energy(&a(&x[0]), &a(&x[1]), &a(&x[2]), x[3][0])]
    }),
];

/// One closed-loop function's eleven inputs (y, w, x2, recv, weight, gains, corr, sw, dsw,
/// o, g), or, with `tracking`, sixteen: those, then (beta, sigma, ff, plant_o, plant_g); with
/// `sliding`, the same without sw and dsw.
macro_rules! follower_fn {
    ($f:path) => {
        |x: &[Vec<f64>]| {
            $f(
                &a(&x[0]),
                &a(&x[1]),
                x[2][0],
                &a(&x[3]),
                x[4][0],
                &a(&x[5]),
                &a(&x[6]),
                &a(&x[7]),
                &a(&x[8]),
                &a(&x[9]),
                x[10][0],
            )
            .to_vec()
        }
    };
    (tracking $f:path) => {
        |x: &[Vec<f64>]| {
            $f(
                &a(&x[0]),
                &a(&x[1]),
                x[2][0],
                &a(&x[3]),
                x[4][0],
                &a(&x[5]),
                &a(&x[6]),
                &a(&x[7]),
                &a(&x[8]),
                &a(&x[9]),
                x[10][0],
                x[11][0],
                &a(&x[12]),
                &a(&x[13]),
                &a(&x[14]),
                x[15][0],
            )
            .to_vec()
        }
    };
    (sliding $f:path) => {
        |x: &[Vec<f64>]| {
            $f(
                &a(&x[0]),
                &a(&x[1]),
                x[2][0],
                &a(&x[3]),
                x[4][0],
                &a(&x[5]),
                &a(&x[6]),
                &a(&x[7]),
                x[8][0],
            )
            .to_vec()
        }
    };
    (tracking sliding $f:path) => {
        |x: &[Vec<f64>]| {
            $f(
                &a(&x[0]),
                &a(&x[1]),
                x[2][0],
                &a(&x[3]),
                x[4][0],
                &a(&x[5]),
                &a(&x[6]),
                &a(&x[7]),
                x[8][0],
                x[9][0],
                &a(&x[10]),
                &a(&x[11]),
                &a(&x[12]),
                x[13][0],
            )
            .to_vec()
        }
    };
}

/// Every generated closed-loop function.
const LOOP_FUNCTIONS: &[(&str, Eval)] = {
    use elsync::sim::jacobian::generated as f;
    &[
        (
            "follower_sliding",
            follower_fn!(sliding f::follower_sliding),
        ),
        ("follower_rhs", follower_fn!(f::follower_rhs)),
        ("follower_jacobian", follower_fn!(f::follower_jacobian)),
        (
            "follower_message_jacobian",
            follower_fn!(f::follower_message_jacobian),
        ),
        (
            "follower_tracking_sliding",
            follower_fn!(tracking sliding f::follower_tracking_sliding),
        ),
        (
            "follower_tracking_rhs",
            follower_fn!(tracking f::follower_tracking_rhs),
        ),
        (
            "follower_tracking_jacobian",
            follower_fn!(tracking f::follower_tracking_jacobian),
        ),
        (
            "follower_tracking_message_jacobian",
            follower_fn!(tracking f::follower_tracking_message_jacobian),
        ),
    ]
};

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn loop_golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden_loop")
}

fn load_from(dir: &std::path::Path, name: &str) -> Golden {
    let path = dir.join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"))
}

/// The error of `got` relative to the tolerance's normaliser; ≤ RELATIVE_TOLERANCE passes.
fn relative_error(got: f64, expected: f64, scale: f64) -> f64 {
    (got - expected).abs() / expected.abs().max(scale).max(f64::MIN_POSITIVE)
}

#[test]
fn every_generated_function_matches_casadi() {
    check(&golden_dir(), FUNCTIONS, MIN_CASES);
}

#[test]
fn every_generated_closed_loop_function_matches_casadi() {
    check(&loop_golden_dir(), LOOP_FUNCTIONS, MIN_LOOP_CASES);
}

/// Every function of `functions` against its golden file in `dir`.
fn check(dir: &std::path::Path, functions: &[(&str, Eval)], min_cases: usize) {
    for (name, eval) in functions {
        let golden = load_from(dir, name);
        assert_eq!(golden.function, *name);
        assert!(golden.cases.len() >= min_cases, "{name}: too few cases");
        let mut worst = 0.0_f64;
        for case in &golden.cases {
            assert_eq!(case.inputs.len(), golden.inputs.len(), "{name}: arity");
            let got = eval(&case.inputs);
            assert_eq!(got.len(), case.out.len(), "{name}: output length");
            for (k, (&g, (&e, &s))) in got.iter().zip(case.out.iter().zip(&case.scale)).enumerate()
            {
                let err = relative_error(g, e, s);
                assert!(g.is_finite(), "{name}[{k}] at {:?}: {g}", case.inputs);
                assert!(
                    err <= RELATIVE_TOLERANCE,
                    "{name}[{k}] at {:?}: rust {g:e}, casadi {e:e}, scale {s:e}, error {err:e}",
                    case.inputs
                );
                worst = worst.max(err);
            }
        }
        println!(
            "{name}: {} cases, worst relative error {worst:e}",
            golden.cases.len()
        );
    }
}

#[test]
fn every_golden_file_is_tested() {
    for (dir, functions) in [
        (golden_dir(), FUNCTIONS),
        (loop_golden_dir(), LOOP_FUNCTIONS),
    ] {
        assert_eq!(golden_files(&dir), names(functions), "{dir:?}");
    }
}

fn names(functions: &[(&str, Eval)]) -> Vec<String> {
    let mut tested: Vec<String> = functions.iter().map(|(n, _)| n.to_string()).collect();
    tested.sort();
    tested
}

fn golden_files(dir: &std::path::Path) -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .expect("golden directory")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| p.file_stem().expect("stem").to_string_lossy().into_owned())
        .collect();
    files.sort();
    files
}

#[test]
fn tolerance_rejects_an_error_above_it_and_demands_exact_zeros() {
    assert!(relative_error(1.0 + 1e-12, 1.0, 0.5) > RELATIVE_TOLERANCE);
    assert!(relative_error(1.0 + 1e-14, 1.0, 0.5) <= RELATIVE_TOLERANCE);
    assert!(relative_error(1e-300, 0.0, 0.0) > RELATIVE_TOLERANCE);
    assert_eq!(relative_error(0.0, 0.0, 0.0), 0.0);
}
