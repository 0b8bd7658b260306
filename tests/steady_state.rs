//! The steady state in the surface frame (`procedure: SteadyState`, issue #13) against closed
//! forms, the spectral (small-strain, half-plane) steady-sliding solver and itself.
//!
//! * Small strain (`scenes/verification/one_term_full_contact.ron`: one-term rubber,
//!   E∞ = 10 MPa, E₁ = 90 MPa, sine λ = 100 µm, v = 10 mm/s): in full contact (A = 0.05 µm,
//!   p̄ = 1 MPa) µ against `(kA)² E*''/(4 p̄)` for ω0τ = 0.3, 1, 3; in partial contact
//!   (A = 0.2 µm, p̄ = 0.15 MPa) µ and the contact fraction against the spectral solver at
//!   the same three; the energy closure converging like O(h²).
//! * Finite strain: µ does not depend on the block height (B at 25 °C on the scenes' 55.55 µm
//!   block and on the study's 500 µm one), the glassy cell closes its energy balance.
//! * A Coulomb interface (µ_i = 0.3) in full slip against the small-strain estimate.
//! * What it cannot do stops with a message that names it (spectral estimator, no speed).

use std::path::PathBuf;

use hysfric::{Scene, Simulation};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scene(rel: &str, set: &[String]) -> Scene {
    Scene::load(&root().join(rel), set).expect("scene loads")
}

/// `(µ_force, µ_energy, contact fraction)` of a steady-state run.
fn steady(rel: &str, set: &[String]) -> (f64, f64, f64) {
    let r = Simulation::new(scene(rel, set))
        .expect("model builds")
        .run()
        .expect("steady state converges");
    assert_eq!(r.summary.procedure, "SteadyState");
    let s = r.summary.steady_state.as_ref().expect("steady-state summary");
    assert!(s.relative_residual < 1e-6, "residual {}", s.relative_residual);
    (s.estimates.mu_force, s.estimates.mu_energy, r.summary.contact_fraction)
}

const ONE_TERM: &str = "scenes/verification/one_term_full_contact.ron";

/// `(kA)² Im E*(ω0)/(4 p̄)`: the plane-strain modulus `4G(3K + G)/(3K + 4G)` of the one-term
/// rubber at `ω0τ`.
fn full_contact_mu(omega_tau: f64, amplitude: f64, pressure: f64) -> f64 {
    let (g0, bulk) = (100.0 / 3.0, 20000.0);
    // G = G0 (e∞ + e₁ iωτ/(1 + iωτ)), complex as (re, im).
    let d = 1.0 + omega_tau * omega_tau;
    let (gr, gi) = (g0 * (0.1 + 0.9 * omega_tau * omega_tau / d), g0 * 0.9 * omega_tau / d);
    // E* = 4G(3K + G)/(3K + 4G)
    let (nr, ni) = (
        4.0 * (gr * (3.0 * bulk + gr) - gi * gi),
        4.0 * (gi * (3.0 * bulk + gr) + gr * gi),
    );
    let (dr, di) = (3.0 * bulk + 4.0 * gr, 4.0 * gi);
    let e_im = (ni * dr - nr * di) / (dr * dr + di * di);
    let k = 2.0 * std::f64::consts::PI / 100.0;
    (k * amplitude).powi(2) * e_im / (4.0 * pressure)
}

#[test]
fn full_contact_matches_the_closed_form_across_the_transition() {
    let omega0 = 2.0 * std::f64::consts::PI * 1e4 / 100.0;
    for omega_tau in [0.3, 1.0, 3.0] {
        let tau = omega_tau / omega0;
        let set = vec![format!("material.prony=[(fraction: 0.9, tau_s: {tau:e})]")];
        let (mu_f, mu_e, fraction) = steady(ONE_TERM, &set);
        let exact = full_contact_mu(omega_tau, 0.05, 1.0);
        for (name, mu) in [("µ_force", mu_f), ("µ_energy", mu_e)] {
            assert!(
                ((mu - exact) / exact).abs() < 5e-3,
                "ω0τ = {omega_tau}: {name} {mu:.6e} against {exact:.6e}"
            );
        }
        assert!((fraction - 1.0).abs() < 5e-3, "contact fraction {fraction}");
    }
}

