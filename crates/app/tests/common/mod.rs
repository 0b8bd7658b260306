//! Helpers the command-line tests share: run the built `hysfric` binary, read its stderr.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs `hysfric ARGS…` in `dir` and waits for it.
pub fn hysfric(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hysfric"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("runs")
}

/// Its standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}
