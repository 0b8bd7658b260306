//! The spectral estimator from a scene: one steady-sliding solve (`hysfric run` with
//! `estimator: Spectral(..)`), and friction master curves µ(v, T) (`hysfric spectral`).

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use material::linear_viscoelastic::LinearViscoelastic;
use postproc::contact_patch::summarize;
use postproc::spectral::{solve_spectral, SpectralSettings, SpectralSolution};
use rayon::prelude::*;
use serde::Serialize;

use crate::error::AppError;
use crate::output::write_atomic;
use crate::plots::{log_x_plot, per_temperature, Panel};
use crate::scene::Scene;

/// What a spectral run reports (`summary.json`; keys shared with the FE mean the same).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SpectralSummary {
    /// "spectral".
    pub estimator: String,
    /// µ = −F_x/F_y of the steady sliding.
    pub mu_spectral: f64,
    /// Contact length / period.
    pub contact_fraction: f64,
    /// Penetration depth, µm.
    pub penetration_um: f64,
    /// Mean pressure, MPa.
    pub mean_pressure_mpa: f64,
    /// Largest pressure, MPa.
    pub max_pressure_mpa: f64,
    /// Grid points.
    pub points: usize,
    /// Active-set iterations.
    pub active_set_iterations: usize,
    /// BiCGSTAB iterations.
    pub linear_iterations: usize,
    /// Speed, mm/s.
    pub speed_mm_s: f64,
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Excitation frequency v/λ of the cell period, Hz.
    pub excitation_hz: f64,
    /// Tensile storage modulus E' at the excitation, MPa.
    pub storage_at_excitation_mpa: f64,
    /// tan δ at the excitation.
    pub tan_delta_at_excitation: f64,
    /// The semi-analytical µ0 = π (E'/p) tan δ (h/λ)³ with this run's h.
    pub mu_semi_analytical: f64,
    /// Wall-clock time, s.
    pub wall_s: f64,
}

/// The scene's small-strain material, after the checks every estimator makes (loading keys,
/// pressure against the glassy modulus).
pub fn material(scene: &Scene) -> Result<LinearViscoelastic, AppError> {
    crate::wiring::validate_loading(scene)?;
    let lv = scene.material.linear_viscoelastic(scene.base_dir.as_deref())?;
    crate::wiring::validate_pressure(scene, lv.glassy_plane_strain_modulus())?;
    Ok(lv)
}

/// One steady-sliding solve at speed `speed_mm_s` and temperature `t_c`.
pub fn solve(
    scene: &Scene,
    lv: &LinearViscoelastic,
    points: usize,
    speed_mm_s: f64,
    t_c: f64,
    warm: Option<&[f64]>,
) -> Result<(SpectralSolution, SpectralSummary), AppError> {
    let start = Instant::now();
    let surface = scene.surface.build_in(scene.base_dir.as_deref())?;
    let err = std::cell::RefCell::new(None);
    let modulus = |omega: f64| {
        lv.plane_strain_modulus(omega / std::f64::consts::TAU, t_c)
            .unwrap_or_else(|e| {
                *err.borrow_mut() = Some(e);
                nalgebra::Complex::new(f64::NAN, 0.0)
            })
    };
    let settings = SpectralSettings {
        points,
        ..Default::default()
    };
    let sol = solve_spectral(
        surface.as_ref(),
        &modulus,
        1e3 * speed_mm_s,
        scene.loading.pressure_mpa,
        &settings,
        warm,
    );
    if let Some(e) = err.into_inner() {
        return Err(AppError::Invalid(format!("material: {e}")));
    }
    let sol = sol.map_err(|e| AppError::Invalid(e.to_string()))?;
    let s = summarize(
        &sol.contact_nodes(surface.as_ref()),
        surface.period(),
        surface.as_ref(),
        fe_core::contact_geometry::Placement {
            shift: 0.0,
            lift: surface.max_height(),
        },
    );
    let (excitation_hz, semi) = crate::wiring::semi_analytical(scene, lv, 1e3 * speed_mm_s, surface.period(), t_c)?;
    let summary = SpectralSummary {
        estimator: "spectral".into(),
        excitation_hz,
        storage_at_excitation_mpa: semi.storage_mpa,
        tan_delta_at_excitation: semi.tan_delta,
        mu_semi_analytical: semi.mu(s.penetration_um),
        mu_spectral: sol.mu,
        contact_fraction: s.contact_fraction,
        penetration_um: s.penetration_um,
        mean_pressure_mpa: s.mean_pressure_mpa,
        max_pressure_mpa: s.max_pressure_mpa,
        points,
        active_set_iterations: sol.active_set_iterations,
        linear_iterations: sol.linear_iterations,
        speed_mm_s,
        temperature_c: t_c,
        wall_s: start.elapsed().as_secs_f64(),
    };
    Ok((sol, summary))
}

/// `hysfric run` of a spectral scene: solves it and writes contact_pressure.csv and
/// deformed_profile.csv (`summary.json` is the caller's, [`crate::output::write_summary`]).
pub fn run(scene: &Scene, points: usize, dir: &Path) -> Result<SpectralSummary, AppError> {
    run_with_plots(scene, points, dir).map(|(summary, _)| summary)
}

