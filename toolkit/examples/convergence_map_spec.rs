//! Prints the sweep spec of `elsync report`'s convergence map for the paper's scenario (the
//! default `SweepConfig`: 20 × 20 cells, 4 initial conditions) as JSON: the committed
//! `examples/sweeps/convergence_map.json` (`toolkit/tests/convergence_map.rs` checks that the
//! committed file is this output).
//!
//! ```text
//! cargo run --release -p elsync --example convergence_map_spec > examples/sweeps/convergence_map.json
//! ```

use elsync::report::{map_spec, SweepConfig};
use elsync::sim::correction::Design;
use elsync::sim::scenario::Scenario;

fn main() {
    let spec = map_spec(&Scenario::default(), &SweepConfig::default(), Design::Paper)
        .unwrap_or_else(|e| {
            eprintln!("convergence_map_spec: {e}");
            std::process::exit(1)
        });
    match serde_json::to_string_pretty(&spec) {
        Ok(text) => println!("{text}"),
        Err(e) => {
            eprintln!("convergence_map_spec: internal: {e}");
            std::process::exit(1)
        }
    }
}
