//! Finite-strain generalized Maxwell rubber (Simo 1987, CMAME 60; Holzapfel 1996, IJNME 39) in
//! the energy-fraction form of MSC.Marc, on a Mooney-Rivlin (or neo-Hooke) instantaneous base.
//!
//! Branch stresses `Q_i` (second Piola–Kirchhoff, four components 11, 22, 12, 33) follow
//! `Q̇_i + Q_i/τ_i = e_i Ṡ_iso`; with `ξ = Δt/τ_i` the update
//!
//! `Q_i⁺ = e^{−ξ} Q_i + e_i (1 − e^{−ξ})/ξ (S_iso⁺ − S_iso)`
//!
//! is exact for a linear-in-time `S_iso` and stable for any Δt. Total isochoric stress
//! `S = e∞ S_iso + Σ Q_i`, `P = F S`; the algorithmic tangent is
//! `A = g A_iso + δ_ik (S − g S_iso)_JL` with `g = e∞ + Σ e_i (1 − e^{−ξ})/ξ`.
//!
//! Energy bookkeeping with the deviator of `Q_i` (one measure throughout; exact in small strain):
//! stored `e∞ W_iso + Σ |dev Q_i|²/(4 G_i)`, `G_i = e_i G0`; the dissipation of the step is the
//! exact integral of `|dev Q_i(s)|²/(2 G_i τ_i)` over the step for the same linear-in-time
//! `S_iso`. In small strain the rate of stored plus dissipated energy is then exactly the
//! stress power `Q_i : Ė`; at finite strain `S_iso` is not `2 G0 dev E` and the two part by
//! a term that grows faster than the strain: measured on the A+B sliding cell (README) the
//! whole-run balance is −3.0 % at the study's 1 MPa, −0.04 % with amplitudes and pressure
//! scaled by ¼, and exactly closed for an elastic rubber.

use fe_core::{Constitutive, ConstitutiveError, IsochoricResponse, Kinematics, VolumetricResponse};
use nalgebra::Matrix2;

use crate::error::MaterialError;
use crate::hyperelastic::MooneyRivlin;
use crate::prony::PronySeries;
use crate::shift::Shift;
use crate::volumetric;

/// Components stored per stress: 11, 22, 12, 33.
const NS: usize = 4;

/// Viscoelastic rubber at a fixed temperature.
#[derive(Debug, Clone, PartialEq)]
pub struct Viscoelastic {
    base: MooneyRivlin,
    prony: PronySeries,
    shift: Option<Shift>,
    temperature_c: f64,
    /// `a_T τ_i`, s.
    times: Vec<f64>,
    log10_shift: f64,
    /// Per-branch factors for the prepared time step.
    prepared: Option<PreparedStep>,
}

