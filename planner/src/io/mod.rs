//! File formats: job files ([`job`]) and sampled trajectories as CSV ([`csv`]).
//!
//! Formats feed the algorithms, never the reverse: nothing outside `io` and `plan` reads a job.

pub mod csv;
pub mod job;
