//! Scene → concrete adapters. The only place in hysfric that names them.

use fe_core::dofs::TopCondition;
use fe_core::element::Volumetric;
use fe_core::face_spacing::FaceSpacing;
use fe_core::indentation::IndentationSettings;
use fe_core::mesh::{CellMesh, MeshSettings};
use fe_core::model::CellParts;
use fe_core::newton::LineSearch;
use fe_core::sliding::{snapped_increment, SlidingSettings};
use fe_core::solvers::{FaerLdlt, FaerLu, SprsPcg, SymmetricPartGmres};
use fe_core::{Constitutive, LinearSolver, RoughSurface};
use material::linear_viscoelastic::LinearViscoelastic;
use postproc::friction::SemiAnalytical;

use crate::error::AppError;
use crate::scene::{ElementSpec, EstimatorSpec, LineSearchSpec, Procedure, Scene, SolverSpec};

/// Fewest elements per shortest wavelength accepted.
pub const MIN_ELEMENTS_PER_WAVELENGTH: f64 = 8.0;

/// Tallest block, in surface periods: the contact field decays like exp(−2πy/λ), so 100
/// periods (the study's B block is 45) are far past any effect on µ.
pub const MAX_BLOCK_PERIODS: f64 = 100.0;

/// Checks what serde cannot, for the finite-element cell: the loading ([`validate_loading`])
/// and the cell ([`validate_cell`]).
pub fn validate(scene: &Scene, surface: &dyn RoughSurface) -> Result<(), AppError> {
    validate_loading(scene)?;
    validate_cell(scene, surface)
}

/// The cell's mesh resolution and block height: at least [`MIN_ELEMENTS_PER_WAVELENGTH`]
/// elements over the shortest wavelength, a block taller than the surface's peak-to-valley
/// height (a warning below half the period: the rigid top then holds the contact field, which
/// decays like exp(−2πy/λ)).
pub fn validate_cell(scene: &Scene, surface: &dyn RoughSurface) -> Result<(), AppError> {
    // Absent, the size is automatic (`crate::resolution`), which keeps within these bounds.
    let given = scene.mesh.contact_size_um;
    let h = scene.mesh.contact_size();
    if !(h.is_finite() && h > 0.0) {
        return Err(AppError::Invalid(format!(
            "mesh.contact_size_um must be positive, got {h}"
        )));
    }
    let shortest = surface.shortest_wavelength();
    if given.is_some() && shortest / h < MIN_ELEMENTS_PER_WAVELENGTH {
        return Err(AppError::Invalid(format!(
            "mesh.contact_size_um = {h} µm gives {:.1} elements over the shortest wavelength {shortest:.4} µm; \
             at least {MIN_ELEMENTS_PER_WAVELENGTH} are needed: use mesh.contact_size_um ≤ {:.4}",
            shortest / h,
            shortest / MIN_ELEMENTS_PER_WAVELENGTH
        )));
    }
    if let Some(patches) = &scene.mesh.face_patches_um {
        let period = surface.period();
        if scene.procedure() != Procedure::SteadyState {
            return Err(AppError::Invalid(
                "mesh.face_patches_um places the steady state's fine face columns; remove it for the transient \
                 (its face is uniform)"
                    .into(),
            ));
        }
        if patches.len() > 10_000 {
            return Err(AppError::Invalid(format!(
                "mesh.face_patches_um has {} patches; at most 10000",
                patches.len()
            )));
        }
        if let Some((l, r)) = patches
            .iter()
            .find(|(l, r)| !(l.is_finite() && r.is_finite() && l < r && r - l <= period))
        {
            return Err(AppError::Invalid(format!(
                "mesh.face_patches_um: ({l}, {r}) is not a patch: give (left, right) in µm with left < right, \
                 at most the period {period} µm wide"
            )));
        }
    }
    if let Some(c) = scene.mesh.coarse_size_um {
        if scene.procedure() != Procedure::SteadyState {
            return Err(AppError::Invalid(
                "mesh.coarse_size_um grades the face about the contact patches, which only stay in place in \
                 procedure: SteadyState; remove it for the transient (its face is uniform)"
                    .into(),
            ));
        }
        if !(c.is_finite() && (c >= h || given.is_none())) {
            return Err(AppError::Invalid(format!(
                "mesh.coarse_size_um = {c} µm must be at least mesh.contact_size_um = {h} µm"
            )));
        }
        if shortest / c < MIN_ELEMENTS_PER_WAVELENGTH {
            return Err(AppError::Invalid(format!(
                "mesh.coarse_size_um = {c} µm gives {:.1} elements over the shortest wavelength {shortest:.4} µm; \
                 use mesh.coarse_size_um ≤ {:.4}",
                shortest / c,
                shortest / MIN_ELEMENTS_PER_WAVELENGTH
            )));
        }
    }
    let hb = scene.block.height_um;
    if !(hb.is_finite() && hb > 0.0) {
        return Err(AppError::Invalid(format!("block.height_um must be positive, got {hb}")));
    }
    if hb > MAX_BLOCK_PERIODS * surface.period() {
        return Err(AppError::Invalid(format!(
            "block.height_um = {hb} µm is more than {MAX_BLOCK_PERIODS} periods ({:.4} µm): the contact field decays \
             like exp(−2πy/λ) within a period or two, so the extra height only adds elements; use a block of at most \
             {:.4} µm",
            MAX_BLOCK_PERIODS * surface.period(),
            MAX_BLOCK_PERIODS * surface.period()
        )));
    }
    let relief = surface.peak_to_valley();
    if hb <= relief {
        return Err(AppError::Invalid(format!(
            "block.height_um = {hb} µm is not taller than the surface's peak-to-valley height {relief:.4} µm: \
             the asperities would press through the block; use block.height_um ≥ {:.4} (half the period)",
            0.5 * surface.period()
        )));
    }
    if hb < 0.5 * surface.period() {
        tracing::warn!(
            "block.height_um = {hb} µm is below half the period {:.4} µm: the rigid top holds the contact field \
             (it decays like exp(−2πy/λ)), so µ depends on the block",
            surface.period()
        );
    }
    Ok(())
}

