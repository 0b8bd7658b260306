//! `FrictionEstimator` adapters (DESIGN.md §4):
//! * [`ForceEstimator`]: `µ_force = −∫F_x ds / ∫F_y ds` over the last whole period;
//! * [`EnergyEstimator`]: `µ_energy = (ΔALLSE + ΔALLCD + ΔALLFD)/(d F_N)` over the last whole
//!   period (d = the period, F_N its mean normal force);
//! * [`SemiAnalytical`]: `µ0 = π (E'/p̄) tan δ (h/λ)³` (the study's eq. 12 without k³), E' and
//!   tan δ at f = v/λ, h the mean penetration of the last period.

use fe_core::{FrictionEstimate, FrictionEstimator, SlidingHistory, SlidingSample};

fn integral(samples: &[SlidingSample], f: impl Fn(&SlidingSample) -> f64) -> (f64, f64) {
    let mut acc = 0.0;
    let mut d = 0.0;
    for w in samples.windows(2) {
        let ds = (w[1].slide_um - w[0].slide_um).abs();
        acc += 0.5 * (f(&w[0]) + f(&w[1])) * ds;
        d += ds;
    }
    (acc, d)
}

/// Mean of `f` over the last whole period (slide-distance weighted).
pub fn period_mean(h: &SlidingHistory, f: impl Fn(&SlidingSample) -> f64) -> Option<f64> {
    let p = h.last_period()?;
    let (a, d) = integral(&p, f);
    (d > 0.0).then(|| a / d)
}

/// `µ_force = −∫F_x ds / ∫F_y ds` over exactly the last whole period (trapezoidal in the
/// slide distance); `None` if the record is shorter or carries no normal force.
fn force_mu(h: &SlidingHistory) -> Option<f64> {
    let p = h.last_period()?;
    let (fx, _) = integral(&p, |s| s.force_x);
    let (fy, _) = integral(&p, |s| s.force_y);
    (fy != 0.0).then(|| -fx / fy)
}

fn change(h: &SlidingHistory, mu_of: impl Fn(&SlidingHistory) -> Option<f64>) -> f64 {
    // µ of the period before the last, from the record truncated by one period.
    let Some(last) = h.samples.last() else { return f64::NAN };
    let cut = h
        .samples
        .iter()
        .rposition(|s| s.slide_um <= last.slide_um - h.period_um + 1e-9);
    let Some(cut) = cut else { return f64::NAN };
    let earlier = SlidingHistory {
        period_um: h.period_um,
        samples: h.samples[..=cut].to_vec(),
    };
    match (mu_of(h), mu_of(&earlier)) {
        (Some(a), Some(b)) if a != 0.0 => (a - b) / a.abs(),
        _ => f64::NAN,
    }
}

/// Reaction-force friction coefficient.
#[derive(Debug, Clone, Copy, Default)]
pub struct ForceEstimator;

impl FrictionEstimator for ForceEstimator {
    fn name(&self) -> &str {
        "force"
    }
    fn estimate(&self, h: &SlidingHistory) -> Option<FrictionEstimate> {
        Some(FrictionEstimate {
            mu: force_mu(h)?,
            periods: 1.0,
            period_to_period_change: change(h, force_mu),
        })
    }
    fn mu(&self, h: &SlidingHistory) -> Option<f64> {
        force_mu(h)
    }
}

/// Energy friction coefficient.
#[derive(Debug, Clone, Copy, Default)]
pub struct EnergyEstimator;

fn energy_mu(h: &SlidingHistory) -> Option<f64> {
    let p = h.last_period()?;
    let (a, b) = (p.first()?, p.last()?);
    let d = (b.slide_um - a.slide_um).abs();
    let (fy, _) = integral(&p, |s| s.force_y);
    let fn_mean = fy / d.max(1e-300);
    let de = (b.stored_energy - a.stored_energy)
        + (b.viscous_dissipation - a.viscous_dissipation)
        + (b.friction_work - a.friction_work);
    (fn_mean != 0.0).then(|| de / (d * fn_mean))
}

impl FrictionEstimator for EnergyEstimator {
    fn name(&self) -> &str {
        "energy"
    }
    fn estimate(&self, h: &SlidingHistory) -> Option<FrictionEstimate> {
        Some(FrictionEstimate {
            mu: energy_mu(h)?,
            periods: 1.0,
            period_to_period_change: change(h, energy_mu),
        })
    }
}

/// The semi-analytical estimate from the material's E' and tan δ at the excitation frequency.
#[derive(Debug, Clone, Copy)]
pub struct SemiAnalytical {
    /// E' at f = v/λ and the temperature, MPa.
    pub storage_mpa: f64,
    /// tan δ there.
    pub tan_delta: f64,
    /// Mean pressure, MPa.
    pub pressure_mpa: f64,
    /// Wavelength, µm.
    pub wavelength_um: f64,
}

impl SemiAnalytical {
    /// µ0 for penetration `h` (µm).
    pub fn mu(&self, h: f64) -> f64 {
        std::f64::consts::PI * self.storage_mpa / self.pressure_mpa * self.tan_delta * (h / self.wavelength_um).powi(3)
    }
}

impl FrictionEstimator for SemiAnalytical {
    fn name(&self) -> &str {
        "semi-analytical"
    }
    fn estimate(&self, h: &SlidingHistory) -> Option<FrictionEstimate> {
        let pen = period_mean(h, |s| s.penetration_um)?;
        Some(FrictionEstimate {
            mu: self.mu(pen),
            periods: 0.0,
            period_to_period_change: f64::NAN,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn history(mu: f64, periods: usize) -> SlidingHistory {
        let n = 40;
        let samples = (0..=n * periods)
            .map(|k| {
                let s = k as f64 * 100.0 / n as f64;
                SlidingSample {
                    slide_um: s,
                    force_x: -mu * 100.0 * (1.0 + 0.3 * (std::f64::consts::TAU * s / 100.0).sin()),
                    force_y: 100.0,
                    viscous_dissipation: mu * 100.0 * s,
                    stored_energy: 5.0 + (std::f64::consts::TAU * s / 100.0).cos(),
                    penetration_um: 4.83,
                    ..Default::default()
                }
            })
            .collect();
        SlidingHistory {
            period_um: 100.0,
            samples,
        }
    }

    #[test]
    fn estimators_work() {
        let h = history(0.05, 3);
        let f = ForceEstimator.estimate(&h).unwrap();
        let e = EnergyEstimator.estimate(&h).unwrap();
        assert!(
            (f.mu - 0.05).abs() < 1e-12 && (e.mu - 0.05).abs() < 1e-12,
            "{f:?} {e:?}"
        );
        assert!(f.period_to_period_change.abs() < 1e-12);
        // The study's check: A, 25 °C, h = 4.83 µm, µ0 = 1.1e-3 ⇒ E'' ≈ 3.1 MPa.
        let sa = SemiAnalytical {
            storage_mpa: 3.1,
            tan_delta: 1.0,
            pressure_mpa: 1.0,
            wavelength_um: 100.0,
        };
        assert!((sa.estimate(&h).unwrap().mu - 1.1e-3).abs() < 0.05e-3);
        assert!(ForceEstimator
            .estimate(&SlidingHistory {
                period_um: 100.0,
                samples: vec![]
            })
            .is_none());
    }
}
