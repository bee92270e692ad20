//! The command line: any words (the input split at white space) through the grammar
//! (`prism-args`), then, for a command that draws a scene, that scene (the built-in one, or a
//! file; paths are relative to `fuzz/`) with the command's overrides, its frames counted against
//! the limit on pixels in all, and one small frame ([`prism_fuzz::draw_small`]). Nothing is
//! written and no GPU is opened: the commands themselves are the CLI tests' work. Oracles: no
//! panic; every error past clap's own usage messages is one line; every pixel in range.

#![no_main]

use std::path::PathBuf;

use clap::Parser;
use libfuzzer_sys::fuzz_target;
use prism_args::scene_input::load_with_overrides;
use prism_args::{Cli, Command, Overrides, check_frames};
use prism_fuzz::{draw_small, names_a_device, one_line};

/// The scene a command draws, its overrides, and the frames it asks for (with the option that
/// asks); `None` for a command that draws no scene.
fn scene_of(command: &Command) -> Option<Result<(Option<PathBuf>, &Overrides, Option<(&str, u32)>), String>> {
    Some(Ok(match command {
        Command::Render(a) => (a.scene.clone(), &a.overrides, a.turntable.map(|n| ("--turntable", n))),
        Command::Info(a) => (a.scene.clone(), &a.overrides, None),
        Command::Compare(a) if !a.all => (a.scene.clone(), &a.overrides, None),
        Command::Bench(a) => (a.scene.clone(), &a.overrides, Some(("--frames", a.frames))),
        Command::Truth(a) => (a.scene.clone(), &a.overrides, None),
        Command::Trace(a) => match a.scene_and_pixel() {
            Ok((scene, _, _)) => (scene, &a.overrides, None),
            Err(e) => return Some(Err(e)),
        },
        Command::Compare(_) | Command::Materials | Command::Diagram(_) => return None,
    }))
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if names_a_device(text) {
        return;
    }
    // clap's usage errors are its own several lines (exit status 2); they are not checked here.
    let Ok(cli) = Cli::try_parse_from(std::iter::once("prism").chain(text.split_whitespace())) else {
        return;
    };
    let (path, overrides, frames) = match scene_of(&cli.command) {
        None => return,
        Some(Err(e)) => return one_line(&e),
        Some(Ok(v)) => v,
    };
    let scene = match load_with_overrides(path.as_deref(), overrides) {
        Ok(scene) => scene,
        Err(e) => return one_line(&e),
    };
    if let Some((option, n)) = frames
        && let Err(e) = check_frames(option, n, scene.width, scene.height)
    {
        return one_line(&e);
    }
    draw_small(scene);
});
