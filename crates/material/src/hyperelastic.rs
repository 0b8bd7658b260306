//! Isochoric hyperelastic bases (instantaneous response), plane strain, written in the
//! invariants of `C` (see [`crate::invariants`]):
//!
//! Mooney-Rivlin `W_iso = c10 (Ī1 − 3) + c01 (Ī2 − 3)`, `Ī1 = J^{−2/3} I1`, `Ī2 = J^{−4/3} I2`;
//! Neo-Hooke is `c01 = 0`. Small-strain shear modulus `G = 2(c10 + c01)`.
//! Volumetric part `U = K/2 (J − 1)²`.

use fe_core::{Constitutive, ConstitutiveError, IsochoricResponse, Kinematics, VolumetricResponse};
use nalgebra::Matrix2;

use crate::error::{positive, MaterialError};
use crate::invariants::{chain_rule, invariants};
use crate::volumetric;

/// Mooney-Rivlin solid with bulk modulus K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MooneyRivlin {
    /// c10, MPa.
    pub c10: f64,
    /// c01, MPa.
    pub c01: f64,
    /// Bulk modulus K, MPa.
    pub bulk: f64,
}

/// Neo-Hookean solid (Mooney-Rivlin with `c01 = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeoHooke(pub MooneyRivlin);

impl MooneyRivlin {
    /// Checks `c10 + c01 > 0`, `c10, c01 ≥ 0`, `K > 0`.
    pub fn new(c10: f64, c01: f64, bulk: f64) -> Result<Self, MaterialError> {
        positive("bulk_mpa", bulk)?;
        if !(c10.is_finite() && c01.is_finite() && c10 + c01 > 0.0 && c10 >= 0.0 && c01 >= 0.0) {
            return Err(MaterialError::MooneyRivlin { c10, c01 });
        }
        Ok(Self { c10, c01, bulk })
    }

    /// Isochoric energy, `P` and `A` at `f`.
    pub fn response(&self, f: &Matrix2<f64>) -> Result<IsochoricResponse, ConstitutiveError> {
        self.response_with_out_of_plane(f).map(|(r, _)| r)
    }

    /// As [`MooneyRivlin::response`], with the out-of-plane second Piola–Kirchhoff stress
    /// `S33 = 2 ∂W/∂C33 = 2 (W_1 + W_2 (I1 − 1) + W_J J/2)` (MPa) of the isochoric part.
    pub fn response_with_out_of_plane(&self, f: &Matrix2<f64>) -> Result<(IsochoricResponse, f64), ConstitutiveError> {
        let inv = invariants(f);
        let [i1, i2, j] = inv.values;
        if j <= 0.0 || j.is_nan() {
            return Err(ConstitutiveError::InvertedElement { det_f: j });
        }
        let (c10, c01) = (self.c10, self.c01);
        let j23 = j.powf(-2.0 / 3.0);
        let j43 = j23 * j23;
        let w = c10 * (j23 * i1 - 3.0) + c01 * (j43 * i2 - 3.0);
        let (w_1, w_2) = (c10 * j23, c01 * j43);
        let w_j = -(2.0 / 3.0) * c10 * j23 * i1 / j - (4.0 / 3.0) * c01 * j43 * i2 / j;
        let w_1j = -(2.0 / 3.0) * c10 * j23 / j;
        let w_2j = -(4.0 / 3.0) * c01 * j43 / j;
        let w_jj = (10.0 / 9.0) * c10 * j23 * i1 / (j * j) + (28.0 / 9.0) * c01 * j43 * i2 / (j * j);
        let (stress, tangent) = chain_rule(
            &inv,
            [w_1, w_2, w_j],
            [[0.0, 0.0, w_1j], [0.0, 0.0, w_2j], [w_1j, w_2j, w_jj]],
        );
        let s33 = 2.0 * (w_1 + w_2 * (i1 - 1.0) + 0.5 * w_j * j);
        Ok((IsochoricResponse::elastic(stress, tangent, w), s33))
    }
}

impl NeoHooke {
    /// From c10 (MPa, `G = 2 c10`) and the bulk modulus K (MPa).
    pub fn new(c10: f64, bulk: f64) -> Result<Self, MaterialError> {
        positive("c10_mpa", c10)?;
        Ok(Self(MooneyRivlin::new(c10, 0.0, bulk)?))
    }
}

