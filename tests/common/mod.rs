//! Helpers shared by the verification tests.
#![allow(dead_code)]

use hysfric::output::RunResult;
use hysfric::{Scene, Simulation};
use postproc::closed_form::{westergaard_full_contact_pressure, westergaard_half_width, westergaard_pressure};

/// Plane-strain modulus E/(1 − ν²) of the Westergaard scenes (E = 10 MPa, ν = 0.4995).
pub const YOUNGS: f64 = 10.0;
pub const POISSON: f64 = 0.4995;
pub const WAVELENGTH: f64 = 100.0;
pub const AMPLITUDE: f64 = 0.05;

pub fn plane_strain_modulus() -> f64 {
    YOUNGS / (1.0 - POISSON * POISSON)
}

pub fn full_contact_pressure() -> f64 {
    westergaard_full_contact_pressure(plane_strain_modulus(), AMPLITUDE, WAVELENGTH)
}

/// Runs the Westergaard scene at p̄/p* = `ratio` with contact element `h` and extra overrides.
pub fn westergaard_run(ratio: f64, h: f64, extra: &[&str]) -> RunResult {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/verification/westergaard.ron"
    ))
    .unwrap();
    let mut overrides = vec![
        format!("loading.pressure_mpa={:e}", ratio * full_contact_pressure()),
        format!("mesh.contact_size_um={h}"),
    ];
    overrides.extend(extra.iter().map(|s| s.to_string()));
    let scene = Scene::from_ron_with_overrides(&text, "westergaard.ron", &overrides).unwrap();
    Simulation::new(scene).unwrap().run().unwrap()
}

/// (relative half-width error, relative L2 pressure error) of a run against Westergaard.
pub fn westergaard_errors(ratio: f64, r: &RunResult) -> (f64, f64) {
    let pbar = ratio * full_contact_pressure();
    let a_ex = westergaard_half_width(pbar, full_contact_pressure(), WAVELENGTH);
    let a_fe = 0.5 * r.summary.contact_fraction * WAVELENGTH;
    let (mut num, mut den) = (0.0, 0.0);
    for n in &r.contact_nodes {
        let p = westergaard_pressure(n.x_ref, pbar, a_ex, WAVELENGTH);
        num += (n.pressure - p).powi(2) * n.tributary;
        den += p * p * n.tributary;
    }
    ((a_fe - a_ex) / a_ex, (num / den).sqrt())
}
