//! `shadermaps` — render procedurally shaded animations with and without shadermaps.
//!
//! The binary turns raw flags into a validated [`config`] before any work, runs the command, and
//! reports any error as one line on stderr with exit code 2 (never a panic or a backtrace).
//! Standard output is written through [`out!`] ([`stdout`]): a closed pipe ends quietly with
//! status 0.

mod compare;
mod config;
mod export_cmd;
mod filtertest;
mod heap;
mod paper;
mod render_cmd;
mod report;
mod rib_cmd;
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
    /// Write a built-in scene as a RenderMan RIB file (all frames).
    Export(export_cmd::ExportArgs),
}

fn main() -> ExitCode {
    heap::keep_freed_memory();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // Usage errors are one line and exit 2 like every other error.
        Err(e) if e.use_stderr() => {
            eprintln!("shadermaps: error: {}", usage_line(&e.render().to_string()));
            return ExitCode::from(2);
        }
        // Help and version are successes.
        Err(e) => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
    };
    let result = match cli.command {
        Command::Scenes => scenes::builtin::SCENES.iter().try_for_each(|s| {
            out!("{:10} {}\n", s.name, s.description).map_err(anyhow::Error::from)
        }),
        Command::Render(args) if rib_cmd::is_rib(&args.scene) => rib_cmd::run(args),
        Command::Render(args) => config::RenderConfig::from_args(args).and_then(render_cmd::run),
        Command::Compare(args) => config::CompareConfig::from_args(args).and_then(compare::run),
        Command::Filtertest(args) => filtertest::run(args),
        Command::Sl(args) => sl_cmd::run(args),
        Command::Export(args) => export_cmd::run(args),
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
            eprintln!("shadermaps: error: {}", one_line(&e));
            // Interrupted (Ctrl-C): the shell's 128 + SIGINT.
            let interrupted = e.downcast_ref::<render_cmd::Interrupted>().is_some();
            ExitCode::from(if interrupted { 130 } else { 2 })
        }
    }
}

/// A clap usage error (several lines: message, values, tip, usage) as one line: the lines
/// before the usage, joined, then a pointer to `--help`.
fn usage_line(rendered: &str) -> String {
    let text: Vec<&str> = rendered
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    let text = text.join(" ");
    format!(
        "{} (see --help)",
        text.strip_prefix("error: ").unwrap_or(&text)
    )
}

/// An error and its causes as one line, `a: b: c`, leaving out a cause whose text the message
/// before it already contains (errors that print their source, e.g. `cannot access X: {source}`).
fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    let mut previous = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !previous.contains(&text) {
            if !line.is_empty() {
                line.push_str(": ");
            }
            line.push_str(&text);
        }
        previous = text;
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cause_already_in_its_message_is_not_repeated() {
        let io = || std::io::Error::other("Is a directory (os error 21)");
        let wrapped = render::error::ImageError::Io {
            path: "out/x.png".into(),
            source: io(),
        };
        let e = anyhow::Error::new(wrapped).context("frame 3");
        assert_eq!(
            one_line(&e),
            "frame 3: cannot access out/x.png: Is a directory (os error 21)"
        );
        // A cause not in the message is kept.
        let e = anyhow::Error::new(io()).context("cannot write `stats.json`");
        assert_eq!(
            one_line(&e),
            "cannot write `stats.json`: Is a directory (os error 21)"
        );
    }

    #[test]
    fn a_usage_error_is_one_line() {
        let rendered = "error: invalid value 'fast' for '--mode <MODE>'\n  [possible values: shadermap, direct]\n\nFor more information, try '--help'.\n";
        assert_eq!(
            usage_line(rendered),
            "invalid value 'fast' for '--mode <MODE>' [possible values: shadermap, direct] (see --help)"
        );
    }
}
