//! Augmented Lagrange law (Uzawa): `p = ⟨λ − ε g⟩`; after each converged solve
//! `λ ← ⟨λ − ε g⟩`; stop when `max(−g) ≤ tolerance`.

use fe_core::{ContactLaw, NormalResponse, TangentialResponse};

use crate::error::ContactError;

/// Augmented-Lagrange contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AugmentedLagrange {
    stiffness: f64,
    tolerance: f64,
    max_augmentations: usize,
    friction: f64,
}

impl AugmentedLagrange {
    /// Stiffness ε (MPa/µm), penetration tolerance (µm), loop cap.
    pub fn new(stiffness: f64, tolerance: f64, max_augmentations: usize) -> Result<Self, ContactError> {
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(ContactError::Stiffness(stiffness));
        }
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(ContactError::Tolerance(tolerance));
        }
        Ok(Self {
            stiffness,
            tolerance,
            max_augmentations,
            friction: 0.0,
        })
    }
}

impl AugmentedLagrange {
    /// With a Coulomb interface friction coefficient µ ≥ 0 (penalty stick, slip at |t| = µ p).
    pub fn with_friction(mut self, mu: f64) -> Result<Self, ContactError> {
        self.friction = crate::error::checked_friction(mu)?;
        Ok(self)
    }
}

impl ContactLaw for AugmentedLagrange {
    fn friction_coefficient(&self) -> f64 {
        self.friction
    }

    fn tangential(&self, slip: f64, pressure: f64) -> Option<TangentialResponse> {
        (self.friction > 0.0).then(|| crate::coulomb::return_mapping(slip, pressure, self.friction, self.stiffness))
    }

    fn name(&self) -> String {
        format!(
            "augmented Lagrange ε = {:.4e} MPa/µm, gap tolerance {:.3e} µm, ≤ {} augmentations",
            self.stiffness, self.tolerance, self.max_augmentations
        )
    }

    fn normal(&self, gap: f64, multiplier: f64) -> NormalResponse {
        let trial = multiplier - self.stiffness * gap;
        if trial > 0.0 {
            NormalResponse {
                pressure: trial,
                stiffness: self.stiffness,
            }
        } else {
            NormalResponse {
                pressure: 0.0,
                stiffness: 0.0,
            }
        }
    }

    fn augmented_multiplier(&self, gap: f64, multiplier: f64) -> f64 {
        (multiplier - self.stiffness * gap).max(0.0)
    }

    fn penetration_tolerance(&self) -> Option<f64> {
        Some(self.tolerance)
    }

    fn max_augmentations(&self) -> usize {
        self.max_augmentations
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn augmented_lagrange_works() {
        let a = AugmentedLagrange::new(10.0, 1e-4, 20).unwrap();
        assert_eq!(a.normal(-0.1, 0.0).pressure, 1.0);
        assert_eq!(a.normal(0.05, 1.0).pressure, 0.5);
        assert_eq!(a.normal(0.2, 1.0).pressure, 0.0);
        // Uzawa for a node pressed on a rigid wall by a force F: equilibrium λ − ε g = F, so
        // g = (λ − F)/ε; the update λ ← λ − ε g = F closes the gap.
        let f = 2.0;
        let mut lambda = 0.0;
        for _ in 0..3 {
            let g = (lambda - f) / 10.0;
            lambda = a.augmented_multiplier(g, lambda);
        }
        let g: f64 = (lambda - f) / 10.0;
        assert!(g.abs() < 1e-9 && (lambda - f).abs() < 1e-8);
    }

    #[test]
    fn augmented_lagrange_handles_errors() {
        assert!(AugmentedLagrange::new(-1.0, 1e-3, 5).is_err());
        assert_eq!(AugmentedLagrange::new(1.0, 0.0, 5), Err(ContactError::Tolerance(0.0)));
    }
}
