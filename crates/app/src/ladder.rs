//! `hysfric bench --ladder`: the refinement ladder that the presets' published errors come
//! from.
//!
//! For each cell (by default A and B at 25 °C and A at −35 °C on the default scene's rubber,
//! or the scenes given) the rungs are the `Accurate` preset with one knob moved: the face
//! element size `h` and the slide increment `Δs` (each ×2 and /2 from `Accurate`'s automatic
//! choice), the block height (two periods), the Prony band fold (`Fast`'s margin), the Newton
//! tolerance and the steady test (`Fast`'s), and the `Fast` preset and the plain defaults. The
//! finest rung refines `h` and `Δs` both (/2) and keeps every Prony term. Each rung's µ_force
//! and penetration are compared with the finest rung's; its wall time with `Accurate`'s.
//!
//! The rungs run as one local sweep (`crate::study`) into `OUT/`: a rung already done is
//! skipped, so an interrupted ladder continues where it stopped. Writes `OUT/ladder.md`
//! (a Markdown table per cell), `OUT/ladder.csv` and `OUT/ladder.svg` (wall time against
//! µ_force error, log–log).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::error::AppError;
use crate::plots::{Figure, LegendAt, Panel, Series};
use crate::scene::Scene;

/// One cell of the ladder.
#[derive(Debug, Clone)]
pub struct Cell {
    /// Name (the prefix of its rungs' directories).
    pub name: String,
    /// Its scene file (`None`: the built-in default scene).
    pub file: Option<PathBuf>,
    /// Overrides on that scene, before each rung's.
    pub base: Vec<String>,
}

impl Cell {
    /// The cell's scene with `overrides`.
    pub fn scene(&self, overrides: &[String]) -> Result<Scene, AppError> {
        let all: Vec<String> = self.base.iter().chain(overrides).cloned().collect();
        match &self.file {
            None => Scene::default_scene(&all),
            Some(path) => Scene::load(path, &all),
        }
    }
}

/// The built-in cells: A (λ = 100 µm) and B (λ = 11.11 µm, block 5λ as in the paper
/// scenes) at 25 °C, and A at −35 °C, on the default scene's 40-term rubber.
pub fn builtin_cells() -> Vec<Cell> {
    let cell = |name: &str, o: &[&str]| Cell {
        name: name.into(),
        file: None,
        base: o.iter().map(|s| s.to_string()).collect(),
    };
    vec![
        cell("A_25C", &[]),
        cell(
            "B_25C",
            &[
                "surface=Sine(wavelength_um: 11.11, amplitude_um: 1.0)",
                "block.height_um=55.55",
            ],
        ),
        cell("A_m35C", &["temperature_c=-35.0"]),
    ]
}

/// One rung: a name, the knob it moves and the overrides on the cell's scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Rung {
    /// Name (the suffix of its directory).
    pub name: String,
    /// What it moves, in words.
    pub knob: String,
    /// Overrides on the cell's scene.
    pub overrides: Vec<String>,
}

/// The name of the finest rung.
pub const FINEST: &str = "finest";

/// The name of the `Accurate` rung (the time reference).
pub const ACCURATE: &str = "accurate";

