//! Empty: it exists so that the host-side `[build-dependencies]` of Cargo.toml take part in
//! feature resolution.
fn main() {}
