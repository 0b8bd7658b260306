//! Every shipped scene file loads, validates and builds its model (the runs themselves are
//! long studies: `hysfric run scenes/paper/<name>.ron`).

use hysfric::{Scene, Simulation};
use std::path::Path;

#[test]
fn shipped_scenes_load_and_build() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("paper"), root.join("verification")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_some_and(|e| e == "ron") {
                files.push(p);
            }
        }
    }
    assert!(files.len() >= 29, "{} scenes", files.len());
    for f in &files {
        let scene = Scene::load(f, &[]).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let sim = Simulation::new(scene).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!(sim.model().size() > 100);
    }
}
