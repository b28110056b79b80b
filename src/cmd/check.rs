//! `vperf check VEHICLE`: parse and validate a vehicle file, nothing else.
//! Also the baseline of the start-up benchmark (a process that only starts
//! and parses the TOML).

use super::load_with;
use crate::cli::CheckArgs;
use crate::output::write;
use crate::Result;
use anyhow::Context;

pub fn run(args: &CheckArgs) -> Result<()> {
    let loaded = load_with(&args.vehicle, &args.set)?;
    let v = &loaded.vehicle;
    write::stdout(|w| {
        writeln!(
            w,
            "{}: ok: {} ({:.0} kg, {} gear{}, {})",
            args.vehicle,
            v.name,
            v.body.mass,
            v.transmission.gears(),
            if v.transmission.gears() == 1 { "" } else { "s" },
            v.transmission.drive.name()
        )
    })
    .context("cannot write to standard output")?;
    Ok(())
}