/// The spectral solver's steady state of `set` on the one-term rubber: `(µ, contact fraction)`.
fn spectral(set: &[String]) -> (f64, f64) {
    let mut spectral_set = set.to_vec();
    spectral_set.push("estimator=Spectral(points: 8192)".into());
    let mut sc = scene(ONE_TERM, &spectral_set);
    sc.procedure = None;
    let dir = std::env::temp_dir().join(format!("hysfric-steady-spectral-{}", std::process::id()));
    let sp = hysfric::spectral_cmd::run(&sc, 8192, &dir).expect("spectral solve");
    let _ = std::fs::remove_dir_all(&dir);
    (sp.mu_spectral, sp.contact_fraction)
}

/// Partial contact (A = 0.2 µm at p̄ = 0.15 MPa: about a third to a half of the period in
/// contact) of the one-term rubber at ω0τ, with `extra` settings.
fn partial_contact(omega_tau: f64, extra: &[&str]) -> Vec<String> {
    let omega0 = 2.0 * std::f64::consts::PI * 1e4 / 100.0;
    let mut set = vec![
        "surface=Sine(wavelength_um: 100.0, amplitude_um: 0.2)".to_string(),
        "loading.pressure_mpa=0.15".into(),
        "mesh.contact_size_um=0.25".into(),
        format!("material.prony=[(fraction: 0.9, tau_s: {:e})]", omega_tau / omega0),
    ];
    set.extend(extra.iter().map(|s| s.to_string()));
    set
}

#[test]
fn partial_contact_matches_the_spectral_solver_across_the_transition() {
    // The graded face with 8 layers a level into depth (the steady state's default; with 4 the deep elements
    // are a quarter to an eighth of their depth wide, which stiffens the cell: µ_force −0.37,
    // −0.54, −0.50 % and the contact fraction −0.58, −0.28, −0.29 % at ω0τ = 0.3, 1, 3; 16
    // layers at ω0τ = 0.3: −0.06 % and −0.08 %). Measured at 8 layers, ω0τ = 0.3 / 1 / 3: µ_force
    // −0.19 / −0.27 / −0.25 %, µ_energy −0.19 / −0.39 / −0.37 %, contact fraction
    // −0.28 / −0.14 / −0.01 %. The half-space's small-strain solution does not depend on the
    // amplitude at a fixed p̄/(E k A): A = 0.1 and 0.05 µm give the same deviations to 1e−5.
    for omega_tau in [0.3, 1.0, 3.0] {
        let (mu_sp, fraction_sp) = spectral(&partial_contact(omega_tau, &[]));
        let fine = steady(ONE_TERM, &partial_contact(omega_tau, &[]));
        for (name, value, exact) in [
            ("µ_force", fine.0, mu_sp),
            ("µ_energy", fine.1, mu_sp),
            ("contact fraction", fine.2, fraction_sp),
        ] {
            assert!(
                ((value - exact) / exact).abs() < 5e-3,
                "ω0τ = {omega_tau}: {name} {value:.6e} against the spectral solver's {exact:.6e}"
            );
        }
        if omega_tau == 3.0 {
            // Refining into depth closes on the spectral solver, and the graded face gives
            // the uniform face's µ (measured: 4 layers −0.50 %, 8 layers −0.25 %; graded
            // against uniform −0.05 % with 4 355 against 6 951 unknowns).
            let coarse = steady(ONE_TERM, &partial_contact(omega_tau, &["mesh.layers_per_level=4"]));
            let uniform = steady(
                ONE_TERM,
                &partial_contact(omega_tau, &["mesh.coarse_size_um=0.25", "mesh.layers_per_level=4"]),
            );
            let (e4, e8) = ((coarse.0 - mu_sp).abs(), (fine.0 - mu_sp).abs());
            assert!(e8 < 0.7 * e4, "8 layers off by {e8:.3e}, 4 layers by {e4:.3e}");
            assert!(
                ((coarse.0 - uniform.0) / uniform.0).abs() < 2e-3,
                "graded face µ_force {:.6e} against the uniform face's {:.6e}",
                coarse.0,
                uniform.0
            );
        }
    }
}

#[test]
fn the_energy_closure_converges_like_h_squared() {
    // The full-contact case with the whole mesh refined together (face element, deep columns
    // and layers a level halved each time). Measured: µ_energy against µ_force −0.41 %,
    // −0.127 %, −0.034 % (ratios 3.2 and 3.7; at 0.125 µm −0.0088 %, 3.8).
    let closure = |h: &str, columns: &str, layers: &str| {
        let set = [
            format!("mesh.contact_size_um={h}"),
            format!("mesh.min_columns={columns}"),
            format!("mesh.layers_per_level={layers}"),
        ];
        let (mu_f, mu_e, _) = steady(ONE_TERM, &set);
        ((mu_e - mu_f) / mu_f).abs()
    };
    let errors = [
        closure("1.0", "8", "2"),
        closure("0.5", "16", "4"),
        closure("0.25", "32", "8"),
    ];
    // At least h^1.58 on the first halving, h^1.8 on the second.
    assert!(errors[1] < errors[0] / 3.0, "closure errors {errors:?}: not O(h²)");
    assert!(errors[2] < errors[1] / 3.5, "closure errors {errors:?}: not O(h²)");
    assert!(errors[2] < 5e-4, "closure errors {errors:?}");
}

