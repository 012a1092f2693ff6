//! Times every quantity of `elsync gains` (with Lemma 2's and the corrected P) on one of
//! the graph families: `cargo run --release -p elsync-gains --example scale -- N [FAMILY]
//! [sdp|json]`, FAMILY one of star, path, binary-tree, ring, random (default), or
//! random-weights-FAMILY for weights over six decades. Run it under `/usr/bin/time -v` to
//! see peak memory (see gains/benches/README.md). With `json` it only prints the graph as
//! an `elsync gains --graph` file (for `scripts/gains-scale`).

use std::time::Instant;

use elsync_gains::generate::{with_random_weights, Family};
use elsync_gains::{assess, Extra, Gains, GraphAnalysis};

const USAGE: &str =
    "usage: scale N [FAMILY | random-weights-FAMILY] [sdp | json]   (N > 1 followers; \
FAMILY: star, path, binary-tree, ring, random)";

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = match args.next().map(|a| a.parse()) {
        Some(Ok(n)) if n > 1 => n,
        _ => {
            eprintln!("{USAGE}");
            std::process::exit(2);
        }
    };
    let name = args.next().unwrap_or_else(|| "random".into());
    let (base, weighted) = match name.strip_prefix("random-weights-") {
        Some(base) => (base, true),
        None => (name.as_str(), false),
    };
    let Some(family) = Family::ALL.into_iter().find(|f| f.name() == base) else {
        eprintln!("{USAGE}");
        std::process::exit(2);
    };
    let mode = args.next();
    let sdp = mode.as_deref() == Some("sdp");
    let start = Instant::now();
    let topology = match weighted {
        true => with_random_weights(family.topology(n, 1), 6.0, 1),
        false => family.topology(n, 1),
    };
    if mode.as_deref() == Some("json") {
        println!(
            "{}",
            serde_json::to_string(&topology).expect("a topology serialises")
        );
        return;
    }
    let graph = topology
        .validate()
        .expect("every family has a spanning tree");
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
        "{name}, n = {n}: graph {built:?}, everything {:?}; h_max = {:.3}, σ̄ = {:.6}",
        start.elapsed(),
        analysis.h.iter().copied().fold(0.0, f64::max),
        analysis.sigma_max
    );
}
