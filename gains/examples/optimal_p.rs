//! Times the optimal diagonal P ([`elsync_gains::eigopt`]) on one graph and prints one JSON
//! object: `cargo run --release -p elsync-gains --example optimal_p -- FAMILY N [GAP] [SECONDS]`, with
//! FAMILY one of `bench` (the benchmark digraphs, in-degree 5, seed 1), `ring`, `random`
//! (random sparse weighted digraph, mean in-degree 4, seed 1) or `complete`; GAP the relative
//! gap tolerance (default 1e-6), SECONDS the time budget (default 120). Run it under
//! `/usr/bin/time -v` for peak memory. With `sdp` as a fifth argument the clarabel SDP is
//! also solved (small n only); with `ipm`, `bundle` or `ascent` that method is used
//! whatever n (default: [`eigopt::Method::for_size`]).

use std::time::Instant;

use elsync_gains::eigopt::{self, Method, Settings};
use elsync_gains::generate::{
    complete_digraph, random_sparse_digraph, spanning_tree_digraph, Family,
};
use elsync_gains::matrices::GraphMatrices;
use elsync_gains::{sdp, spectra};
use serde_json::json;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (family, n) = match args.as_slice() {
        [family, n, ..] => (family.as_str(), n.parse::<usize>().unwrap_or(0)),
        _ => usage(),
    };
    let gap = args
        .get(2)
        .map_or(1e-6, |g| g.parse().unwrap_or_else(|_| usage()));
    let topology = match family {
        "bench" => spanning_tree_digraph(n, 5, 1),
        "ring" => Family::Ring.topology(n, 0),
        "random" => random_sparse_digraph(n, 4, 1),
        "complete" => complete_digraph(n),
        _ => usage(),
    };
    let graph = topology.validate().expect("generated with a spanning tree");
    let start = Instant::now();
    let m = GraphMatrices::new(&graph);
    let h = m.h().expect("h");
    let y = m.left_h().expect("y");
    let warm: Vec<f64> = y.iter().zip(&h).map(|(y, h)| y / h).collect();
    let settings = Settings {
        gap_tolerance: gap,
        max_seconds: args
            .get(3)
            .map_or(120.0, |t| t.parse().unwrap_or_else(|_| usage())),
        ..Settings::default()
    };
    let method = match args.get(4).map(String::as_str) {
        Some("ipm") => Method::InteriorPoint,
        Some("bundle") => Method::Bundle,
        Some("ascent") => Method::Ascent,
        _ => Method::for_size(n),
    };
    let solve = eigopt::optimal_p_by(method, &m, &h, &warm, settings, |s| {
        eprintln!(
            "{:4} value {:.9e} bound {:.9e} gap {:.2e}",
            s.iteration,
            s.value,
            s.bound,
            s.gap()
        );
    })
    .expect("optimiser");
    let seconds = start.elapsed().as_secs_f64();
    let spectrum = spectra::spectrum(&m, &solve.p).ok();
    let check = spectrum.as_ref().map(|s| s.lambda_min);
    let lowest: Option<Vec<f64>> = spectrum
        .and_then(|s| s.all)
        .map(|a| a.into_iter().take(8).collect());
    let reference = (args.get(4).map(String::as_str) == Some("sdp"))
        .then(|| sdp::optimal_p(&m, solve.epsilon).expect("sdp").t_solver);
    let out = json!({
        "family": family, "n": n, "nnz": m.l_plus_b().compute_nnz(), "wall_s": seconds,
        "value": solve.value, "bound": solve.bound, "gap": solve.gap, "stop": solve.stop,
        "method": solve.method, "iterations": solve.iterations, "serious_steps": solve.serious_steps,
        "warm_start_value": solve.warm_start_value, "eigen_solver": solve.eigen_solver,
        "eigen_converged": solve.eigen_converged, "lambda_min_check": check, "lowest_eigenvalues": lowest,
        "sdp_t": reference,
    });
    println!("{out}");
}

fn usage() -> ! {
    eprintln!(
        "usage: optimal_p bench|ring|random|complete N [GAP] [SECONDS] [sdp|ipm|bundle|ascent]"
    );
    std::process::exit(2)
}
