//! The `hysfric` command line: parses it, sets up logging, runs the subcommand, and on error
//! prints `error: …` and exits with code 2.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use hysfric::cli::Cli;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let level = match cli.verbose {
        0 => "warn",
        1 => "info",
        _ => "debug",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| level.into());
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        // Colour codes only for a terminal: logs of sweeps and SLURM tasks are files.
        .with_ansi(std::io::stderr().is_terminal())
        .init();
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
