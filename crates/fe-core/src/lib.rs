//! # fe-core — the finite-element core of hysfric
//!
//! Units: one consistent system throughout, **µm – MPa – s** (forces per unit depth in
//! µm·MPa = N/m, energies per unit depth in µm²·MPa = µJ/m). Conversions happen only at the
//! edges (the `hysfric` app).
//!
//! The core owns the *ports* (traits) that the adapter crates implement:
//! [`Constitutive`] (point law, `material` crate), [`ContactLaw`] (normal and Coulomb contact law,
//! `contact` crate), [`RoughSurface`] (rigid counter-surface, `surface` crate),
//! [`LinearSolver`] (its adapters live here in [`solvers`], behind cargo features) and [`FrictionEstimator`]
//! (`postproc` crate). It never names an adapter of another crate.
//!
//! Three layers, one owner each: point laws → element kernel ([`element`]) → global assembly
//! ([`assembly`] for the elements, [`contact_assembly`] for the contact face, both behind
//! [`model`]), driven by a small Newton ([`newton`]) and the [`procedures`] (indentation,
//! transient sliding). The model holds no state of a run: a procedure owns a [`CellState`] and
//! passes each step's [`StepLoad`].
//!
//! Cargo features `faer` and `sprs` (both on by default) build the two `LinearSolver`
//! backends in [`solvers`]; without them the core and its port tests compile with no
//! backend, and only the app's wiring names one.

pub mod assembly;
mod assembly_plan;
pub mod constitutive;
pub mod contact_assembly;
pub mod contact_geometry;
pub mod contact_law;
pub mod dofs;
pub mod element;
pub mod error;
pub mod face_spacing;
pub mod fields;
pub mod friction_estimator;
pub mod input_file;
pub mod linear_solver;
pub mod mesh;
pub mod model;
pub mod newton;
mod prefetch;
pub mod procedures;
pub mod rough_surface;
mod scatter;
pub mod shapes;
pub mod solvers;
pub mod sparse;
pub mod state;
pub mod tangent_check;
pub mod translation;

pub use constitutive::{
    Constitutive, ConstitutiveError, IsochoricResponse, Kinematics, MaxwellBranches, StepEnergies, VolumetricResponse,
};
pub use contact_law::{ContactLaw, NormalResponse, TangentialResponse};
pub use error::FeError;
pub use friction_estimator::{FrictionEstimate, FrictionEstimator, SlidingHistory, SlidingSample};
pub use linear_solver::{relative_residual, LinearSolver, SolverError};
pub use procedures::{indentation, sliding};
pub use rough_surface::RoughSurface;
pub use state::{CellState, ResidualOffset, StepLoad};
