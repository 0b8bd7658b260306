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

// ---------------------------------------------------------------------------------------------
// Verification references: tests/reference/<name>.json.
//
// Each file names the test target and the command that reproduces its numbers, and holds a list
// of entries. An entry says what is compared (`compares`), where the reference comes from
// (`source.kind`: "closed form" with `formula` and `citation`, "independent computation" with
// `method`, or "refinement ladder" with `ladder`), the reference value or formula
// (`reference`), the error the current code gives (`measured`) and the tolerance the test
// asserts (`tolerance`). The tests take their tolerances from here, never from a literal.
//
// The loader checks every entry: the recorded measurement passes its own tolerance, and the
// tolerance is at most 3× the measurement (about 2×, rounded up to a clean number), except
// where `bound` says "round-off" (an exact zero: the tolerance is then ≤ 1e-11), "reproduction"
// (a recorded run re-run: ≤ 1e-6), or
// "qualitative" (a property such as "the error falls") or "documentary" (a recorded number no
// test asserts, e.g. a rung of a ladder too slow to re-run), both with `tolerance: null`.

use serde_json::Value;

/// The three kinds of reference the issue "Tests that say what they know" allows.
pub const SOURCE_KINDS: [&str; 3] = ["closed form", "independent computation", "refinement ladder"];

/// Largest tolerance / measured ratio a reference may record (the target is 2×).
pub const MAX_TOLERANCE_OVER_MEASURED: f64 = 3.0;

/// A loaded and checked `tests/reference/<name>.json`.
pub struct Reference {
    pub name: String,
    pub doc: Value,
}

/// Loads `tests/reference/<name>.json` and checks its entries (panics on a malformed file).
pub fn reference(name: &str) -> Reference {
    let path = format!("{}/tests/reference/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let doc: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    let r = Reference {
        name: name.to_string(),
        doc,
    };
    r.validate();
    r
}

impl Reference {
    fn entries(&self) -> &Vec<Value> {
        self.doc["entries"]
            .as_array()
            .unwrap_or_else(|| panic!("{}: no `entries` array", self.name))
    }

    fn validate(&self) {
        for key in ["title", "test", "command"] {
            assert!(self.doc[key].is_string(), "{}: top-level `{key}` missing", self.name);
        }
        let mut ids = std::collections::HashSet::new();
        for e in self.entries() {
            let id = e["id"]
                .as_str()
                .unwrap_or_else(|| panic!("{}: an entry without `id`", self.name));
            assert!(ids.insert(id), "{}: duplicate id {id}", self.name);
            let at = format!("{}.json, {id}", self.name);
            assert!(e["compares"].is_string(), "{at}: `compares` missing");
            assert!(!e["reference"].is_null(), "{at}: `reference` missing");
            assert!(
                e["command"].is_string() || self.doc["command"].is_string(),
                "{at}: no reproducing command"
            );
            let kind = e["source"]["kind"]
                .as_str()
                .unwrap_or_else(|| panic!("{at}: `source.kind` missing"));
            assert!(
                SOURCE_KINDS.contains(&kind),
                "{at}: source kind {kind:?} not one of {SOURCE_KINDS:?}"
            );
            let need: &[&str] = match kind {
                "closed form" => &["formula", "citation"],
                "independent computation" => &["method"],
                _ => &["ladder"],
            };
            for k in need {
                assert!(!e["source"][*k].is_null(), "{at}: a {kind} source needs `{k}`");
            }
            assert!(!e["measured"].is_null(), "{at}: `measured` missing");
            let bound = e["bound"].as_str().unwrap_or("2x measured");
            match bound {
                // A property (qualitative) or a recorded number no test asserts (documentary).
                "qualitative" | "documentary" => {
                    assert!(e["tolerance"].is_null(), "{at}: a {bound} entry has no tolerance")
                }
                // Re-running a recorded run (a ladder rung): solver precision, not an error.
                "reproduction" => {
                    let tol = self.tolerance(id);
                    assert!(
                        tol <= 1e-6,
                        "{at}: a reproduction tolerance {tol} is not a reproduction"
                    );
                }
                "round-off" => {
                    let tol = self.tolerance(id);
                    let m = e["measured"]
                        .as_f64()
                        .unwrap_or_else(|| panic!("{at}: `measured` must be a number"));
                    assert!(tol <= 1e-11, "{at}: a round-off tolerance {tol} is not round-off");
                    assert!(m.abs() < tol, "{at}: recorded {m} fails its own tolerance {tol}");
                }
                "2x measured" => {
                    let tol = self.tolerance(id);
                    let m = e["measured"]
                        .as_f64()
                        .unwrap_or_else(|| panic!("{at}: `measured` must be a number"));
                    assert!(m.abs() < tol, "{at}: recorded {m} fails its own tolerance {tol}");
                    assert!(
                        tol <= MAX_TOLERANCE_OVER_MEASURED * m.abs(),
                        "{at}: tolerance {tol} is more than {MAX_TOLERANCE_OVER_MEASURED}× the measured {m}"
                    );
                }
                other => panic!("{at}: unknown bound {other:?}"),
            }
        }
    }