macro_rules! hyperelastic_constitutive {
    ($t:ty, $base:expr, $name:expr) => {
        impl Constitutive for $t {
            fn name(&self) -> String {
                $name(self)
            }
            fn kinematics(&self) -> Kinematics {
                Kinematics::Finite
            }
            fn isochoric(
                &self,
                f: &Matrix2<f64>,
                _dt: f64,
                _o: &[f64],
                _n: &mut [f64],
            ) -> Result<IsochoricResponse, ConstitutiveError> {
                $base(self).response(f)
            }
            fn volumetric(&self, j: f64) -> VolumetricResponse {
                volumetric::quadratic($base(self).bulk, j)
            }
            fn instantaneous_shear_modulus(&self) -> f64 {
                2.0 * ($base(self).c10 + $base(self).c01)
            }
            fn bulk_modulus(&self) -> f64 {
                $base(self).bulk
            }
        }
    };
}

hyperelastic_constitutive!(MooneyRivlin, |m: &MooneyRivlin| *m, |m: &MooneyRivlin| format!(
    "Mooney-Rivlin c10 = {} MPa, c01 = {} MPa, K = {} MPa",
    m.c10, m.c01, m.bulk
));
hyperelastic_constitutive!(NeoHooke, |m: &NeoHooke| m.0, |m: &NeoHooke| format!(
    "Neo-Hooke c10 = {} MPa, K = {} MPa",
    m.0.c10, m.0.bulk
));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tangent_check;

    fn states() -> Vec<Matrix2<f64>> {
        vec![
            Matrix2::new(2.0, 0.0, 0.0, 0.5),        // stretch 2 / compression
            Matrix2::new(0.5, 0.0, 0.0, 1.9),        // compression to 0.5
            Matrix2::new(1.0, 0.8, 0.0, 1.0),        // simple shear
            Matrix2::new(1.3, -0.2, 0.4, 0.7),       // general
            Matrix2::new(1.0 + 1e-4, 0.0, 0.0, 1.0), // small strain
        ]
    }

    #[test]
    fn hyperelastic_tangents_match_finite_differences() {
        let laws: Vec<Box<dyn Constitutive>> = vec![
            Box::new(NeoHooke::new(0.968, 1e3).unwrap()),
            Box::new(MooneyRivlin::new(289.33, 72.33, 1e6).unwrap()),
        ];
        for law in &laws {
            for f in states() {
                let err = tangent_check(law.as_ref(), &f, 0.0, 1e-6);
                assert!(err < 1e-7, "{}: {err:e} at {f}", law.name());
            }
        }
    }

    #[test]
    fn stress_is_derivative_of_energy_and_objective() {
        let m = MooneyRivlin::new(1.0, 0.3, 100.0).unwrap();
        let f = Matrix2::new(1.2, 0.3, -0.1, 0.9);
        let r = m.response(&f).unwrap();
        let h = 1e-6;
        for k in 0..4 {
            let (mut fp, mut fm) = (f, f);
            fp[(k / 2, k % 2)] += h;
            fm[(k / 2, k % 2)] -= h;
            let fd = (m.response(&fp).unwrap().stored_energy - m.response(&fm).unwrap().stored_energy) / (2.0 * h);
            assert!((fd - r.stress[(k / 2, k % 2)]).abs() < 1e-7);
        }
        let q = nalgebra::Rotation2::new(0.7).into_inner();
        let rr = m.response(&(q * f)).unwrap();
        assert!((rr.stored_energy - r.stored_energy).abs() < 1e-12);
        assert!((rr.stress - q * r.stress).norm() < 1e-12);
    }

    #[test]
    fn small_strain_limit_gives_shear_modulus() {
        let m = NeoHooke::new(0.5, 1e4).unwrap();
        let g = 1e-6;
        let r = m.0.response(&Matrix2::new(1.0, g, 0.0, 1.0)).unwrap();
        assert!((r.stress[(0, 1)] / g - 1.0).abs() < 1e-5); // Out-of-plane stress of a uniaxial plane-strain extension: S33 ≈ 2G dev ε33 = −2G e/3.
        let e = 1e-6;
        let (_, s33) =
            m.0.response_with_out_of_plane(&Matrix2::new(1.0 + e, 0.0, 0.0, 1.0))
                .unwrap();
        assert!((s33 / (-2.0 * e / 3.0) - 1.0).abs() < 1e-4, "{s33}");
        // Unstressed reference state.
        assert!(m.0.response(&Matrix2::identity()).unwrap().stress.norm() < 1e-14);
    }

    #[test]
    fn hyperelastic_handles_errors() {
        assert!(NeoHooke::new(0.0, 1.0).is_err());
        assert!(NeoHooke::new(1.0, -1.0).is_err());
        assert!(matches!(
            MooneyRivlin::new(-1.0, 0.5, 1.0),
            Err(MaterialError::MooneyRivlin { .. })
        ));
        let m = NeoHooke::new(1.0, 10.0).unwrap();
        assert!(m
            .isochoric(&Matrix2::new(1.0, 0.0, 0.0, -0.1), 0.0, &[], &mut [])
            .is_err());
    }
}
