//! From DMTA data to a material: master curve (isotherms → shift factors → WLF), Prony fit,
//! and the fit report (errors over the whole span and in the window, tan δ wiggle, E'/tan δ
//! consistency, and the Pareto trade-off of the two errors).

use crate::dmta::{DmtaData, DmtaPoint, Isotherm};
use crate::error::MaterialError;
use crate::linear_viscoelastic::{LinearViscoelastic, TensileModulus};
use crate::master_curve::{fit_wlf, master_curve, refine_shifts, shift_isotherms, ShiftFactors, WlfFit};
use crate::prony_fit::{fit_errors, fit_prony, tan_delta_wiggle, FitErrors, FitSettings, FitTarget, PronyFit};
use crate::shift::Shift;
use crate::spec::{BaseSpec, MaterialSpec};

/// Passes of model-based shift refinement after the overlap shifts.
pub const SHIFT_REFINEMENTS: usize = 2;

/// A frequency window of interest: `lo…hi` Hz at the temperatures `temps_c` (°C), turned into
/// reduced-frequency windows with the fitted shift.
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    /// Lowest frequency, Hz.
    pub lo_hz: f64,
    /// Highest frequency, Hz.
    pub hi_hz: f64,
    /// Temperatures, °C (empty: the reference temperature).
    pub temps_c: Vec<f64>,
}

/// One row of the E'/tan δ trade-off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParetoPoint {
    /// tan δ weight.
    pub weight: f64,
    /// Errors over the data.
    pub errors: FitErrors,
}

/// A decade band where E' and tan δ conflict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conflict {
    /// Band, reduced Hz.
    pub lo_hz: f64,
    /// Band, reduced Hz.
    pub hi_hz: f64,
    /// Mean tan δ error of the E'-only fit in the band (model − data).
    pub storage_fit_tan_delta_error: f64,
    /// Mean tan δ error of the joint fit in the band.
    pub joint_fit_tan_delta_error: f64,
    /// Mean relative E' error of the joint fit in the band.
    pub joint_fit_storage_error: f64,
}

/// Everything a fit produced.
#[derive(Debug, Clone)]
pub struct FitOutcome {
    /// Overlap shift factors (isotherm data only).
    pub overlap_shifts: Option<ShiftFactors>,
    /// Refined shift factors used for the master curve (isotherm data only).
    pub shifts: Option<ShiftFactors>,
    /// WLF fitted to `shifts` (isotherm data only).
    pub wlf: Option<WlfFit>,
    /// Master-curve points at Tref.
    pub master: Vec<DmtaPoint>,
    /// The fit.
    pub fit: PronyFit,
    /// Reduced-frequency windows used.
    pub windows_hz: Vec<(f64, f64)>,
    /// Errors over the whole span.
    pub errors: FitErrors,
    /// Errors within the windows (None without windows).
    pub window_errors: Option<FitErrors>,
    /// tan δ wiggle over the span.
    pub wiggle: f64,
    /// tan δ wiggle in the windows.
    pub window_wiggle: Option<f64>,
    /// Bands where E' and tan δ cannot be fitted together.
    pub conflicts: Vec<Conflict>,
    /// E' and tan δ errors for several tan δ weights (joint fits).
    pub pareto: Vec<ParetoPoint>,
    /// Seconds of the (final) Prony fit alone.
    pub fit_seconds: f64,
}

fn span(points: &[DmtaPoint]) -> (f64, f64) {
    points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.frequency_hz), b.max(p.frequency_hz))
    })
}

/// The master curve and, for isotherm data, its shift factors and WLF law.
type MasterCurve = (
    Option<ShiftFactors>,
    Option<ShiftFactors>,
    Option<WlfFit>,
    Vec<DmtaPoint>,
);

