//! Automatic resolution: the face element size and the slide increment a scene leaves out,
//! chosen from the contact of the small-strain spectral estimate before the finite-element run.
//!
//! The spectral estimate (`postproc::spectral`, 0.1–2 s) is the same physics at small strain.
//! Its narrowest contact patch `w` (µm) sets
//! * the face element size `h = min(0.25 µm, λ_min/8, w/N_e)`: [`Targets::elements_per_contact`]
//!   face elements across the narrowest patch;
//! * the transient's slide increment `Δs = min(λ_min/50, w/(1.1 N_s))`, snapped down to the
//!   face elements: [`crate::output::MIN_STEPS_PER_CONTACT`] steps a crossing (the threshold of the run's
//!   warning too, with a margin for the finite-element contact's narrower width), and at most half a face
//!   element while the contact holds fewer than [`FEW_NODES`] nodes: whole-element steps
//!   alias the node-by-node cogging of so small a contact (surface B at 25 °C, about 12 nodes:
//!   µ_energy 2.9 % from µ_force with whole-element steps, 1.5 % with half ones;
//!   `fe_core::procedures::increment::snapped_increment`).
//!
//! `preset: Fast` puts 6 elements and 5 steps across the contact and lifts the caps to
//! 1 µm and λ_min/25, without the half-element steps ([`Targets::with_preset`],
//! `crate::preset`).
//!
//! A value the scene gives is kept (the run still warns when it under-resolves the contact: a
//! transient face with fewer than [`FEWEST_ELEMENTS_ACROSS`] elements across the spectral
//! estimate's narrowest patch at the start, and when its slide fails; a crossing in too few
//! slide steps at the end);
//! every run reports which applied and why (`summary.json`: `resolution`, and the `accuracy`
//! line).

use fe_core::RoughSurface;
use material::linear_viscoelastic::LinearViscoelastic;
use serde::Serialize;

use crate::scene::{Procedure, Scene};
use crate::simulation::face;
use crate::wiring::MIN_ELEMENTS_PER_WAVELENGTH;

/// The face element size when the contact asks for no finer one, µm: the study's converged size.
pub const DEFAULT_CONTACT_SIZE_UM: f64 = 0.25;

/// Below this many face nodes in contact the slide increment is at most half an element.
pub const FEW_NODES: f64 = 32.0;

/// Most face columns the automatic size puts on the transient's uniform face (its cost grows
/// like columns × steps; past this the steady state is the procedure to use).
pub const MAX_UNIFORM_COLUMNS: f64 = 4096.0;

/// Above this factor on the default's face columns × slide steps, the automatic refinement of
/// a transient warns and points to the steady state.
pub const COSTLY_REFINEMENT: f64 = 4.0;

/// What the automatic choice aims at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Targets {
    /// Face elements across the narrowest contact patch.
    pub elements_per_contact: f64,
    /// Slide steps across it (transient).
    pub steps_per_contact: f64,
    /// Largest face element, µm (before the λ_min/8 cap).
    pub largest_contact_size_um: f64,
    /// The largest slide increment is λ_min over this.
    pub steps_per_wavelength: f64,
    /// Half-element steps on a contact of fewer than [`FEW_NODES`] nodes.
    pub cogging_cap: bool,
}

impl Targets {
    /// The targets of `procedure` without a preset: the transient 12 elements and 12 steps
    /// across the narrowest patch (A at −35 °C: µ_force 0.0351 in 14 steps against 0.0353 in
    /// 28, the spectral estimate 0.0354; docs/paper-study.md, "Slide increment and narrow
    /// contacts"); the steady state, whose graded face makes fine columns cheap, 24 elements
    /// (B at −50 °C: 14 elements 1.3 % from the finest rung of its ladder, 27 within 0.4 %;
    /// docs/steady-state.md).
    pub fn of(procedure: Procedure) -> Self {
        Self::with_preset(procedure, None)
    }

    /// The targets of `procedure` under `preset` (`crate::preset`: `Fast` 6 elements and 5
    /// steps across the contact).
    pub fn with_preset(procedure: Procedure, preset: Option<crate::preset::Preset>) -> Self {
        let transient = crate::preset::transient_targets(preset);
        match procedure {
            Procedure::Transient => transient,
            Procedure::SteadyState => Self {
                elements_per_contact: 2.0 * transient.elements_per_contact,
                ..transient
            },
        }
    }

    /// The targets of `scene`.
    pub fn of_scene(scene: &Scene) -> Self {
        Self::with_preset(scene.procedure(), scene.preset)
    }
}