#[test]
fn near_incompressible_rubber_still_matches_the_closed_form() {
    // K/G0 = 3·10⁴ (ν = 0.99998).
    let set = vec!["material.base=NeoHooke(c10_mpa: 16.666666666666668, bulk_mpa: 1e6)".to_string()];
    let (mu_f, _, _) = steady(ONE_TERM, &set);
    let exact = full_contact_mu(1.0, 0.05, 1.0);
    // The closed form with K = 2·10⁴ differs from K → ∞ by 0.01 %.
    assert!(
        ((mu_f - exact) / exact).abs() < 5e-3,
        "µ_force {mu_f:.6e} against {exact:.6e}"
    );
}

#[test]
fn mu_does_not_depend_on_the_block_height() {
    // At a resolved mesh (37 elements across the contact; at the scene's 0.25 µm, 9 across,
    // the meshes' different depth grading alone moves µ_force by 1.3 %). Measured: µ_force
    // 0.026468 and 0.026433, µ_energy 0.026550 and 0.026552.
    let set = [
        "procedure=SteadyState".to_string(),
        "mesh.contact_size_um=0.0625".into(),
    ];
    let short = steady("scenes/paper/B_25C_joint40.ron", &set);
    let mut tall_set = set.to_vec();
    tall_set.push("block.height_um=500.0".into());
    let tall = steady("scenes/paper/B_25C_joint40.ron", &tall_set);
    assert!(
        ((tall.0 - short.0) / short.0).abs() < 3e-3 && ((tall.1 - short.1) / short.1).abs() < 1e-3,
        "{short:?} against {tall:?}"
    );
}

#[test]
fn glassy_and_rubbery_cells_close_their_energy_balance() {
    // A at −50 °C (contact 3.8 % of the period, 38 elements across it) and at 150 °C.
    for (name, mesh) in [("A_m50C_joint40", "0.1"), ("A_150C_joint40", "0.5")] {
        let (mu_f, mu_e, _) = steady(
            &format!("scenes/paper/{name}.ron"),
            &["procedure=SteadyState".into(), format!("mesh.contact_size_um={mesh}")],
        );
        assert!(
            ((mu_e - mu_f) / mu_f).abs() < 1e-2,
            "{name}: µ_force {mu_f} µ_energy {mu_e}"
        );
    }
}

#[test]
fn a_coulomb_interface_slips_everywhere_and_adds_its_share() {
    // Full contact (the one-term scene) with µ_i = 0.3 sliding everywhere. Small strain,
    // incompressible half-plane: the tangential traction −µ_i p along the surface adds
    // µ_i (1 − (kA)²/4) to µ (the tangent's tilt), and its fluctuation µ_i Δp loads the rubber
    // like the pressure's (equal tangential and normal compliance at ν = 1/2, no coupling), so
    // the hysteretic part grows by (1 + µ_i²). Measured: the excess over µ_i (1 − (kA)²/4) is
    // µ_h (1 + µ_i²) × 1.018 (× 1.0056 at µ_i = 0.1); µ_energy, with the interface's slip
    // work, closes on µ_force to 0.11 % of µ_h.
    let mu_i = 0.3;
    let set = vec![format!(
        "contact=AugmentedLagrange(factor: 10.0, interface_friction: {mu_i})"
    )];
    let (mu_f, mu_e, _) = steady(ONE_TERM, &set);
    let mu_h = full_contact_mu(1.0, 0.05, 1.0);
    let ka = 2.0 * std::f64::consts::PI / 100.0 * 0.05;
    let excess = (mu_f - mu_i * (1.0 - ka * ka / 4.0)) / (mu_h * (1.0 + mu_i * mu_i));
    assert!(
        (excess - 1.0).abs() < 0.025,
        "µ_force {mu_f:.8} gives {excess:.4} of µ_h (1 + µ_i²)"
    );
    assert!(
        (mu_e - mu_f).abs() < 5e-3 * mu_h,
        "µ_energy {mu_e:.8} against µ_force {mu_f:.8}"
    );
}

