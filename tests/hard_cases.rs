//! Hard cases, each asserting physics: near-incompressibility from K/G = 10² to 10⁴, 40 Prony
//! terms over 24 decades stepped from 10⁻⁷ to 1 s, a contact close to closing, augmented
//! Lagrange at penalty factors 0.01 and 1000, a Coulomb interface of µ_i = 0.5 on a curved
//! surface, and the one-term rubber on surface B's steep sine whose algorithmic tangent is
//! indefinite. Outcomes and times are listed in docs/robustness.md; A+B at 0.25 µm is the
//! ignored `ab_25c_at_the_study_mesh`.

mod common;
use common::*;

use std::path::PathBuf;

use hysfric::{Scene, Simulation};
use material::spec::MaterialSpec;
use nalgebra::Matrix2;
use postproc::closed_form::{westergaard_full_contact_pressure, westergaard_half_width};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Poisson's ratio of bulk-to-shear ratio `k_over_g`.
fn poisson(k_over_g: f64) -> f64 {
    (3.0 * k_over_g - 2.0) / (2.0 * (3.0 * k_over_g + 1.0))
}

/// The Westergaard contact fraction 2a/λ of the verification sine at p̄ = `ratio` p* for a
/// rubber of Poisson's ratio `nu`.
fn westergaard_fraction(ratio: f64, nu: f64) -> f64 {
    let pstar = westergaard_full_contact_pressure(YOUNGS / (1.0 - nu * nu), AMPLITUDE, WAVELENGTH);
    2.0 * westergaard_half_width(ratio * pstar, pstar, WAVELENGTH) / WAVELENGTH
}

/// K/G = 10², 10³, 10⁴ (ν = 0.4917 … 0.49995): the mean-dilatation element does not lock,
/// Newton converges, and the contact fraction meets Westergaard's for each ν within 1 %.
#[test]
fn near_incompressibility_from_k_over_g_100_to_10000() {
    for k_over_g in [1e2, 1e3, 1e4] {
        let nu = poisson(k_over_g);
        let pstar = westergaard_full_contact_pressure(YOUNGS / (1.0 - nu * nu), AMPLITUDE, WAVELENGTH);
        let text = std::fs::read_to_string(root().join("scenes/verification/westergaard.ron")).unwrap();
        let set = [
            format!("material=Elastic(youngs_mpa: {YOUNGS}, poisson: {nu})"),
            format!("loading.pressure_mpa={:e}", 0.5 * pstar),
            "mesh.contact_size_um=0.5".to_string(),
        ];
        let scene = Scene::from_ron_with_overrides(&text, "westergaard.ron", &set).unwrap();
        let r = Simulation::new(scene).unwrap().run().unwrap();
        let expected = westergaard_fraction(0.5, nu);
        let err = r.summary.contact_fraction / expected - 1.0;
        println!(
            "K/G = {k_over_g:.0e} (ν = {nu:.6}): contact fraction {:.5} against {expected:.5} ({:+.3} %), {} Newton iterations",
            r.summary.contact_fraction,
            100.0 * err,
            r.summary.newton_iterations
        );
        assert!(err.abs() < 0.01, "K/G = {k_over_g}: {err:+.4}");
        assert_eq!(r.summary.accepted_loose_steps, 0);
    }
}

