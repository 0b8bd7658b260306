//! The `FrictionEstimator` port: a friction coefficient from a sliding record.

/// One recorded step of a sliding run (units µm–MPa–s, per unit depth).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SlidingSample {
    /// Time, s.
    pub time_s: f64,
    /// Distance slid, µm.
    pub slide_um: f64,
    /// Tangential force on the rubber from the surface, µm·MPa (N/m).
    pub force_x: f64,
    /// Normal force, µm·MPa (N/m), positive in compression.
    pub force_y: f64,
    /// Stored elastic energy (ALLSE), µm²·MPa.
    pub stored_energy: f64,
    /// Cumulative viscous dissipation (ALLCD), µm²·MPa.
    pub viscous_dissipation: f64,
    /// Cumulative interface friction work (ALLFD), µm²·MPa.
    pub friction_work: f64,
    /// Contact length / period.
    pub contact_fraction: f64,
    /// Penetration depth, µm.
    pub penetration_um: f64,
    /// Cumulative external work (ALLWK): what the indentation left stored and dissipated, plus
    /// the moving surface's and the top load's work since, µm²·MPa.
    pub external_work: f64,
    /// Vertical displacement of the loaded top, µm.
    pub top_displacement_um: f64,
}

impl SlidingSample {
    /// Whether every recorded value is finite (none may reach an output).
    pub fn is_finite(&self) -> bool {
        [
            self.time_s,
            self.slide_um,
            self.force_x,
            self.force_y,
            self.stored_energy,
            self.viscous_dissipation,
            self.friction_work,
            self.contact_fraction,
            self.penetration_um,
            self.external_work,
            self.top_displacement_um,
        ]
        .iter()
        .all(|v| v.is_finite())
    }
}

/// The record an estimator reads.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SlidingHistory {
    /// Surface period, µm (averages are taken over whole periods).
    pub period_um: f64,
    /// Samples in time order.
    pub samples: Vec<SlidingSample>,
}

impl SlidingHistory {
    /// The samples of exactly the last whole period, if the record is that long: the first one
    /// interpolated (linearly, every field) at one period before the last sample, so that a cut-back
    /// step that straddles the period's start does not add its part outside the period.
    pub fn last_period(&self) -> Option<Vec<SlidingSample>> {
        let last = self.samples.last()?;
        let start = last.slide_um - self.period_um;
        let k = self.samples.iter().rposition(|s| s.slide_um <= start + 1e-9)?;
        let (a, b) = (self.samples[k], *self.samples.get(k + 1)?);
        let t = if b.slide_um > a.slide_um {
            ((start - a.slide_um) / (b.slide_um - a.slide_um)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mix = |x: f64, y: f64| x + t * (y - x);
        let first = SlidingSample {
            time_s: mix(a.time_s, b.time_s),
            slide_um: mix(a.slide_um, b.slide_um),
            force_x: mix(a.force_x, b.force_x),
            force_y: mix(a.force_y, b.force_y),
            stored_energy: mix(a.stored_energy, b.stored_energy),
            viscous_dissipation: mix(a.viscous_dissipation, b.viscous_dissipation),
            friction_work: mix(a.friction_work, b.friction_work),
            contact_fraction: mix(a.contact_fraction, b.contact_fraction),
            penetration_um: mix(a.penetration_um, b.penetration_um),
            external_work: mix(a.external_work, b.external_work),
            top_displacement_um: mix(a.top_displacement_um, b.top_displacement_um),
        };
        let mut window = vec![first];
        window.extend_from_slice(&self.samples[k + 1..]);
        Some(window)
    }
}

/// A friction coefficient with what it rests on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionEstimate {
    /// The coefficient µ (dimensionless).
    pub mu: f64,
    /// Whole periods the average covers (0 for a formula).
    pub periods: f64,
    /// Change of µ between the last two periods, relative (NaN if unknown).
    pub period_to_period_change: f64,
}

/// Turns a sliding record into a friction coefficient.
pub trait FrictionEstimator {
    /// Estimator name, e.g. "force", "energy", "semi-analytical".
    fn name(&self) -> &str;
    /// The estimate; `None` when the record does not allow one (e.g. shorter than one period).
    fn estimate(&self, history: &SlidingHistory) -> Option<FrictionEstimate>;
    /// The coefficient alone (what a steady test needs every period); an estimator whose
    /// [`FrictionEstimate`] costs more than its µ overrides it.
    fn mu(&self, history: &SlidingHistory) -> Option<f64> {
        self.estimate(history).map(|e| e.mu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The window is exactly one period long, its first sample interpolated between the two
    /// samples that straddle its start (steps of 0.7 µm on a 2 µm period here).
    #[test]
    fn last_period_is_exactly_one_period() {
        let samples = (0..8)
            .map(|k| {
                let s = 0.7 * k as f64;
                SlidingSample {
                    slide_um: s,
                    force_x: 3.0 * s,
                    friction_work: s * s,
                    ..SlidingSample::default()
                }
            })
            .collect();
        let h = SlidingHistory {
            period_um: 2.0,
            samples,
        };
        let w = h.last_period().expect("longer than a period");
        let (first, last) = (w[0], w[w.len() - 1]);
        assert!((last.slide_um - first.slide_um - 2.0).abs() < 1e-12);
        assert!((first.slide_um - 2.9).abs() < 1e-12);
        assert!(
            (first.force_x - 8.7).abs() < 1e-12,
            "linear fields are interpolated exactly"
        );
        assert_eq!(w.len(), 4, "the start sample and the three after it");
        let short = SlidingHistory {
            period_um: 10.0,
            samples: h.samples.clone(),
        };
        assert!(short.last_period().is_none());
    }
}