/// Runs the whole identification.
///
/// Phases: the master curve (isotherms shifted, shifts refined, WLF fitted), the reduced-frequency
/// windows, the Prony fit, then the report: errors and tan δ wiggle over the span and in the
/// windows, the E'/tan δ conflicts band by band, and the Pareto trade-off.
pub fn fit_dmta(
    data: &DmtaData,
    tref_c: f64,
    settings: &FitSettings,
    window: Option<&Window>,
) -> Result<FitOutcome, MaterialError> {
    let (overlap, shifts, wlf, master) = build_master_curve(data, tref_c, settings)?;
    let windows_hz = match window {
        None => Vec::new(),
        Some(w) => reduced_windows(w, tref_c, wlf)?,
    };
    let mut s = settings.clone();
    s.windows_hz = windows_hz.clone();
    let t0 = std::time::Instant::now();
    let fit = fit_prony(&master, &s)?;
    let fit_seconds = t0.elapsed().as_secs_f64();
    let (lo, hi) = span(&master);
    let spacing = term_spacing(lo, hi, s.terms);
    let errors = fit_errors(&fit.model, &master, None);
    let (window_errors, window_wiggle) = window_report(&fit.model, &master, &windows_hz, spacing);
    let wiggle = tan_delta_wiggle(&fit.model, (lo, hi), spacing);
    let conflicts = consistency_report(&master, &s, &fit, (lo, hi))?;
    let pareto = pareto_front(&master, &s)?;
    Ok(FitOutcome {
        overlap_shifts: overlap,
        shifts,
        wlf,
        master,
        fit,
        windows_hz,
        errors,
        window_errors,
        wiggle,
        window_wiggle,
        conflicts,
        pareto,
        fit_seconds,
    })
}

/// The master curve at `tref_c` (°C): a master curve as given, or isotherms shifted by overlap,
/// refined `SHIFT_REFINEMENTS` times against a joint fit, with WLF fitted to the refined shifts.
fn build_master_curve(data: &DmtaData, tref_c: f64, settings: &FitSettings) -> Result<MasterCurve, MaterialError> {
    match data {
        DmtaData::Master(points) => Ok((None, None, None, points.clone())),
        DmtaData::Isotherms(iso) => {
            let overlap = shift_isotherms(iso, tref_c)?;
            let sf = refined_shifts(iso, &overlap, settings)?;
            let wlf = fit_wlf(&sf)?;
            let master = master_curve(iso, &sf.log10_shift);
            Ok((Some(overlap), Some(sf), Some(wlf), master))
        }
    }
}

/// Model-based shift refinement: `SHIFT_REFINEMENTS` passes of a joint fit (at least 20 terms)
/// to the current master curve and the shifts re-fitted to that model.
fn refined_shifts(
    iso: &[Isotherm],
    overlap: &ShiftFactors,
    settings: &FitSettings,
) -> Result<ShiftFactors, MaterialError> {
    let mut sf = overlap.clone();
    let mut joint = FitSettings::new(settings.terms.max(20), FitTarget::Both);
    joint.bulk_mpa = settings.bulk_mpa;
    for _ in 0..SHIFT_REFINEMENTS {
        let f = fit_prony(&master_curve(iso, &sf.log10_shift), &joint)?;
        sf = refine_shifts(iso, &sf, &f.model);
    }
    Ok(sf)
}

/// The window `w` as reduced-frequency windows (Hz), one per temperature, shifted by the fitted
/// WLF law (unshifted without one); its temperatures default to `tref_c`.
fn reduced_windows(w: &Window, tref_c: f64, wlf: Option<WlfFit>) -> Result<Vec<(f64, f64)>, MaterialError> {
    if !(w.lo_hz > 0.0 && w.hi_hz > w.lo_hz) {
        return Err(MaterialError::Invalid(format!(
            "window {}…{} Hz: need 0 < LO < HI",
            w.lo_hz, w.hi_hz
        )));
    }
    let temps = if w.temps_c.is_empty() {
        vec![tref_c]
    } else {
        w.temps_c.clone()
    };
    temps
        .iter()
        .map(|&t| {
            let la = wlf.map_or(Ok(0.0), |fit| {
                Shift::Wlf {
                    c1: fit.c1,
                    c2_c: fit.c2_c,
                    tref_c,
                }
                .log10_shift(t)
            })?;
            Ok((w.lo_hz * 10f64.powf(la), w.hi_hz * 10f64.powf(la)))
        })
        .collect::<Result<_, MaterialError>>()
}

/// Decades between log-spaced terms over `lo…hi` Hz (the whole span for one term).
fn term_spacing(lo: f64, hi: f64, terms: usize) -> f64 {
    if terms > 1 {
        (hi / lo).log10() / (terms - 1) as f64
    } else {
        (hi / lo).log10()
    }
}

/// Errors and the largest tan δ wiggle within the windows (both `None` without windows).
fn window_report(
    model: &LinearViscoelastic,
    master: &[DmtaPoint],
    windows_hz: &[(f64, f64)],
    spacing: f64,
) -> (Option<FitErrors>, Option<f64>) {
    let in_window: Vec<DmtaPoint> = master
        .iter()
        .copied()
        .filter(|p| {
            windows_hz
                .iter()
                .any(|&(a, b)| p.frequency_hz >= a && p.frequency_hz <= b)
        })
        .collect();
    let window_errors = (!windows_hz.is_empty()).then(|| fit_errors(model, &in_window, None));
    let window_wiggle = (!windows_hz.is_empty()).then(|| {
        windows_hz
            .iter()
            .map(|&(a, b)| tan_delta_wiggle(model, (a, b.max(a * 1.0001)), spacing))
            .fold(0.0, f64::max)
    });
    (window_errors, window_wiggle)
}

