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

impl Stability {
    /// The warning a run prints when `R > 1`.
    pub fn warning(&self) -> Option<String> {
        self.ratio.filter(|&r| r > 1.0).map(|r| {
            format!(
                "µ falls with speed here (dµ/d ln v = {:.2e}, small-strain estimate) {r:.1} times faster than the \
                 block's own damping absorbs: this steady state is likely unstable (stick–slip); check it with \
                 procedure: Transient, or on a shorter block",
                self.dmu_dlnv
            )
        })
    }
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
    let stability = Stability { dmu_dlnv, ratio };
    if let Some(text) = stability.warning() {
        tracing::warn!("{text}");
    }
    Ok(stability)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The one-term rubber of scenes/verification/one_term_full_contact.ron at ω0τ = 3 (µ falls
    /// with speed there), on a block `height_um` tall.
    fn scene(height_um: f64) -> Scene {
        let tau = 3.0 / (std::f64::consts::TAU * 1e4 / 100.0);
        let text = format!(
            "Scene(surface: Sine(wavelength_um: 100.0, amplitude_um: 0.05), \
             material: Viscoelastic(base: NeoHooke(c10_mpa: 16.666666666666668, bulk_mpa: 20000.0), \
             prony: [(fraction: 0.9, tau_s: {tau:e})]), block: (height_um: {height_um:e}), \
             loading: (pressure_mpa: 1.0, speed_mm_s: 10.0), procedure: SteadyState)"
        );
        Scene::from_ron(&text, "stability test").expect("scene")
    }

    #[test]
    fn the_ratio_is_linear_in_the_block_height_and_past_one_warns() {
        let short = scene(200.0);
        let linear = short.material.linear_viscoelastic(None).unwrap();
        let stable = indicator(&short, &linear, 100.0).unwrap();
        assert!(stable.dmu_dlnv < 0.0, "µ falls with speed above the loss peak");
        let r = stable.ratio.expect("falling µ has a ratio");
        assert!(r > 0.0 && r < 1.0, "a 200 µm block damps it: R = {r:e}");
        // R is the block's shear compliance against its damping: linear in the height, so a
        // block 3/R times taller sits at R = 3 (the slope does not depend on the block). That
        // block is metres tall (R ≈ 1e−4 at 200 µm), far beyond the 100 periods a scene may
        // have: the test checks the formula and its warning, not a cell one could run.
        let tall = scene(200.0 * 3.0 / r);
        let unstable = indicator(&tall, &linear, 100.0).unwrap();
        assert_eq!(unstable.dmu_dlnv, stable.dmu_dlnv);
        let r_tall = unstable.ratio.unwrap();
        assert!((r_tall - 3.0).abs() < 1e-9, "R = {r_tall}");
        assert!(stable.warning().is_none());
        let text = unstable.warning().expect("R = 3 warns");
        assert!(
            text.contains("3.0 times") && text.contains("procedure: Transient"),
            "{text}"
        );
        // Rising µ (below the peak) has no ratio at all.
        let rising = Scene {
            loading: crate::scene::Loading {
                speed_mm_s: 0.1,
                ..tall.loading.clone()
            },
            ..tall.clone()
        };
        let s = indicator(&rising, &linear, 100.0).unwrap();
        assert!(s.dmu_dlnv > 0.0 && s.ratio.is_none(), "{s:?}");
    }
}
