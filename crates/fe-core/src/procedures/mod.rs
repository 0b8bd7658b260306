//! Procedures: named sequences of steps that drive a [`crate::model::CellModel`] through a
//! load history, each owning its [`crate::state::CellState`] and passing every step's loads
//! ([`crate::state::StepLoad`]) to the model.
//!
//! * [`indentation`]: press the cell onto the surface to the mean pressure (direct attempt,
//!   contact search, load stepping, augmentation).
//! * [`sliding`]: the transient slide after the indentation (acceleration, constant-speed
//!   periods until steady), with its [`increment`] control, the predictor (the field
//!   translated with the surface) and [`staged`] solves.
//! * `steady` (feature `faer`): steady sliding in the surface frame, the periodic steady state
//!   in one Newton–Krylov solve.

pub mod increment;
pub mod indentation;
pub(crate) mod predictor;
pub mod sliding;
pub mod staged;
#[cfg(feature = "faer")]
pub mod steady;
