//! Verification: frictionless contact of a rigid sine on an elastic half-plane (Westergaard;
//! Johnson, Contact Mechanics §13.2), at small amplitude (strains ≈ 0.3 %).
//!
//! The references, the errors the current code gives and the tolerances asserted (≈ 2× those
//! errors) are in tests/reference/westergaard.json.

mod common;
use common::*;

const RATIOS: [f64; 4] = [0.05, 0.2, 0.5, 0.8];

#[test]
fn half_width_and_pressure_match_westergaard_at_the_default_mesh() {
    let reference = reference("westergaard");
    for ratio in RATIOS {
        let r = westergaard_run(ratio, 0.25, &[]);
        let (ea, ep) = westergaard_errors(ratio, &r);
        println!(
            "p/p* = {ratio}: half-width error {:+.3} %, pressure L2 error {:.3} %",
            100.0 * ea,
            100.0 * ep
        );
        reference.check(&format!("half_width/{ratio}"), ea);
        reference.check(&format!("pressure_l2/{ratio}"), ep);
        reference.check(
            &format!("mean_pressure/{ratio}"),
            r.summary.mean_pressure_mpa / (ratio * full_contact_pressure()) - 1.0,
        );
        // Penetration depth h = A(1 − cos 2πa/λ), within the half-width accuracy.
        let h_ex = postproc::closed_form::westergaard_penetration(
            AMPLITUDE,
            postproc::closed_form::westergaard_half_width(
                ratio * full_contact_pressure(),
                full_contact_pressure(),
                WAVELENGTH,
            ),
            WAVELENGTH,
        );
        reference.check(&format!("penetration/{ratio}"), r.summary.penetration_um / h_ex - 1.0);
    }
}

#[test]
fn westergaard_errors_fall_under_mesh_refinement() {
    let reference = reference("westergaard");
    println!("| h (µm) | DOFs | RMS half-width error | RMS pressure L2 error |");
    println!("|---|---|---|---|");
    let mut table = Vec::new();
    for h in [1.0, 0.5, 0.25] {
        let mut sa = 0.0;
        let mut sp = 0.0;
        let mut dofs = 0;
        for ratio in RATIOS {
            let r = westergaard_run(ratio, h, &[]);
            let (ea, ep) = westergaard_errors(ratio, &r);
            sa += ea * ea / RATIOS.len() as f64;
            sp += ep * ep / RATIOS.len() as f64;
            dofs = r.summary.dofs;
        }
        println!("| {h} | {dofs} | {:.4e} | {:.4e} |", sa.sqrt(), sp.sqrt());
        table.push((sa.sqrt(), sp.sqrt()));
    }
    for (h, (ea, ep)) in [1.0, 0.5, 0.25].iter().zip(&table) {
        reference.check(&format!("refinement/half_width_rms/h={h}"), *ea);
        reference.check(&format!("refinement/pressure_l2_rms/h={h}"), *ep);
    }
    // Qualitative entry "refinement/monotone": both errors fall at every halving of h.
    let _ = reference.entry("refinement/monotone");
    for w in table.windows(2) {
        assert!(w[1].0 < w[0].0, "half-width error did not fall: {table:?}");
        assert!(w[1].1 < w[0].1, "pressure error did not fall: {table:?}");
    }
}

#[test]
fn finite_strain_neo_hooke_matches_westergaard_at_small_amplitude() {
    let reference = reference("westergaard");
    // G = 2 c10 = 3.3344 MPa and K = 3333.3 MPa: the same small-strain moduli as E = 10, ν = 0.4995.
    let g = YOUNGS / (2.0 * (1.0 + POISSON));
    let k = YOUNGS / (3.0 * (1.0 - 2.0 * POISSON));
    let material = format!("material=NeoHooke(c10_mpa: {}, bulk_mpa: {})", g / 2.0, k);
    for ratio in [0.2, 0.5] {
        let r = westergaard_run(ratio, 0.25, &[&material]);
        let (ea, ep) = westergaard_errors(ratio, &r);
        println!(
            "neo-Hooke p/p* = {ratio}: half-width error {:+.3} %, pressure L2 error {:.3} %",
            100.0 * ea,
            100.0 * ep
        );
        reference.check(&format!("neo_hooke/half_width/{ratio}"), ea);
        reference.check(&format!("neo_hooke/pressure_l2/{ratio}"), ep);
    }
}
