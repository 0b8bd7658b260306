//! # fe-core — the finite-element core of hysfric
//!
//! Units: one consistent system throughout, **µm – MPa – s** (forces per unit depth in
//! µm·MPa = N/m, energies per unit depth in µm²·MPa = µJ/m). Conversions happen only at the
//! edges (the `hysfric` app).
//!
//! The core owns the *ports* (traits) that the adapter crates implement:
//! [`Constitutive`] (point law, `material` crate), [`ContactLaw`] (normal contact law,
//! `contact` crate), [`RoughSurface`] (rigid counter-surface, `surface` crate),
//! [`LinearSolver`] (its two adapters live here in [`solvers`]) and [`FrictionEstimator`]
//! (`postproc` crate). It never names an adapter of another crate.
//!
//! Three layers, one owner each: point laws → element kernel ([`element`]) → global assembly
//! ([`model`]), driven by a small Newton ([`newton`]) and the static indentation procedure
//! ([`indentation`]).

pub mod constitutive;
pub mod contact_geometry;
pub mod contact_law;
pub mod dofs;
pub mod element;
pub mod error;
pub mod friction_estimator;
pub mod indentation;
pub mod linear_solver;
pub mod mesh;
pub mod model;
pub mod newton;
pub mod rough_surface;
pub mod sliding;
pub mod solvers;
pub mod sparse;
pub mod translation;

pub use constitutive::{Constitutive, ConstitutiveError, IsochoricResponse, Kinematics, VolumetricResponse};
pub use contact_law::{ContactLaw, NormalResponse};
pub use error::FeError;
pub use friction_estimator::{FrictionEstimate, FrictionEstimator, SlidingHistory, SlidingSample};
pub use linear_solver::{LinearSolver, SolverError};
pub use rough_surface::RoughSurface;