/// The shipped 40-term joint fit (τ from 10⁻¹⁰ to 10¹⁴ s at −45 °C, 24 decades) at a material
/// point: a simple shear γ = 10⁻⁶ ramped over the first 10⁻⁷ s and held, stepped with time
/// steps growing from 10⁻⁷ to 1 s (4 a decade), at −50 °C (glassy) and 150 °C (rubbery).
/// The branch recursion is exact for piecewise-linear strain, so the shear stress equals the
/// closed form G₀γ [e∞ + Σ eᵢ (τᵢ/t₁)(e^{−(t−t₁)/τᵢ} − e^{−t/τᵢ})] at every step; measured
/// at most 10⁻¹⁵ relative at both temperatures, asserted 10⁻¹², although the steps span 7
/// decades and the shifted relaxation times 10⁻²⁴ … 10¹⁶ s.
#[test]
fn forty_terms_over_24_decades_relax_as_the_closed_form() {
    let path = root().join("materials/epdm_joint40.ron");
    let spec = MaterialSpec::load(&path).unwrap();
    let lv = spec.linear_viscoelastic(None).unwrap();
    let gamma = 1e-6;
    let ramp = 1e-7;
    for t_c in [-50.0, 150.0] {
        let law = spec.build(t_c, None).unwrap();
        let a_t = lv.shift_factor(t_c).unwrap();
        let closed = |t: f64| {
            let branches: f64 = lv
                .prony
                .terms()
                .iter()
                .map(|p| {
                    let tau = a_t * p.tau_s;
                    // e^{−(t−t₁)/τ} − e^{−t/τ} = e^{−(t−t₁)/τ} (1 − e^{−t₁/τ}): no cancellation
                    // for τ ≫ t₁, no overflow for τ ≪ t₁.
                    p.fraction * (tau / ramp) * (-(t - ramp) / tau).exp() * -(-ramp / tau).exp_m1()
                })
                .sum();
            lv.shear * gamma * (lv.prony.relaxed_fraction() + branches)
        };
        let f = Matrix2::new(1.0, gamma, 0.0, 1.0);
        let n = law.history_len();
        let (mut old, mut new) = (vec![0.0; n], vec![0.0; n]);
        law.init_history(&mut old);
        let mut t = 0.0;
        let mut dt = ramp;
        let mut worst: f64 = 0.0;
        let mut steps = 0;
        while t < 10.0 {
            let r = law.isochoric(&f, dt, &old, &mut new).unwrap();
            std::mem::swap(&mut old, &mut new);
            t += dt;
            steps += 1;
            let exact = closed(t);
            assert!(exact.is_finite() && exact > 0.0, "closed form at {t} s: {exact}");
            let err = (r.stress[(0, 1)] - exact).abs() / exact;
            worst = worst.max(err);
            dt = (dt * 10f64.powf(0.25)).min(1.0);
        }
        println!(
            "{t_c} °C (log10 a_T = {:.2}): {steps} steps to {t:.2} s, stress within {worst:.2e} of the closed form; G(t)/G0 from {:.3e} to {:.3e}",
            a_t.log10(),
            closed(ramp) / (lv.shear * gamma),
            closed(t) / (lv.shear * gamma)
        );
        assert!(worst < 1e-12, "{t_c} °C: {worst:e}");
    }
}

/// A contact close to closing (p̄ = 0.97 p*, 89 % of the period in contact, the gaps 0.1 %
/// of the amplitude deep): Newton converges and the contact fraction meets Westergaard's
/// within 0.5 %.
#[test]
fn a_contact_close_to_closing() {
    let r = westergaard_run(0.97, 0.25, &[]);
    let expected = westergaard_fraction(0.97, POISSON);
    let err = r.summary.contact_fraction / expected - 1.0;
    println!(
        "p̄/p* = 0.97: contact fraction {:.5} against {expected:.5} ({:+.3} %), {} Newton iterations, {} cut-backs",
        r.summary.contact_fraction,
        100.0 * err,
        r.summary.newton_iterations,
        r.summary.cutbacks
    );
    assert!(err.abs() < 0.005, "{err:+.4}");
}

/// Augmented Lagrange at penalty factors 0.01 and 1000 (five decades apart) still converges,
/// meets its gap tolerance (10⁻³ h) and gives Westergaard's contact fraction within 1 %
/// (measured: factor 1 −0.13 %, 1000 and 0.01 in docs/robustness.md).
#[test]
fn augmented_lagrange_converges_at_extreme_penalties() {
    let h = 0.25;
    let expected = westergaard_fraction(0.5, POISSON);
    for factor in [0.01, 1.0, 1000.0] {
        let r = westergaard_run(0.5, h, &[&format!("contact=AugmentedLagrange(factor: {factor})")]);
        let err = r.summary.contact_fraction / expected - 1.0;
        println!(
            "AL factor {factor}: contact fraction {:.6} ({:+.3} % from Westergaard), max penetration {:.2e} µm, {} augmentations, {} Newton iterations",
            r.summary.contact_fraction,
            100.0 * err,
            r.summary.max_penetration_um,
            r.summary.augmentations,
            r.summary.newton_iterations
        );
        assert!(r.summary.max_penetration_um <= 1e-3 * h, "factor {factor}");
        assert!(err.abs() < 0.01, "factor {factor}: {err:+.4}");
    }
}

