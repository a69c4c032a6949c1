//! The `sphrs` command: run scenes, inspect them, benchmark the stepping.

mod cli;

use clap::Parser;

/// Exit codes: 0 success, 1 other failures, 2 bad input (clap's own for bad flags too),
/// 3 a diverged simulation, 4 output that could not be written (`sphrs::failure`).
fn main() -> std::process::ExitCode {
    let args = cli::Cli::parse();
    match cli::dispatch(args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("error: {failure}");
            std::process::ExitCode::from(failure.code)
        }
    }
}