/// Where a resolution setting came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Source {
    /// Given in the scene (or by `--set`).
    Scene,
    /// Chosen from the spectral estimate's contact.
    Automatic,
}

/// The resolution a run used and why (`summary.json`: `resolution`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Resolution {
    /// Face element size, µm.
    pub contact_size_um: f64,
    /// Where it came from.
    pub contact_size: Source,
    /// Slide increment asked for before it is snapped to the face elements, µm (transient
    /// runs that slide; `null` otherwise).
    pub slide_increment_um: Option<f64>,
    /// Where it came from (`null` where there is none).
    pub slide_increment: Option<Source>,
    /// Width of the spectral estimate's narrowest contact patch, µm (`null` when it was not
    /// needed or not available).
    pub narrowest_patch_um: Option<f64>,
    /// Contact patches of the spectral estimate.
    pub spectral_patches: usize,
    /// The choice in words.
    pub reason: String,
    /// The Prony terms folded outside the run's band (`crate::preset::band_material`; `null`
    /// without a preset that folds).
    pub prony_band: Option<crate::preset::BandChoice>,
    /// The spectral patches (µm, `[left, right]`) and the grid they were found on, for the
    /// steady state's face placement.
    #[serde(skip)]
    pub patches: Option<(usize, Vec<[f64; 2]>)>,
}

/// Fewer face elements than this across the narrowest contact patch put the contact on one or
/// two nodes: its µ is not resolved, and a transient's contact set chatters (B at −50 °C on a
/// 1 µm face, 0.27 µm of contact: the slide gave up after 404 cut-backs).
pub const FEWEST_ELEMENTS_ACROSS: f64 = 2.0;

impl Resolution {
    /// What to do when a given face element leaves fewer than [`FEWEST_ELEMENTS_ACROSS`]
    /// elements across the spectral estimate's narrowest patch (`None` otherwise, and for an
    /// automatic size).
    pub fn under_resolved(&self) -> Option<String> {
        let w = self.narrowest_patch_um?;
        let across = w / self.contact_size_um;
        (self.contact_size == Source::Scene && across < FEWEST_ELEMENTS_ACROSS).then(|| {
            format!(
                "mesh.contact_size_um = {:.4} µm puts {across:.2} face elements across the narrowest contact \
                 patch ({w:.4} µm of the spectral estimate): the contact sits on one or two nodes; leave the key \
                 out for the automatic size, give one below {:.4} µm, or use procedure: SteadyState",
                self.contact_size_um,
                w / FEWEST_ELEMENTS_ACROSS
            )
        })
    }

    /// The scene with the chosen values written in, so that everything downstream reads them.
    pub fn applied_to(&self, mut scene: Scene) -> Scene {
        scene.mesh.contact_size_um = Some(self.contact_size_um);
        if let Some(ds) = self.slide_increment_um {
            scene.loading.slide_increment_um = Some(ds);
        }
        scene
    }
}

/// The largest face element size `surface` admits without a preset, µm: the default, at
/// most λ_min/8.
pub fn largest_contact_size(surface: &dyn RoughSurface) -> f64 {
    largest_size(surface, DEFAULT_CONTACT_SIZE_UM)
}

/// `largest` µm, at most λ_min/8 of `surface`.
fn largest_size(surface: &dyn RoughSurface, largest: f64) -> f64 {
    largest.min(surface.shortest_wavelength() / MIN_ELEMENTS_PER_WAVELENGTH)
}

/// The face element size for contact patches `patches` (µm) under `targets`: `w/N_e` for
/// the narrowest patch `w`, at most [`largest_contact_size`] (and the scene's coarse size),
/// at least what [`MAX_UNIFORM_COLUMNS`] allows on the transient's uniform face; with the
/// size, whether that floor held it back.
pub fn contact_size_for(scene: &Scene, surface: &dyn RoughSurface, patches: &[[f64; 2]]) -> (f64, bool) {
    let targets = Targets::of_scene(scene);
    let mut largest = largest_size(surface, targets.largest_contact_size_um);
    if let Some(c) = scene.mesh.coarse_size_um {
        largest = largest.min(c);
    }
    let Some(w) = narrowest(patches) else {
        return (largest, false);
    };
    let wanted = (w / targets.elements_per_contact).min(largest);
    let floor = match scene.procedure() {
        Procedure::Transient => surface.period() / MAX_UNIFORM_COLUMNS,
        Procedure::SteadyState => 0.0,
    };
    if wanted < floor {
        (floor.min(largest), true)
    } else {
        (wanted, false)
    }
}