#[test]
fn what_the_steady_state_cannot_do_is_refused_by_name() {
    let spectral = Scene::load(&root().join(ONE_TERM), &["estimator=Spectral(points: 1024)".into()]);
    let spectral = spectral.and_then(|s| {
        hysfric::dispatch::run_scene(
            s,
            &std::env::temp_dir().join("hysfric-steady-refusal"),
            hysfric::dispatch::Resume::No,
        )
        .map(|_| ())
    });
    let msg = spectral
        .expect_err("the procedure key with the spectral estimator")
        .to_string();
    assert!(msg.contains("procedure") && msg.contains("spectral"), "{msg}");
    let still = Simulation::new(scene(ONE_TERM, &["loading.speed_mm_s=0.0".into()]));
    let msg = still.err().expect("a steady state without speed").to_string();
    assert!(msg.contains("speed_mm_s"), "{msg}");
}

/// `(µ_force, closure, DOFs)` of a steady run.
fn steady_run(rel: &str, set: &[String]) -> (f64, f64, usize) {
    let r = Simulation::new(scene(rel, set))
        .expect("model builds")
        .run()
        .expect("steady state converges");
    let s = r.summary.steady_state.as_ref().expect("steady-state summary");
    (s.estimates.mu_force, s.closure_error, r.summary.dofs)
}

#[test]
fn a_cold_cell_converges_on_the_graded_face_and_meets_the_small_strain_estimate() {
    // B at −45 °C (one 0.5 µm patch on the 11.11 µm period, glassy E' ≈ 1 GPa, strains of a
    // few per cent). Measured: µ_force 0.002012, 0.002023, 0.002027 at 0.02, 0.01, 0.005 µm;
    // spectral 0.00205.
    let rel = "scenes/paper/B_m45C_joint40.ron";
    let ladder: Vec<(f64, f64, usize)> = ["0.02", "0.01", "0.005"]
        .iter()
        .map(|h| steady_run(rel, &[format!("mesh.contact_size_um={h}")]))
        .collect();
    let change = |a: f64, b: f64| ((b - a) / a).abs();
    let (coarse, mid) = (change(ladder[0].0, ladder[1].0), change(ladder[1].0, ladder[2].0));
    assert!(
        mid < 0.6 * coarse && mid < 5e-3,
        "changes {coarse:.2e} then {mid:.2e}: {ladder:?}"
    );
    assert!(ladder.iter().all(|r| r.1.abs() < 1e-2), "closures {ladder:?}");
    let mut sp = scene(rel, &["estimator=Spectral(points: 16384)".into()]);
    sp.procedure = None;
    let dir = std::env::temp_dir().join(format!("hysfric-steady-cold-{}", std::process::id()));
    let spectral = hysfric::spectral_cmd::run(&sp, 16384, &dir).expect("spectral solve");
    let _ = std::fs::remove_dir_all(&dir);
    let dev = (ladder[2].0 - spectral.mu_spectral) / spectral.mu_spectral;
    assert!(
        dev.abs() < 0.03,
        "µ_force {} against spectral {}",
        ladder[2].0,
        spectral.mu_spectral
    );
}

#[test]
fn the_graded_face_gives_the_uniform_faces_mu_with_fewer_unknowns() {
    // A at −50 °C: one 3.8 µm patch on the 100 µm period. Measured: µ_force 0.000848 on both
    // faces, 3 869 against 7 681 DOFs, at 4 layers a level into depth (the face is what this
    // test compares; at the default 8 the uniform face's 1 000 columns hold 32 993 DOFs).
    let rel = "scenes/paper/A_m50C_joint40.ron";
    let base = [
        "procedure=SteadyState".to_string(),
        "mesh.contact_size_um=0.1".into(),
        "mesh.layers_per_level=4".into(),
    ];
    let graded = steady_run(rel, &base);
    let mut set = base.to_vec();
    set.push("mesh.coarse_size_um=0.1".into());
    let uniform = steady_run(rel, &set);
    assert!(
        ((graded.0 - uniform.0) / uniform.0).abs() < 3e-3,
        "{graded:?} against {uniform:?}"
    );
    assert!(
        2 * graded.2 < uniform.2 + uniform.2 / 5,
        "{graded:?} against {uniform:?}"
    );
}

