//! Bad input never panics: property tests (proptest) throw random and mutated text at every
//! parser and validator that reads user input, through the library as `hysfric check` uses
//! it (`Scene` parsing, the `--set` patcher, `dispatch::describe_model`, material files, DMTA
//! CSV, profile CSV). Each input must end in `Ok` or a clean `Err`, never a panic, and the
//! validators must stop what would blow up memory or time before it is allocated (the mesh
//! and history caps). Run the full count with `PROPTEST_CASES=10000`.

use std::path::PathBuf;

use hysfric::dispatch::describe_model;
use hysfric::Scene;
use proptest::prelude::*;

fn repo() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(repo().join(rel)).expect("shipped file")
}

/// Numbers and tokens that break naive code: huge, tiny, negative, NaN, inf, overflowing
/// integers, deep nesting, non-ASCII.
fn nasty() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1e-308".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0".to_string()),
        Just("-0.0".to_string()),
        Just("18446744073709551616".to_string()),
        Just("99999999999".to_string()),
        Just("(((((((((((".to_string()),
        Just("\"\u{0}\u{ffff}é\"".to_string()),
        Just("[]".to_string()),
        Just("Some(".to_string()),
        any::<f64>().prop_map(|x| format!("{x:e}")),
        any::<i64>().prop_map(|x| x.to_string()),
        "[ -~]{0,12}",
    ]
}

/// `text` with one span replaced by `insert` (a mutation of a valid file).
fn mutate(text: &str, at: usize, len: usize, insert: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let at = at % (chars.len() + 1);
    let end = (at + len % 16).min(chars.len());
    let mut out: String = chars[..at].iter().collect();
    out.push_str(insert);
    out.extend(&chars[end..]);
    out
}

/// What `hysfric check` does with a scene text: parse, then validate and build the model.
fn check(text: &str) {
    if let Ok(mut scene) = Scene::from_ron(text, "fuzz") {
        scene.base_dir = Some(repo().join("scenes/paper"));
        let _ = describe_model(&scene);
    }
}

/// The keys a `--set` may name, valid and not.
fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("loading.pressure_mpa"),
        Just("loading.speed_mm_s"),
        Just("loading.slide_increment_um"),
        Just("loading.max_periods"),
        Just("mesh.contact_size_um"),
        Just("mesh.layers_per_level"),
        Just("mesh.min_columns"),
        Just("mesh.max_aspect"),
        Just("mesh.growth"),
        Just("mesh.coarse_size_um"),
        Just("block.height_um"),
        Just("temperature_c"),
        Just("surface"),
        Just("surface.amplitude_um"),
        Just("surface.wavelength_um"),
        Just("estimator"),
        Just("procedure"),
        Just("contact"),
        Just("material"),
        Just("numerics.relative_tolerance"),
        Just("numerics.sliding_increment_tolerance"),
        Just("output.checkpoint_every"),
        Just("no.such.key"),
        Just(""),
        Just("."),
    ]
    .prop_map(str::to_string)
}

