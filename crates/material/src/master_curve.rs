//! Time–temperature superposition: shift factors from the overlap of adjacent isotherms, a
//! WLF law fitted to them, and the master curve at the reference temperature.
//!
//! **Shift criterion.** Adjacent isotherms are overlaid on *both* log E' and log E'' (no
//! vertical shift): log E' is monotonic in frequency, so it fixes the shift uniquely in the
//! transition, and log E'' carries the loss peak and the broad low-frequency process where E'
//! is nearly flat. (tan δ alone is not monotonic around its peak and is flat on the plateau of a
//! filled rubber, where its shift is ill-determined.) Each isotherm is smoothed by a quadratic
//! in log f, compared over the overlap extended by half a decade, and the shift minimising the
//! mean squared mismatch is taken (a 0.005-decade scan, then golden-section refinement).

use crate::dmta::{DmtaPoint, Isotherm};
use crate::error::MaterialError;

/// Shift factors `log10 a_T` of the isotherms relative to `tref_c`.
#[derive(Debug, Clone, PartialEq)]
pub struct ShiftFactors {
    /// Reference temperature, °C.
    pub tref_c: f64,
    /// Isotherm temperatures, °C (increasing).
    pub temperatures: Vec<f64>,
    /// `log10 a_T` per isotherm.
    pub log10_shift: Vec<f64>,
}

/// WLF constants fitted to shift factors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WlfFit {
    /// C1.
    pub c1: f64,
    /// C2, °C.
    pub c2_c: f64,
    /// Reference temperature, °C.
    pub tref_c: f64,
    /// RMS misfit of `log10 a_T`, decades.
    pub rms_decades: f64,
}

impl WlfFit {
    /// `log10 a_T` of the fitted law.
    pub fn log10_shift(&self, t_c: f64) -> f64 {
        let d = t_c - self.tref_c;
        -self.c1 * d / (self.c2_c + d)
    }
}

/// Least-squares quadratic `a + b x + c x²`.
fn quadratic(xs: &[f64], ys: &[f64]) -> [f64; 3] {
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for (&x, &y) in xs.iter().zip(ys) {
        let p = nalgebra::Vector3::new(1.0, x, x * x);
        m += p * p.transpose();
        r += p * y;
    }
    let c = m
        .try_inverse()
        .map(|mi| mi * r)
        .unwrap_or_else(nalgebra::Vector3::zeros);
    [c[0], c[1], c[2]]
}

fn eval(c: &[f64; 3], x: f64) -> f64 {
    c[0] + c[1] * x + c[2] * x * x
}

struct Smoothed {
    lo: f64,
    hi: f64,
    storage: [f64; 3],
    loss: [f64; 3],
}

fn smooth(iso: &Isotherm) -> Smoothed {
    let xs: Vec<f64> = iso.points.iter().map(|p| p.frequency_hz.log10()).collect();
    let e1: Vec<f64> = iso.points.iter().map(|p| p.storage_mpa.log10()).collect();
    let e2: Vec<f64> = iso.points.iter().map(|p| p.loss_mpa.log10()).collect();
    Smoothed {
        lo: xs[0],
        hi: xs[xs.len() - 1],
        storage: quadratic(&xs, &e1),
        loss: quadratic(&xs, &e2),
    }
}

/// Mean squared mismatch of `warm` shifted by `delta` decades against `cold`.
fn mismatch(cold: &Smoothed, warm: &Smoothed, delta: f64) -> f64 {
    let ext = 0.5;
    let lo = cold.lo.max(warm.lo + delta) - ext;
    let hi = cold.hi.min(warm.hi + delta) + ext;
    let (lo, hi) = (
        lo.max(cold.lo - ext).max(warm.lo + delta - ext),
        hi.min(cold.hi + ext).min(warm.hi + delta + ext),
    );
    if hi - lo < 0.3 {
        return f64::INFINITY;
    }
    let n = 24;
    (0..n)
        .map(|k| {
            let x = lo + (hi - lo) * (k as f64 + 0.5) / n as f64;
            (eval(&cold.storage, x) - eval(&warm.storage, x - delta)).powi(2)
                + (eval(&cold.loss, x) - eval(&warm.loss, x - delta)).powi(2)
        })
        .sum::<f64>()
        / n as f64
}