#[test]
fn the_stick_slip_indicator_has_the_closed_forms_slope() {
    // Full contact, one-term rubber: µ ∝ Im E*(ω0) rises with speed below the loss peak and
    // falls above it. dµ/d ln v from the summary (the spectral estimate at v/1.25 and 1.25 v)
    // against the closed form's difference over the same speeds.
    let omega0 = 2.0 * std::f64::consts::PI * 1e4 / 100.0;
    for omega_tau in [0.3, 3.0] {
        let tau = omega_tau / omega0;
        let set = vec![format!("material.prony=[(fraction: 0.9, tau_s: {tau:e})]")];
        let r = Simulation::new(scene(ONE_TERM, &set))
            .expect("model builds")
            .run()
            .expect("steady state converges");
        let s = r.summary.steady_state.as_ref().expect("steady-state summary");
        let step: f64 = 1.25;
        let exact = (full_contact_mu(omega_tau * step, 0.05, 1.0) - full_contact_mu(omega_tau / step, 0.05, 1.0))
            / (2.0 * step.ln());
        let slope = s.dmu_dlnv.expect("the indicator's estimate");
        assert!(
            ((slope - exact) / exact).abs() < 0.02,
            "ω0τ = {omega_tau}: dµ/d ln v {slope:.4e} against {exact:.4e}"
        );
        // Falling µ comes with the damping ratio; a stiff rubber block's own damping wins.
        assert_eq!(s.stick_slip_ratio.is_some(), exact < 0.0, "ω0τ = {omega_tau}");
        assert!(s.stick_slip_ratio.is_none_or(|r| r < 1.0));
    }
}

#[test]
fn continuation_gives_the_cold_starts_mu_in_fewer_iterations() {
    // µ(v) of A at 25 °C at 8, 10, 12.5 mm/s on one mesh (0.5 µm, the face graded over every
    // point's patches): each point from the previous one's steady state against each from its
    // own indentation. Measured: 4 and 3 Newton iterations against 9 and 9. (On the glassy
    // cells, which converge in 3–4 iterations from the indentation, continuation gains
    // nothing: B −45 → −42 °C in 1 °C steps, 3–6 against 4.)
    use hysfric::steady_curve::{steady_curve, Axis, CurvePoint};
    let sc = scene("scenes/paper/A_25C_joint40.ron", &["mesh.contact_size_um=0.5".into()]);
    let speeds = [8.0, 10.0, 12.5];
    let warm = steady_curve(&sc, Axis::Speed, &speeds, true).expect("continuation");
    let cold = steady_curve(&sc, Axis::Speed, &speeds, false).expect("cold starts");
    for (w, c) in warm.iter().zip(&cold) {
        assert!(
            ((w.mu_force - c.mu_force) / c.mu_force).abs() < 1e-5,
            "{w:?} against {c:?}"
        );
    }
    assert!(warm.iter().skip(1).all(|p| p.continued) && cold.iter().all(|p| !p.continued));
    let newton = |c: &[CurvePoint]| c.iter().skip(1).map(|p| p.iterations).sum::<usize>();
    assert!(newton(&warm) * 3 < newton(&cold) * 2, "{warm:?} against {cold:?}");
    // At 25 °C tan δ falls with frequency here (0.138 at 10 Hz, 0.126 at 100 Hz): so does µ.
    assert!(warm[0].mu_force > warm[1].mu_force && warm[1].mu_force > warm[2].mu_force);
}

#[test]
fn moving_the_surface_along_the_period_leaves_mu_unchanged() {
    // Periodicity and the face's placement: A at −50 °C (one 3.7 µm patch) with its asperity
    // at x = 0, across the cell's seam (φ = π: the patch wraps) and at an arbitrary phase.
    // Measured: µ_force 0.00084841 at φ = 0 and π (to 1e−8), 0.00084822 at φ = 1.
    let mu = |phase: f64| {
        steady(
            "scenes/paper/A_m50C_joint40.ron",
            &[
                "procedure=SteadyState".into(),
                "mesh.contact_size_um=0.1".into(),
                format!("surface=Superposed([(wavelength_um: 100.0, amplitude_um: 4.0, phase_rad: {phase})])"),
            ],
        )
    };
    let base = mu(0.0);
    for phase in [std::f64::consts::PI, 1.0] {
        let moved = mu(phase);
        assert!(
            ((moved.0 - base.0) / base.0).abs() < 1e-3,
            "φ = {phase}: {moved:?} against {base:?}"
        );
        assert!(
            ((moved.2 - base.2) / base.2).abs() < 1e-4,
            "φ = {phase}: {moved:?} against {base:?}"
        );
    }
}