/// [`run`], also writing the plots ([`SPECTRAL_PLOTS`]) and returning each file's name and
/// SVG text (for the run report).
pub fn run_with_plots(
    scene: &Scene,
    points: usize,
    dir: &Path,
) -> Result<(SpectralSummary, Vec<(String, String)>), AppError> {
    let lv = material(scene)?;
    let (sol, summary) = solve(scene, &lv, points, scene.loading.speed_mm_s, scene.temperature_c, None)?;
    std::fs::create_dir_all(dir).map_err(|source| AppError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut p = String::from("x_um,pressure_mpa\n");
    let mut d = String::from("x_um,rubber_surface_um,rigid_profile_um\n");
    for j in 0..sol.x.len() {
        let _ = writeln!(p, "{:.6},{:.8e}", sol.x[j], sol.pressure[j]);
        let _ = writeln!(
            d,
            "{:.6},{:.8e},{:.8e}",
            sol.x[j], sol.surface_height[j], sol.profile[j]
        );
    }
    write_atomic(&dir.join("contact_pressure.csv"), &p)?;
    write_atomic(&dir.join("deformed_profile.csv"), &d)?;
    let mut plots = Vec::with_capacity(SPECTRAL_PLOTS.len());
    for (name, figure) in spectral_plots(&sol, &summary) {
        let svg = crate::plots::render(&figure);
        write_atomic(&dir.join(name), &svg)?;
        plots.push((name.to_string(), svg));
    }
    Ok((summary, plots))
}

/// The plots a spectral run writes: `contact_pressure.svg` and `deformed_profile.svg`.
pub const SPECTRAL_PLOTS: [&str; 2] = ["contact_pressure.svg", "deformed_profile.svg"];

fn spectral_plots(
    sol: &postproc::spectral::SpectralSolution,
    s: &SpectralSummary,
) -> [(&'static str, crate::plots::Figure); 2] {
    use crate::plots::{Figure, Panel, Series};
    let xy = |y: &[f64]| sol.x.iter().copied().zip(y.iter().copied()).collect::<Vec<_>>();
    let figure = |title: String, y_label: &str, series: Vec<Series>| Figure {
        title,
        x_label: "x (µm)".into(),
        panels: vec![Panel {
            y_label: y_label.into(),
            series,
            ..Panel::default()
        }],
        ..Figure::default()
    };
    [
        (
            SPECTRAL_PLOTS[0],
            figure(
                format!(
                    "spectral contact pressure at {} mm/s, {} °C (µ = {:.5})",
                    s.speed_mm_s, s.temperature_c, s.mu_spectral
                ),
                "contact pressure (MPa)",
                vec![Series::line("pressure", xy(&sol.pressure))],
            ),
        ),
        (
            SPECTRAL_PLOTS[1],
            figure(
                "rubber surface and rigid profile (small strain)".into(),
                "y (µm)",
                vec![
                    Series::line("rubber surface", xy(&sol.surface_height)),
                    Series::dashed("rigid profile", xy(&sol.profile)),
                ],
            ),
        ),
    ]
}

/// µ(v, T) on log-spaced speeds (mm/s), in parallel over temperatures; CSV + SVG into `dir`.
pub fn master_curves(
    scene: &Scene,
    points: usize,
    speeds: &[f64],
    temps: &[f64],
    dir: &Path,
) -> Result<Vec<SpectralSummary>, AppError> {
    let lv = material(scene)?;
    let per_temp: Vec<Result<Vec<SpectralSummary>, AppError>> = temps
        .par_iter()
        .map(|&t| {
            let mut warm: Option<Vec<f64>> = None;
            let mut out = Vec::new();
            for &v in speeds {
                let (sol, s) = solve(scene, &lv, points, v, t, warm.as_deref())?;
                warm = Some(sol.pressure);
                out.push(s);
            }
            Ok(out)
        })
        .collect();
    let mut all = Vec::new();
    for r in per_temp {
        all.extend(r?);
    }
    std::fs::create_dir_all(dir).map_err(|source| AppError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut csv = String::from("temperature_C,speed_mm_s,mu,contact_fraction,penetration_um,wall_s\n");
    for s in &all {
        let _ = writeln!(
            csv,
            "{},{:.6e},{:.6e},{:.6e},{:.6e},{:.4e}",
            s.temperature_c, s.speed_mm_s, s.mu_spectral, s.contact_fraction, s.penetration_um, s.wall_s
        );
    }
    write_atomic(&dir.join("mu_curves.csv"), &csv)?;
    let series = |f: &dyn Fn(&SpectralSummary) -> f64| {
        per_temperature(temps, &all, |s| s.temperature_c, |s| (s.speed_mm_s, f(s)))
    };
    let panels = [
        Panel {
            y_label: "µ (hysteretic)".into(),
            log_y: false,
            series: series(&|s| s.mu_spectral),
            ..Panel::default()
        },
        Panel {
            y_label: "contact fraction".into(),
            log_y: false,
            series: series(&|s| s.contact_fraction),
            ..Panel::default()
        },
    ];
    let svg = log_x_plot(
        "spectral friction master curves",
        "speed (mm/s)",
        &panels,
        &[(10.0, "10 mm/s".into())],
    );
    write_atomic(&dir.join("mu_curves.svg"), &svg)?;
    Ok(all)
}

/// Parses `LO..HI` (mm/s) into `count` log-spaced speeds.
pub fn parse_speeds(range: &str, count: usize) -> Result<Vec<f64>, AppError> {
    let (lo, hi) = range
        .split_once("..")
        .ok_or_else(|| AppError::Invalid(format!("--speeds {range}: expected LO..HI in mm/s, e.g. 1e-4..1e2")))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| AppError::Invalid(format!("--speeds: '{s}' is not a number")))
    };
    let (lo, hi) = (parse(lo)?, parse(hi)?);
    if !(lo > 0.0 && hi > lo) || count < 2 {
        return Err(AppError::Invalid("--speeds needs 0 < LO < HI and --count ≥ 2".into()));
    }
    Ok((0..count)
        .map(|k| lo * (hi / lo).powf(k as f64 / (count - 1) as f64))
        .collect())
}
