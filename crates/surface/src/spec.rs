//! Serde description of a surface, as written in scene files (RON).
//!
//! ```
//! let s: surface::SurfaceSpec = ron::from_str("Sine(wavelength_um: 100.0, amplitude_um: 4.0)").unwrap();
//! assert_eq!(s.build().unwrap().period(), 100.0);
//! ```

use fe_core::RoughSurface;
use serde::{Deserialize, Serialize};

use crate::{Harmonic, Sine, Superposed, SurfaceError};

/// A rigid counter-surface (µm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SurfaceSpec {
    /// `s(x) = A cos(2πx/λ)`.
    Sine {
        /// Wavelength λ, µm.
        wavelength_um: f64,
        /// Amplitude A (half the peak-to-peak height), µm.
        amplitude_um: f64,
    },
    /// `s(x) = Σ A_i cos(2πx/λ_i + φ_i)` with commensurate wavelengths.
    Superposed(Vec<Harmonic>),
    /// A measured periodic profile (CSV `x_um,height_um`, uniform spacing, one period),
    /// represented by its `harmonics` dominant Fourier components.
    Measured {
        /// Profile file, relative to the scene file.
        path: std::path::PathBuf,
        /// Dominant harmonics kept (default 32).
        #[serde(default = "default_harmonics")]
        harmonics: usize,
    },
}

fn default_harmonics() -> usize {
    32
}

impl SurfaceSpec {
    /// Builds the surface, checking its parameters (relative profile paths from the working
    /// directory).
    pub fn build(&self) -> Result<Box<dyn RoughSurface>, SurfaceError> {
        self.build_in(None)
    }

    /// Builds the surface; relative profile paths are taken from `base_dir`.
    pub fn build_in(&self, base_dir: Option<&std::path::Path>) -> Result<Box<dyn RoughSurface>, SurfaceError> {
        Ok(match self {
            SurfaceSpec::Measured { path, harmonics } => {
                let full = match base_dir {
                    Some(d) if path.is_relative() => d.join(path),
                    _ => path.clone(),
                };
                Box::new(crate::measured::measured_surface(&full, *harmonics)?)
            }
            SurfaceSpec::Sine {
                wavelength_um,
                amplitude_um,
            } => Box::new(Sine::new(*wavelength_um, *amplitude_um)?),
            SurfaceSpec::Superposed(h) => Box::new(Superposed::new(h)?),
        })
    }
}
