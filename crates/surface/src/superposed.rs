//! Superposed harmonics `s(x) = Σ A_i cos(2πx/λ_i + φ_i)` on a common period.
//!
//! The period `L` is the smallest multiple `m·λ_max` (m ≤ 64) such that every `L/λ_i` is
//! within 0.005 of a whole number `n_i`; the wavelengths are then snapped to `L/n_i` so the
//! profile is exactly periodic (the study's 11.11 µm under 100 µm becomes 100/9 = 11.111 µm).

use fe_core::RoughSurface;

use crate::error::SurfaceError;
use crate::harmonic::Harmonic;

/// A profile of several commensurate harmonics.
#[derive(Debug, Clone, PartialEq)]
pub struct Superposed {
    harmonics: Vec<Harmonic>,
    period: f64,
    max_height: f64,
    min_height: f64,
}

/// Tolerance on `L/λ_i` being whole (absolute, on the ratio).
const COMMENSURATE_TOLERANCE: f64 = 5e-3;

impl Superposed {
    /// Validates, finds the common period and snaps the wavelengths to it.
    pub fn new(harmonics: &[Harmonic]) -> Result<Self, SurfaceError> {
        if harmonics.is_empty() {
            return Err(SurfaceError::Empty);
        }
        harmonics.iter().try_for_each(Harmonic::validate)?;
        let longest = harmonics.iter().map(|h| h.wavelength_um).fold(0.0, f64::max);
        let period = (1..=64)
            .map(|m| m as f64 * longest)
            .find(|&l| {
                harmonics.iter().all(|h| {
                    let r = l / h.wavelength_um;
                    (r - r.round()).abs() <= COMMENSURATE_TOLERANCE
                })
            })
            .ok_or_else(|| {
                let list: Vec<String> = harmonics.iter().map(|h| format!("{} µm", h.wavelength_um)).collect();
                SurfaceError::Incommensurate(format!(
                    "[{}] share no period up to 64 × {} µm",
                    list.join(", "),
                    longest
                ))
            })?;
        let snapped: Vec<Harmonic> = harmonics
            .iter()
            .map(|h| Harmonic {
                wavelength_um: period / (period / h.wavelength_um).round(),
                ..*h
            })
            .collect();
        let mut s = Self {
            harmonics: snapped,
            period,
            max_height: 0.0,
            min_height: 0.0,
        };
        (s.max_height, s.min_height) = s.extremes();
        Ok(s)
    }

    /// The (snapped) harmonics.
    pub fn harmonics(&self) -> &[Harmonic] {
        &self.harmonics
    }

    /// Global maximum and minimum: dense sampling, then Newton on `s' = 0` from the best samples.
    fn extremes(&self) -> (f64, f64) {
        let n = 64 * (self.period / self.shortest_wavelength()).ceil() as usize + 64;
        let xs: Vec<f64> = (0..n).map(|i| self.period * i as f64 / n as f64).collect();
        let refine = |mut x: f64| {
            for _ in 0..50 {
                let d2 = self.second_derivative(x);
                if d2 == 0.0 {
                    break;
                }
                let step = self.slope(x) / d2;
                x -= step;
                if step.abs() < 1e-14 * self.period {
                    break;
                }
            }
            self.height(x)
        };
        let by = |sign: f64| {
            let best = xs.iter().copied().fold(xs[0], |b, x| {
                if sign * self.height(x) > sign * self.height(b) {
                    x
                } else {
                    b
                }
            });
            let refined = refine(best);
            if sign * refined >= sign * self.height(best) {
                refined
            } else {
                self.height(best)
            }
        };
        (by(1.0), by(-1.0))
    }
}

impl RoughSurface for Superposed {
    fn describe(&self) -> String {
        let parts: Vec<String> = self
            .harmonics
            .iter()
            .map(|h| {
                format!(
                    "λ = {:.4} µm, A = {} µm, φ = {} rad",
                    h.wavelength_um, h.amplitude_um, h.phase_rad
                )
            })
            .collect();
        format!("superposed [{}], period {} µm", parts.join("; "), self.period)
    }
    fn period(&self) -> f64 {
        self.period
    }
    fn shortest_wavelength(&self) -> f64 {
        self.harmonics
            .iter()
            .map(|h| h.wavelength_um)
            .fold(f64::INFINITY, f64::min)
    }
    fn height(&self, x: f64) -> f64 {
        self.harmonics.iter().map(|h| h.height(x)).sum()
    }
    fn slope(&self, x: f64) -> f64 {
        self.harmonics.iter().map(|h| h.slope(x)).sum()
    }
    fn second_derivative(&self, x: f64) -> f64 {
        self.harmonics.iter().map(|h| h.second_derivative(x)).sum()
    }
    fn max_height(&self) -> f64 {
        self.max_height
    }
    fn peak_to_valley(&self) -> f64 {
        self.max_height - self.min_height
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn h(l: f64, a: f64) -> Harmonic {
        Harmonic {
            wavelength_um: l,
            amplitude_um: a,
            phase_rad: 0.0,
        }
    }

    #[test]
    fn superposed_works() {
        let s = Superposed::new(&[h(100.0, 4.0), h(11.11, 1.0)]).unwrap();
        assert_eq!(s.period(), 100.0);
        assert!((s.harmonics()[1].wavelength_um - 100.0 / 9.0).abs() < 1e-12);
        assert!((s.max_height() - 5.0).abs() < 1e-9, "{}", s.max_height());
        for x in [1.0, 33.3, 71.0] {
            assert!((s.height(x + 100.0) - s.height(x)).abs() < 1e-9);
        }
        // 30 and 20 µm: common period 60 µm.
        let t = Superposed::new(&[h(30.0, 1.0), h(20.0, 1.0)]).unwrap();
        assert!((t.period() - 60.0).abs() < 1e-12);
        // Peak-to-valley of a single harmonic.
        let one = Superposed::new(&[h(50.0, 2.0)]).unwrap();
        assert!((one.peak_to_valley() - 4.0).abs() < 1e-9);
    }

    #[test]
    fn superposed_handles_errors() {
        assert_eq!(Superposed::new(&[]), Err(SurfaceError::Empty));
        // λ ratio 3.7 = 37/10: commensurate, on a period of 10 × 100 µm.
        assert!((Superposed::new(&[h(100.0, 1.0), h(100.0 / 3.7, 1.0)]).unwrap().period() - 1000.0).abs() < 1e-9);
        assert!(matches!(
            Superposed::new(&[h(100.0, 1.0), h(100.0 / 2f64.sqrt(), 1.0)]),
            Err(SurfaceError::Incommensurate(_))
        ));
        assert!(matches!(
            Superposed::new(&[h(100.0, 1.0), h(100.0 / std::f64::consts::PI, 1.0)]),
            Err(SurfaceError::Incommensurate(_))
        ));
        assert!(matches!(
            Superposed::new(&[h(-1.0, 1.0)]),
            Err(SurfaceError::Wavelength(_))
        ));
    }
}
