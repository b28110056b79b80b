//! vperf: road-vehicle longitudinal performance.
//!
//! - [`model`]: the physics core, pure functions on SI values.
//! - [`vehicle`] and [`units`]: the TOML vehicle file and unit strings.
//! - [`cli`], [`cmd`]: the command line, one module per subcommand.
//! - [`output`]: CSV, JSON and PNG writers.
//! - [`diagram`]: each command's diagram as a plot figure.
//! - [`examples`]: the bundled example vehicles.
//! - [`csvdiff`]: comparing two CSV tables within their rounding (`vperf diff`).
//! - [`error`]: the error of a run and its exit status.

// First, so that its `usage!` macro is in scope in every module below.
#[macro_use]
pub mod error;

pub mod cli;
pub mod cmd;
pub mod csvdiff;
pub mod diagram;
pub mod examples;
pub mod model;
pub mod output;
pub mod units;
pub mod vehicle;

pub use error::{Error, Result};
