//! The direct and the iterative linear solver give the same indentation to the Newton
//! tolerance: Westergaard's partial contact (p̄/p* = 0.5, ν = 0.4995) solved with faer's
//! supernodal LDLᵀ and with sprs-based Jacobi-preconditioned CG at a tight tolerance.

mod common;

use common::westergaard_run;

#[test]
fn direct_and_iterative_solvers_agree_to_the_newton_tolerance() {
    // Newton to 1e−8 of the load (the default is 1e−7), so that the agreement is tested tight.
    let direct = westergaard_run(0.5, 1.0, &["numerics.relative_tolerance=1e-8"]);
    let iterative = westergaard_run(
        0.5,
        1.0,
        &[
            "numerics.relative_tolerance=1e-8",
            "numerics.solver=SprsPcg(tolerance: 1e-12, max_iterations: 200000)",
        ],
    );
    assert!(
        iterative.summary.model.solver.contains("pcg"),
        "{}",
        iterative.summary.model.solver
    );
    for (key, a, b) in [
        (
            "contact fraction",
            direct.summary.contact_fraction,
            iterative.summary.contact_fraction,
        ),
        (
            "penetration",
            direct.summary.penetration_um,
            iterative.summary.penetration_um,
        ),
        (
            "top displacement",
            direct.summary.top_displacement_um,
            iterative.summary.top_displacement_um,
        ),
        (
            "max pressure",
            direct.summary.max_pressure_mpa,
            iterative.summary.max_pressure_mpa,
        ),
    ] {
        // The Newton tolerance is 1e−8 of the load on the residual; the fields agree to it.
        println!(
            "{key}: direct {a:.12e}, iterative {b:.12e}, relative {:.1e}",
            (a - b) / a
        );
        assert!((a - b).abs() <= 1e-9 * a.abs(), "{key}: direct {a}, iterative {b}");
    }
    for (p, q) in direct.contact_nodes.iter().zip(&iterative.contact_nodes) {
        assert!((p.pressure - q.pressure).abs() <= 1e-6 * direct.summary.max_pressure_mpa);
    }
}
