//! The study table from whatever has finished: each task's state read from its
//! `summary.json` header, and the study-style table (Markdown and CSV) of µ_force, µ_energy,
//! µ0, h, the contact fraction, the material's E' and tan δ at v/λ, the steady flag, the
//! energy balance error and the steps in which the rubber crosses a contact.

use std::fmt::Write as _;
use std::path::Path;

use postproc::vtk::escape;

use crate::error::AppError;
use crate::output::{write_atomic, Provenance};
use crate::plots::render;
use crate::plots::sweep::{mu_temperature, SweepPoint};

use super::manifest::{Manifest, Task};

/// Where a task stands.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskState {
    /// Its directory holds a complete summary with its hash.
    Done,
    /// It ran and stopped: the first line of its error.
    Failed(String),
    /// No summary of this scene yet (none, or one of another hash).
    Missing,
}

/// The state of `task` in the study directory `dir`.
pub fn task_state(dir: &Path, task: &Task) -> TaskState {
    if let Some(e) = &task.error {
        return TaskState::Failed(first_line(e));
    }
    match Provenance::read(&dir.join(&task.name)) {
        Some(p) if Some(&p.scene_hash) == task.hash.as_ref() => {
            if p.complete {
                TaskState::Done
            } else {
                TaskState::Failed(first_line(p.error.as_deref().unwrap_or("stopped without a message")))
            }
        }
        _ => TaskState::Missing,
    }
}

fn first_line(text: &str) -> String {
    text.lines().next().unwrap_or("").to_string()
}

/// A collected study.
#[derive(Debug, Clone, PartialEq)]
pub struct Collection {
    /// The table, as written to `table.md`.
    pub table: String,
    /// Failed tasks: index, name and the first line of the error.
    pub failed: Vec<(usize, String, String)>,
    /// Tasks without a result yet: index and name.
    pub missing: Vec<(usize, String)>,
    /// Tasks in the study.
    pub tasks: usize,
}

impl Collection {
    /// Whether every task is done.
    pub fn is_complete(&self) -> bool {
        self.failed.is_empty() && self.missing.is_empty()
    }
}

