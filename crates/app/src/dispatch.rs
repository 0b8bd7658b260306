//! The one place that chooses the estimator of a scene: the finite-element cell or the
//! spectral half-plane solver (`estimator: Spectral(..)`). `run`, `check` and `sweep` go
//! through here.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::AppError;
use crate::output::{human_summary, write_run, RunResult};
use crate::scene::{EstimatorSpec, Scene};
use crate::simulation::Simulation;
use crate::spectral_cmd::{self, SpectralSummary};

/// What running a scene gave.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// A finite-element run.
    FiniteElement(Box<RunResult>),
    /// A spectral steady-sliding solve.
    Spectral(SpectralSummary),
}

/// Runs `scene` with its estimator and writes the results into `dir` (`summary.json`,
/// `contact_pressure.csv`, and `history.csv` or `deformed_profile.csv`).
pub fn run_scene(scene: Scene, dir: &Path) -> Result<Outcome, AppError> {
    if let EstimatorSpec::Spectral { points } = scene.estimator {
        return Ok(Outcome::Spectral(spectral_cmd::run(&scene, points, dir)?));
    }
    let result = Simulation::new(scene)?.run()?;
    write_run(dir, &result)?;
    Ok(Outcome::FiniteElement(Box::new(result)))
}

impl Outcome {
    /// The lines `hysfric run` prints after writing into `dir`.
    pub fn report(&self, dir: &Path) -> String {
        let mut out = String::new();
        match self {
            Outcome::Spectral(r) => {
                let _ = writeln!(
                    out,
                    "spectral  µ = {:.5e}, contact fraction {:.4}, penetration {:.4} µm, max pressure {:.4} MPa ({} points, {} active-set iterations, {:.3} s)",
                    r.mu_spectral, r.contact_fraction, r.penetration_um, r.max_pressure_mpa, r.points, r.active_set_iterations, r.wall_s
                );
                let _ = writeln!(
                    out,
                    "written   {}/summary.json, contact_pressure.csv, deformed_profile.csv",
                    dir.display()
                );
            }
            Outcome::FiniteElement(result) => {
                out.push_str(&human_summary(result));
                let _ = writeln!(
                    out,
                    "written   {}/summary.json, {}/contact_pressure.csv",
                    dir.display(),
                    dir.display()
                );
            }
        }
        out
    }
}

/// What `hysfric check` prints: the model `scene` would build with its estimator (validating
/// the scene on the way).
pub fn describe_model(scene: &Scene) -> Result<String, AppError> {
    let mut out = String::new();
    if let EstimatorSpec::Spectral { points } = scene.estimator {
        let surface = scene.surface.build_in(scene.base_dir.as_deref())?;
        let lv = spectral_cmd::material(scene)?;
        let _ = writeln!(out, "scene is valid (spectral estimator)");
        let _ = writeln!(out, "surface   {}", surface.describe());
        let _ = writeln!(
            out,
            "material  G0 = {:.4} MPa, K = {} MPa, {} Prony terms",
            lv.shear,
            lv.bulk,
            lv.prony.len()
        );
        let _ = writeln!(out, "grid      {points} points over {} µm", surface.period());
    } else {
        let sim = Simulation::new(scene.clone())?;
        let m = sim.model();
        let _ = writeln!(out, "scene is valid");
        let _ = writeln!(out, "surface   {}", m.surface.describe());
        let _ = writeln!(out, "material  {}", m.law.name());
        let _ = writeln!(
            out,
            "contact   {}",
            m.contact.as_ref().map_or("none".into(), |c| c.name())
        );
        let _ = writeln!(out, "solver    {}", sim.solver_name());
        let _ = writeln!(
            out,
            "mesh      {} elements, {} nodes ({} hanging), {} layers, contact element {:.4} µm, max aspect {:.2}",
            m.mesh.elements.len(),
            m.mesh.nodes.len(),
            m.mesh.hanging.len(),
            m.mesh.layers,
            m.mesh.contact_size,
            m.mesh.max_aspect_ratio()
        );
        let _ = writeln!(out, "unknowns  {} DOFs", m.size());
    }
    let _ = writeln!(
        out,
        "loading   p = {} MPa, v = {} mm/s, T = {} °C",
        scene.loading.pressure_mpa, scene.loading.speed_mm_s, scene.temperature_c
    );
    Ok(out)
}
