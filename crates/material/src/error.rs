//! Errors of the material crate: bad parameters, said in the user's terms.

/// A material parameter is out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialError {
    /// A modulus must be positive and finite.
    #[error("{name} must be a positive modulus in MPa, got {value}")]
    NonPositiveModulus {
        /// Parameter name as in the scene file.
        name: &'static str,
        /// Value given.
        value: f64,
    },
    /// Poisson's ratio outside (−1, 0.5).
    #[error(
        "poisson must lie in (-1, 0.5) for a compressible law, got {0}; for rubber use 0.499–0.4999 \
         (the element is locking-free), or a hyperelastic law with a bulk modulus"
    )]
    Poisson(f64),
    /// Mooney-Rivlin constants that give no positive shear modulus.
    #[error("c10 + c01 must be positive (the shear modulus is 2(c10 + c01)), got c10 = {c10}, c01 = {c01} MPa")]
    MooneyRivlin {
        /// c10, MPa.
        c10: f64,
        /// c01, MPa.
        c01: f64,
    },
    /// Anything else.
    #[error("{0}")]
    Invalid(String),
}

/// Checks that `value` is a positive, finite modulus.
pub fn positive(name: &'static str, value: f64) -> Result<f64, MaterialError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(MaterialError::NonPositiveModulus { name, value })
    }
}