/// The procedure key: only for the finite-element cell, and the steady state needs a speed.
fn validate_procedure(scene: &Scene) -> Result<(), AppError> {
    if let (Some(p), EstimatorSpec::Spectral { .. }) = (scene.procedure, scene.estimator) {
        return Err(AppError::Invalid(format!(
            "procedure: {p:?} applies to estimator: FiniteElement; the spectral estimator is already a steady \
             state: remove the procedure key"
        )));
    }
    if scene.procedure() == Procedure::SteadyState
        && scene.loading.speed_mm_s.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
    {
        return Err(AppError::Invalid(
            "procedure: SteadyState needs loading.speed_mm_s > 0 (an indentation is run with procedure: Transient)"
                .into(),
        ));
    }
    Ok(())
}

/// Checks the loading, time and numerics keys that every estimator uses.
pub fn validate_loading(scene: &Scene) -> Result<(), AppError> {
    validate_procedure(scene)?;
    let p = scene.loading.pressure_mpa;
    if !(p.is_finite() && p > 0.0) {
        return Err(AppError::Invalid(format!(
            "loading.pressure_mpa must be positive, got {p}"
        )));
    }
    let v = scene.loading.speed_mm_s;
    if !(v.is_finite() && v >= 0.0) {
        return Err(AppError::Invalid(format!(
            "loading.speed_mm_s must be zero or positive, got {v}"
        )));
    }
    if matches!(scene.numerics.solver, SolverSpec::SprsPcg { .. }) && scene.contact.interface_friction() > 0.0 {
        return Err(AppError::Invalid(
            "numerics.solver = SprsPcg (conjugate gradients) needs a symmetric tangent, and the Coulomb interface \
             (contact interface_friction > 0) makes it non-symmetric: use solver FaerLdlt (GMRES on the LDLᵀ of its symmetric part is then \
             chosen) or FaerLu"
                .into(),
        ));
    }
    if let Some(ds) = scene.loading.slide_increment_um {
        if !(ds.is_finite() && ds > 0.0) {
            return Err(AppError::Invalid(format!(
                "loading.slide_increment_um must be positive, got {ds}"
            )));
        }
    }
    if let Some(ta) = scene.loading.acceleration_time_s {
        if !(ta.is_finite() && ta >= 0.0) {
            return Err(AppError::Invalid(format!(
                "loading.acceleration_time_s must be zero or positive, got {ta}"
            )));
        }
    }
    if v > 0.0 && scene.loading.max_periods == 0 {
        return Err(AppError::Invalid("loading.max_periods must be at least 1".into()));
    }
    let t = scene.loading.indentation_time_s;
    if !(t.is_finite() && t > 0.0) {
        return Err(AppError::Invalid(format!(
            "loading.indentation_time_s must be positive, got {t}"
        )));
    }
    if !scene.temperature_c.is_finite() {
        return Err(AppError::Invalid("temperature_c must be a number".into()));
    }
    if !(scene.numerics.relative_tolerance > 0.0 && scene.numerics.relative_tolerance < 1.0) {
        return Err(AppError::Invalid(
            "numerics.relative_tolerance must lie in (0, 1)".into(),
        ));
    }
    if let Some(t) = scene.numerics.sliding_increment_tolerance {
        if !(t > 0.0 && t < 1.0) {
            return Err(AppError::Invalid(format!(
                "numerics.sliding_increment_tolerance must lie in (0, 1) (a fraction of the face element), got {t}"
            )));
        }
    }
    if let Some(m) = scene.numerics.prony_band_margin {
        if !(m == 0.0 || (m.is_finite() && m >= 1.0)) {
            return Err(AppError::Invalid(format!(
                "numerics.prony_band_margin must be 0 (keep every Prony term) or a factor of at least 1, got {m}"
            )));
        }
    }
    validate_steady_state(scene)
}

