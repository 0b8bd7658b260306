//! Sliding verification: full-contact viscoelastic sliding against the closed form, the energy
//! balance, force vs energy friction, elastic sliding without friction, periodicity, and the
//! spectral estimator against the FE.
//!
//! The references, the errors the current code gives and the tolerances asserted (≈ 2× those
//! errors, or round-off for exact zeros) are in tests/reference/sliding.json; the slide-increment
//! ladder behind `MIN_STEPS_PER_CONTACT` is in tests/reference/slide_increment.json.

mod common;
use common::reference;

use hysfric::output::{RunResult, SlidingSummary, MIN_STEPS_PER_CONTACT};
use hysfric::{Scene, Simulation};
use material::spec::MaterialSpec;
use nalgebra::Complex;
use postproc::closed_form::full_contact_sliding_friction;
use std::f64::consts::TAU;

const LAMBDA: f64 = 100.0;
const TAU_S: f64 = 1.5915e-3; // loss peak at 100 Hz: 10 mm/s on λ = 100 µm
const MATERIAL: &str =
    "Viscoelastic(base: NeoHooke(c10_mpa: 16.667, bulk_mpa: 33333.0), prony: [(fraction: 0.9, tau_s: 1.5915e-3)])";

fn run(extra: &[String]) -> RunResult {
    let base = format!(
        "Scene(surface: Sine(wavelength_um: {LAMBDA}, amplitude_um: 0.05), material: {MATERIAL}, mesh: (contact_size_um: 1.0), \
         loading: (pressure_mpa: 0.5, speed_mm_s: 10.0, indentation_time_s: 0.01, acceleration_time_s: 0.0))"
    );
    let scene = Scene::from_ron_with_overrides(&base, "sliding test", extra).unwrap();
    Simulation::new(scene).unwrap().run().unwrap()
}

fn sliding(r: &RunResult) -> &SlidingSummary {
    r.summary.sliding.as_ref().expect("a sliding run")
}

/// Plane-strain complex modulus of MATERIAL at angular frequency ω.
fn plane_strain(omega: f64) -> Complex<f64> {
    let spec = MaterialSpec::from_ron(MATERIAL, "t").unwrap();
    spec.linear_viscoelastic(None)
        .unwrap()
        .plane_strain_modulus(omega / TAU, 25.0)
        .unwrap()
}

#[test]
fn full_contact_sliding_matches_closed_form_and_balances_energy() {
    let reference = reference("sliding");
    let k = TAU / LAMBDA;
    let amplitude = 0.05;
    for speed_mm_s in [3.0, 10.0, 30.0] {
        let e = plane_strain(k * speed_mm_s * 1e3);
        // Keep the contact closed: p̄ ≥ (kA/2)|E*|, with margin.
        let pbar = 3.0 * 0.5 * k * amplitude * e.norm();
        let r = run(&[
            format!("loading.speed_mm_s={speed_mm_s}"),
            format!("loading.pressure_mpa={pbar}"),
        ]);
        let s = sliding(&r);
        let exact = full_contact_sliding_friction(LAMBDA, amplitude, e.im, 0.0, pbar);
        println!(
            "v = {speed_mm_s} mm/s (ωτ = {:.2}): µ_force {:.5e}, µ_energy {:.5e}, closed form {:.5e}; balance {:+.3} %; {} steps",
            k * speed_mm_s * 1e3 * TAU_S,
            s.estimates.mu_force,
            s.estimates.mu_energy,
            exact,
            100.0 * s.energy_balance_error,
            s.sliding_steps
        );
        assert!(
            r.summary.contact_fraction > 0.999,
            "contact opened: {}",
            r.summary.contact_fraction
        );
        reference.check(
            &format!("full_contact/mu_force/v={speed_mm_s}"),
            s.estimates.mu_force / exact - 1.0,
        );
        reference.check(
            &format!("full_contact/mu_energy_vs_force/v={speed_mm_s}"),
            s.estimates.mu_energy / s.estimates.mu_force - 1.0,
        );
        reference.check(
            &format!("full_contact/energy_balance/v={speed_mm_s}"),
            s.energy_balance_error,
        );
        assert!(s.steady);
    }
}

