//! `hysfric steady-curve`: µ(v) or µ(T) of a scene with the steady-state procedure, by
//! continuation: one mesh for every point (the face graded over the union of the points'
//! spectral patches), each solve started from the previous point's converged state instead of
//! an indentation.

use std::fmt::Write as _;
use std::path::Path;

use fe_core::CellState;

use crate::error::AppError;
use crate::output::write_atomic;
use crate::scene::{Procedure, Scene};
use crate::simulation::{face, Simulation};

/// What varies along the curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// `loading.speed_mm_s`, mm/s.
    Speed,
    /// `temperature_c`, °C.
    Temperature,
}

impl Axis {
    fn header(self) -> &'static str {
        match self {
            Axis::Speed => "speed_mm_s",
            Axis::Temperature => "temperature_C",
        }
    }
}

/// One point of the curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePoint {
    /// Speed (mm/s) or temperature (°C).
    pub value: f64,
    /// µ from the reactions.
    pub mu_force: f64,
    /// µ from the dissipation.
    pub mu_energy: f64,
    /// Contact length / period.
    pub contact_fraction: f64,
    /// Newton iterations of the steady solve.
    pub iterations: usize,
    /// GMRES iterations.
    pub linear_iterations: usize,
    /// Whether it started from the previous point.
    pub continued: bool,
    /// Wall-clock time of the point, s.
    pub wall_s: f64,
}

/// The scene at one point of the curve, with the steady procedure.
fn at(scene: &Scene, axis: Axis, value: f64) -> Scene {
    let mut s = scene.clone();
    s.procedure = Some(Procedure::SteadyState);
    match axis {
        Axis::Speed => s.loading.speed_mm_s = value,
        Axis::Temperature => s.temperature_c = value,
    }
    s
}

/// µ along `values` of `axis`; with `continuation` each point starts from the previous one's
/// converged state (a point that fails that way is solved again from its indentation).
pub fn steady_curve(
    scene: &Scene,
    axis: Axis,
    values: &[f64],
    continuation: bool,
) -> Result<Vec<CurvePoint>, AppError> {
    if values.is_empty() {
        return Err(AppError::Invalid("give at least one speed or temperature".into()));
    }
    let surface = scene.surface.build_in(scene.base_dir.as_deref())?;
    let linear = scene.material.linear_viscoelastic(scene.base_dir.as_deref())?;
    let mut patches = Vec::new();
    for &v in values {
        let s = at(scene, axis, v);
        crate::wiring::validate(&s, surface.as_ref())?;
        match face::spectral_patches(&s, &linear, surface.as_ref()) {
            Ok(p) => patches.extend(p),
            Err(e) => tracing::warn!("steady curve: no spectral patches at {v} ({e})"),
        }
    }
    // One element size for the curve: the finest any point's own patches ask for.
    let mut scene = scene.clone();
    if scene.mesh.contact_size_um.is_none() {
        let (h, _) = crate::resolution::contact_size_for(&at(&scene, axis, values[0]), surface.as_ref(), &patches);
        scene.mesh.contact_size_um = Some(h);
    }
    let scene = &scene;
    let shared = face::graded(scene, surface.as_ref(), &patches);
    let mut points = Vec::with_capacity(values.len());
    let mut previous: Option<CellState> = None;
    for &v in values {
        let start = std::time::Instant::now();
        let s = at(scene, axis, v);
        let from = previous.as_ref().filter(|_| continuation);
        let attempt = Simulation::with_face(s.clone(), shared.clone())?.run_steady_from(from);
        let (result, state, continued) = match attempt {
            Ok((r, st)) => (r, st, from.is_some()),
            Err(e) if from.is_some() => {
                tracing::warn!("steady curve: continuing to {v} failed ({e}); solving it from its indentation");
                let (r, st) = Simulation::with_face(s, shared.clone())?.run_steady_from(None)?;
                (r, st, false)
            }
            Err(e) => return Err(e),
        };
        let st = result
            .summary
            .steady_state
            .as_ref()
            .ok_or_else(|| AppError::Invalid("the steady procedure gave no steady-state summary".into()))?;
        points.push(CurvePoint {
            value: v,
            mu_force: st.estimates.mu_force,
            mu_energy: st.estimates.mu_energy,
            contact_fraction: result.summary.contact_fraction,
            iterations: st.iterations,
            linear_iterations: st.linear_iterations,
            continued,
            wall_s: start.elapsed().as_secs_f64(),
        });
        previous = Some(state);
    }
    Ok(points)
}

/// Writes `dir/steady_curve.csv`.
pub fn write_curve(dir: &Path, axis: Axis, points: &[CurvePoint]) -> Result<(), AppError> {
    std::fs::create_dir_all(dir).map_err(|source| AppError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut csv = format!(
        "{},mu_force,mu_energy,contact_fraction,iterations,linear_iterations,continued,wall_s\n",
        axis.header()
    );
    for p in points {
        let _ = writeln!(
            csv,
            "{},{:.8e},{:.8e},{:.6},{},{},{},{:.3}",
            p.value,
            p.mu_force,
            p.mu_energy,
            p.contact_fraction,
            p.iterations,
            p.linear_iterations,
            p.continued,
            p.wall_s
        );
    }
    write_atomic(&dir.join("steady_curve.csv"), &csv)
}
