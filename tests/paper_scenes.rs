//! The shipped paper scenes (scenes/paper/*.ron) as regression tests at preview resolution
//! (mesh 1 µm at the contact and, for the transient scenes, the slide increment they had
//! before it became automatic; every other key as shipped): µ_force, µ_energy, the contact
//! fraction and the penetration against the values committed in
//! tests/reference/paper_scenes_preview.json (the transient's, or for the cold scenes that run
//! `procedure: SteadyState` the steady state's; the glassy B cells at −50 °C, whose transient
//! gives up at this mesh, run the steady state at their Table 3 face). Surfaces A and B run
//! in CI; the A+B scenes (1–8 minutes each at this resolution) are `#[ignore]`d:
//! `cargo test --release --test paper_scenes -- --ignored`.
//!
//! The committed values are a regression record, not a verification reference: they pin what
//! the code computes, so that a change of any result is a reviewed change of that file. Runs
//! are bit-identical on one machine whatever the thread count; the tolerance (relative 1e−6)
//! leaves room for a different CPU's SIMD paths in the sparse solver.

use std::path::PathBuf;

use hysfric::{Scene, Simulation};
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference/paper_scenes_preview.json");
    serde_json::from_str(&std::fs::read_to_string(path).expect("reference file")).expect("reference JSON")
}

/// Runs `scenes/paper/NAME.ron` at preview resolution and compares it with its reference.
fn check(name: &str) {
    let reference = reference();
    let tolerance = reference["tolerance_relative"].as_f64().expect("tolerance");
    let expected = &reference["scenes"][name];
    assert!(expected.is_object(), "no reference for {name}");
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/paper/{name}.ron"));
    let mut set = vec![reference["preview_set"].as_str().expect("preview_set").to_string()];
    // The transient scenes' slide increments from before it became automatic (the record's
    // `preview_extra_reason`).
    if let Some(extra) = expected["preview_extra"].as_array() {
        set.extend(extra.iter().map(|v| v.as_str().expect("an override").to_string()));
    }
    let scene = Scene::load(&path, &set).expect("scene loads");
    let r = Simulation::new(scene)
        .expect("model builds")
        .run()
        .expect("run succeeds");
    // The transient's µ, or the steady state's (the cold scenes added for it run it).
    let (mu_force, mu_energy, steady) = match (&r.summary.sliding, &r.summary.steady_state) {
        (Some(s), _) => (s.estimates.mu_force, s.estimates.mu_energy, Some(s.steady)),
        (None, Some(s)) => (s.estimates.mu_force, s.estimates.mu_energy, None),
        (None, None) => panic!("{name}: not a sliding scene"),
    };
    let got = [
        ("mu_force", mu_force),
        ("mu_energy", mu_energy),
        ("contact_fraction", r.summary.contact_fraction),
        ("penetration_um", r.summary.penetration_um),
    ];
    for (key, value) in got {
        let want = expected[key].as_f64().expect("reference value");
        println!("{name} {key}: {value:.10e} (reference {want:.10e})");
        assert!(
            (value - want).abs() <= tolerance * want.abs(),
            "{name}: {key} = {value:e}, committed {want:e} (relative {:+.2e}); if the change is \
             intended, update tests/reference/paper_scenes_preview.json",
            (value - want) / want
        );
    }
    if let Some(steady) = steady {
        let want = expected["steady"].as_bool().expect("reference steadiness");
        assert_eq!(steady, want, "{name}: steady {steady} but committed {want}");
    } else {
        assert_eq!(
            expected["procedure"].as_str(),
            Some(r.summary.procedure),
            "{name}: procedure"
        );
    }
}

macro_rules! paper_scenes {
    ($($(#[$attr:meta])* $test:ident => $name:literal),* $(,)?) => {
        $(
            $(#[$attr])*
            #[test]
            fn $test() {
                check($name);
            }
        )*
    };
}

paper_scenes! {
    a_25c_joint40 => "A_25C_joint40",
    a_25c_storage40 => "A_25C_storage40",
    a_25c_storage10 => "A_25C_storage10",
    a_150c_joint40 => "A_150C_joint40",
    a_150c_storage40 => "A_150C_storage40",
    a_m35c_joint40 => "A_m35C_joint40",
    b_m45c_joint40 => "B_m45C_joint40",
    b_m35c_joint40 => "B_m35C_joint40",
    ab_m45c_joint40 => "AB_m45C_joint40",
    ab_m35c_joint40 => "AB_m35C_joint40",
    a_m35c_storage10 => "A_m35C_storage10",
    a_m45c_joint40 => "A_m45C_joint40",
    a_m45c_storage10 => "A_m45C_storage10",
    a_m50c_joint40 => "A_m50C_joint40",
    a_m50c_storage40 => "A_m50C_storage40",
    b_25c_joint40 => "B_25C_joint40",
    b_25c_storage40 => "B_25C_storage40",
    b_25c_storage10 => "B_25C_storage10",
    b_150c_joint40 => "B_150C_joint40",
    b_150c_storage40 => "B_150C_storage40",
    b_m35c_storage10 => "B_m35C_storage10",
    b_m45c_storage10 => "B_m45C_storage10",
    // Glassy B: the steady state at its Table 3 face (the record's `preview_extra_reason`).
    b_m50c_joint40 => "B_m50C_joint40",
    b_m50c_storage40 => "B_m50C_storage40",
    #[ignore = "A+B at preview resolution: 1–2 minutes"] ab_25c_joint40 => "AB_25C_joint40",
    #[ignore = "A+B at preview resolution: 1–2 minutes"] ab_25c_storage40 => "AB_25C_storage40",
    #[ignore = "A+B at preview resolution: 1–2 minutes"] ab_25c_storage10 => "AB_25C_storage10",
    #[ignore = "A+B at preview resolution: 1–2 minutes"] ab_150c_joint40 => "AB_150C_joint40",
    #[ignore = "A+B at preview resolution: 1–2 minutes"] ab_150c_storage40 => "AB_150C_storage40",
    #[ignore = "A+B at preview resolution: 1–2 minutes"] ab_m35c_storage10 => "AB_m35C_storage10",
    #[ignore = "A+B at preview resolution: 1–2 minutes"] ab_m45c_storage10 => "AB_m45C_storage10",
    #[ignore = "A+B at preview resolution: 7–8 minutes"] ab_m50c_joint40 => "AB_m50C_joint40",
    #[ignore = "A+B at preview resolution: 7–8 minutes"] ab_m50c_storage40 => "AB_m50C_storage40",
}

/// Every shipped paper scene has a test above and a reference.
#[test]
fn every_paper_scene_is_covered() {
    let reference = reference();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/paper");
    let this = include_str!("paper_scenes.rs");
    for entry in std::fs::read_dir(dir).expect("scenes/paper") {
        let path = entry.expect("entry").path();
        let name = path.file_stem().expect("stem").to_string_lossy().to_string();
        assert!(
            reference["scenes"][&name].is_object(),
            "{name} has no committed reference"
        );
        assert!(this.contains(&format!("=> \"{name}\"")), "{name} has no test");
    }
}
