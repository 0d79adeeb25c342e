//! Path-constrained motion (thesis Ch. 5).

pub mod rows;
pub mod solver;

pub use rows::{ConeRow, JerkConeRow, JerkRow, KnotRows, LinearRow, RowSource};