/// Consistency: E'-only and joint fits compared decade by decade over `lo…hi` Hz (the main fit
/// serves as one of them when its target is the same).
fn consistency_report(
    master: &[DmtaPoint],
    s: &FitSettings,
    fit: &PronyFit,
    (lo, hi): (f64, f64),
) -> Result<Vec<Conflict>, MaterialError> {
    let with_target = |target: FitTarget| -> Result<PronyFit, MaterialError> {
        if s.target == target {
            Ok(fit.clone())
        } else {
            fit_prony(master, &FitSettings { target, ..s.clone() })
        }
    };
    let storage_fit = with_target(FitTarget::Storage)?;
    let joint_fit = with_target(FitTarget::Both)?;
    let mut conflicts = Vec::new();
    let mut d = lo.log10().floor();
    while d < hi.log10() {
        let band: Vec<&DmtaPoint> = master
            .iter()
            .filter(|p| p.frequency_hz.log10() >= d && p.frequency_hz.log10() < d + 1.0)
            .collect();
        if band.len() >= 5 {
            conflicts.extend(band_conflict(&band, d, &storage_fit.model, &joint_fit.model));
        }
        d += 1.0;
    }
    Ok(conflicts)
}

/// The decade `10^d…10^(d+1)` Hz as a conflict when the E'-only fit's mean tan δ error is large
/// (> max(0.01, 10 % of the band's tan δ)) and the joint fit's (> 0.005) has the same sign.
fn band_conflict(
    band: &[&DmtaPoint],
    d: f64,
    storage: &LinearViscoelastic,
    joint: &LinearViscoelastic,
) -> Option<Conflict> {
    let mean = |m: &LinearViscoelastic, f: &dyn Fn(&TensileModulus, &DmtaPoint) -> f64| {
        band.iter()
            .map(|p| m.tensile_modulus(p.frequency_hz, 0.0).map_or(0.0, |t| f(&t, p)))
            .sum::<f64>()
            / band.len() as f64
    };
    let tan_err = |t: &TensileModulus, p: &DmtaPoint| t.tan_delta() - p.tan_delta();
    let st = mean(storage, &tan_err);
    let jt = mean(joint, &tan_err);
    let je = mean(joint, &|t, p| t.storage / p.storage_mpa - 1.0);
    let tan_level = band.iter().map(|p| p.tan_delta()).sum::<f64>() / band.len() as f64;
    (st.abs() > 0.01f64.max(0.1 * tan_level) && jt.abs() > 0.005 && st.signum() == jt.signum()).then(|| Conflict {
        lo_hz: 10f64.powf(d),
        hi_hz: 10f64.powf(d + 1.0),
        storage_fit_tan_delta_error: st,
        joint_fit_tan_delta_error: jt,
        joint_fit_storage_error: je,
    })
}

/// The E'/tan δ trade-off: joint fits for tan δ weights 0.3…30 and their errors over the data.
fn pareto_front(master: &[DmtaPoint], s: &FitSettings) -> Result<Vec<ParetoPoint>, MaterialError> {
    [0.3, 1.0, 3.0, 10.0, 30.0]
        .iter()
        .map(|&w| {
            let f = fit_prony(
                master,
                &FitSettings {
                    target: FitTarget::Both,
                    tan_delta_weight: w,
                    ..s.clone()
                },
            )?;
            Ok(ParetoPoint {
                weight: w,
                errors: fit_errors(&f.model, master, None),
            })
        })
        .collect::<Result<Vec<_>, MaterialError>>()
}

impl FitOutcome {
    /// The fitted material: neo-Hookean base of the instantaneous modulus, the Prony terms,
    /// the fitted WLF law (isotherm data).
    pub fn material(&self, tref_c: f64) -> MaterialSpec {
        let g0 = self.fit.model.shear;
        MaterialSpec::Viscoelastic {
            base: BaseSpec::NeoHooke {
                c10_mpa: g0 / 2.0,
                bulk_mpa: self.fit.model.bulk,
            },
            prony: self.fit.terms.clone(),
            shift: self.wlf.map(|w| Shift::Wlf {
                c1: w.c1,
                c2_c: w.c2_c,
                tref_c,
            }),
        }
    }
}
