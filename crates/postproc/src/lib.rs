//! # postproc — what a hysfric run reports
//!
//! * [`contact_patch`]: contact fraction, edges, penetration depth and pressures of the
//!   contact face (DESIGN.md §4),
//! * [`closed_form`]: the verification references (Westergaard; full-contact viscoelastic
//!   sliding; DESIGN.md §5).

pub mod closed_form;
pub mod contact_patch;
pub mod friction;
pub mod polonsky_keer;
pub mod spectral;
pub mod vtk;

pub use contact_patch::{ContactPatch, ContactSummary};
