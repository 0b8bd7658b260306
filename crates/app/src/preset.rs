//! Presets: `preset: Fast | Accurate`, a top-level scene key (also `--set preset=Fast`).
//!
//! A preset is a set of defaults aimed at an accuracy, each with the error the ladder
//! (`hysfric bench --ladder`, docs/presets.md) measured against its finest rung. It fills
//! only what the scene leaves out: a key the scene (or `--set`) gives is kept. Without a
//! preset a scene runs at the plain defaults and the automatic resolution.
//!
//! What each sets:
//!
//! | | no preset | `Accurate` | `Fast` |
//! |---|---|---|---|
//! | face elements / slide steps across the narrowest contact | 12 / 12 | 12 / 12 | 6 / 5 |
//! | largest face element, µm | 0.25 | 0.25 | 1.0 |
//! | largest slide increment | λ_min/50 | λ_min/50 | λ_min/25 |
//! | half-element steps on a contact of < 32 nodes | yes | yes | no |
//! | Prony terms outside the run's band folded (margin) | no | 1000 | 100 |
//! | block height (`block.height_um`) | 500 µm | 500 µm | min(500 µm, 2 periods) |
//! | Newton tolerance (`numerics.relative_tolerance`) | 1e−7 | 1e−7 | 1e−3 |
//! | Newton increment test of a sliding step, × face element (`numerics.sliding_increment_tolerance`) | 1e−5 | 1e−5 | 1e−3 |
//! | steady test (`loading.steady_tolerance`) | 0.005 | 0.005 | 0.02 |
//!
//! The block: the contact's fields decay like `exp(−2πy/λ)` (3e−6 at two periods), so the height beyond
//! that only adds the column's shear compliance. The band fold: `material::band`.

use serde::{Deserialize, Serialize};

use crate::error::AppError;
use crate::resolution::Targets;
use crate::scene::Scene;

/// The accuracy a scene aims at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Preset {
    /// Within 5 % of the ladder's finest rung in µ_force (measured: 1.3–3.1 %), and quicker
    /// than `Accurate`, side by side: 10.6× on surface A at 25 °C, 11.8× on B at 25 °C; 70× on
    /// A at −35 °C in the ladder (docs/presets.md).
    Fast,
    /// Within 1 % of the ladder's finest rung in µ_force (measured: 0.30–0.68 %).
    Accurate,
}

/// Block height of `Fast`, in surface periods (the longest wavelength a periodic surface has).
pub const FAST_BLOCK_PERIODS: f64 = 2.0;

/// What the transient's automatic resolution aims at under `preset` (`None`: no preset; see
/// the module table).
pub fn transient_targets(preset: Option<Preset>) -> Targets {
    match preset {
        None | Some(Preset::Accurate) => Targets {
            elements_per_contact: 12.0,
            steps_per_contact: crate::output::MIN_STEPS_PER_CONTACT,
            largest_contact_size_um: crate::resolution::DEFAULT_CONTACT_SIZE_UM,
            steps_per_wavelength: 50.0,
            cogging_cap: true,
        },
        Some(Preset::Fast) => Targets {
            elements_per_contact: 6.0,
            // Five, not six: with the 1.1 width margin six would snap a contact of six
            // elements to half-element steps (B at 25 °C: 2.6× the time for −0.9 % in µ_force).
            steps_per_contact: 5.0,
            largest_contact_size_um: 1.0,
            steps_per_wavelength: 25.0,
            cogging_cap: false,
        },
    }
}

/// The margin of the Prony band fold of `scene`: `numerics.prony_band_margin`, else its
/// preset's. A term whose shifted relaxation time lies this factor below the run's shortest
/// time step is folded into the relaxed modulus, one this factor above its duration into the
/// glassy one (`None`: every term is kept).
pub fn band_margin(scene: &Scene) -> Option<f64> {
    let margin = scene.numerics.prony_band_margin.or(match scene.preset {
        None => None,
        Some(Preset::Accurate) => Some(ACCURATE_BAND_MARGIN),
        Some(Preset::Fast) => Some(FAST_BAND_MARGIN),
    });
    margin.filter(|m| *m > 0.0)
}