/// The steady-state test of the sliding: a tolerance in (0, 1) and at least two periods (the
/// test compares two whole periods).
fn validate_steady_state(scene: &Scene) -> Result<(), AppError> {
    let tol = scene.loading.steady_tolerance;
    if !(tol > 0.0 && tol < 1.0) {
        return Err(AppError::Invalid(format!(
            "loading.steady_tolerance must lie in (0, 1), got {tol}"
        )));
    }
    if scene.loading.min_periods < 2 {
        return Err(AppError::Invalid(format!(
            "loading.min_periods must be at least 2 (steady sliding compares two periods), got {}",
            scene.loading.min_periods
        )));
    }
    Ok(())
}

/// The indentation settings of a scene: its duration, the Newton tolerance, iteration cap and
/// line search; the increments and cut-backs keep fe-core's defaults.
pub fn indentation_settings(scene: &Scene) -> IndentationSettings {
    let mut settings = IndentationSettings {
        relative_tolerance: scene.numerics.relative_tolerance,
        duration_s: scene.loading.indentation_time_s,
        ..Default::default()
    };
    settings.newton.max_iterations = scene.numerics.max_iterations;
    settings.newton.line_search = match scene.numerics.line_search {
        LineSearchSpec::Energy => LineSearch::Energy,
        LineSearchSpec::Residual => LineSearch::Residual,
        LineSearchSpec::None => LineSearch::None,
    };
    settings
}

/// The sliding settings of a scene on `surface`, with face nodes `face_spacing_um` (µm) apart;
/// Newton as in [`indentation_settings`].
///
/// The slide increment is `loading.slide_increment_um`, by default λ_min/50 (docs/paper-study.md:
/// convergence study), snapped to a whole number of face elements or a whole fraction of one
/// ([`snapped_increment`]). The ramp (default `min(0.2 s, 2λ/v)`) is rounded so that it slides
/// a whole number of increments: the constant-speed steps then keep the surface's phase
/// relative to the face nodes that the increment cycles through.
pub fn sliding_settings(scene: &Scene, surface: &dyn RoughSurface, face_spacing_um: f64) -> SlidingSettings {
    let l = &scene.loading;
    let v = 1e3 * l.speed_mm_s; // µm/s
    let period = surface.period();
    let ds = snapped_increment(
        l.slide_increment_um.unwrap_or(surface.shortest_wavelength() / 50.0),
        face_spacing_um,
    );
    let ramp = l.acceleration_time_s.unwrap_or((2.0 * period / v).min(0.2));
    let acceleration_time = 2.0 * (0.5 * v * ramp / ds).round() * ds / v;
    let indentation = indentation_settings(scene);
    SlidingSettings {
        speed: v,
        acceleration_time,
        slide_increment: ds,
        max_periods: l.max_periods,
        min_periods: l.min_periods,
        steady_tolerance: l.steady_tolerance,
        relative_tolerance: indentation.relative_tolerance,
        relative_increment_tolerance: crate::preset::sliding_increment_tolerance(scene),
        newton: indentation.newton,
    }
}

