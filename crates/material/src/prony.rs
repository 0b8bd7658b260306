//! Prony series in energy-fraction form (MSC.Marc): branch i carries the fraction `e_i` of the
//! instantaneous energy and relaxes with time `τ_i`; `e∞ = 1 − Σ e_i` is the relaxed part.
//!
//! Normalised relaxation function `g(t) = e∞ + Σ e_i exp(−t/τ_i)` and its Fourier form
//! `g*(ω) = e∞ + Σ e_i iωτ_i/(1 + iωτ_i)` (Tschoegl 1989): `g' = e∞ + Σ e_i ω²τ_i²/(1 + ω²τ_i²)`,
//! `g'' = Σ e_i ωτ_i/(1 + ω²τ_i²)`.

use serde::{Deserialize, Serialize};

use crate::error::MaterialError;

/// One Maxwell branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PronyTerm {
    /// Energy fraction e_i ∈ [0, 1].
    pub fraction: f64,
    /// Relaxation time τ_i at the reference temperature, s.
    pub tau_s: f64,
}

/// A validated Prony series.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PronySeries {
    terms: Vec<PronyTerm>,
}

impl PronySeries {
    /// Checks `τ_i > 0`, `e_i ∈ [0, 1]` and `Σ e_i ≤ 1`.
    pub fn new(terms: &[PronyTerm]) -> Result<Self, MaterialError> {
        for (i, t) in terms.iter().enumerate() {
            if !(t.tau_s.is_finite() && t.tau_s > 0.0) {
                return Err(MaterialError::Invalid(format!(
                    "prony term {}: tau_s must be a positive time in s, got {}",
                    i + 1,
                    t.tau_s
                )));
            }
            if !(t.fraction.is_finite() && (0.0..=1.0).contains(&t.fraction)) {
                return Err(MaterialError::Invalid(format!(
                    "prony term {}: fraction must lie in [0, 1], got {}",
                    i + 1,
                    t.fraction
                )));
            }
        }
        let sum: f64 = terms.iter().map(|t| t.fraction).sum();
        if sum > 1.0 + 1e-12 {
            return Err(MaterialError::Invalid(format!(
                "prony fractions sum to {sum:.6} > 1; e_inf = 1 − Σ e_i must not be negative"
            )));
        }
        Ok(Self { terms: terms.to_vec() })
    }

    /// The terms.
    pub fn terms(&self) -> &[PronyTerm] {
        &self.terms
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// No terms (elastic).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Relaxed fraction `e∞ = 1 − Σ e_i`.
    pub fn relaxed_fraction(&self) -> f64 {
        (1.0 - self.terms.iter().map(|t| t.fraction).sum::<f64>()).max(0.0)
    }

    /// `g(t)` with the times scaled by the shift factor `a_t`.
    pub fn relaxation(&self, t: f64, a_t: f64) -> f64 {
        self.relaxed_fraction()
            + self
                .terms
                .iter()
                .map(|p| p.fraction * (-t / (a_t * p.tau_s)).exp())
                .sum::<f64>()
    }

    /// `(g', g'')` at angular frequency `omega` (rad/s) with shift factor `a_t`.
    pub fn complex_modulus(&self, omega: f64, a_t: f64) -> (f64, f64) {
        let mut re = self.relaxed_fraction();
        let mut im = 0.0;
        for p in &self.terms {
            let wt = omega * a_t * p.tau_s;
            let d = 1.0 + wt * wt;
            re += p.fraction * wt * wt / d;
            im += p.fraction * wt / d;
        }
        (re, im)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prony_series_works() {
        let p = PronySeries::new(&[PronyTerm {
            fraction: 0.9,
            tau_s: 1e-3,
        }])
        .unwrap();
        assert!((p.relaxed_fraction() - 0.1).abs() < 1e-15);
        assert!((p.relaxation(0.0, 1.0) - 1.0).abs() < 1e-15);
        assert!((p.relaxation(1e-3, 1.0) - (0.1 + 0.9 / std::f64::consts::E)).abs() < 1e-15);
        // Peak of g'' at ωτ = 1: g'' = e/2.
        let (re, im) = p.complex_modulus(1e3, 1.0);
        assert!((im - 0.45).abs() < 1e-12 && (re - 0.55).abs() < 1e-12);
        // Shift: a_T = 10 moves the curve a decade down in frequency.
        assert!((p.complex_modulus(1e2, 10.0).1 - 0.45).abs() < 1e-12);
    }

    #[test]
    fn prony_series_handles_errors() {
        assert!(PronySeries::new(&[PronyTerm {
            fraction: 0.5,
            tau_s: 0.0
        }])
        .is_err());
        assert!(PronySeries::new(&[PronyTerm {
            fraction: -0.1,
            tau_s: 1.0
        }])
        .is_err());
        assert!(PronySeries::new(&[
            PronyTerm {
                fraction: 0.6,
                tau_s: 1.0
            },
            PronyTerm {
                fraction: 0.6,
                tau_s: 2.0
            }
        ])
        .is_err());
    }
}
