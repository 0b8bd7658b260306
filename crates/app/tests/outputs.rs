//! What a run writes for people to look at, opened and checked against the run's own
//! numbers: the ParaView files (counts, the closed seam, the contact force summing to the
//! load, the dissipation field integrating to µ_energy), the `.pvd` listing every snapshot,
//! the plots (axes and series), the report (the summary's µ), and the log modes.

use std::path::Path;
use std::process::{Command, Output};

mod common;

use common::{hysfric, stderr};

/// A parsed `.vtu`: counts, and every DataArray by name.
struct Vtu {
    points: usize,
    cells: usize,
    arrays: std::collections::HashMap<String, (usize, Vec<f64>)>,
}

impl Vtu {
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{} is not XML: {e}", path.display()));
        let piece = doc.descendants().find(|n| n.has_tag_name("Piece")).expect("a Piece");
        let count = |k: &str| piece.attribute(k).unwrap().parse::<usize>().unwrap();
        let arrays = doc
            .descendants()
            .filter(|n| n.has_tag_name("DataArray"))
            .map(|n| {
                let comps = n.attribute("NumberOfComponents").map_or(1, |c| c.parse().unwrap());
                let values = n
                    .text()
                    .unwrap_or("")
                    .split_whitespace()
                    .map(|v| v.parse::<f64>().unwrap())
                    .collect();
                (n.attribute("Name").unwrap().to_string(), (comps, values))
            })
            .collect();
        Self {
            points: count("NumberOfPoints"),
            cells: count("NumberOfCells"),
            arrays,
        }
    }

    fn array(&self, name: &str) -> &[f64] {
        &self.arrays.get(name).unwrap_or_else(|| panic!("no {name}")).1
    }
}

