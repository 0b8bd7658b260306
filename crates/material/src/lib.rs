//! # material — rubber laws for hysfric
//!
//! `Constitutive` adapters (units MPa, s, °C): small-strain linear elasticity
//! ([`LinearElastic`]); the hyperelastic bases [`NeoHooke`] and [`MooneyRivlin`] with the
//! isochoric/volumetric split `W = W_iso(C̄) + U(J)`, `U = K/2 (J − 1)²`; the finite-strain
//! generalized Maxwell rubber [`Viscoelastic`] (n-term Prony series in energy-fraction form,
//! WLF or Arrhenius shift). [`linear_viscoelastic`] gives E(t), E', E'', tan δ as a DMTA reports
//! them; [`tangent_check`] compares any law's tangent with finite differences of its stress;
//! [`spec`] reads scene and material files (RON).

pub mod band;
pub mod dmta;
pub mod elastic;
pub mod error;
pub mod fit_pipeline;
pub mod hyperelastic;
pub mod instant_branches;
pub mod invariants;
pub mod linear_viscoelastic;
pub mod master_curve;
pub mod prony;
pub mod prony_fit;
pub mod shift;
pub mod spec;
pub mod tangent_check;
pub mod viscoelastic;
pub mod volumetric;

pub use elastic::LinearElastic;
pub use error::MaterialError;
pub use hyperelastic::{MooneyRivlin, NeoHooke};
pub use tangent_check::tangent_check;
pub use viscoelastic::Viscoelastic;