#[test]
fn elastic_frictionless_sliding_has_no_friction() {
    let r = run(&[
        "material=NeoHooke(c10_mpa: 1.5, bulk_mpa: 3000.0)".into(),
        "surface=Sine(wavelength_um: 100.0, amplitude_um: 2.0)".into(),
        "loading.pressure_mpa=0.3".into(),
    ]);
    let reference = reference("sliding");
    let s = sliding(&r);
    println!(
        "elastic: µ_force {:.3e}, µ_energy {:.3e}, contact fraction {:.3}, balance {:.3e}",
        s.estimates.mu_force, s.estimates.mu_energy, r.summary.contact_fraction, s.energy_balance_error
    );
    assert!(r.summary.contact_fraction < 0.9, "partial contact expected");
    reference.check("elastic/mu_force", s.estimates.mu_force);
    reference.check("elastic/mu_energy", s.estimates.mu_energy);
    reference.check("elastic/energy_balance", s.energy_balance_error);
}

/// Surface B's steep, short sine (λ = 11.11 µm, kA = 0.57) with a slide increment of one face
/// spacing: the predictor (the field translated with the surface) is then the exact steady
/// state of an elastic rubber and every step converges at its first Newton iteration. (The
/// default increment here is half a spacing, which samples the contact's node-by-node cogging;
/// a fractional shift interpolates the face across the contact edges and needs iterations.)
/// The face spacing of the steep-sine cell: 23 columns of ≤ 0.5 µm over 11.11 µm.
const STEEP_SPACING: f64 = 11.11 / 23.0;

/// Elastic neo-Hooke rubber sliding two periods over surface B's sine at 1 MPa, mesh 0.5 µm,
/// with `extra` overrides.
fn run_steep_elastic(extra: &[String]) -> RunResult {
    let mut overrides: Vec<String> = vec![
        "material=NeoHooke(c10_mpa: 5.0, bulk_mpa: 2000.0)".into(),
        "surface=Sine(wavelength_um: 11.11, amplitude_um: 1.0)".into(),
        "mesh.contact_size_um=0.5".into(),
        "loading.pressure_mpa=1.0".into(),
        "loading.max_periods=2".into(),
    ];
    overrides.extend_from_slice(extra);
    run(&overrides)
}

#[test]
fn elastic_sliding_on_a_steep_sine_is_predicted_exactly() {
    let reference = reference("sliding");
    let spacing = STEEP_SPACING;
    let r = run_steep_elastic(&[format!("loading.slide_increment_um={spacing}")]);
    let s = sliding(&r);
    println!(
        "steep elastic: {} steps of {:.4} µm, {} Newton iterations, µ_force {:.2e}, µ_energy {:.2e}, contact fraction {:.3}",
        s.sliding_steps,
        s.slide_increment_um,
        s.sliding_newton_iterations,
        s.estimates.mu_force,
        s.estimates.mu_energy,
        r.summary.contact_fraction
    );
    assert!((s.slide_increment_um / spacing - 1.0).abs() < 1e-9);
    assert!(r.summary.contact_fraction < 0.6, "partial contact expected");
    assert!(
        s.sliding_newton_iterations <= s.sliding_steps + 2,
        "one iteration per step"
    );
    reference.check("steep_elastic/whole_spacing/mu_force", s.estimates.mu_force);
}

/// The same steep sine with the former default increment, λ/50 = 0.22 µm (given: the
/// automatic one would resolve the contact finer), which is below one face spacing
/// (0.483 µm) and so becomes half a spacing: every other step interpolates the face across
/// the contact edges, and the run must still converge and find no friction.
#[test]
fn elastic_sliding_on_a_steep_sine_with_half_spacing_steps() {
    let reference = reference("sliding");
    let spacing = STEEP_SPACING;
    let r = run_steep_elastic(&[format!("loading.slide_increment_um={}", 11.11 / 50.0)]);
    let s = sliding(&r);
    println!(
        "steep elastic, default increment: {} steps of {:.4} µm, {} Newton iterations, µ_force {:.2e}, µ_energy {:.2e}, balance {:.2e}",
        s.sliding_steps, s.slide_increment_um, s.sliding_newton_iterations, s.estimates.mu_force, s.estimates.mu_energy, s.energy_balance_error
    );
    assert!((s.slide_increment_um / (0.5 * spacing) - 1.0).abs() < 1e-9);
    reference.check("steep_elastic/half_spacing/mu_force", s.estimates.mu_force);
    reference.check("steep_elastic/half_spacing/mu_energy", s.estimates.mu_energy);
    reference.check("steep_elastic/half_spacing/energy_balance", s.energy_balance_error);
}

