//! Penalty and augmented Lagrange give the same contact; augmented Lagrange meets its gap
//! tolerance (10⁻³ × element size) whatever its penalty.
//!
//! The measured differences and the tolerances asserted are in tests/reference/contact_laws.json.

mod common;
use common::*;

#[test]
fn penalty_and_augmented_lagrange_agree() {
    let reference = reference("contact_laws");
    let ratio = 0.3;
    let p = westergaard_run(ratio, 0.25, &["contact=Penalty(factor: 100.0)"]);
    let a = westergaard_run(ratio, 0.25, &["contact=AugmentedLagrange(factor: 1.0)"]);
    let (fp, fa) = (p.summary.contact_fraction, a.summary.contact_fraction);
    println!("contact fraction: penalty {fp:.7}, augmented Lagrange {fa:.7}");
    reference.check("penalty_vs_al/contact_fraction", fp / fa - 1.0);
    let (mut num, mut den) = (0.0, 0.0);
    for (np, na) in p.contact_nodes.iter().zip(&a.contact_nodes) {
        num += (np.pressure - na.pressure).powi(2);
        den += na.pressure.powi(2);
    }
    println!("pressure profiles differ by {:.4e} (relative L2)", (num / den).sqrt());
    reference.check("penalty_vs_al/pressure_l2", (num / den).sqrt());
}

#[test]
fn augmented_lagrange_meets_the_gap_tolerance_without_tuning() {
    let reference = reference("contact_laws");
    let h = 0.25;
    let mut fractions = Vec::new();
    for factor in [0.1, 1.0, 10.0] {
        let r = westergaard_run(0.5, h, &[&format!("contact=AugmentedLagrange(factor: {factor})")]);
        println!(
            "AL factor {factor}: max penetration {:.3e} µm ({} augmentations), contact fraction {:.5}",
            r.summary.max_penetration_um, r.summary.augmentations, r.summary.contact_fraction
        );
        assert!(
            r.summary.max_penetration_um <= 1e-3 * h,
            "penetration {}",
            r.summary.max_penetration_um
        );
        fractions.push(r.summary.contact_fraction);
    }
    let spread =
        fractions.iter().cloned().fold(f64::MIN, f64::max) - fractions.iter().cloned().fold(f64::MAX, f64::min);
    println!("contact fraction spread over the AL factors: {spread:.4e} ({fractions:?})");
    reference.check("al_factors/contact_fraction_spread", spread);
    // A soft pure penalty, by contrast, penetrates far beyond that tolerance.
    let soft = westergaard_run(0.5, h, &["contact=Penalty(factor: 0.1)"]);
    assert!(soft.summary.max_penetration_um > 1e-3 * h);
}
