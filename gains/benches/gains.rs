//! Scale benchmarks of issue 3, item 8: every quantity of items 3–4 (L+B, H, P, Q, λ̄_P,
//! λ_min(Q), σ̄(L+B), the bound and α's) for n = 2,000 and n = 100,000 followers, and the
//! SDP for the optimal P. Figures: gains/benches/README.md.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use elsync_gains::generate::spanning_tree_digraph;
use elsync_gains::{assess, Gains, GraphAnalysis};

/// Random digraph with a spanning tree and about 5 in-edges per follower (fixed seed).
const IN_DEGREE: usize = 5;

fn everything(c: &mut Criterion) {
    let mut group = c.benchmark_group("items_3_4");
    group.sample_size(10);
    for n in [2_000, 100_000] {
        let topology = spanning_tree_digraph(n, IN_DEGREE, 1);
        group.bench_with_input(BenchmarkId::from_parameter(n), &topology, |b, t| {
            b.iter(|| {
                let graph = t.validate().expect("spanning tree by construction");
                let analysis = GraphAnalysis::new(&graph, false).expect("numerics succeed");
                let gains = Gains::default();
                analysis
                    .lemma2
                    .constants
                    .map(|c| assess(&c, &gains, Some(0.0)))
            })
        });
    }
    group.finish();
}

fn sdp(c: &mut Criterion) {
    let mut group = c.benchmark_group("sdp");
    group.sample_size(10);
    for n in [20, 50] {
        let graph = spanning_tree_digraph(n, IN_DEGREE, 1)
            .validate()
            .expect("spanning tree");
        group.bench_with_input(BenchmarkId::from_parameter(n), &graph, |b, g| {
            b.iter(|| GraphAnalysis::new(g, true).expect("SDP succeeds").optimal)
        });
    }
    group.finish();
}

criterion_group!(benches, everything, sdp);
criterion_main!(benches);