/// The mesh settings of a scene for a surface period, with its face columns.
pub fn mesh_settings(scene: &Scene, period: f64, face: FaceSpacing) -> MeshSettings {
    let m = &scene.mesh;
    MeshSettings {
        width: period,
        height: scene.block.height_um,
        contact_size: m.contact_size(),
        layers_per_level: m.layers_per_level(scene.procedure() == crate::scene::Procedure::SteadyState),
        min_columns: m.min_columns,
        max_aspect: m.max_aspect,
        growth: m.growth,
        face,
    }
}

/// Ratio of neighbouring face columns in the steady state's graded face.
pub const FACE_GROWTH: f64 = 1.25;

/// The steady state's coarse face size, µm: `mesh.coarse_size_um`, or a sixteenth of the
/// shortest wavelength, at most a 32nd of the period (never below the contact size). Measured on
/// A+B at −50 °C (one 0.8 µm patch per 100 µm): coarse 0.1, 0.4 and 0.69 µm at contact size
/// 0.00625 µm give µ_force within 0.6 % of each other.
pub fn coarse_face_size(scene: &Scene, surface: &dyn RoughSurface) -> f64 {
    let h = scene.mesh.contact_size();
    scene.mesh.coarse_size_um.unwrap_or_else(|| {
        (surface.shortest_wavelength() / 16.0)
            .min(surface.period() / 32.0)
            .max(h)
    })
}

/// Refuses a mean pressure above the rubber's glassy plane-strain modulus `E*` (MPa): the
/// strains would exceed any the model is meant for (full contact of a sine needs
/// `p* = π E* A/λ`).
pub fn validate_pressure(scene: &Scene, glassy_plane_strain_mpa: f64) -> Result<(), AppError> {
    let p = scene.loading.pressure_mpa;
    if p > glassy_plane_strain_mpa {
        return Err(AppError::Invalid(format!(
            "loading.pressure_mpa = {p} MPa exceeds the rubber's glassy plane-strain modulus {glassy_plane_strain_mpa:.4e} MPa; \
             a rubber contact pressure is a small fraction of it"
        )));
    }
    Ok(())
}

/// The material law of a scene.
pub fn material(scene: &Scene) -> Result<Box<dyn Constitutive>, AppError> {
    Ok(scene.material.build(scene.temperature_c, scene.base_dir.as_deref())?)
}

/// The linear solver of a scene (a Coulomb interface makes the tangent non-symmetric: GMRES
/// on the LDLᵀ of its symmetric part, with faer's LU behind it).
pub fn solver(scene: &Scene) -> Box<dyn LinearSolver> {
    match scene.numerics.solver {
        SolverSpec::FaerLdlt if scene.contact.interface_friction() > 0.0 => Box::new(SymmetricPartGmres::default()),
        SolverSpec::FaerLdlt => Box::new(FaerLdlt::default()),
        SolverSpec::FaerLu => Box::new(FaerLu::default()),
        SolverSpec::SprsPcg {
            tolerance,
            max_iterations,
        } => Box::new(SprsPcg::new(tolerance, max_iterations)),
    }
}

