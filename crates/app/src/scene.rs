//! The scene file: a typed tree, one struct per concern, every field but `surface` and
//! `material` with a documented default, unknown keys rejected.
//!
//! ```text
//! Scene(
//!     surface: Sine(wavelength_um: 100.0, amplitude_um: 4.0),
//!     material: NeoHooke(c10_mpa: 1.5, bulk_mpa: 3000.0),
//!     temperature_c: 25.0,
//!     block: (height_um: 500.0),
//!     mesh: (contact_size_um: 0.25),
//!     contact: Penalty(factor: 10.0),
//!     loading: (pressure_mpa: 1.0, speed_mm_s: 0.0),
//! )
//! ```

use std::path::Path;

use contact::ContactSpec;
use material::spec::MaterialSpec;
use serde::{Deserialize, Serialize};
use surface::SurfaceSpec;

use crate::error::AppError;
use crate::overrides::Document;
pub use crate::preset::Preset;

/// The built-in default scene of `hysfric run` (surface A of the reference study).
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/default.ron");

/// A complete scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The accuracy the scene aims at: `Fast` or `Accurate` (`crate::preset`), filling the
    /// keys it sets that the scene leaves out. Absent: the plain defaults.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<Preset>,
    /// The rigid counter-surface.
    pub surface: SurfaceSpec,
    /// The rubber.
    pub material: MaterialSpec,
    /// Temperature, °C (default 25; used by temperature-dependent materials).
    #[serde(default = "default_temperature")]
    pub temperature_c: f64,
    /// The rubber block.
    #[serde(default)]
    pub block: Block,
    /// The mesh.
    #[serde(default)]
    pub mesh: Mesh,
    /// The contact law (default `Penalty(factor: 10.0)`).
    #[serde(default)]
    pub contact: ContactSpec,
    /// Load and speed.
    #[serde(default)]
    pub loading: Loading,
    /// Linear solver and element technology.
    #[serde(default)]
    pub numerics: Numerics,
    /// Which estimator runs the scene: `FiniteElement` (default) or `Spectral(points: 4096)`.
    #[serde(default)]
    pub estimator: EstimatorSpec,
    /// How the finite-element cell slides: `Transient` (default: indentation, acceleration,
    /// periods until steady, the reference study's protocol) or `SteadyState` (the periodic
    /// steady state in the surface frame, one Newton–Krylov solve). Only with
    /// `estimator: FiniteElement`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub procedure: Option<Procedure>,
    /// What a run keeps besides its results (not part of the scene hash).
    #[serde(default)]
    pub output: OutputSettings,
    /// Directory that relative paths in the scene (material files) are taken from.
    #[serde(skip)]
    pub base_dir: Option<std::path::PathBuf>,
}

fn default_temperature() -> f64 {
    25.0
}

/// The rubber block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Block {
    /// Height of the block, µm (default 500, as in the study).
    pub height_um: f64,
}

impl Default for Block {
    fn default() -> Self {
        Self { height_um: 500.0 }
    }
}

/// What a run keeps besides its results; these keys do not change the computation, so they
/// are left out of the scene hash.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSettings {
    /// Transient runs: write `checkpoint.bin` every this many sliding steps, to resume from
    /// after a kill (default 100; 0: only when interrupted by Ctrl-C or SIGTERM).
    pub checkpoint_every: usize,
    /// Write ParaView files (`run.pvd`, `vtk/*.vtu`) of the end of the indentation and the
    /// last step (default true).
    pub vtk: bool,
    /// Also write them every this many sliding steps (default 0: only those two).
    pub vtk_every: usize,
}

impl Default for OutputSettings {
    fn default() -> Self {
        Self {
            checkpoint_every: 100,
            vtk: true,
            vtk_every: 0,
        }
    }
}

