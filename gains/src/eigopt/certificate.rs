//! The certificate's upper bound: for a trace-one W ⪰ 0 with g_i = ⟨A_i, W⟩,
//! f* ≤ max over the box ε ≤ p_i ≤ 1 of ⟨g, p⟩.

/// max over the box of ⟨g, p⟩: Σ_i max(g_i, ε g_i).
pub(super) fn box_max(g: &[f64], epsilon: f64) -> f64 {
    g.iter().map(|&x| x.max(epsilon * x)).sum()
}
