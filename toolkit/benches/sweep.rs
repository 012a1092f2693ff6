//! The convergence sweep of `elsync report` on the paper's scenario. The full map is
//! 20 × 20 cells × 4 initial conditions = 1,600 runs of 10 s; criterion needs ≥ 10 samples,
//! so this measures a 5 × 5 × 4 slice (100 runs, the same per-run work) and the full map's
//! time is 16 × this on the same machine (the closing note also times `elsync report`).

use criterion::{criterion_group, criterion_main, Criterion};
use elsync::report::region::Region;
use elsync::report::{convergence_map, SweepConfig};
use elsync::sim::correction::Design;
use elsync::sim::scenario::Scenario;

fn bench(c: &mut Criterion) {
    let scenario = Scenario::default();
    let prepared = scenario.prepare().expect("paper scenario");
    let analysis =
        elsync_gains::GraphAnalysis::new(&prepared.checked().graph, true).expect("analysis");
    let zbar0 = elsync::sim::run::run(&prepared)
        .expect("paper run")
        .summary
        .theorem
        .zbar0;
    let region = Region::new(&analysis, &scenario, zbar0).expect("region");
    let config = SweepConfig {
        size: 5,
        ..SweepConfig::default()
    };
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("paper_5x5x4_runs_of_10s", |b| {
        b.iter(|| {
            convergence_map::run(&scenario, &config, &region, Design::Paper, || {}).expect("sweep")
        });
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