/// The per-branch factors of one time step: `e^{−ξ}`, `(1 − e^{−ξ})/ξ` and the three
/// dissipation integrals of the step update (`Viscoelastic::respond`).
#[derive(Debug, Clone, PartialEq)]
struct PreparedStep {
    dt: f64,
    factors: Vec<BranchFactors>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct BranchFactors {
    xi: f64,
    decay: f64,
    gamma: f64,
    i2: f64,
    i4_over_xi: f64,
    i3_over_xi2: f64,
}

fn branch_factors(dt: f64, tau: f64) -> BranchFactors {
    let xi = dt.max(0.0) / tau;
    let (i2, i4_over_xi, i3_over_xi2) = if xi > 0.0 {
        (
            0.5 * tau * -(-2.0 * xi).exp_m1(),
            0.5 * tau * (-xi).exp_m1().powi(2) / xi,
            tau * ramp_integral(xi),
        )
    } else {
        (0.0, 0.0, 0.0)
    };
    BranchFactors {
        xi,
        decay: (-xi).exp(),
        gamma: gamma(xi),
        i2,
        i4_over_xi,
        i3_over_xi2,
    }
}

fn dev_norm2(s: &[f64]) -> f64 {
    let m = (s[0] + s[1] + s[3]) / 3.0;
    (s[0] - m).powi(2) + (s[1] - m).powi(2) + (s[3] - m).powi(2) + 2.0 * s[2] * s[2]
}

fn dev_dot(a: &[f64], b: &[f64]) -> f64 {
    let (ma, mb) = ((a[0] + a[1] + a[3]) / 3.0, (b[0] + b[1] + b[3]) / 3.0);
    (a[0] - ma) * (b[0] - mb) + (a[1] - ma) * (b[1] - mb) + (a[3] - ma) * (b[3] - mb) + 2.0 * a[2] * b[2]
}

/// `(1 − e^{−ξ})/ξ`, accurate for small ξ.
fn gamma(xi: f64) -> f64 {
    if xi < 1e-8 {
        1.0 - 0.5 * xi
    } else {
        -(-xi).exp_m1() / xi
    }
}

/// `∫₀^Δt (1 − e^{−s/τ})² ds / (τ ξ²)` = `(ξ − 2(1 − e^{−ξ}) + (1 − e^{−2ξ})/2)/ξ²`.
fn ramp_integral(xi: f64) -> f64 {
    if xi < 0.5 {
        // Σ_{k≥3} (−1)^{k+1} (2^{k−1} − 2) ξ^{k−2}/k!
        // Horner evaluation of the series, coefficients c_k = (−1)^{k+1}(2^{k−1} − 2)/k!.
        const N: usize = 17;
        let mut coef = [0.0; N];
        let mut fact = 2.0;
        for (i, c) in coef.iter_mut().enumerate() {
            let k = (i + 3) as i32;
            fact *= k as f64;
            *c = (2f64.powi(k - 1) - 2.0) * if k % 2 == 1 { 1.0 } else { -1.0 } / fact;
        }
        xi * coef.iter().rev().fold(0.0, |acc, c| acc * xi + c)
    } else {
        (xi + 2.0 * (-xi).exp_m1() - 0.5 * (-2.0 * xi).exp_m1()) / (xi * xi)
    }
}

impl Viscoelastic {
    /// A viscoelastic law at temperature `temperature_c` (°C).
    pub fn new(
        base: MooneyRivlin,
        prony: PronySeries,
        shift: Option<Shift>,
        temperature_c: f64,
    ) -> Result<Self, MaterialError> {
        if let Some(s) = &shift {
            s.validate()?;
        }
        let log10_shift = match &shift {
            Some(s) => s.log10_shift(temperature_c)?,
            None => 0.0,
        };
        let a_t = 10f64.powf(log10_shift);
        let times = prony.terms().iter().map(|t| a_t * t.tau_s).collect();
        Ok(Self {
            base,
            prony,
            shift,
            temperature_c,
            times,
            log10_shift,
            prepared: None,
        })
    }

    /// The instantaneous base.
    pub fn base(&self) -> &MooneyRivlin {
        &self.base
    }

    /// The Prony series (times at the reference temperature).
    pub fn prony(&self) -> &PronySeries {
        &self.prony
    }

    /// `log10 a_T` at the law's temperature.
    pub fn log10_shift(&self) -> f64 {
        self.log10_shift
    }

    /// Relaxation times at the law's temperature, s.
    pub fn relaxation_times(&self) -> &[f64] {
        &self.times
    }

