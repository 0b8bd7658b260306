//! The stick–slip indicator of a steady state.
//!
//! A steady sliding state can exist and still be unstable. Between the held top and the face
//! the block is a viscoelastic shear spring, `G*(ω)/H` per unit face area (MPa/µm). Where µ
//! falls with speed the friction is a negative damping `p̄ dµ/dv`, and the block's own damping
//! `G''(ω)/(ω H)` opposes it; a perturbation at the period's frequency `ω = 2πv/λ` (µ follows
//! the speed quasi-statically only over slower changes than the contact's crossing) grows when
//!
//! `R = p̄ |dµ/d ln v| · 2π H / (λ G''(v/λ)) > 1`.
//!
//! `dµ/d ln v` comes from the small-strain spectral estimate at `v/1.25` and `1.25 v` (two
//! solves, 0.1–1 s). The indicator leaves out inertia and the snap of a compliant block over a
//! single asperity (docs/paper-study.md, "Surface B, A+B and the block height"), which the transient shows.

use material::linear_viscoelastic::LinearViscoelastic;

use crate::error::AppError;
use crate::scene::Scene;

/// Speed factor of the difference.
const SPEED_STEP: f64 = 1.25;

/// What the indicator reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stability {
    /// `dµ/d ln v` of the small-strain estimate.
    pub dmu_dlnv: f64,
    /// `R` where `dµ/d ln v < 0`: above 1 the steady state is unstable.
    pub ratio: Option<f64>,
}

/// The indicator of `scene` at its speed and temperature, for the cell period `period_um`.
pub fn indicator(scene: &Scene, linear: &LinearViscoelastic, period_um: f64) -> Result<Stability, AppError> {
    let v = scene.loading.speed_mm_s;
    let t_c = scene.temperature_c;
    let mu = |speed: f64| -> Result<f64, AppError> {
        crate::spectral_cmd::solve(scene, linear, 4096, speed, t_c, None).map(|(s, _)| s.mu)
    };
    let (slow, fast) = (mu(v / SPEED_STEP)?, mu(v * SPEED_STEP)?);
    let dmu_dlnv = (fast - slow) / (2.0 * SPEED_STEP.ln());
    let (_, loss) = linear.shear_modulus(1e3 * v / period_um, t_c)?;
    let ratio = (dmu_dlnv < 0.0 && loss > 0.0).then(|| {
        scene.loading.pressure_mpa * dmu_dlnv.abs() * std::f64::consts::TAU * scene.block.height_um / (period_um * loss)
    });
    if let Some(r) = ratio.filter(|&r| r > 1.0) {
        tracing::warn!(
            "µ falls with speed here (dµ/d ln v = {dmu_dlnv:.2e}, small-strain estimate) {r:.1} times faster than the \
             block's own damping absorbs: this steady state is likely unstable (stick–slip); check it with \
             procedure: Transient, or on a shorter block"
        );
    }
    Ok(Stability { dmu_dlnv, ratio })
}
