//! One harmonic `A cos(2πx/λ + φ)`.

use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

use crate::error::SurfaceError;

/// A cosine component of a profile (µm, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// Wavelength λ, µm.
    pub wavelength_um: f64,
    /// Amplitude A (half the peak-to-peak height), µm.
    pub amplitude_um: f64,
    /// Phase φ, rad.
    #[serde(default)]
    pub phase_rad: f64,
}

impl Harmonic {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), SurfaceError> {
        if !(self.wavelength_um.is_finite() && self.wavelength_um > 0.0) {
            return Err(SurfaceError::Wavelength(self.wavelength_um));
        }
        if !(self.amplitude_um.is_finite() && self.amplitude_um >= 0.0) {
            return Err(SurfaceError::Amplitude(self.amplitude_um));
        }
        if !self.phase_rad.is_finite() {
            return Err(SurfaceError::Phase(self.phase_rad));
        }
        Ok(())
    }

    fn k(&self) -> f64 {
        TAU / self.wavelength_um
    }

    /// `s(x)`.
    pub fn height(&self, x: f64) -> f64 {
        self.amplitude_um * (self.k() * x + self.phase_rad).cos()
    }

    /// `s'(x)`.
    pub fn slope(&self, x: f64) -> f64 {
        -self.amplitude_um * self.k() * (self.k() * x + self.phase_rad).sin()
    }

    /// `s''(x)`.
    pub fn second_derivative(&self, x: f64) -> f64 {
        -self.amplitude_um * self.k().powi(2) * (self.k() * x + self.phase_rad).cos()
    }
}
