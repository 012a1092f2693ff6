//! Times every quantity of `elsync gains` on a random digraph with a spanning tree:
//! `cargo run --release -p elsync-gains --example scale -- N [sdp]`. Run it under
//! `/usr/bin/time -v` to see peak memory (see gains/benches/README.md).

use std::time::Instant;

use elsync_gains::generate::spanning_tree_digraph;
use elsync_gains::{assess, Extra, Gains, GraphAnalysis};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = match args.next().map(|a| a.parse()) {
        Some(Ok(n)) if n > 1 => n,
        _ => {
            eprintln!("usage: scale N [sdp]   (N > 1 followers)");
            std::process::exit(2);
        }
    };
    let sdp = args.next().as_deref() == Some("sdp");
    let start = Instant::now();
    let graph = spanning_tree_digraph(n, 5, 1)
        .validate()
        .expect("generated with a spanning tree");
    let built = start.elapsed();
    let analysis = match GraphAnalysis::with_extra(
        &graph,
        Extra {
            corrected: true,
            optimal: sdp,
        },
    ) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let gains = Gains::default();
    let others = analysis.corrected.iter().chain(&analysis.optimal);
    for pa in std::iter::once(&analysis.lemma2).chain(others) {
        let bound = pa
            .constants
            .map(|c| assess(&c, &gains, Some(0.0)).kc2_bound);
        println!(
            "{:?}: λ_min(Q) = {:.6e}, λ̄_P = {:.6e}, k_c2 bound = {bound:?}",
            pa.choice, pa.lambda_min_q, pa.lambda_max_p
        );
    }
    println!(
        "n = {n}: graph {built:?}, everything {:?}; h_max = {:.3}, σ̄ = {:.6}",
        start.elapsed(),
        analysis.h.iter().copied().fold(0.0, f64::max),
        analysis.sigma_max
    );
}
