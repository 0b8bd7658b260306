//! The `Constitutive` port: the stress response of the rubber at one integration point.
//!
//! Plane strain: the in-plane deformation gradient `F` (2×2) is given, `F33 = 1`. A law splits
//! its strain energy as `W = W_iso(C̄) + U(J)` (Simo–Taylor–Pister 1985): the element evaluates
//! the isochoric part at every Gauss point and the volumetric part `U` once per element at the
//! mean dilatation (Q1P0), which is what keeps near-incompressible rubber (K/G ~ 10³) from locking.

use nalgebra::{Matrix2, Matrix4};

/// Which kinematics a law is written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kinematics {
    /// Geometrically linear: the law's stress is the Cauchy stress of the small strain
    /// `ε = sym(F − I)`; the element uses the linearised dilatation.
    Small,
    /// Large strain: the law returns the first Piola–Kirchhoff stress `P = ∂W/∂F`.
    Finite,
}

/// Isochoric response at one integration point.
#[derive(Debug, Clone, Copy)]
pub struct IsochoricResponse {
    /// First Piola–Kirchhoff stress `P` (in-plane components), MPa.
    pub stress: Matrix2<f64>,
    /// `∂P/∂F` over the index pairs (11, 12, 21, 22) in that order, MPa. For a viscoelastic law:
    /// the consistent algorithmic tangent of the time-discrete update.
    pub tangent: Matrix4<f64>,
    /// Stored (Helmholtz) energy density at the end of the step, MPa (= µJ/µm³... per unit volume).
    pub stored_energy: f64,
    /// Viscous dissipation density in this step, MPa (zero for elastic laws).
    pub dissipation: f64,
    /// Incremental potential density of the step, MPa: a function of `F` (history fixed) whose
    /// derivative is `stress`. The stored energy for an elastic law; for a viscoelastic one the
    /// algorithmic energy of its time-discrete update (up to a constant of the step). The
    /// Newton line search minimises its integral.
    pub potential: f64,
}

impl IsochoricResponse {
    /// The response of an elastic law: no dissipation, potential = stored energy.
    pub fn elastic(stress: Matrix2<f64>, tangent: Matrix4<f64>, stored_energy: f64) -> Self {
        Self {
            stress,
            tangent,
            stored_energy,
            dissipation: 0.0,
            potential: stored_energy,
        }
    }
}

/// A point's energies at the end of a booked step ([`Constitutive::book_step`]), MPa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepEnergies {
    /// Stored (Helmholtz) energy density at the end of the step.
    pub stored: f64,
    /// Viscous dissipation density in the step.
    pub dissipation: f64,
}

/// Volumetric energy `U(J)` and its first two derivatives.
#[derive(Debug, Clone, Copy)]
pub struct VolumetricResponse {
    /// `U(J)`, MPa.
    pub energy: f64,
    /// `U'(J)` (the hydrostatic pressure with sign: positive in tension), MPa.
    pub pressure: f64,
    /// `U''(J)`, MPa.
    pub stiffness: f64,
}

/// The generalized-Maxwell structure of a viscoelastic law (Simo 1987): the total isochoric
/// second Piola–Kirchhoff stress is `S = e∞ S_iso + Σ_i Q_i` with `Q̇_i + Q_i/τ_i = e_i Ṡ_iso`,
/// `S_iso` the instantaneous base's stress ([`Constitutive::instantaneous`]) and
/// `e∞ + Σ e_i = 1`. A procedure that integrates the branches itself (the steady state in the
/// surface frame, [`crate::procedures::steady`]) reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct MaxwellBranches {
    /// Branch energy fractions `e_i`.
    pub fractions: Vec<f64>,
    /// Branch relaxation times `τ_i` at the law's temperature (shift applied), s.
    pub times_s: Vec<f64>,
}

impl MaxwellBranches {
    /// The relaxed fraction `e∞ = 1 − Σ e_i`.
    pub fn relaxed_fraction(&self) -> f64 {
        1.0 - self.fractions.iter().sum::<f64>()
    }
}

/// A point law failed (a physics failure, reported as an `Err`, never a panic).
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum ConstitutiveError {
    /// The element is inverted or degenerate at this point.
    #[error("non-positive Jacobian det F = {det_f:.3e}: the element is inverted (reduce the load step)")]
    InvertedElement {
        /// det F at the point.
        det_f: f64,
    },
    /// The law cannot evaluate this state (NaN, overflow).
    #[error("material law failed: {0}")]
    Invalid(String),
}