/// The mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Mesh {
    /// Element size along the contact face, µm. Absent: automatic (`crate::resolution`): the
    /// study's converged 0.25 µm, refined to put [`crate::resolution::Targets`]' elements
    /// across the narrowest contact patch of the small-strain spectral estimate. A value given
    /// is used as is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_size_um: Option<f64>,
    /// Layers of equal elements before the element width doubles with depth. Absent: 8 under
    /// `procedure: SteadyState`, whose branches are carried along the element rows and whose
    /// µ_force the depth grading moves by 0.6–1.7 % from 4 to 8 layers in the cold cells and by
    /// 0.12–0.47 % from 8 to 16; 4 in the transient, whose µ_force it moves by 1e−5
    /// (docs/steady-state.md, "The depth grading in the ladders").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layers_per_level: Option<usize>,
    /// Fewest element columns deep in the block (default 16).
    pub min_columns: usize,
    /// Largest element aspect ratio in the upper block (default 4).
    pub max_aspect: f64,
    /// Growth of layer heights in the upper block (default 1.1).
    pub growth: f64,
    /// `procedure: SteadyState` only: the face element size away from the contact patches,
    /// µm. The face is fine (`contact_size_um`) over each patch, placed from the spectral
    /// estimate and re-placed once from the FE contact, and grows by 1.25 per element to this
    /// size between patches. Default: a sixteenth of the shortest wavelength, at most a 32nd of
    /// the period; `contact_size_um` itself gives a uniform face.
    pub coarse_size_um: Option<f64>,
    /// `procedure: SteadyState` only: the x ranges `(left, right)` (µm, in the cell) to
    /// refine the face over, instead of the spectral estimate's patches (and no re-placement
    /// from the FE contact). A sweep over temperatures or speeds writes the union of its
    /// points' patches here, so that every point has one mesh and can start from its
    /// neighbour. Default: placed from the spectral estimate. (Left out of the resolved scene
    /// when absent, so that the scene hashes of earlier studies stay.)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face_patches_um: Option<Vec<(f64, f64)>>,
}

/// Layers a level of the steady state's mesh when the scene gives none.
pub const STEADY_LAYERS_PER_LEVEL: usize = 8;
/// Layers a level of the transient's mesh when the scene gives none.
pub const TRANSIENT_LAYERS_PER_LEVEL: usize = 4;

impl Mesh {
    /// The layers of equal elements a level: the scene's, else the procedure's default
    /// ([`STEADY_LAYERS_PER_LEVEL`], [`TRANSIENT_LAYERS_PER_LEVEL`]).
    pub fn layers_per_level(&self, steady: bool) -> usize {
        self.layers_per_level.unwrap_or(if steady {
            STEADY_LAYERS_PER_LEVEL
        } else {
            TRANSIENT_LAYERS_PER_LEVEL
        })
    }

    /// The face element size, µm: the scene's, or the automatic choice once
    /// [`crate::resolution`] has filled it in, else the default
    /// [`crate::resolution::DEFAULT_CONTACT_SIZE_UM`].
    pub fn contact_size(&self) -> f64 {
        self.contact_size_um
            .unwrap_or(crate::resolution::DEFAULT_CONTACT_SIZE_UM)
    }
}

impl Default for Mesh {
    fn default() -> Self {
        Self {
            contact_size_um: None,
            layers_per_level: None,
            min_columns: 16,
            max_aspect: 4.0,
            growth: 1.1,
            coarse_size_um: None,
            face_patches_um: None,
        }
    }
}

/// Load and speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Loading {
    /// Mean contact pressure p̄ on the top, MPa (default 1, as in the study).
    pub pressure_mpa: f64,
    /// Sliding speed, mm/s (default 0: indentation only).
    pub speed_mm_s: f64,
    /// Duration of the indentation, s (default 0.2, as in the study; matters for
    /// viscoelastic rubber).
    pub indentation_time_s: f64,
    /// Duration of the linear speed ramp to `speed_mm_s`, s. Default: the study's 0.2 s, but
    /// sliding at most one surface period (`min(0.2, 2λ/v)`); a value given is used as is
    /// (the study's full 0.2 s lets the memory of the indentation fade before the constant
    /// speed, see docs/paper-study.md, "The protocol's memory").
    pub acceleration_time_s: Option<f64>,
    /// Surface displacement per step, µm. Absent: automatic (`crate::resolution`): the
    /// shortest wavelength / 50 (the convergence study in docs/paper-study.md), refined so that
    /// the rubber crosses the narrowest contact patch of the spectral estimate in
    /// [`crate::output::MIN_STEPS_PER_CONTACT`] steps.
    pub slide_increment_um: Option<f64>,
    /// Most periods of constant-speed sliding (default 6).
    pub max_periods: usize,
    /// Fewest periods of constant-speed sliding before the run may stop as steady (default 2,
    /// at least 2: the steady test compares the last two periods).
    pub min_periods: usize,
    /// Steady-state tolerance: sliding is steady once the per-period µ_force changes by less
    /// than this fraction between two periods (default 0.005; in (0, 1)).
    pub steady_tolerance: f64,
}

