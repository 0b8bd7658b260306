//! Prony-series identification from a master curve: non-negative least squares (Lawson–Hanson)
//! on fixed, log-spaced relaxation times, to E' (`Storage`), to tan δ (`TanDelta`) or to both
//! (`Both`), with an optional frequency window where the fit must be best.
//!
//! The fit is done in shear, consistently with the FE law: the tensile data are converted with
//! the (non-relaxing) bulk modulus, `G* = 3K E*/(9K − E*)`, and the model is
//! `G' = G∞ + Σ G_i ω²τ_i²/(1 + ω²τ_i²)`, `G'' = Σ G_i ωτ_i/(1 + ω²τ_i²)`, linear in the
//! non-negative moduli. Rows (each × the point's weight):
//! * E' rows: `G'_model/G'_data − 1` (≈ the relative error of E'),
//! * tan δ rows: `(G''_model − tan δ_data G'_model)/G'_data` (≈ the error of tan δ), scaled by
//!   the tan δ weight.
//!
//! `TanDelta` keeps E' rows at weight 0.05 so that the moduli's scale stays fixed.

use ndarray::{Array1, Array2};

use crate::dmta::DmtaPoint;
use crate::error::MaterialError;
use crate::linear_viscoelastic::LinearViscoelastic;
use crate::prony::{PronySeries, PronyTerm};

/// What the fit matches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitTarget {
    /// E' only (the common practice; ViscoData-style).
    Storage,
    /// tan δ (with a weak E' term for the scale).
    TanDelta,
    /// E' and tan δ jointly, weighted.
    Both,
}

/// Fit settings.
#[derive(Debug, Clone, PartialEq)]
pub struct FitSettings {
    /// Number of Prony terms.
    pub terms: usize,
    /// Target.
    pub target: FitTarget,
    /// Weight of the tan δ rows against the E' rows (`Both`; default 3).
    pub tan_delta_weight: f64,
    /// Reduced-frequency windows (Hz) where points weigh `window_weight` times more.
    pub windows_hz: Vec<(f64, f64)>,
    /// Extra weight inside the windows (default 10).
    pub window_weight: f64,
    /// Bulk modulus K, MPa (default 2000).
    pub bulk_mpa: f64,
    /// Optimise the relaxation times too (variable projection; default false: log-spaced).
    pub free_times: bool,
}

impl FitSettings {
    /// Defaults for `terms` terms and `target`.
    pub fn new(terms: usize, target: FitTarget) -> Self {
        Self {
            terms,
            target,
            tan_delta_weight: 3.0,
            windows_hz: Vec::new(),
            window_weight: 10.0,
            bulk_mpa: 2000.0,
            free_times: false,
        }
    }
}

/// A fitted Prony model.
#[derive(Debug, Clone, PartialEq)]
pub struct PronyFit {
    /// The model (no shift law; the caller attaches one).
    pub model: LinearViscoelastic,
    /// The terms.
    pub terms: Vec<PronyTerm>,
}

/// Converts a tensile complex modulus to shear with bulk modulus `k`: `G* = 3K E*/(9K − E*)`.
pub fn shear_from_tensile(storage: f64, loss: f64, k: f64) -> (f64, f64) {
    let e = nalgebra::Complex::new(storage, loss);
    let g = 3.0 * k * e / (9.0 * k - e);
    (g.re, g.im)
}

/// Fits a Prony series to master-curve points (reduced frequencies).
///
/// Phases: check the inputs, place the relaxation times log-spaced over the data's span, solve
/// the moduli by NNLS, optionally move the times (variable projection), build the series.
pub fn fit_prony(points: &[DmtaPoint], s: &FitSettings) -> Result<PronyFit, MaterialError> {
    validate_fit_input(points, s)?;
    let (tau_lo, tau_hi) = time_span(points);
    let taus = log_spaced_times(tau_lo, tau_hi, s.terms);
    let (moduli, residual) = solve_moduli(points, s, &taus);
    let (taus, moduli) = if s.free_times {
        optimise_times(points, s, (tau_lo, tau_hi), taus, moduli, residual)
    } else {
        (taus, moduli)
    };
    prony_from_moduli(&taus, &moduli, s.bulk_mpa)
}

/// The bulk modulus a fit takes when none is given, MPa: `max(2000, 2 E'_max)` for data whose
/// largest storage modulus is `max_storage_mpa`. 2000 MPa is a filled rubber's; glassy polymer
/// data (E' of several GPa) need `K > E'/3` for `G* = 3K E*/(9K − E*)`, and `2 E'_max` keeps the
/// glassy Poisson ratio `ν = (3K − E)/(6K)` at most 5/12 ≈ 0.42, a glassy polymer's.
pub fn default_bulk_modulus(max_storage_mpa: f64) -> f64 {
    2000f64.max(2.0 * max_storage_mpa)
}

