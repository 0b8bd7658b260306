//! `hysfric example NAME [--out FILE]`: a commented starter scene, with the files it refers to
//! written beside it.

use std::fmt::Write as _;
use std::path::Path;

use crate::cli::{ExampleArgs, ExampleName};
use crate::error::AppError;
use crate::output::write_atomic;

const JOINT40: &str = include_str!("../../../../materials/epdm_joint40.ron");

/// The example's scene text and its one-line description.
fn scene(name: ExampleName) -> (&'static str, &'static str) {
    match name {
        ExampleName::Sine => (
            include_str!("examples/sine.ron"),
            "a rubber block slid over a rigid sine",
        ),
        ExampleName::Superposed => (
            include_str!("examples/superposed.ron"),
            "two superposed harmonics (the study's A+B), one-term viscoelastic rubber",
        ),
        ExampleName::Measured => (
            include_str!("examples/measured.ron"),
            "a measured profile (CSV), written beside as profile.csv",
        ),
        ExampleName::Fit => (
            include_str!("examples/fit.ron"),
            "a viscoelastic rubber from a Prony fit (the shipped 40-term EPDM, written beside)",
        ),
        ExampleName::Steady => (
            include_str!("examples/steady.ron"),
            "the steady-state sliding procedure on cold, glassy rubber",
        ),
    }
}

/// The files the example's scene refers to: (name, contents).
fn companions(name: ExampleName) -> Vec<(&'static str, String)> {
    match name {
        ExampleName::Measured => vec![("profile.csv", sample_profile())],
        ExampleName::Fit | ExampleName::Steady => vec![("epdm_joint40.ron", JOINT40.to_string())],
        ExampleName::Sine | ExampleName::Superposed => Vec::new(),
    }
}

/// A sample profile: 256 points over 100 µm of two harmonics (4 µm at 100 µm, 0.5 µm at
/// 20 µm), as a profilometer would give it.
fn sample_profile() -> String {
    let mut csv = String::from("# a sample periodic profile: one period, uniform spacing\nx_um,height_um\n");
    let n = 256;
    for i in 0..n {
        let x = 100.0 * i as f64 / n as f64;
        let k = std::f64::consts::TAU / 100.0;
        let h = 4.0 * (k * x).cos() + 0.5 * (5.0 * k * x + 0.3).cos();
        let _ = writeln!(csv, "{x:.6},{h:.6}");
    }
    csv
}

/// Prints the list, prints a scene, or writes it (with its companions) to `--out`; an
/// existing file is not overwritten.
pub fn example(args: ExampleArgs) -> Result<(), AppError> {
    let Some(name) = args.name else {
        println!("examples (hysfric example NAME [--out FILE]):");
        for n in [
            ExampleName::Sine,
            ExampleName::Superposed,
            ExampleName::Measured,
            ExampleName::Fit,
            ExampleName::Steady,
        ] {
            println!("  {:<11} {}", format!("{n:?}").to_lowercase(), scene(n).1);
        }
        return Ok(());
    };
    let (text, _) = scene(name);
    let Some(out) = args.out else {
        print!("{text}");
        return Ok(());
    };
    let dir = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut files = vec![(out.clone(), text.to_string())];
    files.extend(companions(name).into_iter().map(|(f, t)| (dir.join(f), t)));
    if let Some((taken, _)) = files.iter().find(|(f, _)| f.exists()) {
        return Err(AppError::Invalid(format!(
            "{} exists; choose another --out (an example never overwrites a file)",
            taken.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|source| AppError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    for (file, contents) in &files {
        write_atomic(file, contents)?;
    }
    let names: Vec<String> = files.iter().map(|(f, _)| f.display().to_string()).collect();
    println!("written   {}", names.join(", "));
    println!("next      hysfric check {0}   then   hysfric run {0}", out.display());
    Ok(())
}