/// The width of the narrowest of `patches`, µm.
fn narrowest(patches: &[[f64; 2]]) -> Option<f64> {
    patches
        .iter()
        .map(|p| p[1] - p[0])
        .filter(|w| *w > 0.0)
        .min_by(f64::total_cmp)
}

/// The slide increment asked for (µm, before snapping) on a face of `h` µm with narrowest
/// patch `w` µm (none: the contact asks for nothing finer than λ_min/50).
///
/// The crossing is aimed at [`WIDTH_MARGIN`] × the target steps, and the increment is
/// snapped down (to `h/m` or a whole number of elements, never up), so that the run's own
/// count, over the finite-element contact, meets the target it warns below.
pub fn slide_increment_for(surface: &dyn RoughSurface, h: f64, w: Option<f64>, targets: Targets) -> f64 {
    let mut ds = surface.shortest_wavelength() / targets.steps_per_wavelength;
    if let Some(w) = w {
        ds = ds.min(w / (WIDTH_MARGIN * targets.steps_per_contact));
        if targets.cogging_cap && w / h < FEW_NODES {
            ds = ds.min(0.5 * h);
        }
    }
    if ds >= h {
        (ds / h + 1e-9).floor() * h
    } else {
        h / (h / ds - 1e-9).ceil()
    }
}

/// How much wider the spectral (small-strain) contact may be than the finite-element one: the
/// margin on the automatic increment (A at −35 °C: the transient's contact 7.0 µm, the
/// spectral estimate's 7.49 µm; docs/paper-study.md, "Slide increment and narrow contacts").
pub const WIDTH_MARGIN: f64 = 1.1;

/// The resolution of `scene` on `surface` (see the module docs): what the scene gives, the
/// rest from the spectral estimate's contact.
pub fn choose(scene: &Scene, linear: &LinearViscoelastic, surface: &dyn RoughSurface) -> Resolution {
    let sliding = scene.loading.speed_mm_s > 0.0;
    let transient = scene.procedure() == Procedure::Transient;
    let given_h = scene.mesh.contact_size_um;
    let given_ds = scene.loading.slide_increment_um;
    let wants_ds = sliding && transient;
    let needs_estimate = sliding && (given_h.is_none() || (wants_ds && given_ds.is_none()));
    // A transient given both still checks its face against the contact (`under_resolved`).
    let checks_estimate = wants_ds && given_h.is_some();
    let mut notes = Vec::new();
    let mut patches = None;
    if needs_estimate || checks_estimate {
        match spectral_patches(scene, linear, surface) {
            Ok(p) => patches = Some(p),
            Err(e) if !needs_estimate => tracing::debug!("the spectral estimate for the resolution check failed: {e}"),
            Err(e) => {
                tracing::warn!("automatic resolution: the spectral estimate failed ({e}); using the defaults");
                notes.push(format!("the spectral estimate failed ({e}), so the defaults"));
            }
        }
    }
    let list = patches
        .as_ref()
        .map_or(&[][..], |(_, p): &(usize, Vec<[f64; 2]>)| p.as_slice());
    let w = narrowest(list);
    let (h, source_h) = match given_h {
        Some(h) => (h, Source::Scene),
        None => {
            let (h, floored) = contact_size_for(scene, surface, list);
            if floored {
                tracing::warn!(
                    "automatic resolution: the narrowest contact patch ({:.4} µm) would need more than {MAX_UNIFORM_COLUMNS} \
                     face columns on the transient's uniform face; using {h:.4} µm, which under-resolves it: \
                     procedure: SteadyState refines only at the contact",
                    w.unwrap_or(0.0)
                );
                notes.push(format!("held at {MAX_UNIFORM_COLUMNS} face columns"));
            }
            (h, Source::Automatic)
        }
    };
    let targets = Targets::of_scene(scene);
    let (ds, source_ds) = match (wants_ds, given_ds) {
        (false, _) => (None, None),
        (true, Some(ds)) => (Some(ds), Some(Source::Scene)),
        (true, None) => (
            Some(slide_increment_for(surface, h, w, targets)),
            Some(Source::Automatic),
        ),
    };
    if transient && source_h == Source::Automatic {
        let cost = (largest_contact_size(surface) / h) * ds.map_or(1.0, |ds| surface.shortest_wavelength() / 50.0 / ds);
        if cost > COSTLY_REFINEMENT {
            tracing::warn!(
                "automatic resolution: resolving the {:.4} µm contact makes this transient {cost:.0}× the default's face \
                 columns × slide steps; procedure: SteadyState resolves it at a fraction of that (its face is fine only \
                 at the contact)",
                w.unwrap_or(0.0)
            );
        }
    }
    let reason = describe(
        scene,
        surface,
        w,
        list.len(),
        (h, source_h),
        ds.zip(source_ds),
        targets,
        &notes,
    );
    Resolution {
        contact_size_um: h,
        contact_size: source_h,
        slide_increment_um: ds,
        slide_increment: source_ds,
        narrowest_patch_um: w,
        spectral_patches: list.len(),
        reason,
        prony_band: None,
        patches,
    }
}

