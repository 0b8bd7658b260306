//! Volumetric energy `U(J) = K/2 (J − 1)²` (the ABAQUS `D1 = 2/K` form).

use fe_core::VolumetricResponse;

/// `U`, `U'`, `U''` of `K/2 (J − 1)²` at `j`.
pub fn quadratic(bulk: f64, j: f64) -> VolumetricResponse {
    VolumetricResponse {
        energy: 0.5 * bulk * (j - 1.0).powi(2),
        pressure: bulk * (j - 1.0),
        stiffness: bulk,
    }
}
