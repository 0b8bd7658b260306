//! Prony identification on the synthetic EPDM shipped in data/ (ground truth: WLF C1 = 17.4,
//! C2 = 51.6 °C at −45 °C; exact master curve in epdm_master_m45C.csv).

use material::dmta::{read_dmta, DmtaData, DmtaPoint};
use material::fit_pipeline::{fit_dmta, FitOutcome, Window};
use material::prony_fit::{fit_errors, tan_delta_wiggle, FitSettings, FitTarget};
use std::path::Path;

fn data(name: &str) -> DmtaData {
    read_dmta(&Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(name)).unwrap()
}

fn exact_master() -> Vec<DmtaPoint> {
    match data("epdm_master_m45C.csv") {
        DmtaData::Master(p) => p,
        _ => panic!("master curve expected"),
    }
}

const SPAN: (f64, f64) = (1e-12, 1e9);

/// The 40-term joint fit of the isotherms, shared by the tests that read it.
fn joint40() -> &'static FitOutcome {
    static FIT: std::sync::OnceLock<FitOutcome> = std::sync::OnceLock::new();
    FIT.get_or_init(|| {
        fit_dmta(
            &data("epdm_isotherms.csv"),
            -45.0,
            &FitSettings::new(40, FitTarget::Both),
            None,
        )
        .unwrap()
    })
}

#[test]
fn wlf_is_recovered_from_the_isotherms() {
    let o = joint40();
    let w = o.wlf.unwrap();
    println!(
        "WLF: C1 = {:.3} (17.4), C2 = {:.2} °C (51.6), RMS {:.3} decades",
        w.c1, w.c2_c, w.rms_decades
    );
    assert!((w.c1 / 17.4 - 1.0).abs() < 0.1 && (w.c2_c / 51.6 - 1.0).abs() < 0.1);
    // In fact much closer than the 10 % asked for.
    assert!((w.c1 / 17.4 - 1.0).abs() < 0.02 && (w.c2_c / 51.6 - 1.0).abs() < 0.02);
}

#[test]
fn joint_40_term_fit_matches_the_exact_master_curve() {
    let o = joint40();
    let e = fit_errors(&o.fit.model, &exact_master(), Some(SPAN));
    println!(
        "40-term joint fit vs exact: RMS E' {:.3} %, max |Δ tan δ| {:.4}, fit {:.1} ms",
        100.0 * e.rms_relative_storage,
        e.max_abs_tan_delta,
        1e3 * o.fit_seconds
    );
    assert!(e.rms_relative_storage < 0.02, "{e:?}");
    assert!(e.max_abs_tan_delta < 0.01, "{e:?}");
    assert!(e.points > 80);
}

#[test]
fn ten_terms_oscillate_and_miss_e_prime() {
    let iso = data("epdm_isotherms.csv");
    let exact = exact_master();
    let mut rows = Vec::new();
    for terms in [10, 40] {
        let o = fit_dmta(&iso, -45.0, &FitSettings::new(terms, FitTarget::Storage), None).unwrap();
        let spacing = (SPAN.1 / SPAN.0).log10() / (terms - 1) as f64;
        let wiggle = tan_delta_wiggle(&o.fit.model, SPAN, spacing);
        let e = fit_errors(&o.fit.model, &exact, Some(SPAN));
        println!(
            "{terms}-term E' fit: wiggle {wiggle:.4}, RMS E' {:.3} %, max |Δ tan δ| {:.4}",
            100.0 * e.rms_relative_storage,
            e.max_abs_tan_delta
        );
        rows.push((wiggle, e));
    }
    assert!(
        rows[0].0 > 5.0 * rows[1].0,
        "10-term wiggle {} vs 40-term {}",
        rows[0].0,
        rows[1].0
    );
    assert!(rows[0].1.rms_relative_storage > 3.0 * rows[1].1.rms_relative_storage);
}