/// The modulus the contact penalty is scaled with, MPa: the magnitude of the plane-strain
/// modulus at the frequency the scene loads the rubber at (v over the shortest wavelength when
/// sliding, else one over the indentation time). For a viscoelastic rubber this is far below
/// the glassy modulus; scaling the penalty with the glassy one would make it 10²–10⁴ times too
/// stiff for the rubbery response and spoil Newton's convergence.
pub fn penalty_modulus(
    scene: &Scene,
    lv: &LinearViscoelastic,
    law: &dyn Constitutive,
    surface: &dyn RoughSurface,
) -> Result<f64, AppError> {
    if lv.prony.is_empty() {
        return Ok(law.plane_strain_modulus());
    }
    let v = 1e3 * scene.loading.speed_mm_s;
    let f = if v > 0.0 {
        v / surface.shortest_wavelength()
    } else {
        1.0 / scene.loading.indentation_time_s
    };
    Ok(lv.plane_strain_modulus(f, scene.temperature_c)?.norm())
}

/// Everything the cell model needs, from a scene, its (already built) mesh, surface and law,
/// and the modulus the contact penalty is scaled with ([`penalty_modulus`]).
pub fn cell_parts(
    scene: &Scene,
    mesh: CellMesh,
    surface: Box<dyn RoughSurface>,
    law: Box<dyn Constitutive>,
    contact_modulus: f64,
) -> Result<CellParts, AppError> {
    let contact = scene.contact.build(contact_modulus, mesh.contact_size)?;
    let volumetric = match scene.numerics.element {
        ElementSpec::MeanDilatation => Volumetric::MeanDilatation,
        ElementSpec::Displacement => Volumetric::Full,
    };
    Ok(CellParts {
        mesh,
        law,
        contact: Some(contact),
        surface,
        volumetric,
        top: TopCondition::SharedVertical,
    })
}

/// The semi-analytical estimator (DESIGN.md §4) with the material's E' and tan δ at the
/// excitation `f = v/λ` of the cell period `period_um` (µm) at speed `speed_um_s` (µm/s);
/// returns `f` (Hz) with it.
pub fn semi_analytical(
    scene: &Scene,
    lv: &LinearViscoelastic,
    speed_um_s: f64,
    period_um: f64,
    temperature_c: f64,
) -> Result<(f64, SemiAnalytical), AppError> {
    let f = speed_um_s / period_um;
    let e = lv.tensile_modulus(f, temperature_c)?;
    Ok((
        f,
        SemiAnalytical {
            storage_mpa: e.storage,
            tan_delta: e.tan_delta(),
            pressure_mpa: scene.loading.pressure_mpa,
            wavelength_um: period_um,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        Scene::default_scene(&[]).unwrap()
    }

    #[test]
    fn sliding_settings_work() {
        let s = scene();
        let surface = s.surface.build_in(None).unwrap();
        let settings = sliding_settings(&s, surface.as_ref(), 1.0);
        assert_eq!(settings.min_periods, 2);
        assert_eq!(settings.steady_tolerance, 0.005);
        assert_eq!(settings.slide_increment, 2.0, "λ/50 of the 100 µm sine");
        assert_eq!(settings.newton, indentation_settings(&s).newton);
        assert_eq!(settings.relative_increment_tolerance, 1e-5);
        assert!(validate_steady_state(&s).is_ok());
        let fast = Scene::default_scene(&["preset=Fast".into()]).unwrap();
        let settings = sliding_settings(&fast, surface.as_ref(), 1.0);
        assert_eq!(settings.relative_increment_tolerance, 1e-3);
    }

    #[test]
    fn the_increment_tolerance_is_a_fraction_of_an_element() {
        for (t, ok) in [
            (1e-3, true),
            (0.0, false),
            (1.0, false),
            (-1e-5, false),
            (f64::NAN, false),
        ] {
            let mut s = scene();
            s.numerics.sliding_increment_tolerance = Some(t);
            let r = validate_loading(&s);
            assert_eq!(r.is_ok(), ok, "{t}: {r:?}");
            if let Err(e) = r {
                assert!(e.to_string().contains("sliding_increment_tolerance"), "{e}");
            }
        }
    }

    #[test]
    fn sliding_settings_handle_errors() {
        for (tol, min) in [(0.0, 2), (1.0, 2), (f64::NAN, 2), (0.01, 1)] {
            let mut s = scene();
            s.loading.steady_tolerance = tol;
            s.loading.min_periods = min;
            assert!(validate_steady_state(&s).is_err(), "{tol} {min}");
        }
    }
}