/// Reads every task's state and summary and writes `dir/table.md` and `dir/table.csv`.
pub fn collect(manifest: &Manifest, dir: &Path) -> Result<Collection, AppError> {
    let mut md = String::from("| scene | µ_force | µ_energy | µ0 | h (µm) | contact fraction | E' at v/λ (MPa) | tan δ at v/λ | steady | balance error (fraction) | steps a contact | status |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let mut csv = String::from("scene,mu_force,mu_energy,mu_semi_analytical,penetration_um,contact_fraction,storage_at_excitation_mpa,tan_delta_at_excitation,steady,energy_balance_error,steps_per_contact,status\n");
    let mut failed = Vec::new();
    let mut missing = Vec::new();
    let mut points = Vec::new();
    let mut runs = Vec::new();
    for task in &manifest.tasks {
        let state = task_state(dir, task);
        let status = match &state {
            TaskState::Done => "ok".to_string(),
            TaskState::Failed(e) => {
                failed.push((task.index, task.name.clone(), e.clone()));
                format!("failed: {}", e.replace('|', "/").replace(',', ";"))
            }
            TaskState::Missing => {
                missing.push((task.index, task.name.clone()));
                "missing".to_string()
            }
        };
        let summary = (state == TaskState::Done)
            .then(|| std::fs::read_to_string(dir.join(&task.name).join("summary.json")).ok())
            .flatten()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .unwrap_or(serde_json::Value::Null);
        let cells = row(&summary);
        let mu = summary
            .get("mu_force")
            .or_else(|| summary.get("mu_spectral"))
            .and_then(|m| m.as_f64());
        let temperature = summary.pointer("/scene/temperature_c").and_then(|t| t.as_f64());
        if let (Some(mu), Some(temperature_c)) = (mu, temperature) {
            points.push(SweepPoint {
                name: task.name.clone(),
                temperature_c,
                mu,
            });
        }
        runs.push((task.name.clone(), cells.clone(), status.clone()));
        let _ = writeln!(
            md,
            "| {} | {} | {status} |",
            task.name.replace('|', "/"),
            cells.join(" | ")
        );
        let _ = writeln!(csv, "{},{},{status}", task.name.replace(',', ";"), cells.join(","));
    }
    write_atomic(&dir.join("table.md"), &md)?;
    write_atomic(&dir.join("table.csv"), &csv)?;
    let plot = mu_temperature(&points).map(|f| render(&f));
    let plot_file = dir.join("mu_temperature.svg");
    match &plot {
        Some(svg) => write_atomic(&plot_file, svg)?,
        // An earlier collection's plot of other tasks must not stay.
        None if plot_file.exists() => std::fs::remove_file(&plot_file).map_err(|source| AppError::Io {
            path: plot_file,
            source,
        })?,
        None => {}
    }
    write_atomic(&dir.join("report.html"), &sweep_report(dir, &runs, plot.as_deref()))?;
    Ok(Collection {
        table: md,
        failed,
        missing,
        tasks: manifest.tasks.len(),
    })
}

const COLUMNS: [&str; 10] = [
    "µ_force",
    "µ_energy",
    "µ0",
    "h (µm)",
    "contact fraction",
    "E' at v/λ (MPa)",
    "tan δ at v/λ",
    "steady",
    "balance error",
    "steps a contact",
];

/// The sweep's `report.html`: the µ(T) plot (when there is one) and the table, each task's
/// name linking to its own `report.html` when it has one.
fn sweep_report(dir: &Path, runs: &[(String, Vec<String>, String)], plot: Option<&str>) -> String {
    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>hysfric sweep</title>\n<style>\
         body{font-family:sans-serif;margin:2em;color:#222}table{border-collapse:collapse}\
         td,th{border-bottom:1px solid #ddd;padding:3px 8px;text-align:right}td:first-child,th:first-child{text-align:left}\
         .bad{color:#b00}</style></head><body>\n",
    );
    let _ = writeln!(html, "<h1>hysfric sweep: {} scenes</h1>", runs.len());
    if let Some(svg) = plot {
        let body = svg.find("<svg").map_or(svg, |i| &svg[i..]);
        let _ = writeln!(
            html,
            "<figure>{body}<figcaption>µ against temperature; points: the study's Table 3</figcaption></figure>"
        );
    }
    html.push_str("<table><tr><th>scene</th>");
    for c in COLUMNS {
        let _ = write!(html, "<th>{}</th>", escape(c));
    }
    html.push_str("<th>status</th></tr>\n");
    for (name, cells, status) in runs {
        let link = if dir.join(name).join("report.html").exists() {
            format!("<a href=\"{0}/report.html\">{1}</a>", escape(name), escape(name))
        } else {
            escape(name)
        };
        let _ = write!(html, "<tr><td>{link}</td>");
        for c in cells {
            let _ = write!(html, "<td>{}</td>", escape(c));
        }
        let class = if status == "ok" { "" } else { " class=\"bad\"" };
        let _ = writeln!(html, "<td{class}>{}</td></tr>", escape(status));
    }
    html.push_str("</table></body></html>\n");
    html
}

/// The table's cells of one summary (dashes for what it lacks).
fn row(v: &serde_json::Value) -> Vec<String> {
    let mu = if v.get("mu_force").is_some() {
        field(v, "mu_force")
    } else {
        field(v, "mu_spectral")
    };
    vec![
        mu,
        field(v, "mu_energy"),
        field(v, "mu_semi_analytical"),
        field(v, "penetration_um"),
        field(v, "contact_fraction"),
        field(v, "storage_at_excitation_mpa"),
        field(v, "tan_delta_at_excitation"),
        v.get("steady").map_or("–".into(), |s| s.to_string()),
        field(v, "energy_balance_error"),
        field(v, "steps_per_contact"),
    ]
}

fn field(v: &serde_json::Value, k: &str) -> String {
    v.get(k).and_then(|x| x.as_f64()).map_or("–".into(), |x| {
        if x != 0.0 && x.abs() < 0.01 {
            format!("{x:.3e}")
        } else {
            format!("{x:.4}")
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::write_summary;
    use crate::scene::Scene;

    /// Done, failed, missing and stale (another hash) tasks are told apart, and only a done
    /// task's numbers enter the table.
    #[test]
    fn collect_tells_the_states_apart() {
        let dir = tempfile::tempdir().unwrap();
        let scene = Scene::default_scene(&[]).unwrap().resolved().unwrap();
        let task = |index: usize, name: &str| Task {
            index,
            name: name.into(),
            source: format!("{name}.ron").into(),
            scene: Some(format!("scenes/{index:04}.ron").into()),
            hash: Some(format!("h{index}")),
            error: None,
            chain: None,
        };
        let mut tasks = vec![task(0, "done"), task(1, "failed"), task(2, "missing"), task(3, "stale")];
        tasks.push(Task {
            scene: None,
            hash: None,
            error: Some("bad.ron:1:7: unexpected end\nmore".into()),
            ..task(4, "broken")
        });
        let m = Manifest {
            format: 1,
            hysfric_version: "t".into(),
            overrides: vec![],
            tasks,
        };
        let mu = serde_json::json!({"mu_force": 0.0189, "steady": true});
        write_summary(&dir.path().join("done"), &Provenance::complete("h0"), Some(&mu), &scene).unwrap();
        let failed = Provenance::failed("h1", "contact search: gave up\nat step 3");
        write_summary::<()>(&dir.path().join("failed"), &failed, None, &scene).unwrap();
        write_summary(
            &dir.path().join("stale"),
            &Provenance::complete("old"),
            Some(&mu),
            &scene,
        )
        .unwrap();
        let c = collect(&m, dir.path()).unwrap();
        assert_eq!(
            c.failed,
            vec![
                (1, "failed".into(), "contact search: gave up".into()),
                (4, "broken".into(), "bad.ron:1:7: unexpected end".into())
            ]
        );
        assert_eq!(c.missing, vec![(2, "missing".into()), (3, "stale".into())]);
        assert!(!c.is_complete());
        assert!(c.table.contains("| done | 0.0189 |"), "{}", c.table);
        assert!(c.table.contains("| stale | – |"), "{}", c.table);
        let csv = std::fs::read_to_string(dir.path().join("table.csv")).unwrap();
        assert_eq!(csv.lines().count(), 6);
    }
}
