//! elsync: the paper's model (generated from CasADi), plant, observer, controller,
//! simulator, gain calculator and report.

pub mod input;
pub mod model;

pub mod controller;
pub mod integrate;
pub mod leader;
pub mod measurement;
pub mod network;
pub mod observer;
pub mod plant;
pub mod scenario;
pub mod simulate;
pub mod summary;
pub mod theorem;
pub mod x_map;
