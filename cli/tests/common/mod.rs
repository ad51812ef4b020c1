//! Helpers of the command-line tests: run the binary, a temporary folder, path strings.
#![allow(dead_code, reason = "each test binary uses its own subset")]

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs `synergrasp` with `args`.
pub fn synergrasp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_synergrasp")).args(args).output().unwrap()
}

/// A fresh folder under the system's temporary folder, named after the test and the process.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("synergrasp-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A path as a command-line argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
