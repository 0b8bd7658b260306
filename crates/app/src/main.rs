//! The `hysfric` command line: parses it, sets up logging, runs the subcommand, and on error
//! prints `error: …` and exits with code 2.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use hysfric::cli::Cli;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let level = match (cli.quiet, cli.verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        _ => "debug",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| level.into());
    let terminal = std::io::stderr().is_terminal();
    use hysfric::progress::{set_mode, LogWriter, Mode};
    set_mode(match (cli.quiet || cli.log_json, terminal) {
        (true, _) => Mode::Off,
        (false, true) => Mode::Bar,
        (false, false) => Mode::Lines,
    });
    let logs = tracing_subscriber::fmt().with_env_filter(filter).with_writer(LogWriter);
    if cli.log_json {
        logs.json().with_ansi(false).init();
    } else {
        // Colour codes only for a terminal: logs of sweeps and SLURM tasks are files.
        logs.with_ansi(terminal).init();
    }
    hysfric::interrupt::install();
    match hysfric::commands::dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ (hysfric::AppError::Interrupted { .. } | hysfric::AppError::SweepInterrupted { .. })) => {
            eprintln!("stopped: {e}");
            ExitCode::from(hysfric::interrupt::EXIT_CODE)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
