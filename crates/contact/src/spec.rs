//! Serde description of the contact law, as written in scene files (RON).

use fe_core::ContactLaw;
use serde::{Deserialize, Serialize};

use crate::{default_stiffness, AugmentedLagrange, ContactError, Penalty};

/// The penalty factor: a node's contact spring is 10 times the rubber's plane-strain modulus
/// at the loading frequency. Measured (docs/paper-study.md, "Contact penalty"): the A+B cell at factor 100
/// did not finish one period in 10 minutes (Newton lifts the face off its ripple contacts and
/// cuts back to 0.01 µm steps), at 10 it runs in 3.5 minutes; µ changes by 0 % on A, 1 % on
/// A+B and ≤ 1.5 % on B between 10 and 100, the largest penetration is 0.4 % of the depth.
fn default_penalty_factor() -> f64 {
    10.0
}
fn default_al_factor() -> f64 {
    1.0
}
fn default_gap_tolerance() -> f64 {
    1e-3
}
fn default_max_augmentations() -> usize {
    30
}

/// A normal contact law. The stiffness is `factor · E*/h` unless given in MPa/µm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ContactSpec {
    /// Penalty `p = ε⟨−g⟩`.
    Penalty {
        /// ε as a multiple of `E*/h` (default 10).
        #[serde(default = "default_penalty_factor")]
        factor: f64,
        /// ε in MPa/µm; overrides `factor`.
        #[serde(default)]
        stiffness_mpa_per_um: Option<f64>,
        /// Coulomb interface friction coefficient (the study used 0.025 and 0; default 0).
        #[serde(default)]
        interface_friction: f64,
    },
    /// Augmented Lagrange (Uzawa) until `max(−g) ≤ gap_tolerance · h`.
    AugmentedLagrange {
        /// ε as a multiple of `E*/h` (default 1).
        #[serde(default = "default_al_factor")]
        factor: f64,
        /// ε in MPa/µm; overrides `factor`.
        #[serde(default)]
        stiffness_mpa_per_um: Option<f64>,
        /// Largest penetration as a fraction of the contact element size h (default 1e-3).
        #[serde(default = "default_gap_tolerance")]
        gap_tolerance: f64,
        /// Uzawa loop cap (default 30).
        #[serde(default = "default_max_augmentations")]
        max_augmentations: usize,
        /// Coulomb interface friction coefficient (default 0).
        #[serde(default)]
        interface_friction: f64,
    },
}

impl Default for ContactSpec {
    fn default() -> Self {
        ContactSpec::Penalty {
            factor: default_penalty_factor(),
            stiffness_mpa_per_um: None,
            interface_friction: 0.0,
        }
    }
}

impl ContactSpec {
    /// Builds the law for a rubber of plane-strain modulus `modulus` (MPa) and contact element
    /// size `element_size` (µm).
    pub fn build(&self, modulus: f64, element_size: f64) -> Result<Box<dyn ContactLaw>, ContactError> {
        Ok(match *self {
            ContactSpec::Penalty {
                factor,
                stiffness_mpa_per_um,
                interface_friction,
            } => Box::new(
                Penalty::new(stiffness_mpa_per_um.unwrap_or(default_stiffness(factor, modulus, element_size)))?
                    .with_friction(interface_friction)?,
            ),
            ContactSpec::AugmentedLagrange {
                factor,
                stiffness_mpa_per_um,
                gap_tolerance,
                max_augmentations,
                interface_friction,
            } => Box::new(
                AugmentedLagrange::new(
                    stiffness_mpa_per_um.unwrap_or(default_stiffness(factor, modulus, element_size)),
                    gap_tolerance * element_size,
                    max_augmentations,
                )?
                .with_friction(interface_friction)?,
            ),
        })
    }

    /// The interface friction coefficient.
    pub fn interface_friction(&self) -> f64 {
        match *self {
            ContactSpec::Penalty { interface_friction, .. }
            | ContactSpec::AugmentedLagrange { interface_friction, .. } => interface_friction,
        }
    }
}