/// Rejects a term count outside 1…400, fewer than 3 points, a non-positive bulk modulus, or
/// one too small for the data (`K ≤ E'/3`, where `G* = 3K E*/(9K − E*)` breaks down).
fn validate_fit_input(points: &[DmtaPoint], s: &FitSettings) -> Result<(), MaterialError> {
    if s.terms == 0 || s.terms > 400 {
        return Err(MaterialError::Invalid(format!(
            "terms must be between 1 and 400, got {}",
            s.terms
        )));
    }
    if points.len() < 3 {
        return Err(MaterialError::Invalid("a Prony fit needs at least 3 points".into()));
    }
    if !(s.bulk_mpa.is_finite() && s.bulk_mpa > 0.0) {
        return Err(MaterialError::Invalid(format!(
            "bulk modulus must be positive, got {}",
            s.bulk_mpa
        )));
    }
    if let Some(p) = points.iter().find(|p| 9.0 * s.bulk_mpa <= 3.0 * p.storage_mpa) {
        return Err(MaterialError::Invalid(format!(
            "bulk modulus {} MPa is too small for E' = {} MPa (need K > E'/3); raise --bulk-mpa",
            s.bulk_mpa, p.storage_mpa
        )));
    }
    Ok(())
}

/// The relaxation-time span `1/(2π f_max) … 1/(2π f_min)`, s, of the points' frequencies.
fn time_span(points: &[DmtaPoint]) -> (f64, f64) {
    let (fmin, fmax) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.frequency_hz), b.max(p.frequency_hz))
    });
    (
        1.0 / (std::f64::consts::TAU * fmax),
        1.0 / (std::f64::consts::TAU * fmin),
    )
}

/// `terms` relaxation times (s) log-spaced from `tau_lo` to `tau_hi` (one term: their geometric
/// mean).
fn log_spaced_times(tau_lo: f64, tau_hi: f64, terms: usize) -> Vec<f64> {
    (0..terms)
        .map(|i| {
            let x = if terms == 1 { 0.5 } else { i as f64 / (terms - 1) as f64 };
            tau_lo * (tau_hi / tau_lo).powf(x)
        })
        .collect()
}

/// Variable projection: coordinate descent on log τ_i (the moduli re-solved by NNLS at every
/// trial), steps from a quarter of the term spacing (decades), halved after each of 4 sweeps;
/// a trial is kept when it lowers the residual.
fn optimise_times(
    points: &[DmtaPoint],
    s: &FitSettings,
    (tau_lo, tau_hi): (f64, f64),
    mut taus: Vec<f64>,
    mut moduli: Vec<f64>,
    mut residual: f64,
) -> (Vec<f64>, Vec<f64>) {
    let spacing = if s.terms > 1 {
        (tau_hi / tau_lo).log10() / (s.terms - 1) as f64
    } else {
        1.0
    };
    let mut step = 0.25 * spacing;
    for _ in 0..4 {
        for i in 0..taus.len() {
            for dir in [1.0, -1.0] {
                let mut trial = taus.clone();
                trial[i] *= 10f64.powf(dir * step);
                let (m, r) = solve_moduli(points, s, &trial);
                if r < residual {
                    (taus, moduli, residual) = (trial, m, r);
                    break;
                }
            }
        }
        step *= 0.5;
    }
    (taus, moduli)
}

/// The fitted model from moduli `[G∞, G_1, …]` (MPa) and times (s): `G0 = Σ` moduli, fractions
/// `G_i/G0`, bulk modulus `bulk_mpa`; an error when `G0` is not positive.
fn prony_from_moduli(taus: &[f64], moduli: &[f64], bulk_mpa: f64) -> Result<PronyFit, MaterialError> {
    let g0: f64 = moduli.iter().sum();
    if g0 <= 0.0 || g0.is_nan() {
        return Err(MaterialError::Invalid(
            "the fit gave a zero modulus; check the data".into(),
        ));
    }
    let terms: Vec<PronyTerm> = taus
        .iter()
        .zip(&moduli[1..])
        .map(|(&tau, &g)| PronyTerm {
            fraction: g / g0,
            tau_s: tau,
        })
        .collect();
    let model = LinearViscoelastic {
        shear: g0,
        bulk: bulk_mpa,
        prony: PronySeries::new(&terms)?,
        shift: None,
    };
    Ok(PronyFit { model, terms })
}

