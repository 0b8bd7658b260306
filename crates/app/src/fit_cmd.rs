//! `hysfric fit`: DMTA data → master curve → Prony series → a material file, with a fit report
//! and plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use material::dmta::read_dmta;
use material::fit_pipeline::{fit_dmta, FitOutcome, Window};
use material::prony_fit::{FitErrors, FitSettings, FitTarget};

use crate::error::AppError;
use crate::output::write_atomic;
use crate::plots::{log_x_plot, Panel, Series};

/// What the user asked for.
#[derive(Debug, Clone)]
pub struct FitRequest {
    /// DMTA CSV.
    pub data: PathBuf,
    /// Terms.
    pub terms: usize,
    /// Target.
    pub target: FitTarget,
    /// Reference temperature, °C.
    pub tref_c: f64,
    /// Window of interest.
    pub window: Option<Window>,
    /// tan δ weight (joint fits).
    pub weight: f64,
    /// Bulk modulus, MPa (`None`: [`material::prony_fit::default_bulk_modulus`] of the data).
    pub bulk_mpa: Option<f64>,
    /// Optimise the relaxation times.
    pub free_times: bool,
    /// Output material file.
    pub out: PathBuf,
}

fn invalid(e: material::MaterialError) -> AppError {
    AppError::Invalid(e.to_string())
}

fn errors_row(name: &str, e: &FitErrors) -> String {
    format!(
        "| {name} | {} | {:.3} % | {:.4} | {:+.4} |",
        e.points,
        100.0 * e.rms_relative_storage,
        e.max_abs_tan_delta,
        e.worst_tan_delta
    )
}

/// The fit report (Markdown).
pub fn report(req: &FitRequest, o: &FitOutcome) -> String {
    let mut r = String::new();
    let target = match req.target {
        FitTarget::Storage => "storage (E')".to_string(),
        FitTarget::TanDelta => "tan-delta".to_string(),
        FitTarget::Both => format!("both (E' and tan δ, tan δ weight {})", req.weight),
    };
    let _ = writeln!(r, "# Prony fit of {}\n", req.data.display());
    let taus = &o.fit.terms;
    let _ = writeln!(
        r,
        "target {target}; {} terms, τ = {:.3e} … {:.3e} s (log-spaced{}); K = {} MPa{}; Tref = {} °C; fit {:.1} ms; {} master-curve points\n",
        taus.len(),
        taus.first().map_or(0.0, |t| t.tau_s),
        taus.last().map_or(0.0, |t| t.tau_s),
        if req.free_times { ", then optimised" } else { "" },
        o.fit.model.bulk,
        if req.bulk_mpa.is_none() {
            " (the default: max(2000, 2 × the data's largest E'); set --bulk-mpa to choose)"
        } else {
            ""
        },
        req.tref_c,
        1e3 * o.fit_seconds,
        o.master.len()
    );
    let e0 = o.fit.model.instantaneous_youngs();
    let einf = o.fit.model.relaxation_modulus(1e300, 0.0).unwrap_or(f64::NAN);
    let _ = writeln!(r, "glassy E0 = {e0:.4} MPa, relaxed E∞ = {einf:.4} MPa\n");
    master_curve_section(&mut r, o);
    errors_section(&mut r, o);
    consistency_section(&mut r, o);
    tradeoff_section(&mut r, o);
    r
}

/// The shift factors and the WLF law, when the data were isotherms.
fn master_curve_section(r: &mut String, o: &FitOutcome) {
    if let (Some(ov), Some(sf), Some(w)) = (&o.overlap_shifts, &o.shifts, &o.wlf) {
        let _ = writeln!(r, "## Master curve\n");
        let _ = writeln!(
            r,
            "Shift factors from the overlap of adjacent isotherms on log E' and log E'' (E' is monotonic and fixes the \
             shift in the transition; E'' carries the loss peak and the low-frequency process where E' is flat), then \
             refined twice against a 40-term joint fit. WLF fitted to the refined factors: **C1 = {:.3}, C2 = {:.2} °C** \
             (Tref = {} °C), RMS misfit {:.3} decades.\n",
            w.c1, w.c2_c, w.tref_c, w.rms_decades
        );
        let _ = writeln!(
            r,
            "| T (°C) | log10 aT overlap | log10 aT refined | WLF |\n|---|---|---|---|"
        );
        for ((t, a), b) in sf.temperatures.iter().zip(&ov.log10_shift).zip(&sf.log10_shift) {
            let _ = writeln!(r, "| {t} | {a:.3} | {b:.3} | {:.3} |", w.log10_shift(*t));
        }
        let _ = writeln!(r);
    }
}

/// The model's errors against the master curve, over the span and in the window.
fn errors_section(r: &mut String, o: &FitOutcome) {
    let _ = writeln!(r, "## Errors (model vs master-curve data)\n");
    let _ = writeln!(
        r,
        "| range | points | RMS E' error | max abs tan δ error | worst tan δ error |\n|---|---|---|---|---|"
    );
    let _ = writeln!(r, "{}", errors_row("whole span", &o.errors));
    if let Some(we) = &o.window_errors {
        let list: Vec<String> = o
            .windows_hz
            .iter()
            .map(|(a, b)| format!("{a:.2e}…{b:.2e} Hz"))
            .collect();
        let _ = writeln!(r, "{}", errors_row(&format!("window ({})", list.join(", ")), we));
    }
    let _ = writeln!(
        r,
        "\ntan δ oscillation between terms (wiggle): {:.4} over the span",
        o.wiggle
    );
    if let Some(w) = o.window_wiggle {
        let _ = writeln!(r, ", {w:.4} in the window");
    }
}