/// The spectral estimate's patches of `scene` and the grid they were found on: the grid of
/// the default element size (4 096 points or more), whatever the scene gives, so that an
/// oversized mesh is refused at its build and not after a huge spectral solve.
fn spectral_patches(
    scene: &Scene,
    linear: &LinearViscoelastic,
    surface: &dyn RoughSurface,
) -> Result<(usize, Vec<[f64; 2]>), crate::error::AppError> {
    let mut coarse = scene.clone();
    coarse.mesh.contact_size_um = Some(largest_contact_size(surface));
    let points = face::patch_grid(&coarse, surface);
    face::spectral_patches(&coarse, linear, surface).map(|p| (points, p))
}

/// The choice in words, for the `accuracy` line and `summary.json`.
#[allow(clippy::too_many_arguments)]
fn describe(
    scene: &Scene,
    surface: &dyn RoughSurface,
    w: Option<f64>,
    patches: usize,
    (h, source_h): (f64, Source),
    ds: Option<(f64, Source)>,
    targets: Targets,
    notes: &[String],
) -> String {
    let mut parts = Vec::new();
    let whence = |s: Source| match s {
        Source::Scene => "as given",
        Source::Automatic => "automatic",
    };
    parts.push(format!("face element {h:.4} µm ({})", whence(source_h)));
    if let Some((ds, s)) = ds {
        parts.push(format!("slide increment {ds:.4} µm ({})", whence(s)));
    }
    let mut text = parts.join(", ");
    match w {
        Some(w) => {
            text.push_str(&format!(
                "; narrowest spectral contact patch {w:.4} µm of {patches}: {:.1} elements across it (target {})",
                w / h,
                targets.elements_per_contact
            ));
            if let Some((ds, _)) = ds {
                text.push_str(&format!(
                    ", crossed in {:.1} steps (target {}, λ_min/{} = {:.4} µm)",
                    w / ds,
                    targets.steps_per_contact,
                    targets.steps_per_wavelength,
                    surface.shortest_wavelength() / targets.steps_per_wavelength
                ));
            }
        }
        None if scene.loading.speed_mm_s <= 0.0 => text.push_str("; indentation only: the defaults"),
        None if source_h == Source::Scene && ds.is_none_or(|(_, s)| s == Source::Scene) => {}
        None => text.push_str("; no narrow contact patch (full contact or none found): the defaults"),
    }
    for n in notes {
        text.push_str("; ");
        text.push_str(n);
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use surface::SurfaceSpec;

    fn scene(procedure: Procedure) -> Scene {
        let mut s = Scene::default_scene(&[]).expect("default scene");
        s.procedure = Some(procedure);
        s.mesh.contact_size_um = None;
        s.loading.slide_increment_um = None;
        s
    }

    fn sine(wavelength_um: f64) -> Box<dyn RoughSurface> {
        SurfaceSpec::Sine {
            wavelength_um,
            amplitude_um: 1.0,
        }
        .build_in(None)
        .expect("surface")
    }

    /// A wide contact keeps the defaults; a narrow one gets 12 elements and 12 steps across it
    /// in the transient (24 elements in the steady state), half-element steps while it holds
    /// few nodes.
    #[test]
    fn the_narrowest_patch_sets_element_and_increment() {
        let a = sine(100.0);
        let t = scene(Procedure::Transient);
        assert_eq!(contact_size_for(&t, a.as_ref(), &[[-18.0, 18.0]]), (0.25, false));
        let ds = slide_increment_for(a.as_ref(), 0.25, Some(36.0), Targets::of(Procedure::Transient));
        assert!((ds - 2.0).abs() < 1e-12, "λ/50 crosses 36 µm in 18 steps: {ds}");
        // 20 µm: 20/(1.1 · 12) = 1.52 µm, snapped down to six elements.
        let ds = slide_increment_for(a.as_ref(), 0.25, Some(20.0), Targets::of(Procedure::Transient));
        assert!((ds - 1.5).abs() < 1e-12, "{ds}");
        // A 3.7 µm contact (A at −50 °C): 0.25 µm holds 14.8 nodes, fewer than 32, so half
        // elements rather than 3.7/12 = 0.31 µm.
        let ds = slide_increment_for(a.as_ref(), 0.25, Some(3.7), Targets::of(Procedure::Transient));
        assert!((ds - 0.125).abs() < 1e-12, "{ds}");
        // A 0.27 µm contact on B's 11.11 µm cell (B at −50 °C).
        let b = sine(11.11);
        let (h, floored) = contact_size_for(&t, b.as_ref(), &[[5.0, 5.27], [8.0, 9.0]]);
        assert!(!floored && (h - 0.0225).abs() < 1e-12, "{h}");
        let ds = slide_increment_for(b.as_ref(), h, Some(0.27), Targets::of(Procedure::Transient));
        assert!((ds - h / 2.0).abs() < 1e-12, "12 nodes across: half elements, {ds}");
        // On a given 1 µm face a 6 µm contact: 6/13.2 = 0.45 µm, snapped down to h/3.
        let ds = slide_increment_for(a.as_ref(), 1.0, Some(6.0), Targets::of(Procedure::Transient));
        assert!((ds - 1.0 / 3.0).abs() < 1e-12, "{ds}");
        let (h, _) = contact_size_for(&scene(Procedure::SteadyState), b.as_ref(), &[[5.0, 5.27]]);
        assert!((h - 0.27 / 24.0).abs() < 1e-12, "{h}");
    }

    /// The automatic size never breaks the scene's own limits: λ_min/8, the steady state's
    /// coarse size, and the transient's column cap (warned as floored).
    #[test]
    fn the_automatic_size_keeps_within_the_limits() {
        let t = scene(Procedure::Transient);
        let fine = sine(1.6);
        assert_eq!(contact_size_for(&t, fine.as_ref(), &[]).0, 0.2, "λ/8");
        let a = sine(100.0);
        let (h, floored) = contact_size_for(&t, a.as_ref(), &[[0.0, 0.01]]);
        assert!(floored && (h - 100.0 / MAX_UNIFORM_COLUMNS).abs() < 1e-12, "{h}");
        let mut s = scene(Procedure::SteadyState);
        s.mesh.coarse_size_um = Some(0.1);
        assert_eq!(contact_size_for(&s, a.as_ref(), &[[-18.0, 18.0]]).0, 0.1);
    }

    /// Given values are kept (a given face still checked against the contact), and the automatic
    /// ones are written into the scene run.
    #[test]
    fn given_values_are_kept_and_choices_applied() {
        let mut s = scene(Procedure::Transient);
        s.mesh.contact_size_um = Some(0.5);
        s.loading.slide_increment_um = Some(1.0);
        let linear = s.material.linear_viscoelastic(None).expect("material");
        let surface = s.surface.build_in(None).expect("surface");
        let r = choose(&s, &linear, surface.as_ref());
        assert_eq!(
            (r.contact_size, r.slide_increment),
            (Source::Scene, Some(Source::Scene))
        );
        assert_eq!((r.contact_size_um, r.slide_increment_um), (0.5, Some(1.0)));
        let w = r
            .narrowest_patch_um
            .expect("the given face is checked against the contact");
        assert_eq!(r.under_resolved(), None, "{} elements across", w / 0.5);
        // A face coarser than half the patch warns, naming the key and the way out.
        s.mesh.contact_size_um = Some(0.6 * w);
        let coarse = choose(&s, &linear, surface.as_ref());
        let hint = coarse.under_resolved().expect("1.7 elements across warn");
        assert!(
            hint.contains("mesh.contact_size_um")
                && hint.contains("1.67 face elements")
                && hint.contains("SteadyState"),
            "{hint}"
        );
        s.mesh.contact_size_um = Some(0.49 * w);
        assert_eq!(
            choose(&s, &linear, surface.as_ref()).under_resolved(),
            None,
            "2.04 across"
        );
        let s = scene(Procedure::Transient);
        let r = choose(&s, &linear, surface.as_ref());
        assert_eq!(r.contact_size, Source::Automatic);
        let w = r.narrowest_patch_um.expect("a patch");
        assert!(w > 20.0 && w < 50.0, "the default scene's contact, {w}");
        let applied = r.applied_to(s);
        assert_eq!(applied.mesh.contact_size_um, Some(0.25));
        let ds = applied.loading.slide_increment_um.expect("an increment");
        assert!((ds - 2.0).abs() < 1e-9, "{ds}");
        assert!(
            r.reason.contains("automatic") && r.reason.contains("narrowest"),
            "{}",
            r.reason
        );
    }
}
