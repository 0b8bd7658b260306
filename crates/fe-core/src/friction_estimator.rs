//! The `FrictionEstimator` port: a friction coefficient from a sliding record.

/// One recorded step of a sliding run (units µm–MPa–s, per unit depth).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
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
}

/// The record an estimator reads.
#[derive(Debug, Clone, Default)]
pub struct SlidingHistory {
    /// Surface period, µm (averages are taken over whole periods).
    pub period_um: f64,
    /// Samples in time order.
    pub samples: Vec<SlidingSample>,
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
}
