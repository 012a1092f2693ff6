//! The interior-point method stops on its certified gap: at the requested
//! tolerance, with the value a dense λ_min(Q) of the returned P and the bound above it, on
//! the shapes that made it stall before (a complete digraph, whose λ_min is tiny against
//! ‖Q‖) and on a directed path (h_i up to n, so P spans two decades).

use elsync_gains::eigopt::{self, Method, Settings, Stop};
use elsync_gains::generate::{complete_digraph, Family};
use elsync_gains::matrices::GraphMatrices;
use elsync_gains::{spectra, Topology};

/// The target gap.
const GAP: f64 = 1e-4;

/// Solves `t` by the interior-point method at [`GAP`] and checks the certificate.
fn certified(t: &Topology) {
    let m = GraphMatrices::new(&t.validate().unwrap());
    let h = m.h().unwrap();
    let y = m.left_h().unwrap();
    let warm: Vec<f64> = y.iter().zip(&h).map(|(y, h)| y / h).collect();
    let settings = Settings {
        gap_tolerance: GAP,
        max_iterations: 200,
        max_seconds: 120.0,
    };
    let s = eigopt::optimal_p_by(Method::InteriorPoint, &m, &h, &warm, settings, |_| {}).unwrap();
    assert_eq!(
        s.stop,
        Stop::Gap,
        "stopped by {:?} at gap {}",
        s.stop,
        s.gap
    );
    assert!(s.gap <= GAP, "gap {} above the tolerance {GAP}", s.gap);
    // The value is λ_min(Q) of the returned P, recomputed independently (dense eigenvalues:
    // 1e-12 relative is their rounding on these O(n)-sized matrices).
    let check = spectra::spectrum(&m, &s.p).unwrap().lambda_min;
    assert!((check - s.value).abs() <= 1e-12 * check.abs().max(1.0));
    assert!(s.value >= s.warm_start_value && s.value > 0.0);
    // value ≤ bound up to the bound's rounding: a sum of n terms of size up to ‖Q‖/n that
    // cancel down to λ_min, so an error up to n·u·‖Q‖ (the eigopt module docs), with
    // ‖Q‖ ≤ 2‖L+B‖₂ ≤ 2√(‖L+B‖₁‖L+B‖_∞) for p ≤ 1.
    let a = m.l_plus_b().to_dense();
    let n = m.len();
    let row = (0..n)
        .map(|i| (0..n).map(|k| a[(i, k)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let col = (0..n)
        .map(|k| (0..n).map(|i| a[(i, k)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let rounding = n as f64 * f64::EPSILON * 2.0 * (row * col).sqrt();
    assert!(
        s.value <= s.bound + rounding,
        "value {} above the bound {} (rounding allowance {rounding:e})",
        s.value,
        s.bound
    );
    assert!(s.p.iter().all(|&p| p >= s.epsilon && p <= 1.0));
}

#[test]
fn a_complete_digraph_is_certified_at_the_tolerance() {
    certified(&complete_digraph(200));
}

#[test]
fn a_directed_path_is_certified_at_the_tolerance() {
    certified(&Family::Path.topology(150, 0));
}
