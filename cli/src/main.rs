//! The `prism` command line: `render`, `info`, `materials`, `compare`, `bench`, `trace`, `truth`,
//! `diagram` (docs/cli.md).
//!
//! One module per subcommand, in the order `prism --help` lists them, beside the shared input:
//!
//! | module | what it holds |
//! |---|---|
//! | `args` (crate `prism-args`) | the grammar (clap): subcommands, options, the parsers of their values, and the scene a command starts from (`scene_input`) |
//! | [`render`] | `prism render`: one frame or a turntable, to PNG and EXR |
//! | [`view`] | `prism render --view`: a debug view coloured, with its key |
//! | [`info`] | `prism info`: what a scene contains, then one frame's counts and times per stage |
//! | [`materials`] | `prism materials`: the index table |
//! | [`compare`] | `prism compare`: the CPU against wgpu, against the scene's tolerance |
//! | [`html`] | `prism compare --html`: the comparison as one self-contained page |
//! | [`compare_all`] | `prism compare --all`: every scene, peer and texture model as one table |
//! | [`bench`] | `prism bench`: per-stage times, then run time against error; or the CPU against wgpu |
//! | [`trace`] | `prism trace`: every fragment at one pixel, stage by stage, as text or JSON |
//! | [`truth`] | `prism truth`: the analytic reference image, its convergence, and prism against it |
//! | [`diagram`] | `prism diagram`: the lecture's figures, drawn by `prism-figures` |
//!
//! Every failure is one line on stderr (`prism: error: FILE:LINE:COL: KEY: fault`) and exit
//! status 1; clap's own usage errors exit with status 2. Nothing panics on bad input.

mod bench;
mod compare;
mod compare_all;
mod diagram;
mod html;
mod info;
mod materials;
mod render;
mod trace;
mod truth;
mod view;

use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use prism_args as args;
use prism_args::scene_input;
use prism_args::{CliResult, Command};

/// Parses the command line, runs it, and turns a failure into its one line and exit status 1.
fn main() -> ExitCode {
    let args = args::Cli::parse();
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("prism: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Runs a parsed command line: each subcommand to its module.
fn run(cli: args::Cli) -> CliResult<()> {
    match cli.command {
        Command::Render(a) => render::render_command(a),
        Command::Info(a) => info::info_command(a),
        Command::Materials => {
            print!("{}", materials::materials_table());
            Ok(())
        }
        Command::Compare(a) => compare::compare_command(a),
        Command::Bench(a) => bench::bench_command(a),
        Command::Trace(a) => trace::trace_command(a),
        Command::Truth(a) => truth::truth_command(a),
        Command::Diagram(a) => diagram::diagram_command(a),
    }
}

/// A duration in milliseconds, the unit every report prints.
fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The wgpu backend a command line names.
fn wgpu_backend(b: args::Backend) -> prism_gpu::Backend {
    match b {
        args::Backend::Vulkan => prism_gpu::Backend::Vulkan,
        args::Backend::Gl => prism_gpu::Backend::Gl,
    }
}