#[test]
fn conflicting_e_prime_and_e_loss_are_detected_and_traded() {
    // E'' scaled by 1.3 over 1e-10 … 1e-5 Hz: no linear viscoelastic model fits both now.
    let band = (1e-10, 1e-5);
    let points: Vec<DmtaPoint> = exact_master()
        .into_iter()
        .map(|p| {
            if p.frequency_hz >= band.0 && p.frequency_hz <= band.1 {
                DmtaPoint {
                    loss_mpa: 1.3 * p.loss_mpa,
                    ..p
                }
            } else {
                p
            }
        })
        .collect();
    let master = DmtaData::Master(points.clone());
    let storage = fit_dmta(&master, -45.0, &FitSettings::new(40, FitTarget::Storage), None).unwrap();
    let both = fit_dmta(&master, -45.0, &FitSettings::new(40, FitTarget::Both), None).unwrap();
    let in_band: Vec<DmtaPoint> = points
        .iter()
        .copied()
        .filter(|p| p.frequency_hz >= band.0 && p.frequency_hz <= band.1)
        .collect();
    let es = fit_errors(&storage.fit.model, &in_band, None);
    let eb = fit_errors(&both.fit.model, &in_band, None);
    println!(
        "in the band: E'-only fit tan δ error RMS {:.4} (worst {:+.4}), E' {:.3} %; joint fit tan δ RMS {:.4} (worst {:+.4}), E' {:.3} %",
        es.rms_tan_delta, es.worst_tan_delta, 100.0 * es.rms_relative_storage, eb.rms_tan_delta, eb.worst_tan_delta, 100.0 * eb.rms_relative_storage
    );
    // The E'-only fit underestimates tan δ, as the study found.
    assert!(es.worst_tan_delta < -0.02, "{es:?}");
    // The joint fit trades E' error for tan δ error.
    assert!(eb.rms_tan_delta < 0.7 * es.rms_tan_delta, "{eb:?} vs {es:?}");
    assert!(eb.rms_relative_storage > 1.5 * es.rms_relative_storage);
    // The report says where.
    assert!(!both.conflicts.is_empty(), "no conflict reported");
    for c in &both.conflicts {
        println!(
            "conflict {:.0e}…{:.0e} Hz: E'-only tan δ error {:+.4}, joint {:+.4}, joint E' {:+.2} %",
            c.lo_hz,
            c.hi_hz,
            c.storage_fit_tan_delta_error,
            c.joint_fit_tan_delta_error,
            100.0 * c.joint_fit_storage_error
        );
        assert!(c.hi_hz > band.0 && c.lo_hz < band.1, "conflict outside the band: {c:?}");
    }
    // And the Pareto table shows the trade-off: more tan δ weight, less tan δ error, more E' error.
    let first = both.pareto.first().unwrap().errors;
    let last = both.pareto.last().unwrap().errors;
    assert!(last.max_abs_tan_delta < first.max_abs_tan_delta && last.rms_relative_storage > first.rms_relative_storage);
    // On the consistent synthetic data no conflict is reported.
    let clean = fit_dmta(
        &DmtaData::Master(exact_master()),
        -45.0,
        &FitSettings::new(40, FitTarget::Both),
        None,
    )
    .unwrap();
    assert!(clean.conflicts.is_empty(), "{:?}", clean.conflicts);
}

#[test]
fn shipped_fits_storage_vs_joint_table() {
    let iso = data("epdm_isotherms.csv");
    let exact = exact_master();
    let window = Window {
        lo_hz: 100.0,
        hi_hz: 900.0,
        temps_c: vec![-50.0, -45.0, -35.0, 25.0, 150.0],
    };
    println!("| material | RMS E' (span) | max Δtan δ (span) | RMS E' (window) | max Δtan δ (window) |");
    let mut results = Vec::new();
    for (terms, target) in [
        (10, FitTarget::Storage),
        (40, FitTarget::Storage),
        (40, FitTarget::Both),
    ] {
        let o = fit_dmta(&iso, -45.0, &FitSettings::new(terms, target), Some(&window)).unwrap();
        let span = fit_errors(&o.fit.model, &exact, Some(SPAN));
        let win_pts: Vec<DmtaPoint> = exact
            .iter()
            .copied()
            .filter(|p| {
                o.windows_hz
                    .iter()
                    .any(|&(a, b)| p.frequency_hz >= a / 3.0 && p.frequency_hz <= 3.0 * b)
            })
            .collect();
        let win = fit_errors(&o.fit.model, &win_pts, None);
        println!(
            "| {terms} {target:?} | {:.2} % | {:.4} | {:.2} % | {:.4} |",
            100.0 * span.rms_relative_storage,
            span.max_abs_tan_delta,
            100.0 * win.rms_relative_storage,
            win.max_abs_tan_delta
        );
        results.push((span, win));
    }
    // The joint fit is at least as good as the E'-only fit on tan δ.
    assert!(results[2].0.max_abs_tan_delta <= results[1].0.max_abs_tan_delta + 1e-3);
}
