//! `hysfric fit`.

use std::path::PathBuf;

use material::fit_pipeline::Window;

use crate::cli::FitArgs;
use crate::error::AppError;
use crate::fit_cmd::{report, run_fit, FitRequest};

/// Fits a Prony series to DMTA data, writes the material file (default
/// `out/<data>_<target><terms>.ron`) with its report and plot, and prints the report.
pub fn fit(args: FitArgs) -> Result<(), AppError> {
    let stem = super::stem(Some(&args.data), "fit");
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}_{}{}.ron", args.target.file_tag(), args.terms)));
    let window = match args.window_hz.as_deref() {
        None => None,
        Some([lo, hi]) => Some(Window {
            lo_hz: *lo,
            hi_hz: *hi,
            temps_c: args.temps.clone(),
        }),
        Some(_) => return Err(AppError::Invalid("--window-hz takes two frequencies: LO,HI".into())),
    };
    let req = FitRequest {
        data: args.data,
        terms: args.terms,
        target: args.target.into(),
        tref_c: args.tref,
        window,
        weight: args.weight,
        bulk_mpa: args.bulk_mpa,
        free_times: args.free_times,
        out: out.clone(),
    };
    let o = run_fit(&req)?;
    print!("{}", report(&req, &o));
    println!("\nwritten   {} (+ .fit.md, .fit.svg)", out.display());
    Ok(())
}
