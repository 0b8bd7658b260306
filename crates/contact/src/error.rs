//! Errors of the contact crate.

/// Bad contact-law parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// The penalty stiffness must be positive.
    #[error("contact stiffness must be positive (MPa/µm), got {0}")]
    Stiffness(f64),
    /// The interface friction coefficient must be zero or positive.
    #[error("interface_friction must be zero or positive, got {0}")]
    Friction(f64),
    /// The gap tolerance must be positive.
    #[error("gap tolerance must be positive (µm), got {0}")]
    Tolerance(f64),
}

/// Checks a Coulomb coefficient µ ≥ 0.
pub fn checked_friction(mu: f64) -> Result<f64, ContactError> {
    if mu.is_finite() && mu >= 0.0 {
        Ok(mu)
    } else {
        Err(ContactError::Friction(mu))
    }
}
