//! A single sine (cosine) profile `s(x) = A cos(2πx/λ)`, asperity top at x = 0.

use fe_core::RoughSurface;

use crate::error::SurfaceError;
use crate::harmonic::Harmonic;

/// A sinusoidal surface of wavelength λ and amplitude A (peak-to-peak 2A), µm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sine(Harmonic);

impl Sine {
    /// Checks λ > 0, A ≥ 0.
    pub fn new(wavelength_um: f64, amplitude_um: f64) -> Result<Self, SurfaceError> {
        let h = Harmonic {
            wavelength_um,
            amplitude_um,
            phase_rad: 0.0,
        };
        h.validate()?;
        Ok(Self(h))
    }

    /// Wavelength, µm.
    pub fn wavelength(&self) -> f64 {
        self.0.wavelength_um
    }

    /// Amplitude, µm.
    pub fn amplitude(&self) -> f64 {
        self.0.amplitude_um
    }
}

impl RoughSurface for Sine {
    fn describe(&self) -> String {
        format!(
            "sine λ = {} µm, A = {} µm (peak-to-peak {} µm)",
            self.0.wavelength_um,
            self.0.amplitude_um,
            2.0 * self.0.amplitude_um
        )
    }
    fn period(&self) -> f64 {
        self.0.wavelength_um
    }
    fn shortest_wavelength(&self) -> f64 {
        self.0.wavelength_um
    }
    fn height(&self, x: f64) -> f64 {
        self.0.height(x)
    }
    fn slope(&self, x: f64) -> f64 {
        self.0.slope(x)
    }
    fn second_derivative(&self, x: f64) -> f64 {
        self.0.second_derivative(x)
    }
    fn max_height(&self) -> f64 {
        self.0.amplitude_um
    }
    fn peak_to_valley(&self) -> f64 {
        2.0 * self.0.amplitude_um
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_works() {
        let s = Sine::new(100.0, 4.0).unwrap();
        assert_eq!(s.height(0.0), 4.0);
        assert!((s.height(50.0) + 4.0).abs() < 1e-12);
        let h = 1e-5;
        for x in [3.0, 17.0, 61.0] {
            assert!(((s.height(x + h) - s.height(x - h)) / (2.0 * h) - s.slope(x)).abs() < 1e-8);
            assert!(((s.slope(x + h) - s.slope(x - h)) / (2.0 * h) - s.second_derivative(x)).abs() < 1e-8);
            assert!((s.height(x + 100.0) - s.height(x)).abs() < 1e-12);
        }
        assert_eq!(s.peak_to_valley(), 8.0);
    }

    #[test]
    fn sine_handles_errors() {
        assert_eq!(Sine::new(0.0, 1.0), Err(SurfaceError::Wavelength(0.0)));
        assert_eq!(Sine::new(10.0, -1.0), Err(SurfaceError::Amplitude(-1.0)));
    }
}
