//! The `hysfric` command line: runs, checks, and clear errors (never a panic) on bad input.

use std::process::Command;

mod common;

use common::{hysfric, stderr};

#[test]
fn run_default_scene_writes_summary_and_pressure() {
    let dir = tempfile::tempdir().unwrap();
    // The default scene slides the 40-term rubber; a coarser mesh and two periods keep the
    // test short (the full default run is the README's main job).
    let o = hysfric(
        &[
            "run",
            "--out",
            "res",
            "--set",
            "mesh.contact_size_um=1.0",
            "--set",
            "loading.max_periods=2",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path().join("res/summary.json")).unwrap();
    let s: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in [
        "contact_fraction",
        "penetration_um",
        "mean_pressure_mpa",
        "max_pressure_mpa",
        "dofs",
        "elements",
        "steps",
        "newton_iterations",
        "wall_s",
        "mu_force",
        "mu_energy",
        "energy_balance_error",
    ] {
        assert!(s.get(key).is_some(), "summary.json lacks {key}");
    }
    let f = s["contact_fraction"].as_f64().unwrap();
    assert!(f > 0.3 && f < 0.9, "contact fraction {f}");
    assert!((s["mean_pressure_mpa"].as_f64().unwrap() - 1.0).abs() < 1e-6);
    let csv = std::fs::read_to_string(dir.path().join("res/contact_pressure.csv")).unwrap();
    assert!(csv.starts_with("x_um,pressure_mpa\n"));
    assert_eq!(csv.lines().count(), 1 + 100);
    let mu = s["mu_force"].as_f64().unwrap();
    assert!(mu > 0.005 && mu < 0.05, "µ_force {mu}");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("contact fraction"), "{out}");
}

#[test]
fn superposed_surface_and_overrides_run() {
    let dir = tempfile::tempdir().unwrap();
    let o = hysfric(
        &[
            "run",
            "--out",
            "ab",
            "--set",
            "surface=Superposed([(wavelength_um: 100.0, amplitude_um: 4.0), (wavelength_um: 11.11, amplitude_um: 1.0)])",
            "--set",
            "mesh.contact_size_um=0.5",
            "--set",
            "loading.pressure_mpa=0.3",
            "--set",
            "loading.speed_mm_s=0.0",
            "--set",
            "material=NeoHooke(c10_mpa: 1.5, bulk_mpa: 3000.0)",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("ab/summary.json")).unwrap()).unwrap();
    assert!((s["mean_pressure_mpa"].as_f64().unwrap() - 0.3).abs() < 1e-6);
    assert!(s["contact_patches"].as_u64().unwrap() >= 1);
}

#[test]
fn check_prints_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let o = hysfric(&["check"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("DOFs") && out.contains("elements") && out.contains("sine") && out.contains("40 Prony terms"),
        "{out}"
    );
}

/// `check --tangent` on the default scene (40-term rubber, frictionless) and on a Coulomb
/// scene: measured best relative errors 1.3e−9 and 3.6e−10 (8 of 8 contact nodes slipping).
#[test]
fn check_tangent_reports_a_consistent_tangent() {
    let dir = tempfile::tempdir().unwrap();
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/paper/B_25C_storage10.ron");
    for args in [
        vec!["check", "--tangent", "--set", "mesh.contact_size_um=1.0"],
        vec!["check", scene, "--tangent", "--set", "mesh.contact_size_um=0.5"],
    ] {
        let o = hysfric(&args, dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout);
        let best = out
            .lines()
            .filter_map(|l| l.split("relative error ").nth(1))
            .filter_map(|t| t.split_whitespace().next()?.parse::<f64>().ok())
            .fold(f64::INFINITY, f64::min);
        assert!(out.contains("consistent") && best < 1e-8, "{out}");
    }
}