/// The rungs of a cell whose `Accurate` resolution is `h` µm and `ds` µm (before snapping),
/// with block height `block_um` and period `period_um`.
pub fn rungs(h: f64, ds: f64, block_um: f64, period_um: f64) -> Vec<Rung> {
    let acc = "preset=Accurate".to_string();
    let res = |h: f64, ds: f64| {
        vec![
            acc.clone(),
            format!("mesh.contact_size_um={h:e}"),
            format!("loading.slide_increment_um={ds:e}"),
        ]
    };
    let rung = |name: &str, knob: String, overrides: Vec<String>| Rung {
        name: name.into(),
        knob,
        overrides,
    };
    let mut finest = res(h / 2.0, ds / 2.0);
    finest.push("numerics.prony_band_margin=0".into());
    let mut list = vec![
        rung(
            FINEST,
            format!("h = {:.4} µm, Δs = {:.4} µm, every Prony term", h / 2.0, ds / 2.0),
            finest,
        ),
        rung(
            ACCURATE,
            format!("preset Accurate (h = {h:.4} µm, Δs = {ds:.4} µm)"),
            vec![acc.clone()],
        ),
        rung("fast", "preset Fast".into(), vec!["preset=Fast".into()]),
        rung(
            "default",
            "no preset (every Prony term)".into(),
            vec!["preset=None".into(), "numerics.prony_band_margin=0".into()],
        ),
        rung("h_x2", format!("h = {:.4} µm", 2.0 * h), res(2.0 * h, ds)),
        rung("h_half", format!("h = {:.4} µm", h / 2.0), res(h / 2.0, ds)),
        rung("ds_x2", format!("Δs = {:.4} µm", 2.0 * ds), res(h, 2.0 * ds)),
        rung("ds_half", format!("Δs = {:.4} µm", ds / 2.0), res(h, ds / 2.0)),
    ];
    let two_periods = crate::preset::FAST_BLOCK_PERIODS * period_um;
    if two_periods < block_um {
        list.push(rung(
            "block_2periods",
            format!("block {two_periods:.2} µm (from {block_um:.2})"),
            vec![acc.clone(), format!("block.height_um={two_periods:e}")],
        ));
    }
    list.extend([
        rung(
            "prony_margin100",
            format!("Prony band margin {} (Fast's)", crate::preset::FAST_BAND_MARGIN),
            vec![
                acc.clone(),
                format!("numerics.prony_band_margin={:e}", crate::preset::FAST_BAND_MARGIN),
            ],
        ),
        rung(
            &format!("newton_{:e}", crate::preset::FAST_RELATIVE_TOLERANCE),
            format!(
                "Newton tolerances {:e} on the residual and {:e} of an element on the increment (Fast's)",
                crate::preset::FAST_RELATIVE_TOLERANCE,
                crate::preset::FAST_SLIDING_INCREMENT_TOLERANCE
            ),
            vec![
                acc.clone(),
                format!(
                    "numerics.relative_tolerance={:e}",
                    crate::preset::FAST_RELATIVE_TOLERANCE
                ),
                format!(
                    "numerics.sliding_increment_tolerance={:e}",
                    crate::preset::FAST_SLIDING_INCREMENT_TOLERANCE
                ),
            ],
        ),
        rung(
            "steady_0.02",
            "steady test 0.02 (Fast's)".into(),
            vec![acc, "loading.steady_tolerance=0.02".into()],
        ),
    ]);
    list
}

/// The rungs of `cell`, from its `Accurate` scene's automatic resolution.
pub fn cell_rungs(cell: &Cell) -> Result<Vec<Rung>, AppError> {
    let scene = cell.scene(&["preset=Accurate".into()])?;
    let base = scene.base_dir.as_deref();
    let surface = scene.surface.build_in(base)?;
    let linear = scene.material.linear_viscoelastic(base)?;
    let r = crate::resolution::choose(&scene, &linear, surface.as_ref());
    let ds = r.slide_increment_um.ok_or_else(|| {
        AppError::Invalid(format!(
            "ladder cell {}: the ladder needs a transient sliding scene (loading.speed_mm_s > 0)",
            cell.name
        ))
    })?;
    Ok(rungs(r.contact_size_um, ds, scene.block.height_um, surface.period()))
}

/// Writes every rung of `cells` as a resolved scene file `OUT/rungs/<cell>__<rung>.ron`;
/// returns the files with their cell and rung.
pub fn write_rung_scenes(cells: &[Cell], out: &Path) -> Result<Vec<(PathBuf, String, Rung)>, AppError> {
    let dir = out.join("rungs");
    std::fs::create_dir_all(&dir).map_err(|source| AppError::Io {
        path: dir.clone(),
        source,
    })?;
    let mut files = Vec::new();
    for cell in cells {
        for rung in cell_rungs(cell)? {
            let scene = cell.scene(&rung.overrides)?.resolved()?;
            let text = ron::ser::to_string_pretty(&scene, ron::ser::PrettyConfig::default())
                .map_err(|e| AppError::Invalid(e.to_string()))?;
            let path = dir.join(format!("{}__{}.ron", cell.name, rung.name));
            crate::output::write_atomic(&path, &text)?;
            files.push((path, cell.name.clone(), rung));
        }
    }
    Ok(files)
}

