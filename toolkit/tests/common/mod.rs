//! Helpers shared by integration tests (each test file that needs them declares `mod common;`).

#![allow(dead_code)]

pub mod cli;
pub mod csv;
pub mod json_schema;
pub mod random_case;
pub mod refusal;
