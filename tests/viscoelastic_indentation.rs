//! The viscoelastic law inside the FE: an indentation much slower than every relaxation time
//! gives the relaxed (e∞ W0) contact, a much faster one the instantaneous (W0) contact.

mod common;
use common::*;

#[test]
fn slow_and_fast_indentation_give_relaxed_and_glassy_contact() {
    let (g, k) = (YOUNGS / (2.0 * (1.0 + POISSON)), YOUNGS / (3.0 * (1.0 - 2.0 * POISSON)));
    let e = 0.9;
    let visco = format!(
        "material=Viscoelastic(base: NeoHooke(c10_mpa: {}, bulk_mpa: {k}), prony: [(fraction: {e}, tau_s: 1e-3)])",
        g / 2.0
    );
    let relaxed = format!("material=NeoHooke(c10_mpa: {}, bulk_mpa: {k})", (1.0 - e) * g / 2.0);
    let glassy = format!("material=NeoHooke(c10_mpa: {}, bulk_mpa: {k})", g / 2.0);
    // The same load for all runs: p̄ = 0.1 p* of the relaxed rubber (partial contact for both).
    let ratio = 0.1 * (1.0 - e);
    let slow = westergaard_run(ratio, 0.5, &[&visco, "loading.indentation_time_s=1e4"]);
    let fast = westergaard_run(ratio, 0.5, &[&visco, "loading.indentation_time_s=1e-9"]);
    let r = westergaard_run(ratio, 0.5, &[&relaxed]);
    let gl = westergaard_run(ratio, 0.5, &[&glassy]);
    let (fs, ff, fr, fg) = (
        slow.summary.contact_fraction,
        fast.summary.contact_fraction,
        r.summary.contact_fraction,
        gl.summary.contact_fraction,
    );
    println!("contact fraction: slow {fs:.5} vs relaxed {fr:.5}; fast {ff:.5} vs glassy {fg:.5}");
    assert!((fs - fr).abs() < 2e-3 * fr, "slow {fs} vs relaxed {fr}");
    assert!((ff - fg).abs() < 2e-3 * fg, "fast {ff} vs glassy {fg}");
    assert!(fr > 1.5 * fg, "the relaxed rubber should take a larger contact");
}