/// A given `acceleration_time_s` is honoured (the default ramp slides one period): the
/// constant speed starts at s = v t_acc / 2, rounded to whole increments, and from there the
/// surface moves at v.
/// Finite strain with dissipation: the study's surface B (λ = 11.11 µm, kA = 0.57, contact
/// edges strained tens of %) under the 40-term joint-fit EPDM at 25 °C and 1 MPa, the shipped
/// scene at mesh 0.25 µm and 0.12 µm steps (given: the scene's automatic resolution chooses
/// 0.19 µm and 0.097 µm, 1.8× the work). The whole-run energy balance closes within
/// 0.5 % and µ_energy meets µ_force within 3 % (1.4 % of the 1.5 % is the cell's creep rise:
/// the top load's negative work, docs/paper-study.md). With the small-strain rate |dev Q|²/(2Gτ) booked as
/// the dissipation (DESIGN §2) this run's balance was −1.29 %.
#[test]
fn finite_strain_viscoelastic_sliding_balances_energy() {
    let reference = reference("sliding");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper/B_25C_joint40.ron");
    let set = [
        "mesh.contact_size_um=0.25".to_string(),
        "loading.slide_increment_um=0.12".into(),
    ];
    let r = Simulation::new(Scene::load(&path, &set).unwrap())
        .unwrap()
        .run()
        .unwrap();
    let s = sliding(&r);
    println!(
        "B 25 °C joint40: µ_force {:.5}, µ_energy {:.5}, balance {:+.3} %, h {:.3} µm, {} steps of {:.4} µm, a contact in {:.1}, steady {}",
        s.estimates.mu_force,
        s.estimates.mu_energy,
        100.0 * s.energy_balance_error,
        r.summary.penetration_um,
        s.sliding_steps,
        s.slide_increment_um,
        s.steps_per_contact,
        s.steady
    );
    assert!(
        s.steady && s.estimates.mu_force > 0.02,
        "µ_force {}",
        s.estimates.mu_force
    );
    reference.check("finite_strain_B25/energy_balance", s.energy_balance_error);
    reference.check(
        "finite_strain_B25/mu_energy_vs_force",
        s.estimates.mu_energy / s.estimates.mu_force - 1.0,
    );
    // The contact (a fifth of the 11.11 µm period at this mesh) is crossed in about 19 steps
    // of 0.12 µm.
    assert!(
        (16.0..22.0).contains(&s.steps_per_contact),
        "steps per contact {}",
        s.steps_per_contact
    );
}

/// A contact crossed in fewer than twelve slide steps is flagged with the increment that would
/// take twelve: a narrow contact (A = 2 µm at 0.05 MPa) slid in 4 µm steps.
#[test]
fn a_coarse_increment_over_a_narrow_contact_is_flagged() {
    let r = run(&[
        "surface=Sine(wavelength_um: 100.0, amplitude_um: 2.0)".into(),
        "loading.pressure_mpa=0.05".into(),
        "loading.slide_increment_um=4.0".into(),
        "loading.max_periods=2".into(),
    ]);
    let s = sliding(&r);
    let width = r.summary.contact_fraction * LAMBDA / r.summary.contact_patches as f64;
    println!(
        "narrow contact: width {width:.2} µm, {:.2} steps a crossing, resolving increment {:?}",
        s.steps_per_contact,
        s.resolving_increment()
    );
    assert!(r.summary.contact_patches == 1 && width < 40.0, "contact {width} µm");
    assert!((s.steps_per_contact - width / 4.0).abs() < 1e-9 * width);
    let resolving = s.resolving_increment().expect("fewer than 12 steps a crossing");
    assert!((resolving - width / MIN_STEPS_PER_CONTACT).abs() < 1e-9 * width);
}

