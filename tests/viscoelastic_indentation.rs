//! The viscoelastic law inside the FE: an indentation much slower than every relaxation time
//! gives the relaxed (e∞ W0) contact, a much faster one the instantaneous (W0) contact.
//!
//! The measured differences and the tolerances asserted are in
//! tests/reference/viscoelastic_indentation.json.

mod common;
use common::*;

#[test]
fn slow_and_fast_indentation_give_relaxed_and_glassy_contact() {
    let reference = reference("viscoelastic_indentation");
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
    println!("contact fraction: slow {fs:.7} vs relaxed {fr:.7}; fast {ff:.7} vs glassy {fg:.7}");
    reference.check("slow_vs_relaxed/contact_fraction", fs / fr - 1.0);
    reference.check("fast_vs_glassy/contact_fraction", ff / fg - 1.0);
    assert!(fr > 1.5 * fg, "the relaxed rubber should take a larger contact");
}
