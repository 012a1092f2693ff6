//! `elsync export`: one follower's controller as a crate of its own, to build and deploy on
//! the robot. The crate holds the follower crate's source (the code the simulator runs), the
//! follower's constants ([`spec::FollowerSpec`]), an `extern "C"` interface with its header,
//! a README for the integrator, and tests that replay the simulator's first samples
//! ([`record`]) bit for bit, in Rust and from C.
//!
//! [`generate`] is pure and returns the files; [`write`] is the only I/O.

pub mod error;
pub mod record;
pub mod render;
pub mod sampled;
pub mod spec;
pub mod write;

pub use error::ExportError;
pub use render::generate;
pub use sampled::{sampled_scenario, GOLDEN_SAMPLES};
pub use spec::FollowerSpec;
pub use write::write;