    /// The entry `id`.
    pub fn entry(&self, id: &str) -> &Value {
        self.entries()
            .iter()
            .find(|e| e["id"] == id)
            .unwrap_or_else(|| panic!("{}.json has no entry {id}", self.name))
    }

    /// The tolerance an assert on `id` uses.
    pub fn tolerance(&self, id: &str) -> f64 {
        self.entry(id)["tolerance"]
            .as_f64()
            .unwrap_or_else(|| panic!("{}.json, {id}: `tolerance` must be a number", self.name))
    }

    /// The recorded measurement of `id`.
    pub fn measured(&self, id: &str) -> f64 {
        self.entry(id)["measured"]
            .as_f64()
            .unwrap_or_else(|| panic!("{}.json, {id}: `measured` must be a number", self.name))
    }

    /// A numeric field of entry `id`.
    pub fn number(&self, id: &str, key: &str) -> f64 {
        self.entry(id)[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{}.json, {id}: `{key}` must be a number", self.name))
    }

    /// Asserts |`error`| < tolerance of `id`, printing the error beside the recorded one.
    pub fn check(&self, id: &str, error: f64) {
        let (tol, rec) = (self.tolerance(id), self.measured(id));
        println!(
            "  [{}] {id}: error {error:+.3e} (recorded {rec:+.3e}), tolerance {tol:.2e}",
            self.name
        );
        assert!(
            error.abs() < tol,
            "{}.json, {id}: |error| {:.3e} ≥ tolerance {tol:.2e} (recorded {rec:+.3e}): {}",
            self.name,
            error.abs(),
            self.entry(id)["compares"].as_str().unwrap_or("")
        );
    }
}

/// µ of a Coulomb interface of friction `mu_interface` in full slip over the final contact of
/// `r` on `surface`: µ_i Σ p L_arc / Σ p L_normal (the slip work along the surface over the
/// normal load), the value sliding must give when the rubber itself dissipates nothing.
pub fn slip_work_mu(r: &RunResult, surface: &dyn fe_core::RoughSurface, mu_interface: f64) -> f64 {
    let slid = r.history.samples.last().map_or(0.0, |s| s.slide_um);
    let (mut slip, mut normal) = (0.0, 0.0);
    for n in &r.contact_nodes {
        let arc = (1.0 + surface.slope(n.x_surface + slid).powi(2)).sqrt();
        slip += n.pressure * n.tributary * arc;
        normal += n.pressure * n.tributary / arc;
    }
    mu_interface * slip / normal
}

/// A two-term Mooney–Rivlin rubber (c10 = 4, c01 = 1, K = 5000 MPa; 60 % relaxing in 1 ms,
/// 20 % in 0.1 s) at 25 °C.
pub fn two_term_rubber() -> material::Viscoelastic {
    rubber(&[(0.6, 1e-3), (0.2, 1e-1)])
}

/// The two-term rubber's base (Mooney-Rivlin 4 + 1 MPa, K = 5000 MPa) at 25 °C, no shift, with
/// the Prony terms `(fraction, tau_s)`.
pub fn rubber(terms: &[(f64, f64)]) -> material::Viscoelastic {
    use material::prony::{PronySeries, PronyTerm};
    let terms: Vec<PronyTerm> = terms
        .iter()
        .map(|&(fraction, tau_s)| PronyTerm { fraction, tau_s })
        .collect();
    material::Viscoelastic::new(
        material::MooneyRivlin::new(4.0, 1.0, 5000.0).unwrap(),
        PronySeries::new(&terms).unwrap(),
        None,
        25.0,
    )
    .unwrap()
}
