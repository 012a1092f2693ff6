//! Dormand and Prince's explicit Runge–Kutta pair DOP853: order 8 with a combined 5th/3rd
//! order error estimate, 12 stages plus the first-same-as-last evaluation, 12 right-hand-side
//! evaluations per accepted step (Hairer, Nørsett, Wanner, *Solving ODEs I*, 2nd ed., II.10;
//! the coefficients of Hairer's `dop853.f`, rounded to the nearest f64).
//!
//! Error norm as in `dop853.f`: with sᵢ = atol + rtol·max(|yᵢ|, |ŷᵢ|), e₅ = Σ (E5·k)ᵢ²/sᵢ²
//! and e₃ = Σ (E3·k)ᵢ²/sᵢ² (E3: the 8th-order weights minus BHH),
//! ‖e‖ = h e₅ / √(n (e₅ + 0.01 e₃)); a step is accepted when ‖e‖ ≤ 1, then
//! h ← h·clamp(0.9‖e‖^{−1/8}, 1/3, 6) (no increase right after a rejection).
//!
//! A limit of that norm, measured on the paper's loop: with ε₅ = h√(e₅/n) and ε₃ = h√(e₃/n)
//! (each estimate alone), ‖e‖ = ε₅²/√(ε₅² + 0.01 ε₃²) ≈ 10 ε₅²/ε₃ when ε₃ dominates, so a
//! step whose two estimates are both large can pass. At rtol = atol = 1e-10 the step from
//! t = 0.11099 s (h = 2.92 ms, across a tanh layer of the sliding variables) has ε₅ = 149,
//! ε₃ = 2.6e5, ‖e‖ = 0.86, and a true local error δ of maxᵢ |δᵢ|/sᵢ = 1.4e3 (against 64
//! substeps of h/64): it is accepted, and the run's final error is 8.8e-6 against 9.5e-9 at
//! rtol = 2e-10 and 1.2e-9 at 5e-11 (DoPri5 at 1e-13 the reference). Kept as `dop853.f` has
//! it (a method of its own would not be Hairer's DOP853).

use super::ode::{IntegrateError, OdeSystem, Reached, Stats, Tolerances};
use super::step::{self, Control, Pair, Solution};

/// The pair: the 8th-order weights B, f at the solution evaluated after acceptance.
const PAIR: Pair<12> = Pair {
    c: C,
    a: A,
    solution: Solution::Weights(B),
    error_norm,
    control: Control {
        order: 8.0,
        shrink: 1.0 / 3.0,
        grow: 6.0,
        hold_after_reject: true,
    },
};

/// Nodes c_i of the 12 stages.
const C: [f64; 12] = [
    0.0,
    0.05260015195876773,
    0.0789002279381516,
    0.1183503419072274,
    0.2816496580927726,
    0.3333333333333333,
    0.25,
    0.3076923076923077,
    0.6512820512820513,
    0.6,
    0.8571428571428571,
    1.0,
];
/// Stage coefficients a_ij (row i = stage, j < i).
const A: [[f64; 12]; 12] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        0.05260015195876773,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.0197250569845379,
        0.0591751709536137,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.02958758547680685,
        0.0,
        0.08876275643042054,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.2413651341592667,
        0.0,
        -0.8845494793282861,
        0.924834003261792,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037037037037037035,
        0.0,
        0.0,
        0.17082860872947386,
        0.12546768756682242,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037109375,
        0.0,
        0.0,
        0.17025221101954405,
        0.06021653898045596,
        -0.017578125,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03709200011850479,
        0.0,
        0.0,
        0.17038392571223998,
        0.10726203044637328,
        -0.015319437748624402,
        0.008273789163814023,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.6241109587160757,
        0.0,
        0.0,
        -3.3608926294469414,
        -0.868219346841726,
        27.59209969944671,
        20.154067550477894,
        -43.48988418106996,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.47766253643826434,
        0.0,
        0.0,
        -2.4881146199716677,
        -0.590290826836843,
        21.230051448181193,
        15.279233632882423,
        -33.28821096898486,
        -0.020331201708508627,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.9371424300859873,
        0.0,
        0.0,
        5.186372428844064,
        1.0914373489967295,
        -8.149787010746927,
        -18.52006565999696,
        22.739487099350505,
        2.4936055526796523,
        -3.0467644718982196,
        0.0,
        0.0,
    ],
    [
        2.273310147516538,
        0.0,
        0.0,
        -10.53449546673725,
        -2.0008720582248625,
        -17.9589318631188,
        27.94888452941996,
        -2.8589982771350235,
        -8.87285693353063,
        12.360567175794303,
        0.6433927460157636,
        0.0,
    ],
];
/// The 8th-order weights b.
const B: [f64; 12] = [
    0.054293734116568765,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450312892752409,
    1.8915178993145003,
    -5.801203960010585,
    0.3111643669578199,
    -0.1521609496625161,
    0.20136540080403034,
    0.04471061572777259,
];
/// The 3rd-order embedded weights that differ from zero, as (stage, weight).
const BHH: [(usize, f64); 3] = [
    (0, 0.2440944881889764),
    (8, 0.7338466882816118),
    (11, 0.022058823529411766),
];
/// The 5th-order error weights (8th-order weights minus the embedded 5th-order ones).
const E5: [f64; 12] = [
    0.01312004499419488,
    0.0,
    0.0,
    0.0,
    0.0,
    -1.2251564463762044,
    -0.4957589496572502,
    1.6643771824549864,
    -0.35032884874997366,
    0.3341791187130175,
    0.08192320648511571,
    -0.022355307863886294,
];

