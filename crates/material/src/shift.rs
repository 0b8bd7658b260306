//! Time–temperature shift factors `a_T` (τ_i(T) = a_T τ_i(Tref); reduced frequency a_T·f).
//!
//! WLF (Williams, Landel & Ferry 1955): `log10 a_T = −C1 (T − Tref)/(C2 + T − Tref)`, valid above
//! about `Tref − C2` (singular there). Arrhenius: `ln a_T = (Ea/R)(1/T − 1/Tref)`, T in kelvin.

use serde::{Deserialize, Serialize};

use crate::error::MaterialError;

/// Gas constant, J/(mol·K).
const GAS_CONSTANT: f64 = 8.314_462_618;

/// A shift law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Shift {
    /// Williams–Landel–Ferry.
    Wlf {
        /// C1 (dimensionless).
        c1: f64,
        /// C2, °C (= K).
        c2_c: f64,
        /// Reference temperature, °C.
        tref_c: f64,
    },
    /// Arrhenius.
    Arrhenius {
        /// Activation energy, kJ/mol.
        activation_kj_mol: f64,
        /// Reference temperature, °C.
        tref_c: f64,
    },
}

impl Shift {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), MaterialError> {
        match *self {
            Shift::Wlf { c1, c2_c, tref_c } => {
                if !(c1.is_finite() && c2_c.is_finite() && c2_c > 0.0 && tref_c.is_finite()) {
                    return Err(MaterialError::Invalid(format!(
                        "WLF needs finite c1, a positive c2_c and a finite tref_c; got c1 = {c1}, c2_c = {c2_c}, tref_c = {tref_c}"
                    )));
                }
            }
            Shift::Arrhenius {
                activation_kj_mol,
                tref_c,
            } => {
                if !(activation_kj_mol.is_finite() && tref_c.is_finite() && tref_c > -273.15) {
                    return Err(MaterialError::Invalid(format!(
                        "Arrhenius needs a finite activation energy and tref_c above absolute zero; got {activation_kj_mol} kJ/mol, {tref_c} °C"
                    )));
                }
            }
        }
        Ok(())
    }

    /// `log10 a_T` at temperature `t_c` (°C).
    pub fn log10_shift(&self, t_c: f64) -> Result<f64, MaterialError> {
        match *self {
            Shift::Wlf { c1, c2_c, tref_c } => {
                let d = t_c - tref_c;
                if c2_c + d <= 1e-9 * c2_c || (c2_c + d).is_nan() {
                    return Err(MaterialError::Invalid(format!(
                        "temperature {t_c} °C is at or below the WLF singularity Tref − C2 = {} °C; \
                         WLF is valid above about that temperature",
                        tref_c - c2_c
                    )));
                }
                Ok(-c1 * d / (c2_c + d))
            }
            Shift::Arrhenius {
                activation_kj_mol,
                tref_c,
            } => {
                let (t, tr) = (t_c + 273.15, tref_c + 273.15);
                if t <= 0.0 || t.is_nan() {
                    return Err(MaterialError::Invalid(format!(
                        "temperature {t_c} °C is below absolute zero"
                    )));
                }
                Ok(activation_kj_mol * 1e3 / GAS_CONSTANT * (1.0 / t - 1.0 / tr) / std::f64::consts::LN_10)
            }
        }
    }

    /// `a_T` at `t_c` (°C).
    pub fn factor(&self, t_c: f64) -> Result<f64, MaterialError> {
        Ok(10f64.powf(self.log10_shift(t_c)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shifts_work() {
        let w = Shift::Wlf {
            c1: 17.4,
            c2_c: 51.6,
            tref_c: -45.0,
        };
        assert_eq!(w.log10_shift(-45.0).unwrap(), 0.0);
        // 10 K above Tref: −17.4·10/61.6 decades.
        assert!((w.log10_shift(-35.0).unwrap() + 17.4 * 10.0 / 61.6).abs() < 1e-12);
        assert!(w.factor(25.0).unwrap() < 1e-9);
        let a = Shift::Arrhenius {
            activation_kj_mol: 100.0,
            tref_c: 20.0,
        };
        assert_eq!(a.log10_shift(20.0).unwrap(), 0.0);
        assert!(a.log10_shift(40.0).unwrap() < 0.0);
    }

    #[test]
    fn shifts_handle_errors() {
        let w = Shift::Wlf {
            c1: 17.4,
            c2_c: 51.6,
            tref_c: -45.0,
        };
        assert!(w.log10_shift(-96.6).is_err());
        assert!(w.log10_shift(-100.0).is_err());
        assert!(Shift::Wlf {
            c1: 17.4,
            c2_c: -1.0,
            tref_c: 0.0
        }
        .validate()
        .is_err());
    }
}