#[test]
fn bad_input_gets_a_clear_error_and_no_panic() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        std::fs::write(dir.path().join(name), text).unwrap();
        name.to_string()
    };
    let good_surface = "surface: Sine(wavelength_um: 100.0, amplitude_um: 4.0)";
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec![write("syntax.ron", &format!("Scene(\n  {good_surface},\n  material: NeoHooke(c10_mpa: 1.0 bulk_mpa: 1000.0),\n)"))], "syntax.ron:3:"),
        (vec![write("unknown.ron", &format!("Scene({good_surface}, material: NeoHooke(c10_mpa: 1.0, bulk_mpa: 1e3), loadng: (pressure_mpa: 1.0))"))], "loadng"),
        (vec![write("negative.ron", &format!("Scene({good_surface}, material: NeoHooke(c10_mpa: -1.0, bulk_mpa: 1e3))"))], "c10_mpa must be a positive modulus"),
        (vec![write("poisson.ron", &format!("Scene({good_surface}, material: Elastic(youngs_mpa: 10.0, poisson: 0.5))"))], "poisson must lie in (-1, 0.5)"),
        (vec![write("coarse.ron", &format!("Scene({good_surface}, material: Elastic(youngs_mpa: 10.0, poisson: 0.49), mesh: (contact_size_um: 20.0))"))], "elements over the shortest wavelength"),
        (vec![write("pressure.ron", &format!("Scene({good_surface}, material: Elastic(youngs_mpa: 10.0, poisson: 0.49), loading: (pressure_mpa: 0.0))"))], "pressure_mpa must be positive"),
        (vec![write("incommensurate.ron", "Scene(surface: Superposed([(wavelength_um: 100.0, amplitude_um: 4.0), (wavelength_um: 70.7107, amplitude_um: 1.0)]), material: Elastic(youngs_mpa: 10.0, poisson: 0.49))")], "not commensurate"),
        (vec![write("pcg_coulomb.ron", &format!("Scene({good_surface}, material: Elastic(youngs_mpa: 10.0, poisson: 0.49), contact: Penalty(interface_friction: 0.1), numerics: (solver: SprsPcg(tolerance: 1e-10, max_iterations: 1000)))"))], "needs a symmetric tangent"),
        (vec![write("thin.ron", &format!("Scene({good_surface}, material: Elastic(youngs_mpa: 10.0, poisson: 0.49), block: (height_um: 1e-3))"))], "is not taller than the surface's peak-to-valley height 8"),
        (vec![write("huge_p.ron", &format!("Scene({good_surface}, material: Elastic(youngs_mpa: 10.0, poisson: 0.49), loading: (pressure_mpa: 1e300))"))], "exceeds the rubber's glassy plane-strain modulus"),
        (vec![write("spectral_p.ron", &format!("Scene({good_surface}, material: Elastic(youngs_mpa: 10.0, poisson: 0.49), estimator: Spectral(points: 512), loading: (pressure_mpa: -1.0))"))], "pressure_mpa must be positive"),
        (vec![write("spectral_huge_p.ron", &format!("Scene({good_surface}, material: Elastic(youngs_mpa: 10.0, poisson: 0.49), estimator: Spectral(points: 512), loading: (pressure_mpa: 1e300))"))], "exceeds the rubber's glassy plane-strain modulus"),
        (vec!["missing.ron".to_string()], "missing.ron"),
        (vec![write("ok.ron", &format!("Scene({good_surface}, material: Elastic(youngs_mpa: 10.0, poisson: 0.49))")), "--set".into(), "loading.pressure_mpa".into()], "expected key.path=value"),
    ];
    for (args, expected) in cases {
        let mut full = vec!["check".to_string()];
        full.extend(args.iter().cloned());
        let argv: Vec<&str> = full.iter().map(String::as_str).collect();
        let o = hysfric(&argv, dir.path());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: expected '{expected}' in: {err}");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    }
}

