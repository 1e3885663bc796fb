//! `shadermaps` — render procedurally shaded animations with and without shadermaps.
//!
//! The binary turns raw flags into a validated [`config`] before any work, runs the command, and
//! reports any error as one line on stderr with exit code 2 (never a panic or a backtrace).
//! Standard output is written through [`out!`] ([`stdout`]): a closed pipe ends quietly with
//! status 0.

mod compare;
mod config;
mod filtertest;
mod paper;
mod render_cmd;
mod report;
mod sl_cmd;
mod stdout;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Render procedurally shaded animations with shadermaps (Jones, Perry, Callahan 2001).
#[derive(Parser, Debug)]
#[command(name = "shadermaps", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List the built-in scenes.
    Scenes,
    /// Render an animation (shadermap or direct shading) to images and stats.json.
    Render(config::RenderArgs),
    /// Render an animation with and without shadermaps and write report.html and summary.json.
    Compare(config::CompareArgs),
    /// Render the texture-filter torture scene with each filter and print its error.
    Filtertest(filtertest::FiltertestArgs),
    /// Shading-language tools: `sl check FILE.sl…`, `sl ir FILE.sl`.
    Sl(sl_cmd::SlArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version are successes; usage errors exit 2 like every other error.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Scenes => scenes::builtin::SCENES.iter().try_for_each(|s| {
            out!("{:10} {}\n", s.name, s.description).map_err(anyhow::Error::from)
        }),
        Command::Render(args) => config::RenderConfig::from_args(args).and_then(render_cmd::run),
        Command::Compare(args) => config::CompareConfig::from_args(args).and_then(compare::run),
        Command::Filtertest(args) => filtertest::run(args),
        Command::Sl(args) => sl_cmd::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of our output went away: nothing more to say (as ripgrep does).
        Err(e)
            if e.chain()
                .filter_map(|c| c.downcast_ref::<stdout::StdoutError>())
                .any(stdout::StdoutError::is_broken_pipe) =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("shadermaps: error: {e:#}");
            ExitCode::from(2)
        }
    }
}
