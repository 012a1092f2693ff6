//! A scenario's arm read from its URDF: the file as a serial chain ([`chain`]) and the check
//! that it is the paper's planar two-link arm, with its physical parameters ([`planar_2r`]).
//! The Python side reads the same files (`python -m elsync_symbolic classify`) and says
//! whether the paper's method applies to other arms.

pub mod chain;
pub mod error;
mod geometry;
pub mod planar_2r;

pub use error::UrdfError;

use std::path::Path;

use crate::model::RobotParams;

/// The paper's physical parameters of the arm in the URDF file `path`, gravity `g`.
///
/// # Errors
/// [`UrdfError`]: the file cannot be read or parsed, or its arm is not the paper's.
pub fn robot_params(path: &Path, g: f64) -> Result<RobotParams, UrdfError> {
    let file = path.display().to_string();
    let text = crate::input::read_text(path)
        .map_err(|e| UrdfError::new(&file, (1, 1), "(file)", e.to_string()))?;
    planar_2r::paper_params(&chain::parse(&text, &file)?, g, &file)
}