/// One rung's result.
#[derive(Debug, Clone, PartialEq)]
pub struct RungResult {
    /// Cell name.
    pub cell: String,
    /// The rung.
    pub rung: Rung,
    /// µ_force.
    pub mu_force: f64,
    /// Penetration, µm.
    pub penetration_um: f64,
    /// Wall time, s.
    pub wall_s: f64,
    /// Face element size and slide increment used, µm.
    pub contact_size_um: f64,
    /// Slide increment used, µm.
    pub slide_increment_um: f64,
    /// Degrees of freedom.
    pub dofs: usize,
    /// Prony terms in the law.
    pub prony_terms: Option<usize>,
}

/// Reads a rung's `summary.json` (`None`: not there or not complete).
pub fn read_result(dir: &Path, cell: &str, rung: &Rung) -> Option<RungResult> {
    let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    if v.get("complete")?.as_bool() != Some(true) {
        return None;
    }
    let f = |k: &str| v.get(k).and_then(serde_json::Value::as_f64);
    let prony_terms = v
        .pointer("/resolution/prony_band/kept")
        .and_then(serde_json::Value::as_u64)
        .map(|k| k as usize)
        .or_else(|| {
            v.pointer("/scene/material/Viscoelastic/prony")
                .and_then(serde_json::Value::as_array)
                .map(Vec::len)
        });
    Some(RungResult {
        cell: cell.into(),
        rung: rung.clone(),
        mu_force: f("mu_force")?,
        penetration_um: f("penetration_um")?,
        wall_s: f("wall_s")?,
        contact_size_um: f("contact_size_um")?,
        slide_increment_um: f("slide_increment_um")?,
        dofs: f("dofs")? as usize,
        prony_terms,
    })
}

/// A rung's errors against its cell's finest rung and its speed-up on `Accurate`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compared {
    /// (µ_force − µ_finest)/µ_finest.
    pub mu_error: f64,
    /// (h − h_finest)/h_finest of the penetration.
    pub penetration_error: f64,
    /// `Accurate`'s wall time over this rung's.
    pub speedup: f64,
}

/// Each result compared with its cell's finest and `Accurate` rungs (`None` where either
/// is missing).
pub fn compare(results: &[RungResult]) -> Vec<Option<Compared>> {
    let find = |cell: &str, name: &str| results.iter().find(|r| r.cell == cell && r.rung.name == name);
    results
        .iter()
        .map(|r| {
            let finest = find(&r.cell, FINEST)?;
            let accurate = find(&r.cell, ACCURATE)?;
            Some(Compared {
                mu_error: r.mu_force / finest.mu_force - 1.0,
                penetration_error: r.penetration_um / finest.penetration_um - 1.0,
                speedup: accurate.wall_s / r.wall_s,
            })
        })
        .collect()
}

/// The Markdown report: a table per cell, the command that remakes it.
pub fn markdown(results: &[RungResult], command: &str) -> String {
    let compared = compare(results);
    let mut out = String::new();
    let _ = writeln!(out, "# Refinement ladder\n\n`{command}`\n");
    let _ = writeln!(
        out,
        "Errors against each cell's finest rung; speed-up: `Accurate`'s wall time over the rung's (the rungs ran in one sweep, side by side).\n"
    );
    let mut cells: Vec<&str> = results.iter().map(|r| r.cell.as_str()).collect();
    cells.dedup();
    for cell in cells {
        let _ = writeln!(out, "## {cell}\n");
        let _ = writeln!(
            out,
            "| rung | knob | h (µm) | Δs (µm) | DOFs | Prony terms | µ_force | µ error | penetration (µm) | h error | wall (s) | speed-up |"
        );
        let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|");
        for (r, c) in results.iter().zip(&compared).filter(|(r, _)| r.cell == cell) {
            let pct = |x: f64| format!("{:+.2} %", 100.0 * x);
            let _ = writeln!(
                out,
                "| {} | {} | {:.4} | {:.4} | {} | {} | {:.6} | {} | {:.4} | {} | {:.1} | {} |",
                r.rung.name,
                r.rung.knob,
                r.contact_size_um,
                r.slide_increment_um,
                r.dofs,
                r.prony_terms.map_or("–".into(), |n| n.to_string()),
                r.mu_force,
                c.map_or("–".into(), |c| pct(c.mu_error)),
                r.penetration_um,
                c.map_or("–".into(), |c| pct(c.penetration_error)),
                r.wall_s,
                c.map_or("–".into(), |c| format!("{:.1}×", c.speedup)),
            );
        }
        let _ = writeln!(out);
    }
    out
}