impl Default for Loading {
    fn default() -> Self {
        Self {
            pressure_mpa: 1.0,
            speed_mm_s: 0.0,
            indentation_time_s: 0.2,
            acceleration_time_s: None,
            slide_increment_um: None,
            max_periods: 6,
            min_periods: 2,
            steady_tolerance: 0.005,
        }
    }
}

/// Linear solver backend.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub enum SolverSpec {
    /// faer supernodal sparse LDLᵀ (default; under a Coulomb interface, GMRES preconditioned by
    /// the LDLᵀ of the tangent's symmetric part).
    #[default]
    FaerLdlt,
    /// faer sparse LU, whatever the tangent (what a Coulomb interface selected until
    /// `FaerLdlt` took it on with GMRES; 5.5–13× the LDLᵀ's factorisation time and 1.4–5× its memory on a symmetric tangent, docs/speed.md
    /// "Scale").
    FaerLu,
    /// Jacobi-preconditioned CG on sprs matrices (slow on near-incompressible rubber).
    SprsPcg {
        /// Relative residual tolerance.
        tolerance: f64,
        /// Iteration cap.
        max_iterations: usize,
    },
}

/// Element formulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ElementSpec {
    /// Q4 with mean dilatation (Q1P0), locking-free (default).
    #[default]
    MeanDilatation,
    /// Plain displacement Q4 (locks for near-incompressible rubber; for comparison only).
    Displacement,
}

/// The estimator a scene runs with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub enum EstimatorSpec {
    /// The finite-element cell (default).
    #[default]
    FiniteElement,
    /// The small-strain spectral (boundary-element) steady-sliding solver on a half-plane.
    Spectral {
        /// Grid points over the period.
        points: usize,
    },
}

/// The sliding procedure of the finite-element cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Procedure {
    /// Indentation, acceleration and sliding periods until steady (the study's protocol).
    #[default]
    Transient,
    /// The periodic steady state in the frame of the surface (`fe_core::procedures::steady`).
    SteadyState,
}

impl Scene {
    /// The procedure the scene runs (`Transient` when the key is absent).
    pub fn procedure(&self) -> Procedure {
        self.procedure.unwrap_or_default()
    }
}

/// Newton line search (see `fe_core::newton`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum LineSearchSpec {
    /// Armijo decrease of the total potential (default).
    #[default]
    Energy,
    /// Decrease of the residual norm.
    Residual,
    /// Full Newton steps.
    None,
}

/// Numerical settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Linear solver (default `FaerLdlt`).
    pub solver: SolverSpec,
    /// Element (default `MeanDilatation`).
    pub element: ElementSpec,
    /// Newton residual tolerance relative to the total load (default 1e-7).
    pub relative_tolerance: f64,
    /// Newton iteration cap per increment (default 25).
    pub max_iterations: usize,
    /// Newton line search: `Energy` (default: the total potential must decrease),
    /// `Residual` (the residual norm must decrease) or `None` (full steps).
    pub line_search: LineSearchSpec,
    /// Transient sliding: fold the Prony terms whose relaxation time at the scene's
    /// temperature lies more than this factor below the slide's time step into the relaxed
    /// modulus, and those more than this factor above the run's duration into the glassy one
    /// (`material::band`; the fold changes the response by about the folded fractions over the
    /// margin). `0` keeps every term. Default: the preset's (`Accurate` 1000, `Fast` 100;
    /// without a preset 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prony_band_margin: Option<f64>,
    /// Transient sliding: Newton's increment test of a step, the error it leaves as a
    /// fraction of the face element, in (0, 1) (the indentation keeps 1e-7). Default: the
    /// preset's (`Fast` 1e-3; otherwise 1e-5; `preset::sliding_increment_tolerance`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sliding_increment_tolerance: Option<f64>,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            solver: SolverSpec::FaerLdlt,
            element: ElementSpec::MeanDilatation,
            relative_tolerance: 1e-7,
            max_iterations: 25,
            line_search: LineSearchSpec::Energy,
            prony_band_margin: None,
            sliding_increment_tolerance: None,
        }
    }
}

