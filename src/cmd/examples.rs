//! `vperf examples [NAME]`: list the bundled vehicles, or print one.

use crate::cli::ExamplesArgs;
use crate::examples::{find, names, EXAMPLES};
use crate::output::write;
use crate::Result;
use anyhow::Context;

pub fn run(args: &ExamplesArgs) -> Result<()> {
    match &args.name {
        None => write::stdout(|w| {
            let width = EXAMPLES.iter().map(|e| e.name.len()).max().unwrap_or(0);
            for e in EXAMPLES {
                writeln!(w, "{:<width$}  {}", e.name, e.title())?;
            }
            Ok(())
        }),
        Some(name) => match find(name) {
            Some(e) => write::stdout(|w| w.write_all(e.text.as_bytes())),
            None => usage!(
                "examples: no bundled example `{name}`; expected one of {}",
                names().join(", ")
            ),
        },
    }
    .context("cannot write to standard output")?;
    Ok(())
}
