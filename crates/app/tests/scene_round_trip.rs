//! The `--set` patcher over every shipped scene (`scenes/**/*.ron`): parsed and printed back,
//! a scene reads as the same `Scene` as the original, printing is idempotent, and one `--set`
//! changes exactly the key it names.

use std::path::{Path, PathBuf};

use hysfric::overrides::Document;
use hysfric::Scene;

fn scene_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            scene_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "ron") {
            out.push(path);
        }
    }
}

fn shipped_scenes() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files = Vec::new();
    scene_files(&root, &mut files);
    files.sort();
    assert!(files.len() >= 3, "shipped scenes under {}", root.display());
    files
        .into_iter()
        .map(|f| {
            let text = std::fs::read_to_string(&f).unwrap();
            (f, text)
        })
        .collect()
}

/// Printed back, the document parses to the same tree and prints to the same text.
fn assert_idempotent(doc: &Document, name: &str) -> String {
    let printed = doc.to_ron();
    let again = Document::parse(&printed).unwrap_or_else(|e| panic!("{name}: reprint does not parse: {e:?}"));
    assert_eq!(&again, doc, "{name}: parse(print(doc)) != doc");
    assert_eq!(again.to_ron(), printed, "{name}: print is not idempotent");
    printed
}

#[test]
fn every_shipped_scene_round_trips_through_the_patcher() {
    for (path, text) in shipped_scenes() {
        let name = path.display().to_string();
        let original = Scene::from_ron(&text, &name).unwrap();
        let doc = Document::parse(&text).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let printed = assert_idempotent(&doc, &name);
        let reread = Scene::from_ron(&printed, &name).unwrap_or_else(|e| panic!("{name}: {e}\n{printed}"));
        assert_eq!(reread, original, "{name}: printed:\n{printed}");
    }
}

#[test]
fn every_shipped_scene_round_trips_with_one_override() {
    for (path, text) in shipped_scenes() {
        let name = path.display().to_string();
        let mut expected = Scene::from_ron(&text, &name).unwrap();
        expected.loading.pressure_mpa = 0.375;
        let mut doc = Document::parse(&text).unwrap();
        doc.apply("loading.pressure_mpa=0.375").unwrap();
        let printed = assert_idempotent(&doc, &name);
        assert_eq!(Scene::from_ron(&printed, &name).unwrap(), expected, "{name}");
        let overrides = ["loading.pressure_mpa=0.375".to_string()];
        let patched = Scene::from_ron_with_overrides(&text, &name, &overrides).unwrap();
        assert_eq!(patched, expected, "{name}");
    }
}

/// A scene nested 20 000 brackets deep is a clean syntax error with its position when it goes
/// through the patcher.
#[test]
fn deeply_nested_scenes_are_a_syntax_error() {
    let text = format!(
        "Scene(\n  surface: {}Sine(wavelength_um: 100.0, amplitude_um: 4.0){},\n)",
        "(".repeat(20_000),
        ")".repeat(20_000)
    );
    let e = Scene::from_ron_with_overrides(&text, "deep.ron", &["loading.pressure_mpa=0.5".into()]).unwrap_err();
    assert_eq!(e.to_string(), "deep.ron:2:75: nested deeper than 64 levels");
}