/// Shift factors of the isotherms (increasing temperatures, ≥ 3 points each) at `tref_c`.
pub fn shift_isotherms(isotherms: &[Isotherm], tref_c: f64) -> Result<ShiftFactors, MaterialError> {
    if isotherms.len() < 2 {
        return Err(MaterialError::Invalid(
            "time–temperature superposition needs at least two isotherms".into(),
        ));
    }
    if let Some(i) = isotherms.iter().find(|i| i.points.len() < 3) {
        return Err(MaterialError::Invalid(format!(
            "the isotherm at {} °C has fewer than 3 points",
            i.temperature_c
        )));
    }
    let (t0, t1) = (isotherms[0].temperature_c, isotherms[isotherms.len() - 1].temperature_c);
    if !(t0..=t1).contains(&tref_c) {
        return Err(MaterialError::Invalid(format!(
            "tref {tref_c} °C lies outside the measured temperatures {t0}…{t1} °C"
        )));
    }
    let smoothed: Vec<Smoothed> = isotherms.iter().map(smooth).collect();
    let mut cumulative = vec![0.0];
    for w in smoothed.windows(2) {
        let (cold, warm) = (&w[0], &w[1]);
        // Scan, then golden-section refinement.
        let (mut best, mut best_v) = (0.0, f64::INFINITY);
        let mut d = -8.0;
        while d <= 1.0 {
            let v = mismatch(cold, warm, d);
            if v < best_v {
                best_v = v;
                best = d;
            }
            d += 0.005;
        }
        if !best_v.is_finite() {
            return Err(MaterialError::Invalid(
                "adjacent isotherms do not overlap within 8 decades".into(),
            ));
        }
        let (mut a, mut b) = (best - 0.01, best + 0.01);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..40 {
            let (c, e) = (b - g * (b - a), a + g * (b - a));
            if mismatch(cold, warm, c) < mismatch(cold, warm, e) {
                b = e;
            } else {
                a = c;
            }
        }
        cumulative.push(cumulative.last().copied().unwrap_or(0.0) + 0.5 * (a + b));
    }
    // log a_T(Tref) = 0, interpolating between isotherms when Tref is not one of them.
    let temps: Vec<f64> = isotherms.iter().map(|i| i.temperature_c).collect();
    let k = temps
        .windows(2)
        .position(|w| tref_c >= w[0] && tref_c <= w[1])
        .unwrap_or(0);
    let s = (tref_c - temps[k]) / (temps[k + 1] - temps[k]);
    let at_ref = cumulative[k] + s * (cumulative[k + 1] - cumulative[k]);
    Ok(ShiftFactors {
        tref_c,
        temperatures: temps,
        log10_shift: cumulative.iter().map(|c| c - at_ref).collect(),
    })
}

