//! The `ContactLaw` port: the normal pressure as a function of the signed normal gap, and the
//! tangential (Coulomb) traction as a function of the slip from the node's stick point.

/// Normal contact response at one node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalResponse {
    /// Contact pressure `p ≥ 0`, MPa (compressive positive).
    pub pressure: f64,
    /// `−∂p/∂g ≥ 0`, MPa/µm.
    pub stiffness: f64,
}

/// Tangential response of a node in contact (a return mapping of a regularised Coulomb law).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentialResponse {
    /// Tangential traction on the rubber along the surface tangent `t`, MPa.
    pub traction: f64,
    /// `∂traction/∂g_t`, MPa/µm (`−ε_t` while sticking, 0 while slipping).
    pub slip_stiffness: f64,
    /// `∂traction/∂p` (0 while sticking, `±µ` while slipping).
    pub pressure_factor: f64,
    /// Whether the node sticks (its stick point stays); else it slips and the stick point
    /// follows it so that `|traction| = µ p`.
    pub sticks: bool,
    /// The tangential gap from the stick point after the return mapping, µm: the slip itself
    /// while sticking, the elastic part `−traction/ε_t` while slipping (the stick point moves
    /// by the rest).
    pub elastic_slip: f64,
}

/// A node-to-rigid-surface contact law: the normal response and, for an interface with
/// friction, the tangential one.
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
    /// Tangential response at tangential gap `slip` (µm along the surface, from the node's
    /// committed stick point) under contact pressure `pressure` (MPa, > 0); `None` for a
    /// frictionless interface (the default). A law with a [`ContactLaw::friction_coefficient`]
    /// above zero must answer `Some`.
    fn tangential(&self, _slip: f64, _pressure: f64) -> Option<TangentialResponse> {
        None
    }
    /// Upper bound on augmentation (Uzawa) loops.
    fn max_augmentations(&self) -> usize {
        0
    }
}
