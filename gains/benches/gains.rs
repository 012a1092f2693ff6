//! Scale benchmarks: every quantity of the graph analysis (L+B, H, P, Q, λ̄_P,
//! λ_min(Q), σ̄(L+B), the bound and α's) for n = 2,000 and n = 100,000 followers, and the
//! SDP for the optimal P. Figures: gains/benches/README.md.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use elsync_gains::generate::{spanning_tree_digraph, with_random_weights, Family};
use elsync_gains::{assess, Extra, Gains, GraphAnalysis};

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

/// Each family at n = 100,000 and 200,000, unit weights and weights
/// over six decades, with Lemma 2's and the corrected P (target at 100,000: each ≤ 5 s,
/// ≤ 1 GiB). `scripts/gains-scale` runs the same graphs through the CLI with peak RSS.
fn families(c: &mut Criterion) {
    let mut group = c.benchmark_group("families");
    group.sample_size(10);
    for n in [100_000, 200_000] {
        for family in Family::ALL {
            for weighted in [false, true] {
                let t = match weighted {
                    true => with_random_weights(family.topology(n, 1), 6.0, 1),
                    false => family.topology(n, 1),
                };
                let graph = t.validate().expect("every family has a spanning tree");
                let id = format!(
                    "{}{}/{n}",
                    family.name(),
                    if weighted { "-weights" } else { "" }
                );
                group.bench_with_input(BenchmarkId::from_parameter(id), &graph, |b, g| {
                    let extra = Extra {
                        corrected: true,
                        optimal: false,
                    };
                    b.iter(|| GraphAnalysis::with_extra(g, extra).expect("numerics succeed"))
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, everything, sdp, families);
criterion_main!(benches);
