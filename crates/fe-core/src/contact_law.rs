//! The `ContactLaw` port: normal pressure as a function of the signed normal gap.

/// Normal contact response at one node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalResponse {
    /// Contact pressure `p ≥ 0`, MPa (compressive positive).
    pub pressure: f64,
    /// `−∂p/∂g ≥ 0`, MPa/µm.
    pub stiffness: f64,
}

/// A frictionless normal contact law, node-to-rigid-surface.
///
/// The gap `g` (µm) is the signed distance along the true surface normal, negative when the
/// node penetrates the rigid surface. `multiplier` is the node's current Lagrange-multiplier
/// estimate (MPa): zero and unused for a pure penalty law, updated between solves by an
/// augmented-Lagrange law (Uzawa).
///
/// ```
/// use fe_core::{ContactLaw, NormalResponse};
/// struct Stiff;
/// impl ContactLaw for Stiff {
///     fn name(&self) -> String { "stiff".into() }
///     fn normal(&self, gap: f64, _m: f64) -> NormalResponse {
///         if gap < 0.0 { NormalResponse { pressure: -1e3 * gap, stiffness: 1e3 } }
///         else { NormalResponse { pressure: 0.0, stiffness: 0.0 } }
///     }
/// }
/// assert_eq!(Stiff.normal(-1e-3, 0.0).pressure, 1.0);
/// ```
pub trait ContactLaw: Send + Sync {
    /// A one-line description.
    fn name(&self) -> String;
    /// Pressure and stiffness at gap `gap` with multiplier `multiplier`.
    fn normal(&self, gap: f64, multiplier: f64) -> NormalResponse;
    /// Contact potential per unit length (µm·MPa), whose derivative in the gap is `−p`:
    /// `⟨λ − ε g⟩²/(2ε)` for penalty (λ = 0) and augmented-Lagrange laws, which is what the
    /// default computes from [`ContactLaw::normal`]. Used by the energy line search.
    fn potential(&self, gap: f64, multiplier: f64) -> f64 {
        let r = self.normal(gap, multiplier);
        if r.stiffness > 0.0 {
            0.5 * r.pressure * r.pressure / r.stiffness
        } else {
            0.0
        }
    }
    /// The multiplier after a converged solve (augmented Lagrange: `⟨λ − ε g⟩`). Penalty: 0.
    fn augmented_multiplier(&self, _gap: f64, _multiplier: f64) -> f64 {
        0.0
    }
    /// Largest penetration (µm, positive) the law accepts before it stops augmenting.
    /// `None`: the law does not augment (penalty).
    fn penetration_tolerance(&self) -> Option<f64> {
        None
    }
    /// Coulomb coefficient of the interface (0: frictionless).
    fn friction_coefficient(&self) -> f64 {
        0.0
    }
    /// Tangential penalty stiffness of the stick state, MPa/µm (per unit length of face).
    fn tangential_stiffness(&self) -> f64 {
        0.0
    }
    /// Upper bound on augmentation (Uzawa) loops.
    fn max_augmentations(&self) -> usize {
        0
    }
}