/// A stress–strain law at one integration point, history carried in a caller-owned slice.
///
/// ```
/// use fe_core::{Constitutive, Kinematics};
/// fn describe(law: &dyn Constitutive) -> String {
///     format!("{} ({:?}), G0 = {} MPa", law.name(), law.kinematics(), law.instantaneous_shear_modulus())
/// }
/// ```
pub trait Constitutive: Send + Sync {
    /// A one-line description for `hysfric check` and logs.
    fn name(&self) -> String;
    /// Kinematics this law is written for.
    fn kinematics(&self) -> Kinematics;
    /// Number of history values per integration point (0 for elastic laws).
    fn history_len(&self) -> usize {
        0
    }
    /// Writes the initial (virgin) history into `history` (`history_len()` values).
    fn init_history(&self, history: &mut [f64]) {
        history.iter_mut().for_each(|h| *h = 0.0);
    }
    /// Isochoric stress and tangent at in-plane deformation gradient `f` after a time step `dt`
    /// (s) from the history `history_old`; writes the updated history into `history_new`.
    fn isochoric(
        &self,
        f: &Matrix2<f64>,
        dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError>;
    /// Stress, tangent, potential and history update as [`Constitutive::isochoric`], where
    /// `stored_energy` and `dissipation` may be left at zero: the Newton iterations call this,
    /// and only the converged state's energies are booked. Laws whose energies are not cheap
    /// (many Prony branches) override it.
    fn isochoric_stress(
        &self,
        f: &Matrix2<f64>,
        dt: f64,
        history_old: &[f64],
        history_new: &mut [f64],
    ) -> Result<IsochoricResponse, ConstitutiveError> {
        self.isochoric(f, dt, history_old, history_new)
    }
    /// Called by the assembly before every evaluation with the step's time step (s), so that a
    /// rate-dependent law can compute its per-step factors once instead of at every
    /// integration point. The law must still accept any `dt` in [`Constitutive::isochoric`].
    fn prepare_time_step(&mut self, _dt: f64) {}
    /// Brings what a committed `history` caches for one time step up to `dt` (s) before the
    /// stress-only passes of a step, so that they need not redo it at every iteration (a
    /// viscoelastic law folds its decayed branch stresses into one sum). The cache is a pure
    /// function of the history and `dt`; the default caches nothing.
    fn fold_history(&self, _dt: f64, _history: &mut [f64]) {}
    /// Books a converged step without evaluating the law at `F` again: `history_new` holds what
    /// [`Constitutive::isochoric_stress`] wrote at the step's solution from `history_old` after
    /// `dt` (s); completes it to the history [`Constitutive::isochoric`] would have written and
    /// returns the stored energy and dissipation it would have given. `None` (the default): the
    /// law cannot, and the caller evaluates [`Constitutive::isochoric`] instead.
    fn book_step(&self, _dt: f64, _history_old: &[f64], _history_new: &mut [f64]) -> Option<StepEnergies> {
        None
    }
    /// The instantaneous (glassy) isochoric response at `f`, no history: for a viscoelastic
    /// law its base (`S_iso`, `∂P_iso/∂F`), for an elastic one its response. The default
    /// evaluates [`Constitutive::isochoric_stress`] with no history and so serves only laws
    /// with `history_len() == 0`; a law with history must override it.
    fn instantaneous(&self, f: &Matrix2<f64>) -> Result<IsochoricResponse, ConstitutiveError> {
        if self.history_len() > 0 {
            return Err(ConstitutiveError::Invalid(format!(
                "{} carries history but does not give its instantaneous response",
                self.name()
            )));
        }
        self.isochoric_stress(f, 0.0, &[], &mut [])
    }
    /// The law's Maxwell branches (None: an elastic law).
    fn maxwell_branches(&self) -> Option<MaxwellBranches> {
        None
    }
    /// Volumetric energy `U(J)` (J = area ratio in plane strain) and derivatives.
    fn volumetric(&self, j: f64) -> VolumetricResponse;
    /// Instantaneous (glassy) small-strain shear modulus G0, MPa.
    fn instantaneous_shear_modulus(&self) -> f64;
    /// Small-strain bulk modulus K, MPa.
    fn bulk_modulus(&self) -> f64;
    /// Instantaneous plane-strain modulus `E* = E/(1 − ν²) = 4G(3K + G)/(3K + 4G)`, MPa.
    fn plane_strain_modulus(&self) -> f64 {
        let (g, k) = (self.instantaneous_shear_modulus(), self.bulk_modulus());
        4.0 * g * (3.0 * k + g) / (3.0 * k + 4.0 * g)
    }
}
