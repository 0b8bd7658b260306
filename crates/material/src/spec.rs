//! Serde description of a material, as written in scene and material files (RON).
//!
//! ```
//! let m: material::spec::MaterialSpec = ron::from_str("NeoHooke(c10_mpa: 1.5, bulk_mpa: 3000.0)").unwrap();
//! assert!(m.build().is_ok());
//! ```

use fe_core::Constitutive;
use serde::{Deserialize, Serialize};

use crate::error::MaterialError;
use crate::{LinearElastic, MooneyRivlin, NeoHooke};

/// A material law and its parameters (MPa).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum MaterialSpec {
    /// Small-strain linear elasticity (geometrically linear).
    Elastic {
        /// Young's modulus E, MPa.
        youngs_mpa: f64,
        /// Poisson's ratio ν ∈ (−1, 0.5).
        poisson: f64,
    },
    /// Compressible neo-Hookean solid, `W = c10 (Ī1 − 3) + K/2 (J − 1)²`.
    NeoHooke {
        /// c10, MPa (shear modulus 2 c10).
        c10_mpa: f64,
        /// Bulk modulus K, MPa.
        bulk_mpa: f64,
    },
    /// Mooney-Rivlin solid, `W = c10 (Ī1 − 3) + c01 (Ī2 − 3) + K/2 (J − 1)²`.
    MooneyRivlin {
        /// c10, MPa.
        c10_mpa: f64,
        /// c01, MPa.
        c01_mpa: f64,
        /// Bulk modulus K, MPa.
        bulk_mpa: f64,
    },
}

impl MaterialSpec {
    /// Builds the law, checking its parameters.
    pub fn build(&self) -> Result<Box<dyn Constitutive>, MaterialError> {
        Ok(match *self {
            MaterialSpec::Elastic { youngs_mpa, poisson } => Box::new(LinearElastic::new(youngs_mpa, poisson)?),
            MaterialSpec::NeoHooke { c10_mpa, bulk_mpa } => Box::new(NeoHooke::new(c10_mpa, bulk_mpa)?),
            MaterialSpec::MooneyRivlin {
                c10_mpa,
                c01_mpa,
                bulk_mpa,
            } => Box::new(MooneyRivlin::new(c10_mpa, c01_mpa, bulk_mpa)?),
        })
    }
}
