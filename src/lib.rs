//! Workspace-level verification suite of hysfric: the integration tests live in `tests/`.
//!
//! This crate has no code of its own; it exists so that `cargo test --workspace` runs the
//! cross-crate verification tests (Westergaard, locking, contact laws, CLI) against the
//! public APIs of the `fe-core`, `material`, `contact`, `surface`, `postproc` and `hysfric` crates.