impl Scene {
    /// Parses RON text; `origin` names the source in error messages. A preset fills the keys
    /// it sets that the text leaves out (relative paths from the working directory).
    pub fn from_ron(text: &str, origin: &str) -> Result<Self, AppError> {
        Self::from_ron_with_overrides(text, origin, &[])
    }

    /// Parses RON text after applying `--set key.path=value` overrides.
    pub fn from_ron_with_overrides(text: &str, origin: &str, overrides: &[String]) -> Result<Self, AppError> {
        Self::parse(text, origin, overrides, None)
    }

    /// Parses RON text after `overrides`, with relative paths from `base_dir`, and fills the
    /// preset's keys that neither the text nor the overrides give.
    fn parse(text: &str, origin: &str, overrides: &[String], base_dir: Option<&Path>) -> Result<Self, AppError> {
        let syntax = |e: crate::overrides::SyntaxError| AppError::Scene {
            origin: origin.to_string(),
            line: e.line,
            column: e.column,
            message: e.message,
        };
        let (mut scene, doc) = if overrides.is_empty() {
            (Self::parse_plain(text, origin)?, None)
        } else {
            let mut doc = Document::parse(text).map_err(syntax)?;
            for o in overrides {
                doc.apply(o).map_err(AppError::Override)?;
            }
            let scene = Self::parse_plain(
                &doc.to_ron(),
                &format!("{origin} (after --set {})", overrides.join(" --set ")),
            )?;
            (scene, Some(doc))
        };
        scene.base_dir = base_dir.map(Path::to_path_buf);
        if scene.preset.is_some() {
            let doc = match doc {
                Some(d) => d,
                None => Document::parse(text).map_err(syntax)?,
            };
            crate::preset::fill(&mut scene, |path| doc.contains(path))?;
        }
        Ok(scene)
    }

    /// Parses RON text as it is (serde's defaults, no preset).
    fn parse_plain(text: &str, origin: &str) -> Result<Self, AppError> {
        material::spec::ron_options()
            .from_str(text)
            .map_err(|e| AppError::Scene {
                origin: origin.to_string(),
                line: e.span.start.line,
                column: e.span.start.col,
                message: e.code.to_string(),
            })
    }

    /// Reads a scene file.
    pub fn load(path: &Path, overrides: &[String]) -> Result<Self, AppError> {
        let text = fe_core::input_file::read_text(path).map_err(|source| AppError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string(), overrides, path.parent())
    }

    /// The built-in default scene.
    pub fn default_scene(overrides: &[String]) -> Result<Self, AppError> {
        Self::from_ron_with_overrides(DEFAULT_SCENE, "default scene", overrides)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_defaults_work() {
        let s = Scene::from_ron(
            "Scene(surface: Sine(wavelength_um: 100.0, amplitude_um: 4.0), material: Elastic(youngs_mpa: 10.0, poisson: 0.4995))",
            "t",
        )
        .unwrap();
        assert_eq!(s.block.height_um, 500.0);
        assert_eq!(s.mesh.contact_size_um, None, "automatic");
        assert_eq!(s.mesh.contact_size(), 0.25);
        assert_eq!(s.loading.pressure_mpa, 1.0);
        assert_eq!(s.temperature_c, 25.0);
        assert!(matches!(s.contact, ContactSpec::Penalty { .. }));
        let d = Scene::default_scene(&[]).unwrap();
        assert!(matches!(d.surface, SurfaceSpec::Sine { .. }));
        assert_eq!(d.loading.speed_mm_s, 10.0);
    }

    /// The default scene inlines the shipped 40-term joint fit; the two must not drift apart.
    #[test]
    fn default_scene_material_is_the_shipped_joint_fit() {
        let d = Scene::default_scene(&[]).unwrap();
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../materials/epdm_joint40.ron");
        let shipped = MaterialSpec::from_ron(&std::fs::read_to_string(path).unwrap(), path).unwrap();
        assert_eq!(d.material, shipped);
    }

    #[test]
    fn scene_handles_errors() {
        let e = Scene::from_ron(
            "Scene(surface: Sine(wavelength_um: 100.0, amplitude_um: 4.0), materal: 3)",
            "f.ron",
        )
        .unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("f.ron:1:"), "{msg}");
        assert!(msg.contains("materal"), "{msg}");
        let e = Scene::from_ron(
            "Scene(\n  surface: Sine(wavelength_um: 100.0 amplitude_um: 4.0),\n)",
            "g.ron",
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("g.ron:2:"), "{e}");
    }
}
