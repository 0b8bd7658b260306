//! Small-strain (linear) viscoelastic functions of a material at a temperature, as a DMTA
//! reports them: tensile (Young's) moduli.
//!
//! Shear: `G*(ω) = G0 g*(a_T ω)` with the Prony series' `g*` ([`crate::prony`]). Tension, with a
//! non-relaxing bulk modulus K: `E* = 9 K G*/(3K + G*)` (complex arithmetic; `E0 = 9KG0/(3K + G0)`,
//! → 3 G0 for K ≫ G0: 6 c10 for neo-Hooke, 6(c10 + c01) for Mooney-Rivlin).
//! Relaxation `E(t) = 9 K G(t)/(3K + G(t))` (exact for K → ∞, to O(G/K) otherwise).

use nalgebra::Complex;

use crate::error::MaterialError;
use crate::prony::PronySeries;
use crate::shift::Shift;

/// Linear viscoelastic description: instantaneous shear modulus, bulk modulus, Prony series,
/// optional shift.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearViscoelastic {
    /// Instantaneous (glassy) shear modulus G0, MPa.
    pub shear: f64,
    /// Bulk modulus K, MPa.
    pub bulk: f64,
    /// Prony series at the reference temperature.
    pub prony: PronySeries,
    /// Time–temperature shift.
    pub shift: Option<Shift>,
}

/// E', E'' and tan δ at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensileModulus {
    /// Storage modulus E', MPa.
    pub storage: f64,
    /// Loss modulus E'', MPa.
    pub loss: f64,
}

impl TensileModulus {
    /// tan δ = E''/E'.
    pub fn tan_delta(&self) -> f64 {
        self.loss / self.storage
    }
}

impl LinearViscoelastic {
    /// `a_T` at `t_c` (°C); 1 without a shift law.
    pub fn shift_factor(&self, t_c: f64) -> Result<f64, MaterialError> {
        self.shift.as_ref().map_or(Ok(1.0), |s| s.factor(t_c))
    }

    fn tensile(&self, g: Complex<f64>) -> Complex<f64> {
        let k = Complex::new(self.bulk, 0.0);
        9.0 * k * g / (3.0 * k + g)
    }

    /// Complex shear modulus `(G', G'')` (MPa) at frequency `f_hz` and temperature `t_c`.
    pub fn shear_modulus(&self, f_hz: f64, t_c: f64) -> Result<(f64, f64), MaterialError> {
        let (re, im) = self
            .prony
            .complex_modulus(std::f64::consts::TAU * f_hz, self.shift_factor(t_c)?);
        Ok((self.shear * re, self.shear * im))
    }

    /// Tensile storage and loss moduli (MPa) at `f_hz` and `t_c`.
    pub fn tensile_modulus(&self, f_hz: f64, t_c: f64) -> Result<TensileModulus, MaterialError> {
        let (gr, gi) = self.shear_modulus(f_hz, t_c)?;
        let e = self.tensile(Complex::new(gr, gi));
        Ok(TensileModulus {
            storage: e.re,
            loss: e.im,
        })
    }

    /// The glassy (instantaneous) plane-strain modulus `4G0(3K + G0)/(3K + 4G0)`, MPa.
    pub fn glassy_plane_strain_modulus(&self) -> f64 {
        let (g, k) = (self.shear, self.bulk);
        4.0 * g * (3.0 * k + g) / (3.0 * k + 4.0 * g)
    }

    /// Complex plane-strain modulus `E/(1 − ν²) = 4G*(3K + G*)/(3K + 4G*)` (MPa) at `f_hz` and
    /// `t_c`: what a half-plane's surface responds with.
    pub fn plane_strain_modulus(&self, f_hz: f64, t_c: f64) -> Result<Complex<f64>, MaterialError> {
        let (gr, gi) = self.shear_modulus(f_hz, t_c)?;
        let g = Complex::new(gr, gi);
        let k = Complex::new(self.bulk, 0.0);
        Ok(4.0 * g * (3.0 * k + g) / (3.0 * k + 4.0 * g))
    }

    /// Instantaneous Young's modulus `E0 = 9KG0/(3K + G0)`, MPa.
    pub fn instantaneous_youngs(&self) -> f64 {
        9.0 * self.bulk * self.shear / (3.0 * self.bulk + self.shear)
    }

    /// Tensile relaxation modulus E(t) (MPa) at `t_c`.
    pub fn relaxation_modulus(&self, t: f64, t_c: f64) -> Result<f64, MaterialError> {
        let g = self.shear * self.prony.relaxation(t, self.shift_factor(t_c)?);
        Ok(9.0 * self.bulk * g / (3.0 * self.bulk + g))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prony::PronyTerm;

    #[test]
    fn linear_viscoelastic_functions_work() {
        let lv = LinearViscoelastic {
            shear: 10.0,
            bulk: 1e7,
            prony: PronySeries::new(&[PronyTerm {
                fraction: 0.9,
                tau_s: 1.0 / std::f64::consts::TAU,
            }])
            .unwrap(),
            shift: None,
        };
        // Incompressible limit: E = 3G; peak of E'' at ωτ = 1 (f = 1 Hz): E'' = 3·10·0.45.
        let m = lv.tensile_modulus(1.0, 25.0).unwrap();
        assert!((m.loss - 13.5).abs() < 1e-4 && (m.storage - 16.5).abs() < 1e-4, "{m:?}");
        assert!((lv.instantaneous_youngs() - 30.0).abs() < 1e-4);
        assert!((lv.relaxation_modulus(1e6, 25.0).unwrap() - 3.0).abs() < 1e-5);
        assert!((lv.relaxation_modulus(0.0, 25.0).unwrap() - 30.0).abs() < 1e-4);
        // Finite K: E0 = 9KG/(3K + G).
        let lk = LinearViscoelastic {
            bulk: 20.0,
            ..lv.clone()
        };
        assert!((lk.instantaneous_youngs() - 9.0 * 20.0 * 10.0 / 70.0).abs() < 1e-12);
        assert!((lk.tensile_modulus(1e12, 25.0).unwrap().storage - lk.instantaneous_youngs()).abs() < 1e-6);
    }
}
