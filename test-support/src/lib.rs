//! Test-only items that more than one crate of the workspace uses. It is a dev-dependency of
//! `elsync-gains` and `elsync` and depends on neither, so it sits below both and no circle can
//! form; nothing here is part of a library's API.

use proptest::test_runner::{Config, RngSeed};

/// The fuzz targets' proptest configuration: `ELSYNC_FUZZ_CASES` cases (the long pass
/// of `scripts/fuzz` sets 10⁶), else 10,000; a fixed seed, so every run draws the same inputs;
/// no failure-persistence files.
pub fn fuzz_config() -> Config {
    let cases = std::env::var("ELSYNC_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000);
    Config {
        cases,
        rng_seed: RngSeed::Fixed(12),
        failure_persistence: None,
        ..Config::default()
    }
}
