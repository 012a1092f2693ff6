//! elsync: the paper's model (generated from CasADi), plant, observer, controller,
//! simulator, gain calculator and report.

pub mod gains_report;
pub mod input;
pub mod integrate;
pub mod model;
pub mod report;
pub mod sim;
