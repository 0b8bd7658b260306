//! The same scene gives bit-identical summaries, timings aside, whatever the thread count:
//! the element kernels run in parallel but are scattered in element order, and every sum is
//! taken in a fixed order. Checked on 1 and 2 threads for the default scene (40-term rubber,
//! LDLᵀ) and a Coulomb scene (LU), at coarse meshes.

use std::path::Path;

use hysfric::{Scene, Simulation};

/// The summary of `scene` run on `threads` threads, as JSON without its timings.
fn summary_on(threads: usize, scene: &Scene) -> serde_json::Value {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let r = pool.install(|| Simulation::new(scene.clone()).unwrap().run().unwrap());
    let mut v = serde_json::to_value(&r.summary).unwrap();
    let map = v.as_object_mut().unwrap();
    map.remove("wall_s");
    map.remove("timings");
    v
}

#[test]
fn summaries_do_not_depend_on_the_thread_count() {
    let b = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper/B_25C_storage10.ron");
    let scenes = [
        Scene::default_scene(&["mesh.contact_size_um=2.0".into()]).unwrap(),
        Scene::load(&b, &["mesh.contact_size_um=1.0".into(), "loading.max_periods=2".into()]).unwrap(),
    ];
    for scene in &scenes {
        let (one, two) = (summary_on(1, scene), summary_on(2, scene));
        assert!(one["mu_force"].as_f64().unwrap() > 0.01);
        assert_eq!(one, two, "1 and 2 threads differ");
    }
}