/// The band fold's margin under `Accurate` (its error below 1e−4, tests/band.rs of `material`).
pub const ACCURATE_BAND_MARGIN: f64 = 1000.0;

/// The band fold's margin under `Fast` (about 0.1 % on a cycle's dissipation).
pub const FAST_BAND_MARGIN: f64 = 100.0;

/// The Newton residual tolerance under `Fast`, relative to the load. The increment test
/// ([`FAST_SLIDING_INCREMENT_TOLERANCE`] of an element) still holds each step. Measured
/// against 1e−5 on `Fast`'s three ladder cells, with the increment test at 1e−5: µ_force
/// within 2e−4, and B at 25 °C takes 22 % fewer Newton iterations (docs/presets.md).
pub const FAST_RELATIVE_TOLERANCE: f64 = 1e-3;

/// The sliding step's Newton increment test under `Fast`, relative to the face element: the
/// same 1e−3 as its residual test. Measured against the default 1e−5 on `Fast`'s three ladder
/// cells: µ_force within 1.2e−5 (relative), 2–12 % fewer Newton iterations (docs/presets.md).
pub const FAST_SLIDING_INCREMENT_TOLERANCE: f64 = 1e-3;

/// The sliding step's Newton increment test of `scene`, as a fraction of the face element:
/// `numerics.sliding_increment_tolerance`, else its preset's ([`FAST_SLIDING_INCREMENT_TOLERANCE`]
/// under `Fast`), else fe-core's 1e−5. Taken at use, as [`band_margin`] is, so that a resolved
/// scene stays the scene it was resolved from.
pub fn sliding_increment_tolerance(scene: &Scene) -> f64 {
    scene
        .numerics
        .sliding_increment_tolerance
        .unwrap_or(match scene.preset {
            Some(Preset::Fast) => FAST_SLIDING_INCREMENT_TOLERANCE,
            None | Some(Preset::Accurate) => fe_core::sliding::DEFAULT_RELATIVE_INCREMENT_TOLERANCE,
        })
}

/// Fills the keys `preset` sets that the scene does not give (`given(path)`: whether the
/// scene or an override gave that key).
pub fn fill(scene: &mut Scene, given: impl Fn(&str) -> bool) -> Result<(), AppError> {
    let Some(preset) = scene.preset else {
        return Ok(());
    };
    if preset == Preset::Fast {
        if !given("numerics.relative_tolerance") {
            scene.numerics.relative_tolerance = FAST_RELATIVE_TOLERANCE;
        }
        if !given("loading.steady_tolerance") {
            scene.loading.steady_tolerance = 0.02;
        }
        if !given("block.height_um") {
            let surface = scene.surface.build_in(scene.base_dir.as_deref())?;
            scene.block.height_um = scene.block.height_um.min(FAST_BLOCK_PERIODS * surface.period());
        }
    }
    Ok(())
}

/// The material the finite-element law of `scene` is built from: the scene's, with the Prony
/// terms outside the run's band folded when its preset asks for it ([`band_margin`];
/// `material::band`), and what was folded. The band of a transient sliding run is its
/// shortest time step, the slide increment over the speed, to its longest duration
/// (indentation, ramp and `loading.max_periods` periods); indentations and the steady state
/// keep every term.
pub fn band_material(
    scene: &Scene,
    surface: &dyn fe_core::RoughSurface,
) -> Result<(material::spec::MaterialSpec, Option<BandChoice>), AppError> {
    let (resolved, _) = scene.material.resolve(scene.base_dir.as_deref())?;
    let margin = band_margin(scene);
    let transient = scene.procedure() == crate::scene::Procedure::Transient;
    let (Some(margin), true, true) = (margin, transient, scene.loading.speed_mm_s > 0.0) else {
        return Ok((resolved, None));
    };
    let s = crate::wiring::sliding_settings(scene, surface, scene.mesh.contact_size());
    let time_step_s = s.slide_increment / s.speed;
    let duration_s =
        scene.loading.indentation_time_s + s.acceleration_time + s.max_periods as f64 * surface.period() / s.speed;
    let (shortest_s, longest_s) = (time_step_s / margin, duration_s * margin);
    let (folded, fold) = material::band::fold_to_band(&resolved, scene.temperature_c, shortest_s, longest_s)?;
    Ok((
        folded,
        Some(BandChoice {
            fold,
            shortest_s,
            longest_s,
        }),
    ))
}