/// A Coulomb interface of µ_i = 0.5 on a sine of slope 0.13: the steady µ from the reactions
/// and from the energy both equal the slip work's µ_i Σ p L_arc / Σ p L_normal within 2 %, and
/// the energy balance closes within 2 %.
#[test]
fn coulomb_interface_of_half_on_a_curved_surface() {
    let (lambda, amplitude, mu_i) = (100.0, 2.0, 0.5);
    let text = format!(
        "Scene(surface: Sine(wavelength_um: {lambda}, amplitude_um: {amplitude}), material: NeoHooke(c10_mpa: 1.5, bulk_mpa: 3000.0), \
         block: (height_um: 100.0), mesh: (contact_size_um: 1.0), contact: Penalty(interface_friction: {mu_i}), \
         loading: (pressure_mpa: 0.3, speed_mm_s: 10.0, indentation_time_s: 0.01, acceleration_time_s: 0.0, max_periods: 3))"
    );
    let scene = Scene::from_ron(&text, "coulomb").unwrap();
    let r = Simulation::new(scene).unwrap().run().unwrap();
    let s = r.summary.sliding.as_ref().unwrap();
    let surface = surface::Sine::new(lambda, amplitude).unwrap();
    let expected = slip_work_mu(&r, &surface, mu_i);
    println!(
        "µ_i = {mu_i}: µ_force {:.5}, µ_energy {:.5}, slip work {expected:.5}, balance {:+.3} %, {} steps, {} + {} Newton iterations, {} cut-backs",
        s.estimates.mu_force,
        s.estimates.mu_energy,
        100.0 * s.energy_balance_error,
        s.sliding_steps,
        s.sliding_newton_iterations,
        s.sliding_failed_newton_iterations,
        r.summary.cutbacks
    );
    assert!(
        (s.estimates.mu_force / expected - 1.0).abs() < 0.02,
        "µ_force {}",
        s.estimates.mu_force
    );
    assert!(
        (s.estimates.mu_energy / expected - 1.0).abs() < 0.02,
        "µ_energy {}",
        s.estimates.mu_energy
    );
    assert!(s.energy_balance_error.abs() < 0.02);
}

/// The case that made Newton cycle between two contact sets while sliding was built: a
/// one-term rubber (E₀ = 30 MPa, half of it relaxing with τ at the excitation) on surface
/// B's sine (λ = 11.11 µm, A = 1 µm, slope 0.57). Its algorithmic tangent is indefinite on
/// the contact's edge; the energy line search and the staged retries carry it. Asserted:
/// steady sliding, no loose solves, the energy balance within 2 % and µ_energy within 3 % of
/// µ_force.
#[test]
fn the_indefinite_tangent_case_converges_and_balances() {
    let text = "Scene(surface: Sine(wavelength_um: 11.11, amplitude_um: 1.0), \
         material: Viscoelastic(base: NeoHooke(c10_mpa: 5.0, bulk_mpa: 5000.0), prony: [(fraction: 0.5, tau_s: 1.768e-4)]), \
         block: (height_um: 55.55), mesh: (contact_size_um: 0.125), \
         loading: (pressure_mpa: 1.0, speed_mm_s: 10.0, slide_increment_um: 0.0625, max_periods: 6))";
    let scene = Scene::from_ron(text, "indefinite").unwrap();
    let r = Simulation::new(scene).unwrap().run().unwrap();
    let s = r.summary.sliding.as_ref().unwrap();
    println!(
        "B sine, one term: µ_force {:.5}, µ_energy {:.5}, balance {:+.3} %, steady {} after {:.1} periods, {} steps, {} + {} Newton iterations, {} cut-backs, {} loose",
        s.estimates.mu_force,
        s.estimates.mu_energy,
        100.0 * s.energy_balance_error,
        s.steady,
        s.periods,
        s.sliding_steps,
        s.sliding_newton_iterations,
        s.sliding_failed_newton_iterations,
        r.summary.cutbacks,
        r.summary.accepted_loose_steps
    );
    assert!(s.steady);
    assert_eq!(r.summary.accepted_loose_steps, 0);
    assert!(s.energy_balance_error.abs() < 0.02, "{}", s.energy_balance_error);
    assert!((s.estimates.mu_energy / s.estimates.mu_force - 1.0).abs() < 0.03);
}

/// A+B at 25 °C at the study's 0.25 µm mesh (≈ 1 minute: 62–69 s on 2 cores, 8 085 Newton
/// iterations): steady, the energy balance within 2 % and µ_energy within 2 % of µ_force.
#[test]
#[ignore = "A+B at 0.25 µm: ≈ 1 minute; cargo test --release --test hard_cases -- --ignored"]
fn ab_25c_at_the_study_mesh() {
    let scene = Scene::load(
        &root().join("scenes/paper/AB_25C_joint40.ron"),
        &[
            "mesh.contact_size_um=0.25".into(),
            "loading.slide_increment_um=0.2222".into(),
        ],
    )
    .unwrap();
    let start = std::time::Instant::now();
    let r = Simulation::new(scene).unwrap().run().unwrap();
    let s = r.summary.sliding.as_ref().unwrap();
    println!(
        "A+B 25 °C at 0.25 µm: µ_force {:.5}, µ_energy {:.5}, balance {:+.3} %, steady {}, {} DOFs, {:.0} s",
        s.estimates.mu_force,
        s.estimates.mu_energy,
        100.0 * s.energy_balance_error,
        s.steady,
        r.summary.dofs,
        start.elapsed().as_secs_f64()
    );
    assert!(s.steady);
    assert!(s.energy_balance_error.abs() < 0.02);
    assert!((s.estimates.mu_energy / s.estimates.mu_force - 1.0).abs() < 0.02);
}
