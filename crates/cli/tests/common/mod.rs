//! What the end-to-end tests of the `shadermaps` binary share: running it, and scratch
//! directories named per test binary and process.

#![allow(dead_code)] // each test binary uses its own subset

use std::path::PathBuf;
use std::process::{Command, Output};

/// The binary run with `args`.
pub fn shadermaps(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shadermaps"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A run's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A scratch path for test `name`, removed if it exists (the test decides whether to make it).
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "shadermaps-{}-{}-{name}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// [`scratch`], made.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
