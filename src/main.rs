//! The `sphrs` command: run scenes, inspect them, benchmark the stepping.

mod cli;

use clap::Parser;

fn main() {
    let args = cli::Cli::parse();
    if let Err(message) = cli::dispatch(args) {
        eprintln!("error: {message}");
        std::process::exit(1);
    }
}
