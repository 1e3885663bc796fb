//! `shadermaps sl`: the shading-language tools. `sl check FILE.sl…` compiles every file and
//! prints every diagnostic (file:line:column and a caret excerpt, codespan style) — exit 2 when
//! any file has errors, 0 otherwise; `sl ir FILE.sl` prints the verified IR; `sl factor FILE.sl
//! [--static G…] [--dynamic PARAM…] [--ir]` factors a surface shader automatically
//! (`sl::factor`) and prints the split (channels, FLOPs, source lines per phase).

use anyhow::{bail, Result};
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};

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
    /// Factor a surface shader automatically and print the split.
    Factor {
        /// Shader file.
        file: PathBuf,
        /// A current-space global (P, N, dPdu, dPdv) to take as static: current space is
        /// shader space for this shader's use of it.
        #[arg(long = "static", value_name = "NAME")]
        statics: Vec<String>,
        /// A parameter that animates (parameters are static by default).
        #[arg(long = "dynamic", value_name = "PARAM")]
        dynamics: Vec<String>,
        /// The lights are fixed: diffuse lighting of static normals moves into the static phase
        /// (with `--static P --static N`; a host must give the static phase its lights).
        #[arg(long)]
        static_lights: bool,
        /// FLOPs per value the dynamic phase may recompute to save channels.
        #[arg(long, default_value_t = sl::factor::cut::RECOMPUTE_FLOPS)]
        recompute_flops: u64,
        /// Also print the IR of both generated phases.
        #[arg(long)]
        ir: bool,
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
            let shader = compile_one(&file, include)?;
            crate::out!("{}", shader.ir_text())?;
            Ok(())
        }
        SlCommand::Factor {
            file,
            statics,
            dynamics,
            static_lights,
            recompute_flops,
            ir,
            include,
        } => {
            let ctx = sl::factor::StaticContext {
                dynamic_params: dynamics,
                recompute_flops,
                static_lights,
                ..Default::default()
            };
            factor(&file, &statics, ctx, ir, include)
        }
    }
}

/// Compile one file or print its diagnostics and fail.
fn compile_one(file: &Path, include: Vec<PathBuf>) -> Result<sl::CompiledShader> {
    sl::compile(sl::Input::Path(file), &include_dirs(include)).or_else(|d| {
        eprint!("{}", d.render_to_string());
        bail!("`{}` does not compile", file.display())
    })
}

/// `sl factor`: the automatic split of one surface shader.
fn factor(
    file: &Path,
    statics: &[String],
    mut ctx: sl::factor::StaticContext,
    ir: bool,
    include: Vec<PathBuf>,
) -> Result<()> {
    use sl::factor::staticness::SHADER_SPACE_GLOBALS;
    for name in statics {
        match SHADER_SPACE_GLOBALS.iter().find(|g| g.name() == name) {
            Some(g) => ctx.static_globals.push(*g),
            None => bail!("--static {name}: not one of P, N, dPdu, dPdv"),
        }
    }
    let shader = compile_one(file, include)?;
    for p in &ctx.dynamic_params {
        if shader.ir.param(p).is_none() {
            bail!("--dynamic {p}: `{}` has no such parameter", shader.ir.name);
        }
    }
    let f = sl::factor::factor(&shader, &ctx)?;
    crate::out!("{}", sl::factor::report::report(&shader, &f))?;
    if ir {
        if let Some(s) = &f.static_phase {
            crate::out!("\n{}", s.ir_text())?;
        }
        crate::out!("\n{}", f.dynamic_phase.ir_text())?;
    }
    Ok(())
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