/// Non-negative moduli `[G∞, G_1, …]` for relaxation times `taus`, and the residual norm.
fn solve_moduli(points: &[DmtaPoint], s: &FitSettings, taus: &[f64]) -> (Vec<f64>, f64) {
    let (w_e, w_t) = match s.target {
        FitTarget::Storage => (1.0, 0.0),
        FitTarget::TanDelta => (0.05, 1.0),
        FitTarget::Both => (1.0, s.tan_delta_weight),
    };
    let n = taus.len() + 1;
    let rows_per = if w_t > 0.0 { 2 } else { 1 };
    let mut a = Array2::<f64>::zeros((rows_per * points.len(), n));
    let mut b = Array1::<f64>::zeros(rows_per * points.len());
    for (k, p) in points.iter().enumerate() {
        let (gs, gl) = shear_from_tensile(p.storage_mpa, p.loss_mpa, s.bulk_mpa);
        let tan = gl / gs;
        let omega = std::f64::consts::TAU * p.frequency_hz;
        let inside = s
            .windows_hz
            .iter()
            .any(|&(lo, hi)| p.frequency_hz >= lo && p.frequency_hz <= hi);
        let w = if inside { s.window_weight } else { 1.0 };
        let r = rows_per * k;
        a[[r, 0]] = w * w_e / gs;
        b[r] = w * w_e;
        if w_t > 0.0 {
            a[[r + 1, 0]] = -w * w_t * tan / gs;
        }
        for (i, &tau) in taus.iter().enumerate() {
            let wt = omega * tau;
            let (st, lo) = (wt * wt / (1.0 + wt * wt), wt / (1.0 + wt * wt));
            a[[r, i + 1]] = w * w_e * st / gs;
            if w_t > 0.0 {
                a[[r + 1, i + 1]] = w * w_t * (lo - tan * st) / gs;
            }
        }
    }
    // Column scaling for conditioning.
    let scales: Vec<f64> = (0..n)
        .map(|j| a.column(j).dot(&a.column(j)).sqrt().max(1e-300))
        .collect();
    for (j, &sc) in scales.iter().enumerate() {
        a.column_mut(j).mapv_inplace(|v| v / sc);
    }
    let (x, residual) = nnls::nnls(a.view(), b.view());
    let moduli: Vec<f64> = (0..n).map(|j| x[j] / scales[j]).collect();
    (moduli, residual)
}

/// Errors of a model against points (tensile), over all points or those in `range_hz`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitErrors {
    /// RMS of log10(E'_model/E'_data).
    pub rms_log10_storage: f64,
    /// RMS of the relative E' error.
    pub rms_relative_storage: f64,
    /// Largest |tan δ_model − tan δ_data|.
    pub max_abs_tan_delta: f64,
    /// Signed tan δ error where its magnitude is largest.
    pub worst_tan_delta: f64,
    /// RMS of the tan δ error.
    pub rms_tan_delta: f64,
    /// Points compared.
    pub points: usize,
}

/// Errors of `model` against `points` within `range_hz` (all when `None`).
pub fn fit_errors(model: &LinearViscoelastic, points: &[DmtaPoint], range_hz: Option<(f64, f64)>) -> FitErrors {
    let mut n = 0;
    let (mut s2, mut r2, mut worst, mut t2) = (0.0, 0.0, 0.0f64, 0.0);
    for p in points
        .iter()
        .filter(|p| range_hz.is_none_or(|(lo, hi)| p.frequency_hz >= lo && p.frequency_hz <= hi))
    {
        let Ok(m) = model.tensile_modulus(p.frequency_hz, model.shift.as_ref().map_or(0.0, |_| f64::NAN)) else {
            continue;
        };
        let l = (m.storage / p.storage_mpa).log10();
        s2 += l * l;
        r2 += (m.storage / p.storage_mpa - 1.0).powi(2);
        let dt = m.tan_delta() - p.tan_delta();
        t2 += dt * dt;
        if dt.abs() > worst.abs() {
            worst = dt;
        }
        n += 1;
    }
    let d = (n.max(1)) as f64;
    FitErrors {
        rms_log10_storage: (s2 / d).sqrt(),
        rms_relative_storage: (r2 / d).sqrt(),
        max_abs_tan_delta: worst.abs(),
        worst_tan_delta: worst,
        rms_tan_delta: (t2 / d).sqrt(),
        points: n,
    }
}

/// Amplitude of the tan δ oscillation between terms: on a 50-per-decade grid over `range_hz`,
/// the largest deviation of the model's tan δ from a local quadratic fitted over two term
/// spacings around each point (a quadratic over two periods cannot follow an oscillation whose
/// period is the term spacing, but follows the smooth curvature of a loss peak).
pub fn tan_delta_wiggle(model: &LinearViscoelastic, range_hz: (f64, f64), term_spacing_decades: f64) -> f64 {
    let (lo, hi) = (range_hz.0.log10(), range_hz.1.log10());
    let n = ((hi - lo) * 50.0).ceil().max(2.0) as usize;
    let xs: Vec<f64> = (0..=n).map(|k| lo + (hi - lo) * k as f64 / n as f64).collect();
    let tan: Vec<f64> = xs
        .iter()
        .map(|x| {
            model
                .tensile_modulus(10f64.powf(*x), 0.0)
                .map_or(f64::NAN, |m| m.tan_delta())
        })
        .collect();
    let half = ((term_spacing_decades * 50.0).round() as usize).max(2);
    let mut worst: f64 = 0.0;
    for k in half..tan.len().saturating_sub(half) {
        let mut m = nalgebra::Matrix3::<f64>::zeros();
        let mut r = nalgebra::Vector3::<f64>::zeros();
        for j in k - half..=k + half {
            let t = xs[j] - xs[k];
            let p = nalgebra::Vector3::new(1.0, t, t * t);
            m += p * p.transpose();
            r += p * tan[j];
        }
        if let Some(c) = m.try_inverse().map(|mi| mi * r) {
            worst = worst.max((tan[k] - c[0]).abs());
        }
    }
    worst
}