/// Bands where E' and tan δ cannot both be fitted.
fn consistency_section(r: &mut String, o: &FitOutcome) {
    let _ = writeln!(r, "\n## E' and tan δ consistency\n");
    if o.conflicts.is_empty() {
        let _ = writeln!(
            r,
            "E' and tan δ are fitted together within the data's scatter: no conflicting band found.\n"
        );
    } else {
        let _ = writeln!(
            r,
            "**E' and tan δ conflict** (no linear viscoelastic model fits both; the data are not Kramers–Kronig consistent) in these decades:\n"
        );
        let _ = writeln!(r, "| band (reduced Hz) | tan δ error of the E'-only fit | tan δ error of the joint fit | E' error of the joint fit |\n|---|---|---|---|");
        for c in &o.conflicts {
            let _ = writeln!(
                r,
                "| {:.0e}…{:.0e} | {:+.4} | {:+.4} | {:+.2} % |",
                c.lo_hz,
                c.hi_hz,
                c.storage_fit_tan_delta_error,
                c.joint_fit_tan_delta_error,
                100.0 * c.joint_fit_storage_error
            );
        }
        let _ = writeln!(
            r,
            "\nWeigh E' against tan δ with `--weight` (the trade-off is below).\n"
        );
    }
}

/// The Pareto front of joint fits over the tan δ weight.
fn tradeoff_section(r: &mut String, o: &FitOutcome) {
    let _ = writeln!(r, "## Trade-off of joint fits (`--target both --weight w`)\n");
    let _ = writeln!(r, "| w | RMS E' error | max abs tan δ error |\n|---|---|---|");
    for p in &o.pareto {
        let _ = writeln!(
            r,
            "| {} | {:.3} % | {:.4} |",
            p.weight,
            100.0 * p.errors.rms_relative_storage,
            p.errors.max_abs_tan_delta
        );
    }
}

/// Runs the fit and writes the material, its report and its plot.
pub fn run_fit(req: &FitRequest) -> Result<FitOutcome, AppError> {
    let data = read_dmta(&req.data).map_err(invalid)?;
    let mut s = FitSettings::new(req.terms, req.target);
    s.tan_delta_weight = req.weight;
    s.bulk_mpa = req
        .bulk_mpa
        .unwrap_or_else(|| material::prony_fit::default_bulk_modulus(data.max_storage_mpa()));
    s.free_times = req.free_times;
    let o = fit_dmta(&data, req.tref_c, &s, req.window.as_ref()).map_err(invalid)?;
    let spec = o.material(req.tref_c);
    let pretty = ron::ser::PrettyConfig::default().depth_limit(2);
    let body = material::spec::ron_options()
        .to_string_pretty(&spec, pretty)
        .map_err(|e| AppError::Invalid(e.to_string()))?;
    let header = format!(
        "// Fitted by `hysfric fit {}` ({} terms, target {:?}, Tref {} °C, K = {} MPa).\n// RMS E' error {:.3} %, max |Δ tan δ| {:.4}, tan δ wiggle {:.4} over the data's span.\n",
        req.data.display(),
        req.terms,
        req.target,
        req.tref_c,
        o.fit.model.bulk,
        100.0 * o.errors.rms_relative_storage,
        o.errors.max_abs_tan_delta,
        o.wiggle
    );
    if let Some(dir) = req.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| AppError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
    }
    write_atomic(&req.out, &(header + &body + "\n"))?;
    let stem = req.out.with_extension("");
    write_atomic(&PathBuf::from(format!("{}.fit.md", stem.display())), &report(req, &o))?;
    write_atomic(
        &PathBuf::from(format!("{}.fit.svg", stem.display())),
        &plot(&o, &req.data),
    )?;
    Ok(o)
}

fn plot(o: &FitOutcome, data: &Path) -> String {
    let lo = o.master.first().map_or(1e-12, |p| p.frequency_hz);
    let hi = o.master.last().map_or(1e12, |p| p.frequency_hz);
    let grid: Vec<f64> = (0..=400).map(|k| lo * (hi / lo).powf(k as f64 / 400.0)).collect();
    let model: Vec<(f64, f64, f64)> = grid
        .iter()
        .map(|&f| {
            o.fit
                .model
                .tensile_modulus(f, 0.0)
                .map_or((f, f64::NAN, f64::NAN), |m| (f, m.storage, m.tan_delta()))
        })
        .collect();
    let panels = [
        Panel {
            y_label: "E' (MPa)".into(),
            log_y: true,
            series: vec![
                Series::points(
                    "shifted isotherms",
                    o.master.iter().map(|p| (p.frequency_hz, p.storage_mpa)).collect(),
                ),
                Series::line("Prony fit", model.iter().map(|m| (m.0, m.1)).collect()),
            ],
            ..Panel::default()
        },
        Panel {
            y_label: "tan δ".into(),
            log_y: false,
            series: vec![
                Series::points(
                    "shifted isotherms",
                    o.master.iter().map(|p| (p.frequency_hz, p.tan_delta())).collect(),
                ),
                Series::line("Prony fit", model.iter().map(|m| (m.0, m.2)).collect()),
            ],
            ..Panel::default()
        },
    ];
    log_x_plot(
        &format!("{}: master curve and Prony fit", data.display()),
        "reduced frequency (Hz)",
        &panels,
        &[],
    )
}