/// The band fold a run used (`summary.json`: `resolution.prony_band`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BandChoice {
    /// Terms kept and folded.
    #[serde(flatten)]
    pub fold: material::band::BandFold,
    /// Terms relaxing faster than this (s, at the scene's temperature) were folded into the
    /// relaxed modulus.
    pub shortest_s: f64,
    /// Terms relaxing slower than this (s) into the glassy part.
    pub longest_s: f64,
}

impl BandChoice {
    /// The fold in words.
    pub fn describe(&self) -> String {
        format!(
            "Prony terms {} kept, {} folded into the relaxed and {} into the glassy modulus (relaxation times outside {:.2e} … {:.2e} s)",
            self.fold.kept, self.fold.relaxed, self.fold.glassy, self.shortest_s, self.longest_s
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Procedure;

    fn default_with(overrides: &[&str]) -> Scene {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        Scene::default_scene(&o).unwrap()
    }

    #[test]
    fn a_preset_fills_only_what_the_scene_leaves_out() {
        let plain = default_with(&[]);
        assert_eq!(plain.preset, None);
        let fast = default_with(&["preset=Fast"]);
        assert_eq!(fast.preset, Some(Preset::Fast));
        assert_eq!(fast.numerics.relative_tolerance, FAST_RELATIVE_TOLERANCE);
        assert_eq!(sliding_increment_tolerance(&fast), FAST_SLIDING_INCREMENT_TOLERANCE);
        assert_eq!(sliding_increment_tolerance(&plain), 1e-5);
        assert_eq!(fast.numerics.sliding_increment_tolerance, None, "taken at use");
        assert_eq!(fast.loading.steady_tolerance, 0.02);
        assert_eq!(fast.block.height_um, 200.0, "two periods of surface A");
        // Given keys are kept, from the text or from --set.
        let kept = default_with(&[
            "preset=Fast",
            "numerics.relative_tolerance=1e-7",
            "numerics.sliding_increment_tolerance=1e-5",
            "block.height_um=500.0",
        ]);
        assert_eq!(kept.numerics.relative_tolerance, 1e-7);
        assert_eq!(sliding_increment_tolerance(&kept), 1e-5);
        assert_eq!(kept.block.height_um, 500.0);
        assert_eq!(kept.loading.steady_tolerance, 0.02);
        let text = "Scene(preset: Fast, surface: Sine(wavelength_um: 10.0, amplitude_um: 0.5), \
                    material: NeoHooke(c10_mpa: 1.0, bulk_mpa: 100.0), loading: (steady_tolerance: 0.01))";
        let s = Scene::from_ron(text, "t").unwrap();
        assert_eq!((s.loading.steady_tolerance, s.block.height_um), (0.01, 20.0));
        // Accurate changes no key; both leave a scene that already gives everything alone.
        let accurate = default_with(&["preset=Accurate"]);
        assert_eq!(
            Scene {
                preset: None,
                ..accurate.clone()
            },
            plain
        );
        let resolved = fast.resolved().unwrap();
        let text = ron::ser::to_string(&resolved).unwrap();
        assert_eq!(Scene::from_ron(&text, "r").unwrap().resolved().unwrap(), resolved);
        assert!(Scene::default_scene(&["preset=Quick".into()]).is_err());
    }

    #[test]
    fn fast_coarsens_the_targets_and_lifts_the_caps() {
        let t = Targets::with_preset(Procedure::Transient, Some(Preset::Fast));
        assert_eq!((t.elements_per_contact, t.steps_per_contact), (6.0, 5.0));
        assert_eq!((t.largest_contact_size_um, t.steps_per_wavelength), (1.0, 25.0));
        assert!(!t.cogging_cap);
        let a = Targets::with_preset(Procedure::Transient, Some(Preset::Accurate));
        assert_eq!(a, Targets::of(Procedure::Transient));
        let steady = Targets::with_preset(Procedure::SteadyState, None);
        assert_eq!(steady.elements_per_contact, 24.0);
        // Surface A's 35.7 µm contact: 1 µm elements (35.7/6 capped) and λ/25 = 4 µm steps;
        // a 6 µm contact on 1 µm elements: 6/(1.1 × 5) = 1.09 µm, snapped down to one element
        // (no half-element cap); a 4 µm one: 0.73 µm, snapped down to half an element.
        let surface = default_with(&[]).surface.build().unwrap();
        let ds = crate::resolution::slide_increment_for(surface.as_ref(), 1.0, Some(35.65), t);
        assert_eq!(ds, 4.0);
        let ds = crate::resolution::slide_increment_for(surface.as_ref(), 1.0, Some(6.0), t);
        assert_eq!(ds, 1.0);
        let ds = crate::resolution::slide_increment_for(surface.as_ref(), 1.0, Some(4.0), t);
        assert_eq!(ds, 0.5);
        let ds = crate::resolution::slide_increment_for(surface.as_ref(), 1.0, Some(20.0), t);
        assert_eq!(ds, 3.0, "20/5.5 = 3.6, snapped down to three elements");
    }

    #[test]
    fn the_band_fold_follows_the_preset_and_the_run() {
        let surface = default_with(&[]).surface.build().unwrap();
        let band = |o: &[&str]| {
            let mut scene = default_with(o);
            scene.mesh.contact_size_um = Some(0.25);
            scene.loading.slide_increment_um = Some(2.0);
            band_material(&scene, surface.as_ref()).unwrap().1
        };
        assert_eq!(band(&[]), None, "no preset: every term");
        assert_eq!(band(&["preset=Accurate", "numerics.prony_band_margin=0"]), None);
        assert_eq!(
            band(&["preset=Accurate", "loading.speed_mm_s=0.0"]),
            None,
            "indentation"
        );
        assert_eq!(band(&["preset=Accurate", "procedure=SteadyState"]), None);
        // The default scene at 25 °C: Δt = 2 µm / 10 mm/s = 0.2 ms; the run at most 0.2 s
        // of indentation, a 0.02 s ramp and 6 periods of 0.01 s = 0.28 s.
        let b = band(&["preset=Accurate"]).unwrap();
        assert!(
            (b.shortest_s / 2e-7 - 1.0).abs() < 1e-9 && (b.longest_s / 280.0 - 1.0).abs() < 1e-9,
            "{b:?}"
        );
        assert_eq!((b.fold.kept, b.fold.relaxed, b.fold.glassy), (16, 23, 1));
        let f = band(&["preset=Accurate", "numerics.prony_band_margin=100"]).unwrap();
        assert!(f.fold.kept < b.fold.kept && f.fold.kept + f.fold.relaxed + f.fold.glassy == 40);
        // Colder, the same times shift to slower terms: at −35 °C (a_T 10^5.97 larger) the fold
        // keeps other terms.
        let cold = band(&["preset=Accurate", "temperature_c=-35.0"]).unwrap();
        assert!(cold.fold.relaxed < b.fold.relaxed, "{cold:?}");
        let bad = default_with(&["numerics.prony_band_margin=0.5"]);
        let surface = bad.surface.build().unwrap();
        assert!(crate::wiring::validate(&bad, surface.as_ref()).is_err());
    }
}
