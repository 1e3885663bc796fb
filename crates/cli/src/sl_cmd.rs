//! `shadermaps sl`: the shading-language tools. `sl check FILE.sl…` compiles every file and
//! prints every diagnostic (file:line:column and a caret excerpt, codespan style) — exit 2 when
//! any file has errors, 0 otherwise; `sl ir FILE.sl` prints the verified IR.

use anyhow::{bail, Result};
use clap::{Args, Subcommand};
use std::path::PathBuf;

/// `shadermaps sl` flags.
#[derive(Args, Debug, Clone)]
pub struct SlArgs {
    #[command(subcommand)]
    command: SlCommand,
}

#[derive(Subcommand, Debug, Clone)]
enum SlCommand {
    /// Compile shaders and report every error with its location (exit 2 on any error).
    Check {
        /// Shader files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Extra `#include` directories (the standard shaders are always searched).
        #[arg(short = 'I', long = "include")]
        include: Vec<PathBuf>,
    },
    /// Print every built-in function: signature, FLOPs charged, where it may be used.
    Builtins,
    /// Compile one shader and print its IR.
    Ir {
        /// Shader file.
        file: PathBuf,
        /// Extra `#include` directories.
        #[arg(short = 'I', long = "include")]
        include: Vec<PathBuf>,
    },
}

/// Include directories: the given ones, then the standard shaders.
fn include_dirs(mut dirs: Vec<PathBuf>) -> Vec<PathBuf> {
    dirs.push(PathBuf::from(scenes::sl_adapter::library::STANDARD_SHADERS));
    dirs
}

/// Run `shadermaps sl …`.
pub fn run(args: SlArgs) -> Result<()> {
    match args.command {
        SlCommand::Check { files, include } => check(&files, &include_dirs(include)),
        SlCommand::Builtins => {
            crate::out!("{}", sl::ir::reference::builtin_reference())?;
            Ok(())
        }
        SlCommand::Ir { file, include } => {
            match sl::compile(sl::Input::Path(&file), &include_dirs(include)) {
                Ok(shader) => {
                    crate::out!("{}", shader.ir_text())?;
                    Ok(())
                }
                Err(d) => {
                    eprint!("{}", d.render_to_string());
                    bail!("`{}` does not compile", file.display())
                }
            }
        }
    }
}

/// Compile each file, printing its diagnostics (warnings too) on stderr and `FILE: ok` on stdout.
fn check(files: &[PathBuf], include: &[PathBuf]) -> Result<()> {
    let mut failed = 0;
    for f in files {
        match sl::compile(sl::Input::Path(f), include) {
            Ok(shader) => {
                eprint!("{}", shader.warnings.render_to_string());
                crate::out!("{}: ok\n", f.display())?;
            }
            Err(d) => {
                eprint!("{}", d.render_to_string());
                failed += 1;
            }
        }
    }
    if failed > 0 {
        bail!("{failed} of {} shader files have errors", files.len());
    }
    Ok(())
}