/// The same narrow contact with the slide increment left automatic: the spectral estimate's
/// contact sets it (12 steps a crossing with the 1.1 width margin, at most half an element
/// for a contact of few nodes, snapped down to the face), and the run meets the threshold it
/// warns below, over its own finite-element contact. (That 12 steps resolve a crossing is the
/// ladder's: `min_steps_per_contact_separates_the_slide_increment_ladder`.)
#[test]
fn a_narrow_contact_left_automatic_is_resolved() {
    let r = run(&[
        "surface=Sine(wavelength_um: 100.0, amplitude_um: 2.0)".into(),
        "loading.pressure_mpa=0.05".into(),
        "loading.max_periods=2".into(),
    ]);
    let resolution = r.summary.resolution.as_ref().expect("a resolution");
    assert_eq!(resolution.slide_increment, Some(hysfric::resolution::Source::Automatic));
    assert_eq!(resolution.contact_size, hysfric::resolution::Source::Scene);
    let w = resolution.narrowest_patch_um.expect("the spectral contact");
    let s = sliding(&r);
    println!(
        "narrow contact, automatic increment: spectral contact {w:.3} µm, {:.4} µm steps, {:.1} a crossing; {}",
        s.slide_increment_um, s.steps_per_contact, resolution.reason
    );
    // 1 µm elements, 5 nodes across: half elements at most, w/13.2 snapped down to h/3.
    let expected = 1.0 / (1.0 / (w / (1.1 * 12.0))).ceil();
    assert!(
        (s.requested_slide_increment_um - expected).abs() < 1e-9,
        "{}",
        s.requested_slide_increment_um
    );
    assert!(
        s.resolving_increment().is_none(),
        "{} steps a crossing",
        s.steps_per_contact
    );
    assert!(s.steps_per_contact >= MIN_STEPS_PER_CONTACT);
}

#[test]
fn a_given_acceleration_time_is_used() {
    let r = run(&[
        "material=NeoHooke(c10_mpa: 1.5, bulk_mpa: 3000.0)".into(),
        "loading.acceleration_time_s=0.03".into(),
        "loading.max_periods=2".into(),
    ]);
    let v = 1e4; // µm/s
    let acc_end = 0.5 * v * 0.03; // 150 µm: a period and a half, 75 steps of 2 µm
    let samples = &r.history.samples;
    let k = samples
        .iter()
        .position(|s| (s.slide_um - acc_end).abs() < 1e-9)
        .expect("a sample at the end of the ramp");
    assert!(
        (samples[k].time_s - (0.01 + 0.03)).abs() < 1e-12,
        "the ramp ends at t_ind + t_acc"
    );
    let (a, b) = (samples[k], samples[k + 1]);
    let speed = (b.slide_um - a.slide_um) / (b.time_s - a.time_s);
    assert!((speed / v - 1.0).abs() < 1e-9, "constant speed after the ramp: {speed}");
    // Half-way through the ramp (in time) the surface has slid a quarter of the ramp.
    let mid = samples
        .iter()
        .find(|s| s.time_s >= 0.01 + 0.015 - 1e-12)
        .expect("mid-ramp sample");
    let expected = 0.5 * v * (mid.time_s - 0.01).powi(2) / 0.03;
    assert!((mid.slide_um - expected).abs() < 1e-6, "s(t) = v t²/(2 t_acc)");
}

#[test]
fn quarter_period_phase_shift_changes_nothing() {
    let common = ["loading.pressure_mpa=0.3".to_string()];
    let a = run(&[
        common[0].clone(),
        "surface=Sine(wavelength_um: 100.0, amplitude_um: 0.5)".into(),
    ]);
    let b = run(&[
        common[0].clone(),
        format!(
            "surface=Superposed([(wavelength_um: 100.0, amplitude_um: 0.5, phase_rad: {})])",
            0.5 * std::f64::consts::PI
        ),
    ]);
    let (ma, mb) = (sliding(&a).estimates.mu_force, sliding(&b).estimates.mu_force);
    println!("phase 0: µ {ma:.5e}; phase π/2: µ {mb:.5e}");
    reference("sliding").check("phase_shift/mu_force", ma / mb - 1.0);
}

