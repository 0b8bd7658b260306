//! # surface — rigid periodic counter-surfaces for hysfric
//!
//! `RoughSurface` adapters (µm): a single [`Sine`], and [`Superposed`] harmonics
//! `s(x) = Σ A_i cos(2πx/λ_i + φ_i)` whose wavelengths must be commensurate (the cell period
//! is their least common multiple, found within a relative tolerance).

pub mod error;
pub mod harmonic;
pub mod measured;
pub mod sine;
pub mod superposed;

pub use error::SurfaceError;
pub use harmonic::Harmonic;
pub use sine::Sine;
pub use superposed::Superposed;

pub mod spec;
pub use spec::SurfaceSpec;
