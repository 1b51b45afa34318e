//! Replays every input the fuzzer (`tests/fuzz`) ever found a bug with, through the same
//! oracle the fuzz target uses: load, build, validate, cover, paint, compare.

use std::path::Path;

use bspaint::SceneOptions;
use bspaint::lab::check::audit;
use bspaint::scene::load_obj_bytes;

#[test]
fn every_saved_fuzz_finding_now_passes_the_audit() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz/regressions");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("the regressions directory exists")
        .map(|entry| entry.expect("readable directory entry").path())
        .collect();
    files.sort();
    assert!(
        files.len() >= 3,
        "the saved findings are missing from {dir:?}"
    );
    for path in files {
        let bytes = std::fs::read(&path).expect("readable finding");
        let name = path.display().to_string();
        let scene = load_obj_bytes(&bytes, &name, "finding", None, &SceneOptions::default())
            .unwrap_or_else(|e| panic!("{name} no longer loads: {e}"));
        let audited = audit(&scene, 50_000, (40, 30)).unwrap_or_else(|e| panic!("{name}: {e}"));
        // Each finding drew something: otherwise the replay would check nothing.
        let pixels = audited.interior_pixels.unwrap_or(0);
        assert!(pixels > 0, "{name}: nothing was compared");
    }
}

#[test]
fn the_spike_ring_becomes_one_triangle_facing_the_faces_way() {
    let bytes = b"v 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 1 1 3 2\n";
    let scene =
        load_obj_bytes(bytes, "spike.obj", "spike", None, &SceneOptions::default()).expect("loads");
    let polygons = scene.polygons();
    assert_eq!(polygons.len(), 1, "{polygons:?}");
    assert_eq!(polygons[0].vertices().len(), 3, "the spike is gone");
    // The ring's area is the triangle 1 3 2, so it faces away from (1,1,1).
    assert!(polygons[0].plane().normal().dot(glam::DVec3::ONE) < 0.0);
    assert!((polygons[0].area() - 3f64.sqrt() / 2.0).abs() < 1e-12);
}
