//! The `prism` command line: `prism render`, `prism info`, `prism materials` (see `src/cli`).
//!
//! Errors are printed as one line and give exit status 1; there is no panic on bad input.

mod args;
mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = args::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("prism: error: {e}");
            ExitCode::FAILURE
        }
    }
}
