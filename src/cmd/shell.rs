//! `vperf completions SHELL` and `vperf man [COMMAND]`: shell integration
//! generated from the clap definition in [`crate::cli`], so completions and
//! the manual never drift from `--help`.

use crate::cli::{Cli, CompletionsArgs, ManArgs};
use crate::output::write;
use crate::Result;
use anyhow::Context;
use clap::CommandFactory;

/// Prints the completion script of `args.shell`.
pub fn completions(args: &CompletionsArgs) -> Result<()> {
    let mut cmd = Cli::command();
    // Rendered into memory first: clap_complete panics on a write error,
    // and a closed pipe (`| head`) is not an error.
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "vperf", &mut script);
    write::stdout(|w| w.write_all(&script)).context("cannot write to standard output")?;
    Ok(())
}

/// Prints the roff manual page of vperf, or of one command.
pub fn man(args: &ManArgs) -> Result<()> {
    let mut cmd = Cli::command();
    // Building gives each subcommand its page name (`vperf-traction`) and
    // its usage line (`vperf traction`).
    cmd.build();
    let page = match &args.command {
        None => cmd,
        Some(name) => match cmd.find_subcommand(name) {
            Some(sub) => sub.clone(),
            None => usage!(
                "man: no command `{name}`; expected one of {}",
                cmd.get_subcommands()
                    .map(|s| s.get_name())
                    .filter(|&n| n != "help")
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        },
    };
    let mut roff = Vec::new();
    clap_mangen::Man::new(page)
        .render(&mut roff)
        .context("cannot render the manual page")?;
    write::stdout(|w| w.write_all(&roff)).context("cannot write to standard output")?;
    Ok(())
}
