//! # material — rubber laws for hysfric
//!
//! `Constitutive` adapters (units MPa, s): small-strain linear elasticity ([`LinearElastic`]),
//! and the hyperelastic bases [`NeoHooke`] and [`MooneyRivlin`] with the isochoric/volumetric
//! split `W = W_iso(C̄) + U(J)`, `U = K/2 (J − 1)²`. [`tangent_check`] compares any law's
//! tangent with central finite differences of its stress.

pub mod elastic;
pub mod error;
pub mod hyperelastic;
pub mod invariants;
pub mod spec;
pub mod tangent_check;
pub mod volumetric;

pub use elastic::LinearElastic;
pub use error::MaterialError;
pub use hyperelastic::{MooneyRivlin, NeoHooke};
pub use tangent_check::tangent_check;