    /// The step update; `ENERGIES` adds the stored energy and the step's dissipation.
    fn respond<const ENERGIES: bool>(
        &self,
        f: &Matrix2<f64>,
        dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        let (base, s33) = self.base.response_with_out_of_plane(f)?;
        let finv = f
            .try_inverse()
            .ok_or(ConstitutiveError::InvertedElement { det_f: f.determinant() })?;
        let s2 = finv * base.stress;
        let s_new = [s2[(0, 0)], s2[(1, 1)], 0.5 * (s2[(0, 1)] + s2[(1, 0)]), s33];
        let s_old = &history_old[..NS];
        let ds: [f64; NS] = std::array::from_fn(|k| s_new[k] - s_old[k]);
        let e_inf = self.prony.relaxed_fraction();
        let g0 = 2.0 * (self.base.c10 + self.base.c01);
        let mut total: [f64; NS] = std::array::from_fn(|k| e_inf * s_new[k]);
        let mut g_alg = e_inf;
        let mut stored = if ENERGIES { e_inf * base.stored_energy } else { 0.0 };
        let mut dissipation = 0.0;
        let prepared = self.prepared.as_ref().filter(|p| p.dt == dt);
        for (i, (term, &tau)) in self.prony.terms().iter().zip(&self.times).enumerate() {
            let e = term.fraction;
            let q_old = &history_old[NS * (i + 1)..NS * (i + 2)];
            let bf = prepared.map_or_else(|| branch_factors(dt, tau), |p| p.factors[i]);
            let (xi, decay, gam) = (bf.xi, bf.decay, bf.gamma);
            let q_new: [f64; NS] = std::array::from_fn(|k| decay * q_old[k] + e * gam * ds[k]);
            history_new[NS * (i + 1)..NS * (i + 2)].copy_from_slice(&q_new);
            for k in 0..NS {
                total[k] += q_new[k];
            }
            g_alg += e * gam;
            if ENERGIES && e > 0.0 {
                let gi = e * g0;
                stored += dev_norm2(&q_new) / (4.0 * gi);
                if xi > 0.0 {
                    // q(s) = Q_old e^{−s/τ} + b (1 − e^{−s/τ}), b = e ΔS/ξ.
                    let integral = dev_norm2(q_old) * bf.i2
                        + 2.0 * e * dev_dot(q_old, &ds) * bf.i4_over_xi
                        + e * e * dev_norm2(&ds) * bf.i3_over_xi2;
                    dissipation += integral / (2.0 * gi * tau);
                }
            }
        }
        history_new[..NS].copy_from_slice(&s_new);
        // Algorithmic energy g W_iso(C) + H : E with H = S − g S_iso fixed in the step
        // (E = (C − I)/2, E33 = 0): its F-derivative is F (g S_iso + H) = P.
        let c = f.transpose() * f;
        let h: [f64; NS] = std::array::from_fn(|k| total[k] - g_alg * s_new[k]);
        let potential = g_alg * base.stored_energy
            + 0.5 * (h[0] * (c[(0, 0)] - 1.0) + h[1] * (c[(1, 1)] - 1.0) + 2.0 * h[2] * c[(0, 1)]);
        let s_tot = Matrix2::new(total[0], total[2], total[2], total[1]);
        let s_iso = Matrix2::new(s_new[0], s_new[2], s_new[2], s_new[1]);
        let stress = f * s_tot;
        let mut tangent = g_alg * base.tangent;
        let geometric = s_tot - g_alg * s_iso;
        for i in 0..2 {
            for jj in 0..2 {
                for ll in 0..2 {
                    tangent[(2 * i + jj, 2 * i + ll)] += geometric[(jj, ll)];
                }
            }
        }
        if !stress.iter().all(|v| v.is_finite()) {
            return Err(ConstitutiveError::Invalid("non-finite viscoelastic stress".into()));
        }
        Ok(IsochoricResponse {
            stress,
            tangent,
            stored_energy: stored,
            dissipation,
            potential,
        })
    }
}

impl Constitutive for Viscoelastic {
    fn name(&self) -> String {
        let shift = match self.shift {
            Some(Shift::Wlf { c1, c2_c, tref_c }) => format!("WLF C1 = {c1}, C2 = {c2_c} °C, Tref = {tref_c} °C"),
            Some(Shift::Arrhenius {
                activation_kj_mol,
                tref_c,
            }) => {
                format!("Arrhenius Ea = {activation_kj_mol} kJ/mol, Tref = {tref_c} °C")
            }
            None => "no temperature shift".into(),
        };
        format!(
            "viscoelastic, base Mooney-Rivlin c10 = {} MPa, c01 = {} MPa, K = {} MPa; {} Prony terms, e∞ = {:.4}; {shift}; \
             at {} °C log10 a_T = {:.3}",
            self.base.c10,
            self.base.c01,
            self.base.bulk,
            self.prony.len(),
            self.prony.relaxed_fraction(),
            self.temperature_c,
            self.log10_shift
        )
    }

    fn kinematics(&self) -> Kinematics {
        Kinematics::Finite
    }

    fn history_len(&self) -> usize {
        NS * (1 + self.prony.len())
    }

    fn isochoric(
        &self,
        f: &Matrix2<f64>,
        dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        self.respond::<true>(f, dt, history_old, history_new)
    }

    fn isochoric_stress(
        &self,
        f: &Matrix2<f64>,
        dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        self.respond::<false>(f, dt, history_old, history_new)
    }

    fn prepare_time_step(&mut self, dt: f64) {
        if self.prepared.as_ref().is_none_or(|p| p.dt != dt) {
            let factors = self.times.iter().map(|&tau| branch_factors(dt, tau)).collect();
            self.prepared = Some(PreparedStep { dt, factors });
        }
    }

    fn volumetric(&self, j: f64) -> VolumetricResponse {
        volumetric::quadratic(self.base.bulk, j)
    }

    fn instantaneous_shear_modulus(&self) -> f64 {
        2.0 * (self.base.c10 + self.base.c01)
    }

    fn bulk_modulus(&self) -> f64 {
        self.base.bulk
    }
}