/// Values for the whole-value keys, as a user might mistype them.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        nasty(),
        Just("Sine(wavelength_um: 1e-9, amplitude_um: 4.0)".to_string()),
        Just("Sine(wavelength_um: 100.0, amplitude_um: 1e9)".to_string()),
        Just("Superposed([(amplitude_um: 1.0, wavelength_um: 100.0, phase: 0.0), (amplitude_um: 1.0, wavelength_um: 0.001, phase: 0.0)])".to_string()),
        Just("Spectral(points: 1000000000000)".to_string()),
        Just("Spectral(points: 0)".to_string()),
        Just("SteadyState".to_string()),
        Just("Penalty(factor: 1e300)".to_string()),
        Just("AugmentedLagrange(factor: 0.0)".to_string()),
        Just("Elastic(youngs_mpa: 1e-300, poisson: 0.4999999999)".to_string()),
        Just("NeoHooke(c10_mpa: -1.0, bulk_mpa: 1.0)".to_string()),
        Just("File(path: \"/dev/zero\")".to_string()),
        Just("File(path: \"../../materials/epdm_joint40.ron\")".to_string()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Random text is parsed or refused.
    #[test]
    fn random_scene_text_never_panics(text in "\\PC{0,200}") {
        check(&text);
    }

    /// A shipped scene with one span replaced by a nasty token is parsed and checked or
    /// refused.
    #[test]
    fn mutated_scenes_never_panic(at in 0usize..4000, len in 0usize..16, insert in nasty(), which in 0usize..3) {
        let base = ["scenes/default.ron", "scenes/paper/AB_25C_joint40.ron", "scenes/paper/B_m45C_joint40.ron"][which];
        check(&mutate(&read(base), at, len, &insert));
    }

    /// `--set` assignments, well- or ill-formed, on the default scene.
    #[test]
    fn set_overrides_never_panic(k in key(), v in value(), eq in prop::bool::ANY) {
        let assignment = if eq { format!("{k}={v}") } else { format!("{k}{v}") };
        if let Ok(scene) = Scene::default_scene(&[assignment]) {
            let _ = describe_model(&scene);
        }
    }

    /// Material files, random and mutated.
    #[test]
    fn material_files_never_panic(at in 0usize..20000, len in 0usize..16, insert in nasty(), text in "\\PC{0,80}") {
        for t in [mutate(&read("materials/epdm_joint40.ron"), at, len, &insert), text] {
            if let Ok(spec) = material::spec::MaterialSpec::from_ron(&t, "fuzz") {
                let _ = spec.build(25.0, Some(&repo().join("materials")));
                let _ = spec.linear_viscoelastic(Some(&repo().join("materials")));
            }
        }
    }

    /// DMTA CSV, random and mutated.
    #[test]
    fn dmta_csv_never_panics(at in 0usize..4000, len in 0usize..16, insert in nasty(), text in "\\PC{0,120}") {
        for t in [mutate(&read("data/epdm_isotherms.csv"), at, len, &insert), text] {
            let _ = material::dmta::parse_dmta(&t, "fuzz");
        }
    }

    /// Profile CSV, random and mutated, through a measured surface.
    #[test]
    fn profile_csv_never_panics(lines in prop::collection::vec((nasty(), nasty()), 0..40), text in "\\PC{0,120}") {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("p.csv");
        let mut csv = String::from("x_um,height_um\n");
        for (x, h) in &lines {
            csv.push_str(&format!("{x},{h}\n"));
        }
        for t in [csv, text] {
            std::fs::write(&path, t).expect("write");
            let spec = surface::SurfaceSpec::Measured { path: path.clone(), harmonics: 8 };
            let _ = spec.build();
        }
    }
}

/// Binary and empty files are refused with a message, whatever the reader.
#[test]
fn binary_and_empty_files_are_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let binary: Vec<u8> = (0..4096u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    for (name, bytes) in [("empty", Vec::new()), ("binary", binary)] {
        let path = dir.path().join(name);
        std::fs::write(&path, &bytes).expect("write");
        assert!(Scene::load(&path, &[]).is_err(), "{name} scene");
        assert!(material::spec::MaterialSpec::load(&path).is_err(), "{name} material");
        assert!(material::dmta::read_dmta(&path).is_err(), "{name} DMTA");
        assert!(surface::measured::read_profile(&path).is_err(), "{name} profile");
    }
}

/// What would allocate without bound is stopped before: a block of 10^8 layers per level, a
/// block 10^10 periods tall, a spectral grid of 10^12 points, a face of 10^7 columns; each
/// with a message that names the limit.
#[test]
fn oversized_models_are_refused_before_they_are_built() {
    for (set, says) in [
        ("mesh.layers_per_level=100000000", "branch history would take"),
        ("block.height_um=1e12", "more than 100 periods"),
        ("estimator=Spectral(points: 1000000000000)", "more than 4194304"),
        ("mesh.contact_size_um=0.00001", "more than 10^5 columns"),
    ] {
        let start = std::time::Instant::now();
        let scene = Scene::default_scene(&[set.into()]).expect("parses");
        let e = describe_model(&scene).expect_err(set).to_string();
        assert!(e.contains(says), "{set}: {e}");
        assert!(
            start.elapsed().as_secs_f64() < 20.0,
            "{set}: took {:?}",
            start.elapsed()
        );
    }
}
