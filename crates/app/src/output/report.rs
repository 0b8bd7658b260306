//! The run report: `report.md` (plots linked) and a self-contained `report.html` (plots
//! inlined, no external file or script), written in every run directory. It holds the
//! resolved scene (defaults applied), the model's size, the results, the accuracy checks
//! with their warnings, the convergence counts and the time with its split.

use std::fmt::Write as _;
use std::path::Path;

use super::{write_atomic, RunResult, RunSummary};
use crate::error::AppError;
use crate::scene::Scene;
use postproc::vtk::escape;

/// One row of a report table: a label and its value (with what it is checked against, where
/// there is a check, in the value's text).
type Row = (String, String);

/// The report's sections, as rows, in order.
fn sections(s: &RunSummary) -> Vec<(&'static str, Vec<Row>)> {
    let r = |k: &str, v: String| (k.to_string(), v);
    let mut results = vec![
        r("procedure", s.procedure.to_string()),
        r("contact fraction", format!("{:.4}", s.contact_fraction)),
        r("penetration depth h", format!("{:.4} µm", s.penetration_um)),
        r(
            "mean / max contact pressure",
            format!("{:.4} / {:.4} MPa", s.mean_pressure_mpa, s.max_pressure_mpa),
        ),
        r("contact patches", s.contact_patches.to_string()),
    ];
    let mut accuracy = vec![r(
        "largest node penetration",
        format!("{:.2e} µm", s.max_penetration_um),
    )];
    let mut convergence = vec![
        r("increments", s.steps.to_string()),
        r(
            "Newton iterations",
            format!(
                "{} ({:.2} per increment)",
                s.newton_iterations,
                per(s.newton_iterations, s.steps)
            ),
        ),
        r("cut-backs", s.cutbacks.to_string()),
        r("augmentations", s.augmentations.to_string()),
        r("solves accepted loose", s.accepted_loose_steps.to_string()),
    ];
    if let Some(sl) = &s.sliding {
        results.splice(
            0..0,
            [
                r("µ_force", format!("{:.5}", sl.estimates.mu_force)),
                r("µ_energy", format!("{:.5}", sl.estimates.mu_energy)),
                r(
                    "per-period µ_force",
                    sl.period_mu_force
                        .iter()
                        .map(|m| format!("{m:.5}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                ),
                r(
                    "µ0 (semi-analytical scaling, ×k³ unknown; ranks only)",
                    format!("{:.5}", sl.estimates.mu_semi_analytical),
                ),
                r(
                    "E', tan δ at v/λ",
                    format!(
                        "{:.4} MPa, {:.4} at {:.4} Hz",
                        sl.estimates.storage_at_excitation_mpa,
                        sl.estimates.tan_delta_at_excitation,
                        sl.estimates.excitation_hz
                    ),
                ),
            ],
        );
        accuracy.extend([
            r("steady", format!("{} after {:.1} periods", sl.steady, sl.periods)),
            r(
                "slide steps per contact crossing",
                format!(
                    "{:.1} (at least {} wanted)",
                    sl.steps_per_contact, sl.wanted_steps_per_contact
                ),
            ),
            r(
                "energy balance error",
                format!(
                    "{:+.3} % (W_ext against ALLSE + ALLCD + ALLFD)",
                    100.0 * sl.energy_balance_error
                ),
            ),
            r(
                "µ_energy against µ_force",
                format!(
                    "{:+.2} %",
                    100.0 * (sl.estimates.mu_energy - sl.estimates.mu_force) / sl.estimates.mu_force
                ),
            ),
        ]);
        convergence.extend([
            r(
                "sliding steps",
                format!("{} of {:.4} µm", sl.sliding_steps, sl.slide_increment_um),
            ),
            r(
                "sliding Newton iterations",
                format!(
                    "{} ({:.2} per step, +{} in cut-back attempts)",
                    sl.sliding_newton_iterations,
                    per(sl.sliding_newton_iterations, sl.sliding_steps),
                    sl.sliding_failed_newton_iterations
                ),
            ),
        ]);
    }
    if let Some(st) = &s.steady_state {
        results.splice(
            0..0,
            [
                r("µ_force", format!("{:.5}", st.estimates.mu_force)),
                r("µ_energy", format!("{:.5}", st.estimates.mu_energy)),
                r(
                    "µ0 (semi-analytical scaling, ×k³ unknown; ranks only)",
                    format!("{:.5}", st.estimates.mu_semi_analytical),
                ),
            ],
        );
        accuracy.extend([
            r(
                "energy closure (µ_energy against µ_force)",
                format!("{:+.3} %", 100.0 * st.closure_error),
            ),
            r(
                "face elements across the narrowest contact",
                format!("{:.1}", st.elements_per_contact),
            ),
            r("relative residual", format!("{:.1e}", st.relative_residual)),
        ]);
        convergence.extend([
            r("steady Newton iterations", st.iterations.to_string()),
            r("GMRES iterations", st.linear_iterations.to_string()),
        ]);
    }
    if let Some(w) = &s.westergaard {
        accuracy.push(r(
            "Westergaard contact fraction (small strain)",
            format!(
                "{:.4} ({:+.2} % from the FE)",
                w.contact_fraction,
                100.0 * w.contact_fraction_deviation
            ),
        ));
    }
    let model = vec![
        r("surface", s.model.surface.clone()),
        r("material", s.model.material.clone()),
        r("contact", s.model.contact.clone()),
        r("linear solver", s.model.solver.clone()),
        r(
            "size",
            format!("{} DOFs, {} elements, {} nodes", s.dofs, s.elements, s.nodes),
        ),
        r("contact element", format!("{:.4} µm", s.contact_size_um)),
    ];
    if let Some(res) = &s.resolution {
        accuracy.push(r("resolution", res.reason.clone()));
    }
    let t = &s.timings;
    let time = vec![
        r("wall time", format!("{:.3} s", s.wall_s)),
        r(
            "split",
            format!(
                "mesh {:.3} s, assembly {:.3} s, factorisation {:.3} s, solves {:.3} s, other {:.3} s",
                t.mesh_s,
                t.assembly_s,
                t.factorisation_s,
                t.solve_s,
                (s.wall_s - t.mesh_s - t.assembly_s - t.factorisation_s - t.solve_s).max(0.0)
            ),
        ),
    ];
    vec![
        ("Results", results),
        ("Accuracy", accuracy),
        ("Convergence", convergence),
        ("Model", model),
        ("Time", time),
    ]
}

fn per(a: usize, b: usize) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}

/// What the run should warn a reader of, from its summary.
pub fn warnings(s: &RunSummary) -> Vec<String> {
    let mut w = Vec::new();
    if let Some(sl) = &s.sliding {
        if !sl.steady {
            w.push(format!(
                "not steady after {:.1} periods (max_periods reached): µ may still be drifting",
                sl.periods
            ));
        }
        if let Some(ds) = sl.resolving_increment() {
            w.push(format!(
                "a contact is crossed in {:.1} slide steps, fewer than {}: µ_force may be several % \
                 low; set loading.slide_increment_um ≤ {ds:.3}",
                sl.steps_per_contact, sl.wanted_steps_per_contact
            ));
        }
        if sl.energy_balance_error.abs() > 0.01 {
            w.push(format!(
                "the energy balance is off by {:+.2} % (over 1 %)",
                100.0 * sl.energy_balance_error
            ));
        }
    }
    if let Some(st) = &s.steady_state {
        if st.closure_error.abs() > 0.01 {
            w.push(format!(
                "µ_energy and µ_force differ by {:+.2} % (over 1 %)",
                100.0 * st.closure_error
            ));
        }
        if st.stick_slip_ratio.is_some_and(|r| r > 1.0) {
            w.push(
                "µ falls with speed faster than the block damps: likely stick-slip, check with procedure: Transient"
                    .into(),
            );
        }
    }
    if s.accepted_loose_steps > 0 {
        w.push(format!(
            "{} solves were accepted with the residual above its tolerance",
            s.accepted_loose_steps
        ));
    }
    w
}

/// A report's content, whatever ran.
pub struct Report<'a> {
    /// The title's result line.
    pub headline: String,
    /// One line under it (the surface).
    pub subtitle: String,
    /// What a reader must know first.
    pub warnings: Vec<String>,
    /// Titled tables of (label, value).
    pub sections: Vec<(&'static str, Vec<Row>)>,
    /// The plots: file name and SVG text.
    pub plots: &'a [(String, String)],
    /// Every file of the run.
    pub written: &'a [String],
    /// The resolved scene as RON.
    pub scene: String,
}

/// Writes `report.md` and `report.html` of a finite-element run into `dir`: `scene` is the
/// resolved scene, `plots` the (file name, SVG text) of the run's plots, `written` the run's
/// files.
pub fn write(
    dir: &Path,
    scene: &Scene,
    result: &RunResult,
    plots: &[(String, String)],
    written: &[String],
) -> Result<(), AppError> {
    let s = &result.summary;
    let headline = match (&s.sliding, &s.steady_state) {
        (Some(sl), _) => format!(
            "µ_force {:.5}, µ_energy {:.5}",
            sl.estimates.mu_force, sl.estimates.mu_energy
        ),
        (None, Some(st)) => format!(
            "µ_force {:.5}, µ_energy {:.5} (steady state)",
            st.estimates.mu_force, st.estimates.mu_energy
        ),
        (None, None) => format!(
            "indentation: contact fraction {:.4}, h {:.4} µm",
            s.contact_fraction, s.penetration_um
        ),
    };
    write_report(
        dir,
        &Report {
            headline,
            subtitle: s.model.surface.clone(),
            warnings: warnings(s),
            sections: sections(s),
            plots,
            written,
            scene: scene.canonical_ron()?,
        },
    )
}

/// Writes `report.md` and `report.html` of a spectral (small-strain half-plane) run.
pub fn write_spectral(
    dir: &Path,
    scene: &Scene,
    s: &crate::spectral_cmd::SpectralSummary,
    plots: &[(String, String)],
    written: &[String],
) -> Result<(), AppError> {
    let r = |k: &str, v: String| (k.to_string(), v);
    let sections = vec![
        (
            "Results",
            vec![
                r("µ (spectral, hysteretic)", format!("{:.5}", s.mu_spectral)),
                r("contact fraction", format!("{:.4}", s.contact_fraction)),
                r("penetration depth h", format!("{:.4} µm", s.penetration_um)),
                r(
                    "mean / max contact pressure",
                    format!("{:.4} / {:.4} MPa", s.mean_pressure_mpa, s.max_pressure_mpa),
                ),
                r(
                    "µ0 (semi-analytical scaling, ×k³ unknown; ranks only)",
                    format!("{:.5}", s.mu_semi_analytical),
                ),
                r(
                    "E', tan δ at v/λ",
                    format!(
                        "{:.4} MPa, {:.4} at {:.4} Hz",
                        s.storage_at_excitation_mpa, s.tan_delta_at_excitation, s.excitation_hz
                    ),
                ),
            ],
        ),
        (
            "Model",
            vec![
                r("estimator", s.estimator.clone()),
                r("points", s.points.to_string()),
                r(
                    "speed, temperature",
                    format!("{} mm/s, {} °C", s.speed_mm_s, s.temperature_c),
                ),
            ],
        ),
        (
            "Convergence",
            vec![
                r("active-set iterations", s.active_set_iterations.to_string()),
                r("linear iterations", s.linear_iterations.to_string()),
            ],
        ),
        ("Time", vec![r("wall time", format!("{:.3} s", s.wall_s))]),
    ];
    write_report(
        dir,
        &Report {
            headline: format!("spectral µ {:.5}", s.mu_spectral),
            subtitle: s.estimator.clone(),
            warnings: Vec::new(),
            sections,
            plots,
            written,
            scene: scene.canonical_ron()?,
        },
    )
}

/// Writes `report.md` (plots linked) and the self-contained `report.html` (plots inlined).
pub fn write_report(dir: &Path, report: &Report) -> Result<(), AppError> {
    let Report {
        headline,
        subtitle,
        warnings,
        sections,
        plots,
        written,
        scene: scene_text,
    } = report;
    let mut md = format!("# hysfric run: {headline}\n\n{subtitle}\n\n");
    if !warnings.is_empty() {
        md.push_str("## Warnings\n\n");
        for w in warnings {
            let _ = writeln!(md, "- {w}");
        }
        md.push('\n');
    }
    for (title, rows) in sections {
        let _ = writeln!(md, "## {title}\n\n| | |\n|---|---|");
        for (k, v) in rows {
            let _ = writeln!(md, "| {k} | {} |", v.replace('|', "/"));
        }
        md.push('\n');
    }
    md.push_str("## Plots\n\n");
    for (name, _) in plots.iter() {
        let _ = writeln!(md, "![{name}]({name})\n");
    }
    let _ = writeln!(md, "## Files\n\n{}\n", written.join(", "));
    let _ = writeln!(
        md,
        "## Scene (resolved: every default applied)\n\n```ron\n{scene_text}\n```"
    );
    write_atomic(&dir.join("report.md"), &md)?;

    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>hysfric run</title>\n<style>\
         body{font-family:sans-serif;max-width:960px;margin:2em auto;color:#222}table{border-collapse:collapse;margin-bottom:1em}\
         td{border-bottom:1px solid #ddd;padding:3px 10px;vertical-align:top}td:first-child{color:#555}\
         .warn{background:#fff3cd;border:1px solid #e0c060;padding:.5em 1em}pre{background:#f6f6f6;padding:1em;overflow-x:auto}\
         figure{margin:1em 0}</style></head><body>\n",
    );
    let _ = writeln!(
        html,
        "<h1>hysfric run: {}</h1>\n<p>{}</p>",
        escape(headline),
        escape(subtitle)
    );
    if !warnings.is_empty() {
        html.push_str("<div class=\"warn\"><h2>Warnings</h2><ul>");
        for w in warnings {
            let _ = write!(html, "<li>{}</li>", escape(w));
        }
        html.push_str("</ul></div>\n");
    }
    for (title, rows) in sections {
        let _ = writeln!(html, "<h2>{title}</h2><table>");
        for (k, v) in rows {
            let _ = writeln!(html, "<tr><td>{}</td><td>{}</td></tr>", escape(k), escape(v));
        }
        html.push_str("</table>\n");
    }
    html.push_str("<h2>Plots</h2>\n");
    for (name, svg) in plots.iter() {
        let body = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
        let _ = writeln!(
            html,
            "<figure id=\"{name}\">{body}<figcaption>{name}</figcaption></figure>"
        );
    }
    let _ = writeln!(html, "<h2>Files</h2><p>{}</p>", escape(&written.join(", ")));
    let _ = writeln!(
        html,
        "<h2>Scene (resolved: every default applied)</h2><pre>{}</pre>",
        escape(scene_text)
    );
    html.push_str("</body></html>\n");
    write_atomic(&dir.join("report.html"), &html)
}
