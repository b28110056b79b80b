//! `vperf diff EXPECTED.csv ACTUAL.csv [--rel X] [--abs Y] [--quiet]`:
//! compares two vperf tables within the rounding of their fixed decimals
//! (the rules are in [`crate::csvdiff`]), for golden files in CI.
//!
//! Exit status: 0 equal within the tolerance, 1 different (report on
//! standard output), 2 invalid invocation. An input that cannot be read
//! (missing, not UTF-8) is a file named on the command line that cannot be
//! used, so it is an invalid invocation (exit status 2), like an invalid vehicle
//! file; so are a table that is not CSV and tables with different headers,
//! which cannot be compared. Status 1 therefore always means "compared, and
//! they differ".

use crate::cli::DiffArgs;
use crate::csvdiff::{self, DiffError, Side, Tolerance};
use crate::output::write;
use crate::{Error, Result};
use anyhow::Context;
use std::io::Read;
use std::path::Path;

/// Differences listed before the rest are only counted.
const LISTED: usize = 10;

pub fn run(args: &DiffArgs) -> Result<()> {
    // --rel and --abs are checked (finite, zero or more) when read.
    let tol = Tolerance {
        rel: args.rel,
        abs: args.abs,
    };
    if args.expected.as_os_str() == "-" && args.actual.as_os_str() == "-" {
        usage!("diff: only one of the two tables can be standard input (`-`)");
    }
    let left = read(&args.expected)?;
    let right = read(&args.actual)?;
    let (ln, rn) = (name(&args.expected), name(&args.actual));
    let comparison = csvdiff::compare(&left, &right, &tol).map_err(|e| match e {
        DiffError::Csv { side, message } => Error::Usage(format!(
            "{}: not a valid CSV table: {message}",
            pick(side, &ln, &rn)
        )),
        DiffError::Empty { side } => Error::Usage(format!(
            "{}: empty, expected a CSV header row",
            pick(side, &ln, &rn)
        )),
        DiffError::Header {
            column,
            left,
            right,
        } => Error::Usage(format!(
            "the headers differ at column {column}: {} in {ln}, {} in {rn}; tables with different columns cannot be compared",
            left.map_or("no column".to_string(), |c| format!("`{c}`")),
            right.map_or("no column".to_string(), |c| format!("`{c}`")),
        )),
    })?;
    if comparison.is_equal() {
        return Ok(());
    }
    if !args.quiet {
        let report = comparison.report(&ln, &rn, LISTED);
        write::stdout(|w| w.write_all(report.as_bytes()))
            .context("cannot write to standard output")?;
    }
    Err(Error::Differences(comparison.differences.len()))
}

fn pick<'a>(side: Side, left: &'a str, right: &'a str) -> &'a str {
    match side {
        Side::Left => left,
        Side::Right => right,
    }
}

fn name(path: &Path) -> String {
    if path.as_os_str() == "-" {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    }
}

/// The text of a table; a file that cannot be read is an invalid argument.
fn read(path: &Path) -> Result<String> {
    let text = if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map(|_| s)
            .map_err(|e| Error::Usage(format!("cannot read the table from standard input: {e}")))?
    } else {
        std::fs::read_to_string(path)
            .map_err(|e| Error::Usage(format!("cannot read {}: {e}", path.display())))?
    };
    Ok(text)
}
