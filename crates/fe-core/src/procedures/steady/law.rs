//! The rubber law of the steady state: the instantaneous base with the branches' memory stress
//! supplied from outside.
//!
//! With `Σ_i Q_i = Σ_i e_i (S_iso − w_i ∗ S_iso)` ([`super::kernel`]) and `e∞ + Σ e_i = 1`,
//! the total isochoric stress of the Maxwell law is `S = S_iso − M`, `M = Σ_i e_i w_i ∗ S_iso`
//! the *memory stress*, a non-local function of the row's `S_iso`. [`SteadyLaw`] reads `M`
//! and the local factor `g = 1 − Σ_i e_i w_i(own point)` from its history slot and returns
//! `P = F (S_iso − M)`, with the local part of the tangent, `g A_iso + δ_ik (S − g S_iso)_JL`
//! (the transient's algorithmic tangent with `Δt` replaced by the row's own weights); it
//! writes `S_iso` and `E` back for the row pass. In the *proportional* mode, used for the
//! initial elastic guess, `M = (1 − g) S_iso` pointwise: an elastic law of modulus `g G0`.

use nalgebra::Matrix2;

use crate::constitutive::{Constitutive, ConstitutiveError, IsochoricResponse, Kinematics, VolumetricResponse};

/// History layout per integration point: inputs (copied through to the trial) and outputs.
pub(crate) mod slot {
    /// Memory stress M11, M22, M12 (MPa).
    pub const MEMORY: usize = 0;
    /// Local factor `g`.
    pub const FACTOR: usize = 3;
    /// 1: proportional mode (`M = (1 − g) S_iso`), 0: `M` as given.
    pub const PROPORTIONAL: usize = 4;
    /// Output: `S_iso` 11, 22, 12 (MPa).
    pub const STRESS: usize = 5;
    /// Output: Green–Lagrange (small: linear) strain 11, 22, 12.
    pub const STRAIN: usize = 8;
    /// Values per point.
    pub const LEN: usize = 11;
}

/// How the steady law's name starts.
pub(crate) const NAME_PREFIX: &str = "steady transport of: ";

/// Stands in for a law while it is being wrapped (never evaluated).
pub(crate) struct Placeholder;

impl Constitutive for Placeholder {
    fn name(&self) -> String {
        "placeholder".into()
    }
    fn kinematics(&self) -> Kinematics {
        Kinematics::Finite
    }
    fn isochoric(
        &self,
        _: &Matrix2<f64>,
        _: f64,
        _: &[f64],
        _: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        Err(ConstitutiveError::Invalid("placeholder law evaluated".into()))
    }
    fn volumetric(&self, _: f64) -> VolumetricResponse {
        VolumetricResponse {
            energy: 0.0,
            pressure: 0.0,
            stiffness: 0.0,
        }
    }
    fn instantaneous_shear_modulus(&self) -> f64 {
        0.0
    }
    fn bulk_modulus(&self) -> f64 {
        0.0
    }
}

/// The instantaneous base of `inner` under a memory stress held in the history.
pub struct SteadyLaw {
    inner: Box<dyn Constitutive>,
    initial_factor: f64,
}

impl SteadyLaw {
    /// Wraps `inner`; the virgin history is the proportional mode with factor `initial_factor`.
    pub fn new(inner: Box<dyn Constitutive>, initial_factor: f64) -> Self {
        Self { inner, initial_factor }
    }
}

fn work(s: &Matrix2<f64>, e: &[f64; 3]) -> f64 {
    s[(0, 0)] * e[0] + s[(1, 1)] * e[1] + 2.0 * s[(0, 1)] * e[2]
}

impl Constitutive for SteadyLaw {
    fn name(&self) -> String {
        format!("{NAME_PREFIX}{}", self.inner.name())
    }

    fn kinematics(&self) -> Kinematics {
        self.inner.kinematics()
    }

    fn history_len(&self) -> usize {
        slot::LEN
    }

    fn init_history(&self, history: &mut [f64]) {
        history.iter_mut().for_each(|h| *h = 0.0);
        history[slot::FACTOR] = self.initial_factor;
        history[slot::PROPORTIONAL] = 1.0;
    }

    fn isochoric(
        &self,
        f: &Matrix2<f64>,
        _dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        let base = self.inner.instantaneous(f)?;
        let small = self.inner.kinematics() == Kinematics::Small;
        let (s_iso, strain) = if small {
            let h = f - Matrix2::identity();
            (base.stress, [h[(0, 0)], h[(1, 1)], 0.5 * (h[(0, 1)] + h[(1, 0)])])
        } else {
            let finv = f
                .try_inverse()
                .ok_or(ConstitutiveError::InvertedElement { det_f: f.determinant() })?;
            let c = f.transpose() * f;
            (
                finv * base.stress,
                [0.5 * (c[(0, 0)] - 1.0), 0.5 * (c[(1, 1)] - 1.0), 0.5 * c[(0, 1)]],
            )
        };
        let s12 = 0.5 * (s_iso[(0, 1)] + s_iso[(1, 0)]);
        let s_iso = Matrix2::new(s_iso[(0, 0)], s12, s12, s_iso[(1, 1)]);
        let g = history_old[slot::FACTOR];
        let memory = if history_old[slot::PROPORTIONAL] != 0.0 {
            (1.0 - g) * s_iso
        } else {
            let m = &history_old[slot::MEMORY..slot::MEMORY + 3];
            Matrix2::new(m[0], m[2], m[2], m[1])
        };
        history_new[..slot::STRESS].copy_from_slice(&history_old[..slot::STRESS]);
        history_new[slot::STRESS..slot::STRESS + 3].copy_from_slice(&[s_iso[(0, 0)], s_iso[(1, 1)], s12]);
        history_new[slot::STRAIN..slot::STRAIN + 3].copy_from_slice(&strain);
        let s_tot = s_iso - memory;
        let h = s_tot - g * s_iso;
        let mut tangent = g * base.tangent;
        let stress = if small {
            s_tot
        } else {
            for i in 0..2 {
                for jj in 0..2 {
                    for ll in 0..2 {
                        tangent[(2 * i + jj, 2 * i + ll)] += h[(jj, ll)];
                    }
                }
            }
            f * s_tot
        };
        if !stress.iter().all(|v| v.is_finite()) {
            return Err(ConstitutiveError::Invalid("non-finite steady-state stress".into()));
        }
        Ok(IsochoricResponse {
            stress,
            tangent,
            stored_energy: base.stored_energy,
            dissipation: 0.0,
            potential: g * base.stored_energy + work(&h, &strain),
        })
    }

    fn instantaneous(&self, f: &Matrix2<f64>) -> Result<IsochoricResponse, ConstitutiveError> {
        self.inner.instantaneous(f)
    }

    fn volumetric(&self, j: f64) -> VolumetricResponse {
        self.inner.volumetric(j)
    }

    fn instantaneous_shear_modulus(&self) -> f64 {
        self.inner.instantaneous_shear_modulus()
    }

    fn bulk_modulus(&self) -> f64 {
        self.inner.bulk_modulus()
    }
}