/// `bench --passes` times each part of a sliding step on the indented default scene (a
/// coarse face keeps it short) and says so for every part; the 40-term rubber books its
/// energies. A scene that does not slide gets a clear error.
#[test]
fn bench_passes_times_the_parts_of_a_sliding_step() {
    let dir = tempfile::tempdir().unwrap();
    let o = hysfric(
        &[
            "bench",
            "--passes",
            "--repeat",
            "3",
            "--set",
            "mesh.contact_size_um=2.0",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    for part in hysfric::commands::PASS_PARTS {
        let line = out
            .lines()
            .find(|l| l.contains(part))
            .unwrap_or_else(|| panic!("no {part}: {out}"));
        let ms: f64 = line
            .split_whitespace()
            .rev()
            .nth(3)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("no time in {line:?}"));
        assert!(ms > 0.0 && ms.is_finite(), "{line}");
    }
    assert!(!out.contains("not available"), "{out}");
    // The run's factor solves as the whole one does, to round-off (the two-way factor where
    // it is taken: not on this coarse cell; the solver tests check it).
    let off: f64 = out
        .split("(the whole LDLᵀ) by ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no agreement in {out}"));
    assert!(off < 1e-10, "{out}");
    let o = hysfric(
        &[
            "bench",
            "--passes",
            "--repeat",
            "3",
            "--set",
            "mesh.contact_size_um=2.0",
            "--set",
            "loading.speed_mm_s=0.0",
        ],
        dir.path(),
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("loading.speed_mm_s"), "{}", stderr(&o));
}

#[test]
fn help_describes_the_commands() {
    let dir = tempfile::tempdir().unwrap();
    let o = hysfric(&["--help"], dir.path());
    let out = String::from_utf8_lossy(&o.stdout);
    for word in ["run", "check", "bench", "default scene"] {
        assert!(out.contains(word), "--help lacks '{word}': {out}");
    }
}

