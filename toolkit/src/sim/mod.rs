//! The closed loop and its parts.

pub mod closed_loop;
pub mod controller;
pub mod leader;
pub mod measurement;
pub mod network;
pub mod observer;
pub mod plant;
pub mod scenario;
pub mod summary;
pub mod theorem;
pub mod x_map;