/// `hysfric -q run --out r --set S…` of the default scene in `dir`, which must succeed.
fn quiet_run(dir: &Path, sets: &[&str]) -> Output {
    let mut args = vec!["-q", "run", "--out", "r"];
    for set in sets {
        args.extend(["--set", set]);
    }
    let o = hysfric(&args, dir);
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// Area of quad `c` of `vtu` in the reference configuration (points minus displacements).
fn reference_area(vtu: &Vtu, c: usize) -> f64 {
    let (pts, u, conn) = (
        vtu.array("Points"),
        vtu.array("displacement_um"),
        vtu.array("connectivity"),
    );
    let x: Vec<[f64; 2]> = (0..4)
        .map(|k| {
            let p = conn[4 * c + k] as usize;
            [pts[3 * p] - u[3 * p], pts[3 * p + 1] - u[3 * p + 1]]
        })
        .collect();
    0.5 * (0..4)
        .map(|a| x[a][0] * x[(a + 1) % 4][1] - x[(a + 1) % 4][0] * x[a][1])
        .sum::<f64>()
}

/// The transient run's files: `.vtu` counts with the seam written twice, the contact force
/// summing to p̄λ, the dissipation integrating to µ_energy p̄ λ², the `.pvd` listing every
/// snapshot, plots with their axes and series, and the report with the summary's µ.
#[test]
fn a_transient_run_writes_fields_plots_and_a_report_that_agree_with_its_summary() {
    let dir = tempfile::tempdir().unwrap();
    let o = quiet_run(
        dir.path(),
        &[
            "mesh.contact_size_um=1.0",
            "loading.max_periods=2",
            "output.vtk_every=40",
        ],
    );
    assert!(stderr(&o).is_empty(), "-q prints nothing on stderr: {}", stderr(&o));
    let run = dir.path().join("r");
    let s = summary(&run);
    let (elements, nodes) = (
        s["elements"].as_u64().unwrap() as usize,
        s["nodes"].as_u64().unwrap() as usize,
    );
    let (mu_force, mu_energy) = (s["mu_force"].as_f64().unwrap(), s["mu_energy"].as_f64().unwrap());
    let (lambda, pressure) = (100.0, 1.0);

    // The .pvd: two parts per snapshot, every file there, times increasing; one snapshot at
    // the end of the indentation, one every 40 sliding steps and the last.
    let pvd = std::fs::read_to_string(run.join("run.pvd")).unwrap();
    let doc = roxmltree::Document::parse(&pvd).unwrap();
    let sets: Vec<(f64, String)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .map(|n| {
            (
                n.attribute("timestep").unwrap().parse().unwrap(),
                n.attribute("file").unwrap().to_string(),
            )
        })
        .collect();
    let steps = s["sliding_steps"].as_u64().unwrap() as usize;
    let snapshots = 1 + steps / 40 + usize::from(!steps.is_multiple_of(40));
    assert_eq!(sets.len(), 2 * snapshots, "{pvd}");
    assert!(sets.windows(2).all(|w| w[1].0 >= w[0].0), "times increase");
    for (_, f) in &sets {
        assert!(run.join(f).exists(), "{f} listed but missing");
    }
    let cells_written = std::fs::read_dir(run.join("vtk")).unwrap().count();
    assert_eq!(cells_written, 2 * snapshots, "every file written is listed");

    // The last cell snapshot.
    let last = Vtu::read(&run.join(&sets[sets.len() - 2].1));
    assert_eq!(last.cells, elements);
    let seam = last.points - nodes;
    assert!(seam > 0, "the periodic seam is written twice");
    let (pts, u) = (last.array("Points"), last.array("displacement_um"));
    let reference = |p: usize| [pts[3 * p] - u[3 * p], pts[3 * p + 1] - u[3 * p + 1]];
    let x_max = (0..last.points)
        .map(|p| reference(p)[0])
        .fold(f64::NEG_INFINITY, f64::max);
    for p in nodes..last.points {
        let r = reference(p);
        assert!((r[0] - x_max).abs() < 1e-6, "a duplicate is on the seam's far side");
        let twin = (0..nodes)
            .find(|&q| (reference(q)[0] - (r[0] - lambda)).abs() < 1e-6 && (reference(q)[1] - r[1]).abs() < 1e-6)
            .expect("its twin one period back");
        for c in 0..2 {
            assert!(
                (u[3 * p + c] - u[3 * twin + c]).abs() < 1e-9,
                "same displacement as its twin"
            );
        }
    }
    // The surface's force on the rubber carries the load: Σ F_y = p̄ λ.
    let force = last.array("contact_force_um_mpa");
    let fy: f64 = (0..last.points).map(|p| force[3 * p + 1]).sum();
    assert!(
        (fy - pressure * lambda).abs() < 1e-4 * pressure * lambda,
        "Σ F_y = {fy}"
    );
    // The contact pressure integrates (trapezoid over the face's current x) to ≈ p̄ λ.
    let (p_c, on) = (last.array("contact_pressure_mpa"), last.array("on_face"));
    let mut face: Vec<(f64, f64)> = (0..nodes)
        .filter(|&p| on[p] == 1.0)
        .map(|p| (pts[3 * p], p_c[p]))
        .collect();
    face.sort_by(|a, b| a.0.total_cmp(&b.0));
    let integral: f64 = (0..face.len())
        .map(|k| {
            let (a, b) = (face[k], face[(k + 1) % face.len()]);
            0.5 * (a.1 + b.1) * (b.0 - a.0).rem_euclid(lambda)
        })
        .sum();
    assert!(
        (integral - pressure * lambda).abs() < 0.02 * pressure * lambda,
        "∫ p dx = {integral}"
    );
    // The dissipation field over the last period integrates to the history's ALLCD over that
    // period (µ_energy p̄ λ² once the stored energy is periodic: µ_energy also books ΔALLSE).
    let history = std::fs::read_to_string(run.join("history.csv")).unwrap();
    let rows: Vec<Vec<f64>> = history
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let end = rows.last().unwrap();
    let start = rows.iter().rev().find(|r| r[1] <= end[1] - lambda + 1e-9).unwrap();
    let allcd = end[6] - start[6];
    let d = last.array("dissipation_mj_m3");
    let dissipated: f64 = (0..last.cells).map(|c| d[c] * reference_area(&last, c)).sum();
    assert!(
        (dissipated - allcd).abs() < 1e-6 * allcd,
        "{dissipated} against ΔALLCD {allcd}"
    );
    let steady_share = mu_energy * pressure * lambda * lambda;
    assert!(
        (dissipated - steady_share).abs() < 0.02 * steady_share,
        "{dissipated} against µ_energy p̄λ² {steady_share}"
    );
    // Stress fields are there, finite, and the pressure is −tr σ/3.
    let (sigma, p) = (last.array("cauchy_stress_mpa"), last.array("pressure_mpa"));
    for c in 0..last.cells {
        let tr = sigma[6 * c] + sigma[6 * c + 1] + sigma[6 * c + 2];
        assert!((p[c] + tr / 3.0).abs() < 1e-6 * (1.0 + p[c].abs()));
    }
    // The indentation snapshot's surface sits at shift 0: its top at x = 0, y = 0.
    let surface = Vtu::read(&run.join(&sets[1].1));
    assert_eq!(surface.cells, 1);
    let sp = surface.array("Points");
    let top = (0..surface.points)
        .max_by(|&a, &b| sp[3 * a + 1].total_cmp(&sp[3 * b + 1]))
        .unwrap();
    assert!(sp[3 * top].abs() < 0.1 && sp[3 * top + 1].abs() < 1e-9);

    // Plots: XML with their axes and series.
    // (file, texts, solid series: dashed ones are drawn as short dashes, points as circles)
    for (file, texts, solid) in [
        (
            "mu_history.svg",
            vec!["time (s)", "µ_force per step", "period means", "steady window"],
            1,
        ),
        (
            "contact_pressure.svg",
            vec!["contact pressure (MPa)", "end of indentation", "Westergaard"],
            2,
        ),
        (
            "deformed_face.svg",
            vec!["y (µm)", "rubber face (deformed)", "rigid surface"],
            1,
        ),
    ] {
        let svg = std::fs::read_to_string(run.join(file)).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{file}: {e}"));
        let text: String = doc.descendants().filter_map(|n| n.text()).collect::<Vec<_>>().join("|");
        for t in texts {
            assert!(text.contains(t), "{file} lacks '{t}'");
        }
        // The series are polylines of many points (axes and ticks are two-point ones).
        let series = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .filter(|n| {
                n.attribute("points")
                    .is_some_and(|p| p.split_whitespace().count() >= 20)
            })
            .count();
        assert!(series >= solid, "{file}: {series} series drawn");
        if file == "mu_history.svg" {
            let dots = doc.descendants().filter(|n| n.has_tag_name("circle")).count();
            assert!(dots >= 2, "the period means: {dots} dots");
        }
    }

    // The report holds the summary's µ and embeds the plots.
    let md = std::fs::read_to_string(run.join("report.md")).unwrap();
    let html = std::fs::read_to_string(run.join("report.html")).unwrap();
    for m in [mu_force, mu_energy] {
        let shown = format!("{m:.5}");
        assert!(md.contains(&shown) && html.contains(&shown), "report lacks {shown}");
    }
    assert!(md.contains("![mu_history.svg](mu_history.svg)"));
    assert_eq!(html.matches("<svg").count(), 3, "three plots inlined");
    assert!(
        !html.contains("src=\""),
        "self-contained: nothing loaded from elsewhere"
    );
    let said = String::from_utf8_lossy(&o.stdout);
    for f in [
        "summary.json",
        "history.csv",
        "run.pvd",
        "mu_history.svg",
        "report.html",
    ] {
        assert!(said.contains(f), "the written line lacks {f}: {said}");
    }
}

/// The steady-state procedure writes the same fields once; its dissipation field integrates
/// to µ_energy p̄ λ² (the per-element split of its row integral) and its contact forces to
/// p̄ λ. `--log-json` makes every log line a JSON object.
#[test]
fn the_steady_state_writes_its_fields_once_and_logs_as_json() {
    let dir = tempfile::tempdir().unwrap();
    let o = hysfric(
        &[
            "-v",
            "--log-json",
            "run",
            "--out",
            "s",
            "--set",
            "mesh.contact_size_um=1.0",
            "--set",
            "procedure=SteadyState",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let logs = stderr(&o);
    assert!(logs.lines().count() > 2, "-v logs: {logs}");
    for line in logs.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("not JSON ({e}): {line}"));
        assert!(v.get("level").is_some() && v.get("fields").is_some(), "{line}");
    }
    let run = dir.path().join("s");
    let s = summary(&run);
    let vtu = Vtu::read(&run.join("vtk/cell_0000.vtu"));
    assert!(!run.join("vtk/cell_0001.vtu").exists(), "one snapshot");
    assert_eq!(vtu.cells, s["elements"].as_u64().unwrap() as usize);
    let d = vtu.array("dissipation_mj_m3");
    let dissipated: f64 = (0..vtu.cells).map(|c| d[c] * reference_area(&vtu, c)).sum();
    let expected = s["mu_energy"].as_f64().unwrap() * 1.0 * 100.0 * 100.0;
    assert!(
        (dissipated - expected).abs() < 1e-6 * expected,
        "{dissipated} against {expected}"
    );
    let force = vtu.array("contact_force_um_mpa");
    let fy: f64 = (0..vtu.points).map(|p| force[3 * p + 1]).sum();
    assert!((fy - 100.0).abs() < 1e-4, "Σ F_y = {fy}");
    assert!(!run.join("mu_history.svg").exists(), "no history to plot");
    let html = std::fs::read_to_string(run.join("report.html")).unwrap();
    assert!(html.contains(&format!("{:.5}", s["mu_force"].as_f64().unwrap())));
}

/// A second, independent reader: meshio (Python) from a virtual environment the test
/// creates, reading the `.vtu` and agreeing with ours on the counts and the dissipation
/// integral. Needs python3 with venv and PyPI (`cargo test --release -p hysfric --test
/// outputs -- --ignored`).
#[test]
#[ignore = "creates a Python venv and installs meshio from PyPI"]
fn meshio_reads_the_cell_files() {
    let dir = tempfile::tempdir().unwrap();
    quiet_run(dir.path(), &["mesh.contact_size_um=1.0", "procedure=SteadyState"]);
    let venv = Path::new(env!("CARGO_TARGET_TMPDIR")).join("meshio-venv");
    let python = venv.join("bin/python");
    if !python.exists() {
        let made = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&venv)
            .status()
            .unwrap();
        assert!(made.success(), "python3 -m venv failed");
    }
    let pip = Command::new(&python)
        .args(["-m", "pip", "install", "-q", "meshio"])
        .output()
        .unwrap();
    assert!(pip.status.success(), "{}", String::from_utf8_lossy(&pip.stderr));
    let script = r#"
import sys, meshio, numpy as np
m = meshio.read(sys.argv[1])
q = m.cells_dict["quad"]
x = (m.points[:, :2] - m.point_data["displacement_um"][:, :2])[q]
a = 0.5 * np.sum(x[:, :, 0] * np.roll(x[:, :, 1], -1, axis=1) - np.roll(x[:, :, 0], -1, axis=1) * x[:, :, 1], axis=1)
d = m.cell_data["dissipation_mj_m3"][0].ravel()
print(len(m.points), len(q), float((d * a).sum()), float(m.point_data["contact_force_um_mpa"][:, 1].sum()))
"#;
    let run = dir.path().join("r");
    let read = Command::new(&python)
        .arg("-c")
        .arg(script)
        .arg(run.join("vtk/cell_0000.vtu"))
        .output()
        .unwrap();
    assert!(read.status.success(), "{}", String::from_utf8_lossy(&read.stderr));
    let out = String::from_utf8_lossy(&read.stdout);
    let v: Vec<f64> = out.split_whitespace().map(|x| x.parse().unwrap()).collect();
    let ours = Vtu::read(&run.join("vtk/cell_0000.vtu"));
    assert_eq!(v[0] as usize, ours.points);
    assert_eq!(v[1] as usize, ours.cells);
    let s = summary(&run);
    let expected = s["mu_energy"].as_f64().unwrap() * 1e4;
    assert!(
        (v[2] - expected).abs() < 1e-6 * expected,
        "meshio's integral {} against {expected}",
        v[2]
    );
    assert!((v[3] - 100.0).abs() < 1e-4, "meshio's Σ F_y {}", v[3]);
}

/// The headless look: `scripts/render-report.sh` renders a run's report and every plot with
/// headless Chromium (installing Debian's `chromium` when missing) without an error, into
/// non-empty PNGs (`cargo test --release -p hysfric --test outputs -- --ignored`).
#[test]
#[ignore = "needs headless Chromium (the script installs Debian's package)"]
fn the_report_renders_in_headless_chromium() {
    let dir = tempfile::tempdir().unwrap();
    quiet_run(dir.path(), &["mesh.contact_size_um=1.0", "loading.max_periods=2"]);
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scripts/render-report.sh");
    let r = Command::new("bash")
        .arg(script)
        .arg(dir.path().join("r"))
        .arg(dir.path().join("png"))
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for png in ["report", "mu_history", "contact_pressure", "deformed_face"] {
        let bytes = std::fs::read(dir.path().join(format!("png/{png}.png"))).unwrap();
        assert!(bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"), "{png}.png");
    }
}
