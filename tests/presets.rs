//! Presets and the Prony band fold in a finite-element sliding run (`hysfric::preset`,
//! `material::band`): the fold moves µ_force and the penetration by no more than the
//! fractions it folds over its margin, and `Fast` resolves what it says on the accuracy line.
//! The presets' measured errors against the finest rung are the ladder's
//! (`hysfric bench --ladder`, docs/presets.md), not a test's.

use hysfric::{RunResult, Scene, Simulation};

/// The default scene (A, 25 °C, 40 terms) on a coarse cell: 1 µm face, 4 µm steps, a 200 µm
/// block, at most 3 periods.
fn run(extra: &[&str]) -> RunResult {
    let mut set: Vec<String> = [
        "mesh.contact_size_um=1.0",
        "loading.slide_increment_um=4.0",
        "block.height_um=200.0",
        "loading.max_periods=3",
        "loading.steady_tolerance=0.02",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    set.extend(extra.iter().map(|s| s.to_string()));
    Simulation::new(Scene::default_scene(&set).unwrap())
        .unwrap()
        .run()
        .unwrap()
}

fn mu(r: &RunResult) -> f64 {
    r.summary.sliding.as_ref().expect("sliding").estimates.mu_force
}

#[test]
fn the_band_fold_moves_a_sliding_run_by_its_margin() {
    let full = run(&[]);
    let wide = run(&["numerics.prony_band_margin=1000"]);
    let narrow = run(&["numerics.prony_band_margin=100"]);
    let band = |r: &RunResult| {
        r.summary
            .resolution
            .as_ref()
            .and_then(|x| x.prony_band)
            .expect("folded")
    };
    assert_eq!(full.summary.resolution.as_ref().unwrap().prony_band, None);
    let (w, n) = (band(&wide), band(&narrow));
    assert!(n.fold.kept < w.fold.kept && w.fold.kept < 40, "{w:?} {n:?}");
    let err = |r: &RunResult| (mu(r) / mu(&full) - 1.0).abs();
    let pen = |r: &RunResult| (r.summary.penetration_um / full.summary.penetration_um - 1.0).abs();
    println!(
        "µ_force {:.6} (40 terms), {:.6} ({} terms, margin 1000: {:.1e}), {:.6} ({} terms, margin 100: {:.1e}); penetration {:.1e}, {:.1e}",
        mu(&full),
        mu(&wide),
        w.fold.kept,
        err(&wide),
        mu(&narrow),
        n.fold.kept,
        err(&narrow),
        pen(&wide),
        pen(&narrow)
    );
    // The folded fractions over the margin: about 0.98/1000 and 0.99/100 of the instantaneous
    // modulus, of which the excited part is far smaller.
    assert!(err(&wide) < 1e-3 && pen(&wide) < 1e-3, "margin 1000");
    assert!(err(&narrow) < 1e-2 && pen(&narrow) < 1e-2, "margin 100");
    // The energy still balances.
    let balance = |r: &RunResult| r.summary.sliding.as_ref().unwrap().energy_balance_error.abs();
    assert!(balance(&narrow) < 2.0 * balance(&full).max(1e-3));
}

#[test]
fn fast_chooses_its_coarser_resolution_and_says_so() {
    let scene = Scene::default_scene(&["preset=Fast".into(), "loading.max_periods=3".into()]).unwrap();
    let r = Simulation::new(scene).unwrap().run().unwrap();
    let res = r.summary.resolution.as_ref().unwrap();
    assert_eq!((res.contact_size_um, res.slide_increment_um), (1.0, Some(4.0)));
    assert!(
        res.reason.contains("target 6")
            && res.reason.contains("Prony terms")
            && res.reason.contains("increment test at 1e-3 of a face element"),
        "{}",
        res.reason
    );
    let s = r.summary.sliding.as_ref().unwrap();
    assert_eq!(s.wanted_steps_per_contact, 5.0);
    assert!(
        s.steps_per_contact > 6.0 && s.resolving_increment().is_none(),
        "no warning"
    );
    // Within Fast's 5 % of the study's converged 0.0189 (docs/paper-study.md).
    assert!((mu(&r) / 0.0189 - 1.0).abs() < 0.05, "µ_force {}", mu(&r));
}

/// `Fast`'s sliding increment test, 1e−3 of an element instead of 1e−5: the same µ_force and
/// penetration to well within `Fast`'s error, in fewer Newton iterations (the residual test at
/// 1e−3 of the load holds each step as before, and no step is accepted above it).
#[test]
fn a_looser_increment_test_keeps_the_result_and_saves_iterations() {
    let tight = run(&["numerics.relative_tolerance=1e-3"]);
    let loose = run(&[
        "numerics.relative_tolerance=1e-3",
        "numerics.sliding_increment_tolerance=1e-3",
    ]);
    let iterations = |r: &RunResult| r.summary.sliding.as_ref().unwrap().sliding_newton_iterations;
    let pen = |r: &RunResult| r.summary.penetration_um;
    println!(
        "µ_force {:.9} against {:.9}, penetration {:.9} against {:.9} µm, sliding iterations {} against {}",
        mu(&loose),
        mu(&tight),
        pen(&loose),
        pen(&tight),
        iterations(&loose),
        iterations(&tight)
    );
    assert!((mu(&loose) / mu(&tight) - 1.0).abs() < 1e-4);
    assert!((pen(&loose) / pen(&tight) - 1.0).abs() < 1e-4);
    assert!(iterations(&loose) < iterations(&tight));
    // The residual test (1e−3 of the load) still ends every step: none accepted on a stalled
    // increment with the residual above it.
    assert_eq!(loose.summary.accepted_loose_steps, 0);
}