#[test]
fn spectral_and_fe_agree_on_small_amplitude_partial_contact() {
    let reference = reference("sliding");
    let amplitude = 0.2; // kA = 0.0126: strains ≈ 1 %
    for speed_mm_s in [3.0, 10.0, 30.0] {
        let extra = [
            format!("surface=Sine(wavelength_um: 100.0, amplitude_um: {amplitude})"),
            format!("loading.speed_mm_s={speed_mm_s}"),
            "loading.pressure_mpa=0.15".into(),
            "mesh.contact_size_um=0.5".into(),
        ];
        let fe = run(&extra);
        let mut with_spectral = extra.to_vec();
        with_spectral.push("estimator=Spectral(points: 4096)".into());
        let base = format!(
            "Scene(surface: Sine(wavelength_um: {LAMBDA}, amplitude_um: 0.05), material: {MATERIAL}, \
             loading: (pressure_mpa: 0.5, speed_mm_s: 10.0))"
        );
        let scene = Scene::from_ron_with_overrides(&base, "spectral", &with_spectral).unwrap();
        let lv = scene.material.linear_viscoelastic(None).unwrap();
        let (_, sp) = hysfric::spectral_cmd::solve(&scene, &lv, 4096, speed_mm_s, 25.0, None).unwrap();
        let s = sliding(&fe);
        println!(
            "v = {speed_mm_s} mm/s: FE µ {:.5e} (contact {:.3}), spectral µ {:.5e} (contact {:.3})",
            s.estimates.mu_force, fe.summary.contact_fraction, sp.mu_spectral, sp.contact_fraction
        );
        assert!(fe.summary.contact_fraction < 0.95, "partial contact expected");
        reference.check(
            &format!("spectral_vs_fe/mu/v={speed_mm_s}"),
            s.estimates.mu_force / sp.mu_spectral - 1.0,
        );
    }
}

#[test]
fn coulomb_interface_friction_on_a_flat_surface_gives_mu_interface() {
    let r = run(&[
        "material=NeoHooke(c10_mpa: 1.5, bulk_mpa: 3000.0)".into(),
        "surface=Sine(wavelength_um: 100.0, amplitude_um: 0.0)".into(),
        "mesh.contact_size_um=2.0".into(),
        "contact=Penalty(interface_friction: 0.3)".into(),
        "loading.max_periods=3".into(),
    ]);
    let reference = reference("sliding");
    let s = sliding(&r);
    println!(
        "flat, µ_interface 0.3: µ_force {:.8}, µ_energy {:.8}, ALLFD {:.4e}, balance {:+.4} %, solver {}",
        s.estimates.mu_force,
        s.estimates.mu_energy,
        s.allfd,
        100.0 * s.energy_balance_error,
        r.summary.model.solver
    );
    assert_eq!(r.summary.model.solver, "ldlt-gmres");
    reference.check("coulomb_flat/mu_force", s.estimates.mu_force / 0.3 - 1.0);
    reference.check("coulomb_flat/mu_energy", s.estimates.mu_energy / 0.3 - 1.0);
    assert!(s.allfd > 0.0);
    reference.check("coulomb_flat/energy_balance", s.energy_balance_error);
}

/// Coulomb interface on a curved surface: an elastic rubber in partial contact with a sine
/// dissipates nothing in its bulk, so in steady sliding all the work goes into interface slip.
/// A node's slip per unit slide is the arc-length factor √(1 + s'²) and its normal force has
/// the vertical part 1/√(1 + s'²), so µ = µ_interface · Σ p L √(1 + s'²) / Σ p L / √(1 + s'²)
/// (≈ µ_interface (1 + ⟨s'²⟩_p), 0.5 % above µ_interface here), evaluated on the final contact
/// state. The nodes entering the contact start slipping (their stick point out of contact is the
/// surface point under them), and the first step sticks and drags the block. A 100 µm block
/// (the 500 µm one gives the same µ to 1e-5 but takes 9× longer to pass the stick phase).
#[test]
fn coulomb_interface_friction_on_a_sine_matches_the_slip_work() {
    let reference = reference("sliding");
    let (lambda, amplitude, mu_interface) = (100.0, 2.0, 0.1);
    for law in ["Penalty", "AugmentedLagrange"] {
        let r = run(&[
            "material=NeoHooke(c10_mpa: 1.5, bulk_mpa: 3000.0)".into(),
            format!("surface=Sine(wavelength_um: {lambda}, amplitude_um: {amplitude})"),
            "loading.pressure_mpa=0.3".into(),
            format!("contact={law}(interface_friction: {mu_interface})"),
            "block.height_um=100.0".into(),
            "loading.max_periods=3".into(),
        ]);
        let s = sliding(&r);
        let surface = surface::Sine::new(lambda, amplitude).unwrap();
        let expected = common::slip_work_mu(&r, &surface, mu_interface);
        println!(
            "{law}, sine, µ_interface {mu_interface}: µ_force {:.5}, µ_energy {:.5}, slip work predicts {expected:.5}; ALLFD {:.4e} of W_ext {:.4e}, balance {:+.3} %, contact fraction {:.3}, {} steps, {} + {} Newton iterations",
            s.estimates.mu_force,
            s.estimates.mu_energy,
            s.allfd,
            s.external_work,
            100.0 * s.energy_balance_error,
            r.summary.contact_fraction,
            s.sliding_steps,
            s.sliding_newton_iterations,
            s.sliding_failed_newton_iterations
        );
        assert!(r.summary.contact_fraction < 0.9, "partial contact expected");
        assert!(expected > 1.003 * mu_interface, "the slope must matter here");
        reference.check(
            &format!("coulomb_sine/{law}/mu_force"),
            s.estimates.mu_force / expected - 1.0,
        );
        reference.check(
            &format!("coulomb_sine/{law}/mu_energy"),
            s.estimates.mu_energy / expected - 1.0,
        );
        assert!(s.steady);
        reference.check(&format!("coulomb_sine/{law}/energy_balance"), s.energy_balance_error);
    }
}

