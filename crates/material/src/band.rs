//! Folding the Prony terms a run cannot excite into the glassy or the relaxed modulus.
//!
//! A branch whose shifted relaxation time `a_T τ_i` lies far below the shortest time a run
//! resolves (its time step) has relaxed within every step: `Q_i ≈ 0`, and it carries the
//! fraction `e_i (1 − e^{−ξ})/ξ ≤ e_i/ξ` of the algorithmic modulus, `ξ = Δt/(a_T τ_i)`.
//! Dropping it and scaling the instantaneous isochoric base by `s = 1 − Σ_relaxed e_j` (the
//! kept fractions by `1/s`, so that every kept branch and `e∞` keep their moduli) leaves the
//! response unchanged to that fraction.
//!
//! A branch whose `a_T τ_i` lies far above the run's duration `T` never relaxes: `Q_i = e_i
//! S_iso` to `e_i T/(a_T τ_i)`, which is the elastic part's response; dropping it from the
//! list moves its fraction into `e∞ = 1 − Σ e_i`.
//!
//! In the frequency domain (Tschoegl 1989) the folded series' `g*(ω)` differs from the full
//! one by at most `Σ_folded e_i · min(ωτ_i, 1/(ωτ_i))` over the band: [`band_error`].

use crate::error::MaterialError;
use crate::prony::PronyTerm;
use crate::spec::{BaseSpec, MaterialSpec};

/// What [`fold_to_band`] did.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct BandFold {
    /// Terms kept.
    pub kept: usize,
    /// Terms folded into the relaxed modulus (too fast for the run).
    pub relaxed: usize,
    /// Terms folded into the glassy (elastic) part (too slow for the run).
    pub glassy: usize,
    /// The scale of the instantaneous isochoric base, `1 − Σ_relaxed e_j`.
    pub base_scale: f64,
}

/// `spec` (a resolved material) with the Prony terms whose relaxation time at `temperature_c`
/// lies below `shortest_s` folded into the relaxed modulus and those above `longest_s` into
/// the glassy part (see the module docs); other laws are returned unchanged. When every term
/// would relax and the law has no relaxed part (`e∞ = 0`), nothing is folded.
pub fn fold_to_band(
    spec: &MaterialSpec,
    temperature_c: f64,
    shortest_s: f64,
    longest_s: f64,
) -> Result<(MaterialSpec, BandFold), MaterialError> {
    let MaterialSpec::Viscoelastic { base, prony, shift } = spec else {
        return Ok((spec.clone(), BandFold::default()));
    };
    let a_t = match shift {
        Some(s) => s.factor(temperature_c)?,
        None => 1.0,
    };
    let mut kept = Vec::new();
    let mut fold = BandFold {
        base_scale: 1.0,
        ..BandFold::default()
    };
    for t in prony {
        let tau = a_t * t.tau_s;
        if tau < shortest_s {
            fold.relaxed += 1;
            fold.base_scale -= t.fraction;
        } else if tau > longest_s {
            fold.glassy += 1;
        } else {
            kept.push(*t);
        }
    }
    if fold.base_scale <= 1e-12 {
        return Ok((
            spec.clone(),
            BandFold {
                kept: prony.len(),
                base_scale: 1.0,
                ..BandFold::default()
            },
        ));
    }
    let s = fold.base_scale;
    fold.kept = kept.len();
    let prony: Vec<PronyTerm> = kept
        .into_iter()
        .map(|t| PronyTerm {
            fraction: (t.fraction / s).min(1.0),
            tau_s: t.tau_s,
        })
        .collect();
    let base = match *base {
        BaseSpec::NeoHooke { c10_mpa, bulk_mpa } => BaseSpec::NeoHooke {
            c10_mpa: c10_mpa * s,
            bulk_mpa,
        },
        BaseSpec::MooneyRivlin {
            c10_mpa,
            c01_mpa,
            bulk_mpa,
        } => BaseSpec::MooneyRivlin {
            c10_mpa: c10_mpa * s,
            c01_mpa: c01_mpa * s,
            bulk_mpa,
        },
    };
    Ok((
        MaterialSpec::Viscoelastic {
            base,
            prony,
            shift: *shift,
        },
        fold,
    ))
}

/// The largest relative change the fold makes to the complex shear modulus `|ΔG*|/|G*|` on a
/// log grid of angular frequencies `[omega_low, omega_high]` (rad/s) at `temperature_c`, from
/// the small-strain functions of `full` and `folded`.
pub fn band_error(
    full: &MaterialSpec,
    folded: &MaterialSpec,
    temperature_c: f64,
    omega_low: f64,
    omega_high: f64,
) -> Result<f64, MaterialError> {
    let a = full.linear_viscoelastic(None)?;
    let b = folded.linear_viscoelastic(None)?;
    let n = 64;
    let mut worst: f64 = 0.0;
    for k in 0..=n {
        let w = omega_low * (omega_high / omega_low).powf(k as f64 / n as f64);
        let f = w / (2.0 * std::f64::consts::PI);
        let (ga, gb) = (a.shear_modulus(f, temperature_c)?, b.shear_modulus(f, temperature_c)?);
        let d = ((ga.0 - gb.0).powi(2) + (ga.1 - gb.1).powi(2)).sqrt();
        worst = worst.max(d / ga.0.hypot(ga.1));
    }
    Ok(worst)
}