/// Integrates `sys` from `t0` to `t1` with error control, calling `after_step(sys, t, y)` after
/// every accepted step (the last one lands on t1).
///
/// # Errors
/// [`IntegrateError::Stopped`] from the callback, [`IntegrateError::StepSizeUnderflow`],
/// [`IntegrateError::TooManySteps`].
pub fn integrate<S: OdeSystem, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
) -> Result<Stats, IntegrateError<E>> {
    step::integrate(&PAIR, sys, y, t0, t1, tol, after_step)
}

/// As [`integrate`], but stops early after the first accepted step at which
/// `stop(sys, t, y)` (asked after `after_step`) is true, or where the step falls below
/// rounding level; returns the counts and where it ended, with y the state there.
///
/// # Errors
/// As [`integrate`], except a step size underflow ([`Reached::Underflow`]).
pub fn integrate_until<S: OdeSystem, E>(
    sys: &mut S,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: &Tolerances,
    after_step: impl FnMut(&mut S, f64, &[f64]) -> Result<(), E>,
    stop: impl FnMut(&mut S, f64, &[f64]) -> bool,
) -> Result<(Stats, Reached), IntegrateError<E>> {
    step::integrate_until(&PAIR, sys, y, t0, t1, tol, after_step, stop)
}

/// `dop853.f`'s scaled error norm, combining the 5th-order estimate (weights E5) and the
/// 3rd-order estimate (the 8th-order weights minus BHH).
fn error_norm(y: &[f64], ynew: &[f64], k: &[Vec<f64>; 12], h: f64, tol: &Tolerances) -> f64 {
    let (mut e5, mut e3) = (0.0, 0.0);
    for i in 0..y.len() {
        let scale = tol.atol + tol.rtol * y[i].abs().max(ynew[i].abs());
        let mut d5 = 0.0;
        let mut d3 = 0.0;
        for j in 0..12 {
            d5 += E5[j] * k[j][i];
            d3 += B[j] * k[j][i];
        }
        for &(j, b) in &BHH {
            d3 -= b * k[j][i];
        }
        e5 += (d5 / scale).powi(2);
        e3 += (d3 / scale).powi(2);
    }
    if e5 == 0.0 && e3 == 0.0 {
        return 0.0;
    }
    h.abs() * e5 / (y.len() as f64 * (e5 + 0.01 * e3)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẏ₁ = −y₂ + y₁(1 − r²), ẏ₂ = y₁ + y₂(1 − r²): nonlinear, with the exact solution
    /// y = r(t)(cos t, sin t), r(t) = (1 + (1/r₀² − 1) e^{−2t})^{−1/2} from y(0) = (r₀, 0).
    struct LimitCycle;

    const R0: f64 = 0.5;

    impl OdeSystem for LimitCycle {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
            let g = 1.0 - y[0] * y[0] - y[1] * y[1];
            dy[0] = -y[1] + y[0] * g;
            dy[1] = y[0] + y[1] * g;
        }
    }

    fn exact(t: f64) -> [f64; 2] {
        let r = (1.0 + (1.0 / (R0 * R0) - 1.0) * (-2.0 * t).exp()).powf(-0.5);
        [r * t.cos(), r * t.sin()]
    }

    fn one_step_error(h: f64) -> f64 {
        let y0 = exact(0.0);
        let mut k: [Vec<f64>; 12] = std::array::from_fn(|_| vec![0.0; 2]);
        LimitCycle.rhs(0.0, &y0, &mut k[0]);
        let mut y1 = [0.0; 2];
        step::attempt(&PAIR, &mut LimitCycle, 0.0, &y0, h, &mut k, &mut y1);
        let e = exact(h);
        (y1[0] - e[0]).hypot(y1[1] - e[1])
    }

    /// Order 8: the local error is O(h⁹), so halving h divides it by ≈ 2⁹ = 512. Measured:
    /// log₂ of the ratio 9.2 (h = 0.4 → 0.2) and 9.1 (0.3 → 0.15); below h = 0.1 the error
    /// (4e-15) reaches rounding.
    #[test]
    fn local_error_is_ninth_order() {
        for h in [0.4, 0.3] {
            let ratio = (one_step_error(h) / one_step_error(h / 2.0)).log2();
            assert!((8.5..9.5).contains(&ratio), "h = {h}: log2 ratio {ratio}");
        }
    }

    /// Adaptive over 10 s: the global error follows the tolerance (≤ 100× it; measured 6.4×,
    /// 1.5× and 0.8× at 1e-6, 1e-8, 1e-10), and at 1e-10 DOP853 needs fewer evaluations than
    /// DoPri5 (measured 600 against 1,525).
    #[test]
    fn adaptive_run_matches_the_exact_solution() {
        let t1 = 10.0;
        for tol in [1e-6, 1e-8, 1e-10] {
            let tol = Tolerances {
                rtol: tol,
                atol: tol,
                max_steps: 100_000,
            };
            let mut y = exact(0.0);
            let mut last_t = 0.0;
            let stats = integrate(&mut LimitCycle, &mut y, 0.0, t1, &tol, |_, t, _| {
                last_t = t;
                Ok::<(), ()>(())
            })
            .unwrap();
            assert_eq!(last_t, t1);
            let e = exact(t1);
            let err = (y[0] - e[0]).hypot(y[1] - e[1]);
            assert!(err < 100.0 * tol.rtol, "tol {}: error {err:e}", tol.rtol);
            let mut y5 = exact(0.0);
            let dopri = super::super::dopri5::integrate(
                &mut LimitCycle,
                &mut y5,
                0.0,
                t1,
                &tol,
                |_, _, _| Ok::<(), ()>(()),
            )
            .unwrap();
            if tol.rtol == 1e-10 {
                assert!(stats.rhs_evaluations < dopri.rhs_evaluations);
            }
        }
    }
}
