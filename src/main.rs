//! The `vperf` binary: parse, dispatch, print errors, set the exit status.

use std::process::ExitCode;
use vperf::cli::{Cli, Command};
use vperf::cmd;

fn run(cli: &Cli) -> vperf::Result<()> {
    match &cli.command {
        Command::Traction(a) => cmd::traction::run(a),
        Command::Topspeed(a) => cmd::topspeed::run(a),
        Command::Grade(a) => cmd::grade::run(a),
        Command::Accel(a) => cmd::accel::run(a),
        Command::Brake(a) => cmd::brake::run(a),
        Command::Ssd(a) => cmd::ssd::run(a),
        Command::Tyre(a) => cmd::tyre::run(a),
        Command::Check(a) => cmd::check::run(a),
        Command::Examples(a) => cmd::examples::run(a),
        Command::Diff(a) => cmd::diff::run(a),
        Command::Completions(a) => cmd::shell::completions(a),
        Command::Man(a) => cmd::shell::man(a),
    }
}

fn main() -> ExitCode {
    let cli = vperf::cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if !e.is_reported() {
                eprintln!("vperf: error: {e}");
            }
            ExitCode::from(e.exit_status())
        }
    }
}
