//! Penalty and augmented Lagrange give the same contact; augmented Lagrange meets its gap
//! tolerance (10⁻³ × element size) whatever its penalty.

mod common;
use common::*;

#[test]
fn penalty_and_augmented_lagrange_agree() {
    let ratio = 0.3;
    let p = westergaard_run(ratio, 0.25, &["contact=Penalty(factor: 100.0)"]);
    let a = westergaard_run(ratio, 0.25, &["contact=AugmentedLagrange(factor: 1.0)"]);
    let (fp, fa) = (p.summary.contact_fraction, a.summary.contact_fraction);
    println!("contact fraction: penalty {fp:.5}, augmented Lagrange {fa:.5}");
    assert!((fp - fa).abs() < 2e-3 * fa, "{fp} vs {fa}");
    let (mut num, mut den) = (0.0, 0.0);
    for (np, na) in p.contact_nodes.iter().zip(&a.contact_nodes) {
        num += (np.pressure - na.pressure).powi(2);
        den += na.pressure.powi(2);
    }
    assert!(
        (num / den).sqrt() < 0.01,
        "pressure profiles differ by {}",
        (num / den).sqrt()
    );
}

#[test]
fn augmented_lagrange_meets_the_gap_tolerance_without_tuning() {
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
    assert!(spread < 2e-3, "contact fraction depends on the penalty: {fractions:?}");
    // A soft pure penalty, by contrast, penetrates far beyond that tolerance.
    let soft = westergaard_run(0.5, h, &["contact=Penalty(factor: 0.1)"]);
    assert!(soft.summary.max_penetration_um > 1e-3 * h);
}
