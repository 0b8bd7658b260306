//! The plots of one run, written beside its results:
//! - `mu_history.svg`: µ_force(t) = −F_x/F_y step by step, the steady window (the last period,
//!   which µ_force averages) shaded and each period's mean as a point;
//! - `contact_pressure.svg`: the contact pressure over one period at the end of the
//!   indentation and at the end (steady sliding), with Westergaard's closed form for the
//!   same load (single sine only) dashed;
//! - `deformed_face.svg`: the deformed contact face and the rigid surface at the end, near
//!   the contact.

use std::path::Path;

use fe_core::contact_assembly::ContactNode;
use postproc::closed_form::westergaard_pressure;

use super::{render, Figure, Panel, Series};
use crate::error::AppError;
use crate::output::{write_atomic, RunResult};

/// Writes the run's plots into `dir`; returns each file's name and SVG text.
pub fn write(
    dir: &Path,
    result: &RunResult,
    mean_pressure_mpa: f64,
    period_um: f64,
) -> Result<Vec<(String, String)>, AppError> {
    let mut written = Vec::new();
    let mut put = |name: &str, figure: Figure| -> Result<(), AppError> {
        let svg = render(&figure);
        write_atomic(&dir.join(name), &svg)?;
        written.push((name.to_string(), svg));
        Ok(())
    };
    if let Some(f) = mu_history(result, period_um) {
        put("mu_history.svg", f)?;
    }
    put(
        "contact_pressure.svg",
        contact_pressure(result, mean_pressure_mpa, period_um),
    )?;
    put("deformed_face.svg", deformed_face(result, period_um))?;
    Ok(written)
}

/// µ_force over time, the steady window and the per-period means (`None` without a slide).
pub fn mu_history(result: &RunResult, period_um: f64) -> Option<Figure> {
    let samples = &result.history.samples;
    let last = samples.last()?;
    let sliding = result.summary.sliding.as_ref()?;
    let mu: Vec<(f64, f64)> = samples
        .iter()
        .skip(1)
        .filter(|s| s.force_y != 0.0)
        .map(|s| (s.time_s, -s.force_x / s.force_y))
        .collect();
    let time_at = |slide: f64| {
        samples
            .iter()
            .find(|s| s.slide_um >= slide - 1e-9)
            .map_or(last.time_s, |s| s.time_s)
    };
    let means: Vec<(f64, f64)> = sliding
        .period_mu_force
        .iter()
        .enumerate()
        .map(|(k, &m)| (time_at(result.steady_from_um + (k as f64 + 0.5) * period_um), m))
        .collect();
    let window = (time_at(last.slide_um - period_um), last.time_s);
    Some(Figure {
        title: format!(
            "µ_force over time: {:.5} (µ_energy {:.5})",
            sliding.estimates.mu_force, sliding.estimates.mu_energy
        ),
        x_label: "time (s)".into(),
        log_x: false,
        panels: vec![Panel {
            y_label: "µ = −F_x/F_y".into(),
            log_y: false,
            series: vec![
                Series::line("µ_force per step", mu),
                Series::points("period means", means),
            ],
            spans: vec![(window.0, window.1, "steady window (last period)".into())],
            y_range: None,
        }],
        markers: vec![(time_at(result.steady_from_um), "end of acceleration".into())],
        legend: super::LegendAt::UpperRight,
    })
}

/// One period of contact pressure against x measured from the asperity top, centred.
fn pressure_series(label: &str, nodes: &[ContactNode], top: f64, period_um: f64) -> Series {
    let mut points: Vec<(f64, f64)> = nodes
        .iter()
        .map(|n| {
            let x = n.position[0] - top;
            (x - period_um * (x / period_um).round(), n.pressure)
        })
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    Series::line(label, points)
}

/// x of the highest point of a sampled surface line (the asperity top in the cell frame).
fn top_of(line: &[(f64, f64)]) -> f64 {
    line.iter()
        .copied()
        .fold((0.0, f64::NEG_INFINITY), |a, p| if p.1 > a.1 { p } else { a })
        .0
}

