//! `shadermaps export SCENE [--out FILE]`: a built-in scene written as one RIB file with all
//! its frames (`scenes::rib::export`), which `shadermaps render FILE.rib` renders to the
//! scene's images (through the SL twins of its phases, bit for bit).

use crate::config::builtin_scene;
use anyhow::{Context, Result};
use clap::Args;
use render::image_io;
use scenes::rib::export::export_rib;
use std::io::Write;
use std::path::PathBuf;

/// `shadermaps export` flags.
#[derive(Args, Debug, Clone)]
pub struct ExportArgs {
    /// Built-in scene (see `shadermaps scenes`).
    pub scene: String,
    /// The RIB file to write (default: standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Write the scene's RIB.
pub fn run(a: ExportArgs) -> Result<()> {
    let scene = builtin_scene(&a.scene)?;
    let mut text = Vec::new();
    export_rib(&scene, &mut text)?;
    match &a.out {
        Some(path) => image_io::write_atomic(path, |w| w.write_all(&text))
            .with_context(|| format!("cannot write `{}`", path.display()))?,
        None => crate::out!("{}", String::from_utf8_lossy(&text))?,
    }
    Ok(())
}
