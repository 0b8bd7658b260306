//! # contact — contact laws for hysfric
//!
//! `ContactLaw` adapters, node-to-rigid-surface, gap `g` along the true surface normal (µm,
//! negative = penetration), pressure in MPa:
//!
//! * [`Penalty`]: `p = ε ⟨−g⟩`. The penetration `p/ε` is the error of the method.
//! * [`AugmentedLagrange`]: `p = ⟨λ − ε g⟩` with Uzawa updates `λ ← ⟨λ − ε g⟩` between solves,
//!   until the largest penetration meets a tolerance: the answer does not depend on ε.
//!
//! Both carry an optional Coulomb interface ([`coulomb::return_mapping`]: stick by a
//! tangential penalty of the normal stiffness, slip at `|t| = µ p`).
//!
//! [`default_stiffness`] scales ε with the rubber's instantaneous plane-strain modulus and the
//! contact element size, so that no user has to tune it.

pub mod augmented;
pub mod coulomb;
pub mod error;
pub mod penalty;

pub use augmented::AugmentedLagrange;
pub use error::ContactError;
pub use penalty::Penalty;

/// `ε = factor · E* / h` (MPa/µm): a node's contact spring `ε h` is `factor` times the
/// material's plane-strain modulus `E*` (MPa) for contact element size `h` (µm).
pub fn default_stiffness(factor: f64, plane_strain_modulus: f64, element_size: f64) -> f64 {
    factor * plane_strain_modulus / element_size
}

pub mod spec;
pub use spec::ContactSpec;