/// The CSV table.
pub fn csv(results: &[RungResult]) -> String {
    let mut out = String::from(
        "cell,rung,contact_size_um,slide_increment_um,dofs,prony_terms,mu_force,mu_error,penetration_um,penetration_error,wall_s,speedup\n",
    );
    for (r, c) in results.iter().zip(compare(results)) {
        let opt = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:e}"));
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{:e},{},{},{},{},{}",
            r.cell,
            r.rung.name,
            r.contact_size_um,
            r.slide_increment_um,
            r.dofs,
            r.prony_terms.map_or(String::new(), |n| n.to_string()),
            r.mu_force,
            opt(c.map(|c| c.mu_error)),
            r.penetration_um,
            opt(c.map(|c| c.penetration_error)),
            r.wall_s,
            opt(c.map(|c| c.speedup)),
        );
    }
    out
}

/// The Pareto plot: wall time against |µ_force error| (log–log), one colour per cell, the
/// presets as their own points, the 1 % and 5 % lines dashed.
pub fn pareto(results: &[RungResult]) -> Figure {
    let compared = compare(results);
    let mut cells: Vec<&str> = results.iter().map(|r| r.cell.as_str()).collect();
    cells.dedup();
    let mut series = Vec::new();
    let is_preset = |r: &RungResult| r.rung.name == "fast" || r.rung.name == ACCURATE;
    let (mut t_min, mut t_max) = (f64::INFINITY, 0.0f64);
    for (k, cell) in cells.iter().enumerate() {
        let pick = |preset: bool| -> Vec<(f64, f64)> {
            results
                .iter()
                .zip(&compared)
                .filter(|(r, _)| r.cell == *cell && is_preset(r) == preset && r.rung.name != FINEST)
                .filter_map(|(r, c)| c.map(|c| (r.wall_s, c.mu_error.abs().max(1e-6))))
                .collect()
        };
        let rungs = pick(false);
        let presets = pick(true);
        for &(t, _) in rungs.iter().chain(&presets) {
            t_min = t_min.min(t);
            t_max = t_max.max(t);
        }
        series.push(Series::points(format!("{cell}: rungs"), rungs).with_color(k));
        series.push(Series::points(format!("{cell}: Fast, Accurate"), presets).with_color(k));
    }
    if t_max > 0.0 {
        let span = vec![(t_min / 1.5, 0.01), (t_max * 1.5, 0.01)];
        series.push(Series::dashed("1 % (Accurate)", span.clone()).with_color(7));
        series.push(Series::dashed("5 % (Fast)", span.iter().map(|&(t, _)| (t, 0.05)).collect()).with_color(8));
    }
    Figure {
        title: "Refinement ladder: wall time against µ_force error (finest rung as reference)".into(),
        x_label: "wall time (s)".into(),
        log_x: true,
        panels: vec![Panel {
            y_label: "|µ_force error| (fraction; 1e-6: below it)".into(),
            log_y: true,
            series,
            ..Panel::default()
        }],
        legend: LegendAt::LowerRight,
        ..Figure::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(cell: &str, rung: &str, mu: f64, pen: f64, wall: f64) -> RungResult {
        RungResult {
            cell: cell.into(),
            rung: Rung {
                name: rung.into(),
                knob: rung.into(),
                overrides: vec![],
            },
            mu_force: mu,
            penetration_um: pen,
            wall_s: wall,
            contact_size_um: 0.25,
            slide_increment_um: 2.0,
            dofs: 100,
            prony_terms: Some(16),
        }
    }

    #[test]
    fn the_rungs_move_one_knob_each_from_accurate() {
        let r = rungs(0.25, 2.0, 500.0, 100.0);
        let names: Vec<&str> = r.iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names[..3], [FINEST, ACCURATE, "fast"]);
        let find = |n: &str| r.iter().find(|r| r.name == n).unwrap().overrides.clone();
        assert_eq!(
            find(FINEST),
            [
                "preset=Accurate",
                "mesh.contact_size_um=1.25e-1",
                "loading.slide_increment_um=1e0",
                "numerics.prony_band_margin=0"
            ]
        );
        assert_eq!(
            find("ds_x2")[1..],
            ["mesh.contact_size_um=2.5e-1", "loading.slide_increment_um=4e0"]
        );
        assert_eq!(find("block_2periods")[1], "block.height_um=2e2");
        // The Newton rung moves both of Fast's Newton tests, as Fast does.
        let newton = Scene::default_scene(&find("newton_1e-3")).unwrap();
        assert_eq!(
            newton.numerics.relative_tolerance,
            crate::preset::FAST_RELATIVE_TOLERANCE
        );
        assert_eq!(
            crate::preset::sliding_increment_tolerance(&newton),
            crate::preset::FAST_SLIDING_INCREMENT_TOLERANCE
        );
        assert_eq!(find("default"), ["preset=None", "numerics.prony_band_margin=0"]);
        let plain = Scene::default_scene(&find("default")).unwrap();
        assert_eq!((plain.preset, crate::preset::band_margin(&plain)), (None, None));
        // Every override parses into the default scene.
        for rung in &r {
            Scene::default_scene(&rung.overrides).unwrap();
        }
        // A block already within two periods has no block rung.
        assert!(rungs(0.2, 0.1, 20.0, 11.11).iter().all(|r| r.name != "block_2periods"));
    }

    #[test]
    fn the_ladder_compares_with_the_finest_rung_and_times_against_accurate() {
        let results = vec![
            result("A", FINEST, 0.020, 2.0, 100.0),
            result("A", ACCURATE, 0.0202, 2.02, 20.0),
            result("A", "fast", 0.0195, 1.9, 1.0),
            result("B", FINEST, 0.030, 0.3, 10.0),
        ];
        let c = compare(&results);
        let a = c[1].unwrap();
        assert!((a.mu_error - 0.01).abs() < 1e-12 && (a.penetration_error - 0.01).abs() < 1e-12);
        assert_eq!(a.speedup, 1.0);
        let f = c[2].unwrap();
        assert!((f.mu_error + 0.025).abs() < 1e-12 && f.speedup == 20.0);
        assert_eq!(c[3], None, "B has no Accurate rung");
        let md = markdown(&results, "hysfric bench --ladder");
        assert!(md.contains("## A") && md.contains("## B"));
        assert!(
            md.contains("| fast | fast | 0.2500 | 2.0000 | 100 | 16 | 0.019500 | -2.50 % |"),
            "{md}"
        );
        assert!(md.contains("20.0×"));
        let csv = csv(&results);
        assert_eq!(csv.lines().count(), 5);
        let svg = crate::plots::render(&pareto(&results));
        assert!(svg.starts_with("<svg") || svg.contains("<svg"), "an SVG");
    }

    #[test]
    fn a_rung_result_is_read_from_a_complete_summary_only() {
        let dir = std::env::temp_dir().join(format!("hysfric-ladder-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let rung = Rung {
            name: "fast".into(),
            knob: "preset Fast".into(),
            overrides: vec![],
        };
        let summary = r#"{"complete": true, "mu_force": 0.0185, "penetration_um": 2.46, "wall_s": 2.5,
            "contact_size_um": 1.0, "slide_increment_um": 4.0, "dofs": 2601,
            "resolution": {"prony_band": {"kept": 10}}}"#;
        std::fs::write(dir.join("summary.json"), summary).unwrap();
        let r = read_result(&dir, "A", &rung).unwrap();
        assert_eq!((r.mu_force, r.dofs, r.prony_terms), (0.0185, 2601, Some(10)));
        std::fs::write(dir.join("summary.json"), summary.replace("true", "false")).unwrap();
        assert_eq!(read_result(&dir, "A", &rung), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