/// The slide-increment ladder behind `MIN_STEPS_PER_CONTACT` (tests/reference/slide_increment.json,
/// surface A at −35 °C, mesh 0.5 µm): the threshold in the code is the one the ladder records,
/// the rungs with fewer steps a crossing fall short of the spectral estimate by more than the
/// ladder's tolerance and the rungs with at least as many meet it. Reads the recorded ladder
/// only (no FE); `slide_increment_ladder_reproduces` re-runs it.
#[test]
fn min_steps_per_contact_separates_the_slide_increment_ladder() {
    let reference = reference("slide_increment");
    let ladder = reference.entry("A_m35C/ladder");
    assert_eq!(
        ladder["threshold_steps_per_contact"].as_f64(),
        Some(MIN_STEPS_PER_CONTACT),
        "the threshold in the code is not the ladder's"
    );
    let spectral = ladder["spectral_mu"].as_f64().unwrap();
    let tol = reference.tolerance("A_m35C/resolved_vs_spectral");
    let (mut below, mut above) = (0, 0);
    for rung in ladder["source"]["ladder"].as_array().unwrap() {
        let (steps, mu) = (
            rung["steps_per_contact"].as_f64().unwrap(),
            rung["mu_force"].as_f64().unwrap(),
        );
        let deficit = mu / spectral - 1.0;
        println!(
            "{steps:5.1} steps a crossing: µ_force {mu:.5}, {:+.2} % from the spectral estimate",
            100.0 * deficit
        );
        if steps < MIN_STEPS_PER_CONTACT {
            assert!(
                deficit < -tol,
                "{steps} steps should be flagged as under-resolved: {deficit}"
            );
            below += 1;
        } else {
            assert!(deficit.abs() < tol, "{steps} steps: {deficit} from the spectral µ");
            above += 1;
        }
    }
    assert!(below > 0 && above > 1, "the ladder must bracket the threshold");
}

/// Re-runs the ladder of tests/reference/slide_increment.json (A at −35 °C, mesh 0.5 µm, slide
/// increments 2, 0.5 and 0.25 µm; about 3 minutes) and compares µ_force and the steps a
/// crossing with the recorded rungs.
#[test]
#[ignore = "the ladder takes minutes: cargo test -p hysfric-verification --test sliding -- --ignored --nocapture slide_increment_ladder"]
fn slide_increment_ladder_reproduces() {
    let reference = reference("slide_increment");
    let ladder = reference.entry("A_m35C/ladder");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper/A_m35C_joint40.ron");
    for rung in ladder["source"]["ladder"].as_array().unwrap() {
        let inc = rung["slide_increment_um"].as_f64().unwrap();
        let overrides = [
            "mesh.contact_size_um=0.5".to_string(),
            format!("loading.slide_increment_um={inc}"),
        ];
        let r = Simulation::new(Scene::load(&path, &overrides).unwrap())
            .unwrap()
            .run()
            .unwrap();
        let s = sliding(&r);
        println!(
            "{inc} µm: µ_force {:.5} in {:.2} steps a crossing",
            s.estimates.mu_force, s.steps_per_contact
        );
        reference.check(
            &format!("A_m35C/reproduce/{inc:?}"),
            s.estimates.mu_force / rung["mu_force"].as_f64().unwrap() - 1.0,
        );
        assert!((s.steps_per_contact - rung["steps_per_contact"].as_f64().unwrap()).abs() < 0.05);
    }
}
