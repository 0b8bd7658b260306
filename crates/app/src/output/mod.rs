//! Writing a run's results: `summary.json` and `contact_pressure.csv`, each written to a
//! temporary file and renamed, so an interrupted run never leaves a half-written result.

use std::fmt::Write as _;
use std::path::Path;

pub mod fields;
pub mod report;
mod summary;
mod summary_file;

pub use summary::{
    Estimates, ModelDescription, RunResult, RunSummary, SlidingSummary, SteadySummary, Timings, WestergaardReference,
    MIN_STEPS_PER_CONTACT,
};
pub use summary_file::{write_summary, Provenance, HYSFRIC_VERSION};

use crate::error::AppError;

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> AppError + '_ {
    move |source| AppError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `text` to `path` atomically (temporary file + rename).
pub fn write_atomic(path: &Path, text: &str) -> Result<(), AppError> {
    // `report.md` and `report.html` must not share a temporary name.
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    let tmp = path.with_file_name(name);
    std::fs::write(&tmp, text).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// Writes `contact_pressure.csv` and, after a slide, `history.csv` into `dir` (created if
/// needed) and returns their names; `summary.json` is [`write_summary`]'s.
pub fn write_run(dir: &Path, result: &RunResult) -> Result<Vec<String>, AppError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let mut csv = String::from("x_um,pressure_mpa\n");
    for n in &result.contact_nodes {
        let _ = writeln!(csv, "{:.6},{:.8e}", n.position[0], n.pressure);
    }
    write_atomic(&dir.join("contact_pressure.csv"), &csv)?;
    let mut written = vec!["contact_pressure.csv".to_string()];
    if !result.history.samples.is_empty() {
        write_history(dir, &result.history)?;
        written.push("history.csv".into());
    }
    Ok(written)
}

/// Writes `history.csv`: one line per recorded sliding step.
pub fn write_history(dir: &Path, history: &fe_core::SlidingHistory) -> Result<(), AppError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let mut h =
        String::from("time_s,slide_um,force_x,force_y,mu,allse,allcd,allfd,allwk,contact_fraction,penetration_um,top_displacement_um\n");
    for s in &history.samples {
        let mu = if s.force_y != 0.0 { -s.force_x / s.force_y } else { 0.0 };
        let _ = writeln!(
            h,
            "{:.8e},{:.6},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.6},{:.6},{:.8e}",
            s.time_s,
            s.slide_um,
            s.force_x,
            s.force_y,
            mu,
            s.stored_energy,
            s.viscous_dissipation,
            s.friction_work,
            s.external_work,
            s.contact_fraction,
            s.penetration_um,
            s.top_displacement_um
        );
    }
    write_atomic(&dir.join("history.csv"), &h)
}

/// The short human summary printed after a run.
pub fn human_summary(result: &RunResult) -> String {
    let s = &result.summary;
    let mut out = String::new();
    let _ = writeln!(out, "surface   {}", s.model.surface);
    let _ = writeln!(out, "material  {}", s.model.material);
    let _ = writeln!(out, "contact   {}", s.model.contact);
    let _ = writeln!(
        out,
        "model     {} DOFs, {} elements, contact element {:.4} µm",
        s.dofs, s.elements, s.contact_size_um
    );
    let _ = writeln!(
        out,
        "solved    {} increments, {} Newton iterations ({} chord), {} cut-backs, {} augmentations in {:.3} s \
         (mesh {:.3}, assembly {:.3}, factorisation {:.3}, solve {:.3})",
        s.steps,
        s.newton_iterations,
        s.chord_iterations,
        s.cutbacks,
        s.augmentations,
        s.wall_s,
        s.timings.mesh_s,
        s.timings.assembly_s,
        s.timings.factorisation_s,
        s.timings.solve_s
    );
    let _ = writeln!(
        out,
        "result    contact fraction {:.4}, penetration {:.4} µm, mean pressure {:.4} MPa, max pressure {:.4} MPa",
        s.contact_fraction, s.penetration_um, s.mean_pressure_mpa, s.max_pressure_mpa
    );
    let _ = writeln!(
        out,
        "accuracy  largest node penetration {:.2e} µm",
        s.max_penetration_um
    );
    if let Some(res) = &s.resolution {
        let _ = writeln!(out, "accuracy  resolution: {}", res.reason);
    }
    if let Some(sl) = &s.sliding {
        sliding_lines(&mut out, sl);
    }
    if let Some(st) = &s.steady_state {
        steady_lines(&mut out, st);
    }
    if let Some(w) = &s.westergaard {
        let _ = writeln!(
            out,
            "reference Westergaard (small strain, half-plane): contact fraction {:.4} ({:+.2} %), penetration {:.4} µm",
            w.contact_fraction,
            100.0 * w.contact_fraction_deviation,
            w.penetration_um
        );
    }
    out
}