#[test]
fn curves_writes_master_curves_of_a_material_file() {
    let dir = tempfile::tempdir().unwrap();
    let material = concat!(env!("CARGO_MANIFEST_DIR"), "/../../materials/one_term_example.ron");
    let o = hysfric(&["curves", material, "--temps", "-50,25,150", "--out", "c"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("c/curves.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("temperature_C,frequency_Hz,storage_MPa,loss_MPa,tan_delta")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3 * 241);
    assert!((rows[0][1] - 1e-8).abs() < 1e-20 && (rows[240][1] - 1e16).abs() < 1e4);
    // The one-term rubber: E' from E∞ = 10 MPa to E0 = 100 MPa, tan δ = E''/E'.
    for r in &rows {
        assert!(r[2] > 9.99 && r[2] < 100.01 && (r[4] - r[3] / r[2]).abs() < 1e-6 * r[4].max(1e-12));
    }
    let svg = std::fs::read_to_string(dir.path().join("c/curves.svg")).unwrap();
    assert!(svg.contains("100 Hz") && svg.contains("900 Hz") && svg.contains("150 °C"));
    // A temperature below the WLF singularity is a clear error.
    let o = hysfric(&["curves", material, "--temps", "-100"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("singularity"), "{}", stderr(&o));
}

#[test]
fn viscoelastic_material_files_run_in_scenes() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.ron");
    let material = concat!(env!("CARGO_MANIFEST_DIR"), "/../../materials/one_term_example.ron");
    std::fs::write(
        &scene,
        format!(
            "Scene(surface: Sine(wavelength_um: 100.0, amplitude_um: 1.0), material: File(path: \"{material}\"), temperature_c: -40.0, mesh: (contact_size_um: 1.0), loading: (pressure_mpa: 0.5))"
        ),
    )
    .unwrap();
    let o = hysfric(&["run", "s.ron", "--out", "v"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("viscoelastic") && out.contains("1 Prony terms"), "{out}");
}

#[test]
fn fit_writes_a_usable_material_and_reports_bad_data() {
    let dir = tempfile::tempdir().unwrap();
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/epdm_isotherms.csv");
    let o = hysfric(
        &[
            "fit", data, "--tref", "-45", "--terms", "20", "--target", "both", "--out", "m/f.ron",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("C1 =") && out.contains("RMS E' error") && out.contains("Trade-off"),
        "{out}"
    );
    for f in ["m/f.ron", "m/f.fit.md", "m/f.fit.svg"] {
        assert!(dir.path().join(f).exists(), "{f} missing");
    }
    // The material file works in `curves`.
    let o = hysfric(&["curves", "m/f.ron", "--temps", "25", "--out", "c"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    // The default bulk modulus is the data's: the EPDM's largest E' is 2 267 MPa, so
    // max(2000, 2 E'_max) = 4 534.7 MPa, stated in the report and the material file.
    let report = std::fs::read_to_string(dir.path().join("m/f.fit.md")).unwrap();
    assert!(report.contains("K = 4534.68 MPa (the default"), "{report}");
    // A glassy polymer's master curve (E' from 3 MPa to 6.3 GPa, one decade-wide loss peak
    // per decade) fits without a flag; with the old default of 2000 MPa it was refused.
    let mut glassy = String::from("frequency_Hz,storage_MPa,loss_MPa\n");
    for k in 0..=60 {
        let f = 10f64.powf(-6.0 + 0.25 * k as f64);
        let x = (f.log10() - 1.5) / 2.0;
        let e = 3.0 + (6300.0 - 3.0) / (1.0 + (-2.0 * x).exp());
        let loss = 0.25 * e / (1.0 + x * x);
        glassy += &format!("{f:e},{e:.6},{loss:.6}\n");
    }
    std::fs::write(dir.path().join("glassy.csv"), glassy).unwrap();
    let o = hysfric(
        &["fit", "glassy.csv", "--tref", "20", "--terms", "30", "--out", "g.ron"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("(the default"));
    let o = hysfric(&["fit", "glassy.csv", "--tref", "20", "--bulk-mpa", "2000"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("raise --bulk-mpa"), "{}", stderr(&o));
    // Bad data: file, line and problem.
    std::fs::write(
        dir.path().join("bad.csv"),
        "frequency_Hz,storage_MPa,loss_MPa\n1,10,1\n2,ten,1\n",
    )
    .unwrap();
    let o = hysfric(&["fit", "bad.csv", "--tref", "0"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("bad.csv:3") && err.contains("not a number"), "{err}");
    let o = hysfric(&["fit", data, "--tref", "-45", "--target", "loss"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("[possible values: storage, tan-delta, both]"),
        "{}",
        stderr(&o)
    );
    let o = hysfric(&["fit", "--help"], dir.path());
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(
        help.contains("storage") && help.contains("tan-delta") && help.contains("both"),
        "{help}"
    );
}

#[test]
fn spectral_estimator_runs_scenes_and_master_curves() {
    let dir = tempfile::tempdir().unwrap();
    let material = concat!(env!("CARGO_MANIFEST_DIR"), "/../../materials/one_term_example.ron");
    std::fs::write(
        dir.path().join("s.ron"),
        format!(
            "Scene(surface: Sine(wavelength_um: 100.0, amplitude_um: 1.0), material: File(path: \"{material}\"), temperature_c: -40.0, loading: (pressure_mpa: 0.5, speed_mm_s: 10.0), estimator: Spectral(points: 1024))"
        ),
    )
    .unwrap();
    let o = hysfric(&["run", "s.ron", "--out", "r"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("r/summary.json")).unwrap()).unwrap();
    for key in [
        "mu_spectral",
        "contact_fraction",
        "penetration_um",
        "mean_pressure_mpa",
        "max_pressure_mpa",
        "wall_s",
    ] {
        assert!(s.get(key).is_some(), "{key}");
    }
    assert!(s["mu_spectral"].as_f64().unwrap() > 0.0);
    assert!((s["mean_pressure_mpa"].as_f64().unwrap() - 0.5).abs() < 1e-9);
    assert!(dir.path().join("r/deformed_profile.csv").exists());
    // The same scene through --set on an FE scene file.
    let o = hysfric(
        &[
            "run",
            "s.ron",
            "--out",
            "r2",
            "--set",
            "estimator=Spectral(points: 512)",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = hysfric(
        &[
            "spectral",
            "s.ron",
            "--speeds",
            "1e-2..1e2",
            "--count",
            "5",
            "--temps",
            "-45,25",
            "--points",
            "512",
            "--out",
            "m",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.path().join("m/mu_curves.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 10);
    assert!(dir.path().join("m/mu_curves.svg").exists());
    let o = hysfric(&["spectral", "s.ron", "--speeds", "10"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("LO..HI"));
}

#[test]
fn measured_profiles_run_through_their_dominant_harmonics() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("# a two-mode profile\nx_um,height_um\n");
    for j in 0..512 {
        let x = 100.0 * j as f64 / 512.0;
        let h = 4.0 * (std::f64::consts::TAU * x / 100.0).cos() + (std::f64::consts::TAU * 9.0 * x / 100.0).cos();
        csv.push_str(&format!("{x},{h}\n"));
    }
    std::fs::write(dir.path().join("profile.csv"), csv).unwrap();
    let material = concat!(env!("CARGO_MANIFEST_DIR"), "/../../materials/one_term_example.ron");
    std::fs::write(
        dir.path().join("m.ron"),
        format!(
            "Scene(surface: Measured(path: \"profile.csv\", harmonics: 4), material: File(path: \"{material}\"), temperature_c: -40.0, loading: (pressure_mpa: 0.5, speed_mm_s: 10.0), estimator: Spectral(points: 2048))"
        ),
    )
    .unwrap();
    let o = hysfric(&["check", "m.ron"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("superposed"));
    let o = hysfric(&["run", "m.ron", "--out", "r"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(dir.path().join("bad.csv"), "x_um,height_um\n0,1\n1,x\n").unwrap();
    let o = hysfric(
        &["check", "m.ron", "--set", "surface=Measured(path: \"bad.csv\")"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("bad.csv:3"), "{}", stderr(&o));
}

#[test]
fn sweep_runs_scenes_resumably_and_tabulates() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("scenes")).unwrap();
    let material = concat!(env!("CARGO_MANIFEST_DIR"), "/../../materials/one_term_example.ron");
    // a and b run; c resolves but fails when run (a pressure far above the rubber's modulus);
    // bad does not even parse.
    for (name, speed, pressure) in [("a", 3.0, 0.5), ("b", 30.0, 0.5), ("c", 3.0, 5e5)] {
        std::fs::write(
            dir.path().join("scenes").join(format!("{name}.ron")),
            format!(
                "Scene(surface: Sine(wavelength_um: 100.0, amplitude_um: 1.0), material: File(path: \"{material}\"), temperature_c: -40.0, loading: (pressure_mpa: {pressure}, speed_mm_s: {speed}), estimator: Spectral(points: 512))"
            ),
        )
        .unwrap();
    }
    std::fs::write(dir.path().join("scenes/bad.ron"), "Scene(").unwrap();
    let o = hysfric(&["sweep", "scenes", "--jobs", "2", "--out", "sw"], dir.path());
    // The failing scenes do not stop the others, and the sweep says so in its exit code.
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("2 of 4 scenes failed (bad, c)"), "{}", stderr(&o));
    let table = std::fs::read_to_string(dir.path().join("sw/table.md")).unwrap();
    assert!(
        table.contains("| a | 2.063e-3 |") && table.contains("| b |") && table.contains("| c | – |"),
        "{table}"
    );
    assert!(table.contains("failed: invalid scene: loading.pressure_mpa"), "{table}");
    assert!(table.contains("| steps a contact |"), "{table}");
    let csv = std::fs::read_to_string(dir.path().join("sw/table.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5);
    // One report over the sweep, linking each run's own report.
    let report = std::fs::read_to_string(dir.path().join("sw/report.html")).unwrap();
    assert!(report.contains("<a href=\"a/report.html\">a</a>"), "{report}");
    assert!(report.contains("<td>2.063e-3</td>"), "{report}");
    assert!(!report.contains("href=\"c/report.html\""), "a failed run has no report");
    let run_report = std::fs::read_to_string(dir.path().join("sw/a/report.html")).unwrap();
    assert!(run_report.contains("spectral µ 0.00206"), "{run_report}");
    assert_eq!(run_report.matches("<svg").count(), 2);
    // The failure is recorded where the scene's result would be, with the scene's hash.
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("sw/c/summary.json")).unwrap()).unwrap();
    assert_eq!(c["complete"], false);
    assert_eq!(c["scene_hash"].as_str().map(str::len), Some(64));
    let a = dir.path().join("sw/a/summary.json");
    let stamp = std::fs::metadata(&a).unwrap().modified().unwrap();
    // A second sweep skips what is done and leaves what failed...
    let o = hysfric(&["sweep", "scenes", "--out", "sw"], dir.path());
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains("0 ran, 2 already done, 1 do not resolve, 1 failed before and left so"),
        "{said}"
    );
    // ...which --retry-failed reruns, alone (bad cannot run until it is fixed).
    let o = hysfric(&["sweep", "scenes", "--out", "sw", "--retry-failed"], dir.path());
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains("1 ran, 2 already done, 1 do not resolve, 0 failed before"),
        "{said}"
    );
    assert_eq!(std::fs::metadata(&a).unwrap().modified().unwrap(), stamp);
    // Another --set is another scene: its summaries are not reused.
    let o = hysfric(
        &["sweep", "scenes", "--out", "sw", "--set", "loading.speed_mm_s=10.0"],
        dir.path(),
    );
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("3 ran, 0 already done"), "{said}");
    // The collector reads the same table back, and says what is missing.
    let o = hysfric(&["sweep", "--collect", "sw"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stdout).contains("failed       3 c: invalid scene"));
    // Zero jobs or zero bench repeats are refused, not silently mended.
    for args in [&["sweep", "scenes", "--jobs", "0"][..], &["bench", "--repeat", "0"][..]] {
        let o = hysfric(args, dir.path());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains("0 is not in 1.."), "{args:?}: {}", stderr(&o));
    }
}

/// `run --skip-done` runs a scene once; another scene into the same directory runs.
#[test]
fn run_skip_done_skips_only_the_same_scene() {
    let dir = tempfile::tempdir().unwrap();
    let set = [
        "--set",
        "estimator=Spectral(points: 512)",
        "--set",
        "loading.speed_mm_s=3.0",
    ];
    let mut args = vec!["run", "--out", "r", "--skip-done"];
    args.extend(set);
    let o = hysfric(&args, dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("spectral  µ"));
    let o = hysfric(&args, dir.path());
    assert!(String::from_utf8_lossy(&o.stdout).contains("already holds a complete run"));
    args.extend(["--set", "loading.pressure_mpa=0.5"]);
    let o = hysfric(&args, dir.path());
    assert!(String::from_utf8_lossy(&o.stdout).contains("spectral  µ"));
}

/// A fresh run into a used directory leaves no file of the earlier run, and says what it wrote.
#[test]
fn a_fresh_run_leaves_no_stale_file() {
    let dir = tempfile::tempdir().unwrap();
    let o = hysfric(
        &["run", "--out", "r", "--set", "estimator=Spectral(points: 512)"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("r/deformed_profile.csv").exists());
    std::fs::write(dir.path().join("r/notes.txt"), "mine").unwrap();
    let o = hysfric(
        &[
            "run",
            "--out",
            "r",
            "--set",
            "mesh.contact_size_um=1.0",
            "--set",
            "loading.speed_mm_s=0.0",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("/summary.json, contact_pressure.csv, run.pvd"), "{said}");
    assert!(
        !dir.path().join("r/deformed_profile.csv").exists(),
        "the spectral run's profile is stale"
    );
    assert!(!dir.path().join("r/deformed_profile.svg").exists(), "so is its plot");
    assert!(dir.path().join("r/run.pvd").exists() && dir.path().join("r/vtk/cell_0000.vtu").exists());
    assert!(dir.path().join("r/notes.txt").exists(), "a user's file is left alone");
}

/// Every starter scene is written with the files it refers to and passes `check`; the
/// measured example's profile is recovered by its two harmonics; nothing is overwritten.
#[test]
fn examples_are_valid_starting_points() {
    let dir = tempfile::tempdir().unwrap();
    let o = hysfric(&["example"], dir.path());
    let list = String::from_utf8_lossy(&o.stdout);
    for name in ["sine", "superposed", "measured", "fit", "steady"] {
        assert!(list.contains(&format!("  {name} ")), "{list}");
        let file = format!("{name}/{name}.ron");
        let o = hysfric(&["example", name, "--out", &file], dir.path());
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let o = hysfric(&["check", &file], dir.path());
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let printed = hysfric(&["example", name], dir.path());
        assert_eq!(
            String::from_utf8_lossy(&printed.stdout),
            std::fs::read_to_string(dir.path().join(&file)).unwrap()
        );
    }
    let o = hysfric(&["check", "measured/measured.ron"], dir.path());
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains("λ = 100.0000 µm, A = 3.99999") && said.contains("λ = 20.0000 µm, A = 0.5000"),
        "{said}"
    );
    let o = hysfric(&["example", "fit", "--out", "fit/fit.ron"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("never overwrites"), "{}", stderr(&o));
}

/// A SLURM study is written, not run, without --submit: the script passes `bash -n`, the
/// collector finds every task missing, and options SLURM would refuse are refused here.
#[test]
fn sweep_writes_a_slurm_job_array() {
    let dir = tempfile::tempdir().unwrap();
    let paper = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/paper");
    let a = format!("{paper}/A_25C_joint40.ron");
    let b = format!("{paper}/B_25C_joint40.ron");
    let o = hysfric(
        &[
            "sweep",
            &a,
            &b,
            "--slurm",
            "st",
            "--array-limit",
            "1",
            "--time",
            "0:30:00",
            "--mem",
            "2G",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let script = std::fs::read_to_string(dir.path().join("st/sweep.sbatch")).unwrap();
    assert!(
        script.contains("#SBATCH --array=0-1%1\n#SBATCH --cpus-per-task=1"),
        "{script}"
    );
    assert!(script.contains("--skip-done --resume-if-found"), "{script}");
    assert!(script.contains("#SBATCH --signal=B:TERM@120"), "{script}");
    let check = Command::new("bash")
        .arg("-n")
        .arg(dir.path().join("st/sweep.sbatch"))
        .output()
        .unwrap();
    assert!(check.status.success());
    assert!(dir.path().join("st/scenes/0001.ron").exists() && dir.path().join("st/logs").is_dir());
    let o = hysfric(&["sweep", "--collect", "st"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("2 of 2 have no result yet (A_25C_joint40, B_25C_joint40)"),
        "{}",
        stderr(&o)
    );
    for (flag, value) in [("--time", "1h"), ("--mem", "lots"), ("--partition", "a;b")] {
        let o = hysfric(&["sweep", &a, "--slurm", "st", flag, value], dir.path());
        assert_eq!(o.status.code(), Some(2), "{flag}");
        assert!(stderr(&o).contains(flag), "{flag}: {}", stderr(&o));
    }
    let o = hysfric(&["sweep", "--collect", "nowhere"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("manifest.json"), "{}", stderr(&o));
}

/// A scene nested 20 000 brackets deep, through `--set` (the patcher) and as a `--set` value:
/// exit code 2 and a syntax error, no stack overflow.
#[test]
fn deeply_nested_input_is_a_clean_error() {
    let dir = tempfile::tempdir().unwrap();
    let deep = |inner: &str| format!("{}{inner}{}", "(".repeat(20_000), ")".repeat(20_000));
    let scene = format!(
        "Scene(\n  surface: {},\n  material: Elastic(youngs_mpa: 10.0, poisson: 0.49),\n)",
        deep("Sine(wavelength_um: 100.0, amplitude_um: 4.0)")
    );
    std::fs::write(dir.path().join("deep.ron"), scene).unwrap();
    let value = format!("surface={}", deep("1"));
    for args in [
        vec!["check", "deep.ron"],
        vec!["check", "deep.ron", "--set", "loading.pressure_mpa=0.5"],
        vec!["check", "--set", value.as_str()],
    ] {
        let o = hysfric(&args, dir.path());
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{:?}: {err}", &args[..2]);
        assert!(!err.contains("overflow") && !err.contains("panicked"), "{err}");
        if args.len() > 2 {
            assert!(err.contains("nested deeper than 64 levels"), "{err}");
        }
    }
    let o = hysfric(&["check", "deep.ron", "--set", "loading.pressure_mpa=0.5"], dir.path());
    assert!(
        stderr(&o).contains("deep.ron:2:75: nested deeper than 64 levels"),
        "{}",
        stderr(&o)
    );
}

/// A sweep over temperatures: one task per point, named by it; a steady-state scene's close
/// points continue from their neighbour on one shared mesh, and a continued point gives the
/// same µ as its resolved scene run on its own (to the Newton tolerance); a far point starts
/// from its indentation. A transient scene's points are plain tasks.
#[test]
fn sweep_over_temperatures_continues_close_steady_points() {
    let dir = tempfile::tempdir().unwrap();
    let o = hysfric(
        &[
            "sweep",
            "--out",
            "t",
            "--set",
            "procedure=SteadyState",
            "--set",
            "mesh.contact_size_um=1.0",
            "--temperatures",
            "25,20,-35",
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/default.ron"),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let study = dir.path().join("t");
    let summary = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(study.join(name).join("summary.json")).unwrap()).unwrap()
    };
    let (first, close, far) = (summary("default_25C"), summary("default_20C"), summary("default_m35C"));
    assert_eq!(first["start"], "indentation");
    assert_eq!(close["start"], "continuation", "20 °C is close to 25 °C");
    assert_eq!(far["start"], "indentation", "−35 °C is 8× stiffer than 20 °C");
    assert_eq!(close["scene"]["temperature_c"], 20.0);
    let patches = &first["scene"]["mesh"]["face_patches_um"];
    // One face for the chain: the union of the points' patches (A's contacts nest: one).
    assert!(patches.as_array().is_some_and(|p| !p.is_empty()), "{patches}");
    assert_eq!(patches, &far["scene"]["mesh"]["face_patches_um"]);
    // The continued point alone, from its resolved scene: the same µ.
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(study.join("manifest.json")).unwrap()).unwrap();
    let task = &manifest["tasks"][1];
    assert_eq!(task["name"], "default_20C");
    assert_eq!(task["chain"], 0);
    let scene = study.join(task["scene"].as_str().unwrap());
    let o = hysfric(&["-q", "run", scene.to_str().unwrap(), "--out", "alone"], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let alone: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("alone/summary.json")).unwrap()).unwrap();
    assert_eq!(alone["start"], "indentation");
    let (a, b) = (alone["mu_force"].as_f64().unwrap(), close["mu_force"].as_f64().unwrap());
    assert!((a - b).abs() < 1e-4 * a, "continued {b} against alone {a}");
    // The sweep's µ(T) plot and report.
    assert!(std::fs::read_to_string(study.join("mu_temperature.svg"))
        .unwrap()
        .contains("default"));
    // Transient points are plain tasks; a speed must be positive.
    let o = hysfric(
        &[
            "sweep",
            "--slurm",
            "s",
            "--speeds",
            "1,10",
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/default.ron"),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s/manifest.json")).unwrap()).unwrap();
    let names: Vec<&str> = m["tasks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["default_v1mm_s", "default_v10mm_s"]);
    assert!(m["tasks"][0].get("chain").is_none());
    let o = hysfric(
        &[
            "sweep",
            "--out",
            "z",
            "--speeds",
            "0",
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/default.ron"),
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("0 is not a speed > 0 (mm/s)"), "{}", stderr(&o));
}
