//! Errors of the surface crate.

/// A surface description that cannot be meshed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SurfaceError {
    /// A wavelength must be positive.
    #[error("wavelength_um must be positive, got {0}")]
    Wavelength(f64),
    /// An amplitude must be non-negative and finite.
    #[error("amplitude_um must be zero or positive, got {0}")]
    Amplitude(f64),
    /// A phase must be finite.
    #[error("phase_rad must be finite, got {0}")]
    Phase(f64),
    /// No harmonics.
    #[error("a superposed surface needs at least one harmonic")]
    Empty,
    /// A measured profile that cannot be read or used.
    #[error("measured profile: {0}")]
    Profile(String),
    /// Wavelengths with no common period.
    #[error(
        "wavelengths are not commensurate: {0}. A periodic cell needs a period that is a whole multiple of every \
         wavelength (L/λ within 0.005 of a whole number); adjust the wavelengths, e.g. 100 and 11.111 (= 100/9)"
    )]
    Incommensurate(String),
}
