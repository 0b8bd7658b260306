//! Small-strain isotropic linear elasticity, split into deviatoric and volumetric parts:
//! `σ = 2G dev ε + K tr ε 𝟙`, `ε = sym(F − I)` (plane strain, `ε33 = 0`).

use fe_core::{Constitutive, ConstitutiveError, IsochoricResponse, Kinematics, VolumetricResponse};
use nalgebra::{Matrix2, Matrix4};

use crate::error::{positive, MaterialError};
use crate::volumetric;

/// Linear elastic solid (geometrically linear).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearElastic {
    /// Shear modulus G, MPa.
    pub shear: f64,
    /// Bulk modulus K, MPa.
    pub bulk: f64,
    youngs: f64,
    poisson: f64,
}

impl LinearElastic {
    /// From Young's modulus E (MPa) and Poisson's ratio ν ∈ (−1, 0.5).
    pub fn new(youngs: f64, poisson: f64) -> Result<Self, MaterialError> {
        positive("youngs_mpa", youngs)?;
        if !(poisson.is_finite() && poisson > -1.0 && poisson < 0.5) {
            return Err(MaterialError::Poisson(poisson));
        }
        Ok(Self {
            shear: youngs / (2.0 * (1.0 + poisson)),
            bulk: youngs / (3.0 * (1.0 - 2.0 * poisson)),
            youngs,
            poisson,
        })
    }
}

impl Constitutive for LinearElastic {
    fn name(&self) -> String {
        format!(
            "linear elastic E = {} MPa, ν = {} (G = {:.4} MPa, K = {:.4} MPa)",
            self.youngs, self.poisson, self.shear, self.bulk
        )
    }

    fn kinematics(&self) -> Kinematics {
        Kinematics::Small
    }

    fn isochoric(
        &self,
        f: &Matrix2<f64>,
        _dt: f64,
        _o: &[f64],
        _n: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        let h = f - Matrix2::identity();
        let eps = 0.5 * (h + h.transpose());
        let tr = eps.trace();
        let dev = eps - Matrix2::identity() * (tr / 3.0);
        let g = self.shear;
        let stress = 2.0 * g * dev;
        // ε:ε of the 3D deviator (ε33 = 0 ⇒ dev33 = −tr/3).
        let dev_norm2 = dev.norm_squared() + (tr / 3.0).powi(2);
        let mut tangent = Matrix4::zeros();
        for i in 0..2 {
            for j in 0..2 {
                for k in 0..2 {
                    for l in 0..2 {
                        let d = |a: usize, b: usize| if a == b { 1.0 } else { 0.0 };
                        tangent[(2 * i + j, 2 * k + l)] =
                            2.0 * g * (0.5 * (d(i, k) * d(j, l) + d(i, l) * d(j, k)) - d(i, j) * d(k, l) / 3.0);
                    }
                }
            }
        }
        Ok(IsochoricResponse::elastic(stress, tangent, g * dev_norm2))
    }

    fn volumetric(&self, j: f64) -> VolumetricResponse {
        volumetric::quadratic(self.bulk, j)
    }

    fn instantaneous_shear_modulus(&self) -> f64 {
        self.shear
    }

    fn bulk_modulus(&self) -> f64 {
        self.bulk
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tangent_check;

    #[test]
    fn linear_elastic_works() {
        let m = LinearElastic::new(10.0, 0.25).unwrap();
        assert!((m.shear - 4.0).abs() < 1e-12 && (m.bulk - 10.0 / 1.5).abs() < 1e-12);
        // Uniaxial-strain check of the deviatoric part: ε11 = e ⇒ σ11 = 2G(2e/3).
        let e = 1e-3;
        let r = m
            .isochoric(&Matrix2::new(1.0 + e, 0.0, 0.0, 1.0), 0.0, &[], &mut [])
            .unwrap();
        assert!((r.stress[(0, 0)] - 2.0 * 4.0 * 2.0 * e / 3.0).abs() < 1e-12);
        assert!(tangent_check(&m, &Matrix2::new(1.01, 0.02, -0.03, 0.98), 0.0, 1e-6) < 1e-8);
        // Plane-strain modulus E/(1 − ν²).
        assert!((m.plane_strain_modulus() - 10.0 / (1.0 - 0.0625)).abs() < 1e-10);
    }

    #[test]
    fn linear_elastic_handles_errors() {
        assert!(matches!(
            LinearElastic::new(-1.0, 0.3),
            Err(MaterialError::NonPositiveModulus { .. })
        ));
        assert!(matches!(LinearElastic::new(10.0, 0.5), Err(MaterialError::Poisson(_))));
        assert!(matches!(
            LinearElastic::new(10.0, f64::NAN),
            Err(MaterialError::Poisson(_))
        ));
    }
}
