//! No code. This crate's dependency list makes every build of the workspace (`cargo test`,
//! `cargo build -p elsync`, maturin's build of the bindings) resolve the same features for
//! each dependency, so Cargo compiles each one once; see its Cargo.toml.