/// The contact pressure at the end of the indentation and at the end, with Westergaard's.
pub fn contact_pressure(result: &RunResult, mean_pressure_mpa: f64, period_um: f64) -> Figure {
    let mut series = Vec::new();
    if !result.indentation_nodes.is_empty() {
        let top = top_of(&result.indentation_surface_line);
        series.push(pressure_series(
            "end of indentation",
            &result.indentation_nodes,
            top,
            period_um,
        ));
    }
    let end = if result.summary.sliding.is_some() {
        "steady sliding (end)"
    } else if result.summary.steady_state.is_some() {
        "steady state"
    } else {
        "end"
    };
    if result.summary.sliding.is_some() || result.summary.steady_state.is_some() || series.is_empty() {
        series.push(pressure_series(
            end,
            &result.contact_nodes,
            top_of(&result.surface_line),
            period_um,
        ));
    }
    if let Some(w) = &result.summary.westergaard {
        let a = 0.5 * w.contact_fraction * period_um;
        let n = 801;
        let points = (0..n)
            .map(|i| {
                let x = -0.5 * period_um + period_um * i as f64 / (n - 1) as f64;
                (x, westergaard_pressure(x, mean_pressure_mpa, a, period_um))
            })
            .collect();
        series.push(Series::dashed("Westergaard (small strain, same load)", points));
    }
    Figure {
        title: format!("contact pressure over one period (p̄ = {mean_pressure_mpa} MPa)"),
        x_label: "x from the asperity top (µm)".into(),
        log_x: false,
        panels: vec![Panel {
            y_label: "contact pressure (MPa)".into(),
            log_y: false,
            series,
            spans: Vec::new(),
            y_range: None,
        }],
        markers: Vec::new(),
        legend: super::LegendAt::UpperRight,
    }
}

/// The deformed face and the rigid surface at the end, over the contact and a margin of its
/// width on each side (the whole period when the contact is wide).
pub fn deformed_face(result: &RunResult, period_um: f64) -> Figure {
    let top = top_of(&result.surface_line);
    let centred = |x: f64| {
        let d = x - top;
        d - period_um * (d / period_um).round()
    };
    let in_contact: Vec<f64> = result
        .contact_nodes
        .iter()
        .filter(|n| n.pressure > 0.0)
        .map(|n| centred(n.position[0]))
        .collect();
    let (lo, hi) = in_contact
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let (lo, hi) = if lo.is_finite() && hi - lo < 0.5 * period_um {
        let margin = (hi - lo).max(0.02 * period_um);
        ((lo - margin).max(-0.5 * period_um), (hi + margin).min(0.5 * period_um))
    } else {
        (-0.5 * period_um, 0.5 * period_um)
    };
    let keep = |x: f64| x >= lo && x <= hi;
    let mut face: Vec<(f64, f64)> = result
        .contact_nodes
        .iter()
        .map(|n| (centred(n.position[0]), n.position[1]))
        .filter(|p| keep(p.0))
        .collect();
    face.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut surface: Vec<(f64, f64)> = result
        .surface_line
        .iter()
        .map(|&(x, y)| (centred(x), y))
        .filter(|p| keep(p.0))
        .collect();
    surface.sort_by(|a, b| a.0.total_cmp(&b.0));
    Figure {
        title: "deformed contact face and rigid surface at the end".into(),
        x_label: "x from the asperity top (µm)".into(),
        log_x: false,
        panels: vec![Panel {
            y_label: "y (µm)".into(),
            log_y: false,
            series: vec![
                Series::line("rubber face (deformed)", face),
                Series::dashed("rigid surface", surface),
            ],
            spans: Vec::new(),
            y_range: None,
        }],
        markers: Vec::new(),
        legend: super::LegendAt::UpperRight,
    }
}