/// The semi-analytical µ0 with what it is: the study's eq. 12 scaling µ_hysteresis ≈ k³ µ0,
/// whose factor k³ is unknown and left out, so µ0 ranks temperatures and surfaces but is not
/// a value to compare with µ_force.
fn mu0_line(out: &mut String, mu0: f64) {
    let _ = writeln!(
        out,
        "estimate  µ0 = π (E'/p̄) tan δ (h/λ)³ = {mu0:.5}: the study's semi-analytical scaling (µ ≈ k³ µ0, the \
         factor k³ unknown); it ranks temperatures and surfaces, it is not a µ to compare with µ_force"
    );
}

/// The friction, resolution, material and energy lines of a sliding run.
fn sliding_lines(out: &mut String, sl: &SlidingSummary) {
    let _ = writeln!(
        out,
        "friction  µ_force {:.5}, µ_energy {:.5}; {} after {:.1} periods (per-period µ {:?})",
        sl.estimates.mu_force,
        sl.estimates.mu_energy,
        if sl.steady {
            "steady"
        } else {
            "NOT steady (max_periods reached)"
        },
        sl.periods,
        sl.period_mu_force.iter().map(|m| format!("{m:.5}")).collect::<Vec<_>>()
    );
    mu0_line(out, sl.estimates.mu_semi_analytical);
    let _ = writeln!(
        out,
        "accuracy  a contact is crossed in {:.1} slide steps{}",
        sl.steps_per_contact,
        sl.resolving_increment().map_or(String::new(), |ds| format!(
            " — fewer than {}: µ_force may be several % low, set loading.slide_increment_um ≤ {ds:.3}",
            sl.wanted_steps_per_contact
        ))
    );
    material_line(
        out,
        sl.estimates.excitation_hz,
        sl.estimates.storage_at_excitation_mpa,
        sl.estimates.tan_delta_at_excitation,
    );
    let _ = writeln!(
        out,
        "energy    W_ext {:.5e} = ALLSE {:.5e} + ALLCD {:.5e} + ALLFD {:.5e} (balance error {:+.3} %); {} sliding steps (the last period's of {:.4} µm on average), {} Newton iterations (+{} in cut-back attempts)",
        sl.external_work,
        sl.allse,
        sl.allcd,
        sl.allfd,
        100.0 * sl.energy_balance_error,
        sl.sliding_steps,
        sl.slide_increment_um,
        sl.sliding_newton_iterations,
        sl.sliding_failed_newton_iterations
    );
}

/// The material's small-strain response at the excitation frequency `hz`.
fn material_line(out: &mut String, hz: f64, storage_mpa: f64, tan_delta: f64) {
    let _ = writeln!(
        out,
        "material  at v/λ = {hz:.4} Hz: E' = {storage_mpa:.4} MPa, tan δ = {tan_delta:.4}"
    );
}

/// The friction, accuracy and cost lines of a steady-state run.
fn steady_lines(out: &mut String, st: &SteadySummary) {
    let _ = writeln!(
        out,
        "friction  µ_force {:.5}, µ_energy {:.5}; steady state in the surface frame",
        st.estimates.mu_force, st.estimates.mu_energy
    );
    mu0_line(out, st.estimates.mu_semi_analytical);
    let _ = writeln!(
        out,
        "accuracy  energy closure {:+.3} % (µ_energy against µ_force), {:.1} face elements across the narrowest \
         contact, residual {:.1e}",
        100.0 * st.closure_error,
        st.elements_per_contact,
        st.relative_residual
    );
    material_line(
        out,
        st.estimates.excitation_hz,
        st.estimates.storage_at_excitation_mpa,
        st.estimates.tan_delta_at_excitation,
    );
    let _ = writeln!(
        out,
        "steady    {} Newton iterations, {} GMRES iterations, {} residual evaluations ({:.3} s in GMRES)",
        st.iterations, st.linear_iterations, st.residual_evaluations, st.gmres_s
    );
    let _ = writeln!(
        out,
        "stability dµ/d ln v {} (small strain){}",
        st.dmu_dlnv.map_or("not available".into(), |d| format!("{d:+.3e}")),
        st.stick_slip_ratio.map_or(String::new(), |r| format!(
            "; µ falls with speed: negative damping {r:.3} × the block's own{}",
            if r > 1.0 {
                " — likely unstable, check with procedure: Transient"
            } else {
                " (stable)"
            }
        ))
    );
    let _ = writeln!(
        out,
        "face      {}, {} columns, coarse {:.4} µm{}",
        st.face,
        st.face_columns,
        st.coarse_size_um,
        if st.interface_share > 0.0 {
            format!(
                "; interface slip {:.1} % of the dissipation",
                100.0 * st.interface_share
            )
        } else {
            String::new()
        }
    );
}