/// Least-squares WLF constants (Levenberg–Marquardt on C1, C2) for the shift factors.
pub fn fit_wlf(sf: &ShiftFactors) -> Result<WlfFit, MaterialError> {
    let data: Vec<(f64, f64)> = sf
        .temperatures
        .iter()
        .zip(&sf.log10_shift)
        .map(|(&t, &a)| (t - sf.tref_c, a))
        .filter(|(d, _)| d.abs() > 1e-9)
        .collect();
    if data.len() < 2 {
        return Err(MaterialError::Invalid(
            "WLF needs shift factors at two temperatures other than tref".into(),
        ));
    }
    let d_min = data.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let residual = |c1: f64, c2: f64| -> f64 { data.iter().map(|&(d, a)| (a + c1 * d / (c2 + d)).powi(2)).sum() };
    let (mut c1, mut c2) = (17.44, 51.6f64.max(-d_min + 10.0));
    let mut mu = 1e-3;
    let mut r = residual(c1, c2);
    for _ in 0..200 {
        let (mut jtj, mut jtr) = (nalgebra::Matrix2::<f64>::zeros(), nalgebra::Vector2::<f64>::zeros());
        for &(d, a) in &data {
            let res = a + c1 * d / (c2 + d);
            let j = nalgebra::Vector2::new(d / (c2 + d), -c1 * d / (c2 + d).powi(2));
            jtj += j * j.transpose();
            jtr += j * res;
        }
        let step = (jtj + mu * nalgebra::Matrix2::from_diagonal(&jtj.diagonal()))
            .try_inverse()
            .map(|m| -(m * jtr));
        let Some(step) = step else { break };
        let (n1, n2) = (c1 + step[0], c2 + step[1]);
        let rn = if n2 + d_min > 0.0 {
            residual(n1, n2)
        } else {
            f64::INFINITY
        };
        if rn < r {
            (c1, c2, r) = (n1, n2, rn);
            mu *= 0.3;
            if step.norm() < 1e-10 {
                break;
            }
        } else {
            mu *= 10.0;
        }
    }
    Ok(WlfFit {
        c1,
        c2_c: c2,
        tref_c: sf.tref_c,
        rms_decades: (r / data.len() as f64).sqrt(),
    })
}

/// All points at reduced frequency `f a_T`, sorted.
pub fn master_curve(isotherms: &[Isotherm], log10_shift: &[f64]) -> Vec<DmtaPoint> {
    let mut pts: Vec<DmtaPoint> = isotherms
        .iter()
        .zip(log10_shift)
        .flat_map(|(iso, &la)| {
            iso.points.iter().map(move |p| DmtaPoint {
                frequency_hz: p.frequency_hz * 10f64.powf(la),
                ..*p
            })
        })
        .collect();
    pts.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    pts
}

/// Refines each isotherm's shift against a fitted model: the shift (±0.5 decade around the
/// current one) minimising the mean squared log mismatch of E' and E'' of the isotherm's points
/// with the model, by golden-section search; `log10 a_T(Tref)` is then re-anchored to zero by
/// interpolation. Alternating this with the Prony fit removes the shift errors of the overlap
/// step (≈ 0.03 decade with 1 % noise), which otherwise show as tan δ errors where tan δ is
/// steep.
pub fn refine_shifts(
    isotherms: &[Isotherm],
    sf: &ShiftFactors,
    model: &crate::linear_viscoelastic::LinearViscoelastic,
) -> ShiftFactors {
    let cost = |iso: &Isotherm, la: f64| -> f64 {
        iso.points
            .iter()
            .map(|p| {
                let m = model
                    .tensile_modulus(p.frequency_hz * 10f64.powf(la), 0.0)
                    .map_or((f64::NAN, f64::NAN), |m| (m.storage, m.loss));
                (m.0 / p.storage_mpa).log10().powi(2) + (m.1 / p.loss_mpa).log10().powi(2)
            })
            .sum()
    };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let refined: Vec<f64> = isotherms
        .iter()
        .zip(&sf.log10_shift)
        .map(|(iso, &la)| {
            let (mut a, mut b) = (la - 0.5, la + 0.5);
            for _ in 0..50 {
                let (c, e) = (b - g * (b - a), a + g * (b - a));
                if cost(iso, c) < cost(iso, e) {
                    b = e;
                } else {
                    a = c;
                }
            }
            0.5 * (a + b)
        })
        .collect();
    let temps = &sf.temperatures;
    let k = temps
        .windows(2)
        .position(|w| sf.tref_c >= w[0] && sf.tref_c <= w[1])
        .unwrap_or(0);
    let s = (sf.tref_c - temps[k]) / (temps[k + 1] - temps[k]);
    let at_ref = refined[k] + s * (refined[k + 1] - refined[k]);
    ShiftFactors {
        tref_c: sf.tref_c,
        temperatures: temps.clone(),
        log10_shift: refined.iter().map(|r| r - at_ref).collect(),
    }
}
