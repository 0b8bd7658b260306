//! Penalty law `p = ε ⟨−g⟩`, `−∂p/∂g = ε` in contact.

use fe_core::{ContactLaw, NormalResponse, TangentialResponse};

use crate::error::ContactError;

/// Penalty contact with stiffness ε (MPa/µm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penalty {
    stiffness: f64,
    friction: f64,
}

impl Penalty {
    /// Checks ε > 0.
    pub fn new(stiffness: f64) -> Result<Self, ContactError> {
        if stiffness.is_finite() && stiffness > 0.0 {
            Ok(Self {
                stiffness,
                friction: 0.0,
            })
        } else {
            Err(ContactError::Stiffness(stiffness))
        }
    }
}

impl Penalty {
    /// With a Coulomb interface friction coefficient µ ≥ 0 (stick by a tangential penalty of the
    /// same stiffness, slip at |t| = µ p).
    pub fn with_friction(mut self, mu: f64) -> Result<Self, ContactError> {
        self.friction = crate::error::checked_friction(mu)?;
        Ok(self)
    }
}

impl ContactLaw for Penalty {
    fn friction_coefficient(&self) -> f64 {
        self.friction
    }

    fn tangential(&self, slip: f64, pressure: f64) -> Option<TangentialResponse> {
        (self.friction > 0.0).then(|| crate::coulomb::return_mapping(slip, pressure, self.friction, self.stiffness))
    }

    fn name(&self) -> String {
        format!("penalty ε = {:.4e} MPa/µm", self.stiffness)
    }

    fn normal(&self, gap: f64, _multiplier: f64) -> NormalResponse {
        if gap < 0.0 {
            NormalResponse {
                pressure: -self.stiffness * gap,
                stiffness: self.stiffness,
            }
        } else {
            NormalResponse {
                pressure: 0.0,
                stiffness: 0.0,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn penalty_works() {
        let p = Penalty::new(100.0).unwrap();
        assert_eq!(
            p.normal(-0.01, 0.0),
            NormalResponse {
                pressure: 1.0,
                stiffness: 100.0
            }
        );
        assert_eq!(p.normal(0.01, 0.0).pressure, 0.0);
        assert_eq!(p.penetration_tolerance(), None);
        // Stiffness is the derivative of the pressure.
        let h = 1e-7;
        let fd = -(p.normal(-0.02 + h, 0.0).pressure - p.normal(-0.02 - h, 0.0).pressure) / (2.0 * h);
        assert!((fd - p.normal(-0.02, 0.0).stiffness).abs() < 1e-6);
    }

    #[test]
    fn penalty_handles_errors() {
        assert_eq!(Penalty::new(0.0), Err(ContactError::Stiffness(0.0)));
        assert!(Penalty::new(f64::NAN).is_err());
        assert_eq!(
            Penalty::new(1.0).unwrap().with_friction(-0.1),
            Err(ContactError::Friction(-0.1))
        );
        assert_eq!(
            Penalty::new(1.0)
                .unwrap()
                .with_friction(0.025)
                .unwrap()
                .friction_coefficient(),
            0.025
        );
    }
}
