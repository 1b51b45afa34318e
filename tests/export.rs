//! `export`: a scene written as OBJ and MTL loads back as the same scene, face ids kept.

mod common;

use std::path::Path;

use bspaint::scene::{export_obj, load_obj, load_obj_str};
use bspaint::{Scene, SceneOptions};

/// Writes the scene's export into `dir` and loads it back through the OBJ loader.
fn round_trip(scene: &Scene, dir: &Path) -> Scene {
    let export = export_obj(scene, "scene.mtl");
    std::fs::write(dir.join("scene.mtl"), &export.mtl).unwrap();
    std::fs::write(dir.join("scene.obj"), &export.obj).unwrap();
    load_obj(&dir.join("scene.obj"), &SceneOptions::default()).unwrap()
}

/// The same polygons (coordinates bit for bit, face ids, colour and opacity), the same
/// counts and the same tolerance.
fn assert_same_scene(original: &Scene, loaded: &Scene, what: &str) {
    assert_eq!(original.stats(), loaded.stats(), "{what}: counts");
    assert_eq!(
        original.tolerance(),
        loaded.tolerance(),
        "{what}: tolerance"
    );
    assert_eq!(original.polygons().len(), loaded.polygons().len(), "{what}");
    for (i, (a, b)) in original
        .polygons()
        .iter()
        .zip(loaded.polygons())
        .enumerate()
    {
        assert_eq!(a.vertices(), b.vertices(), "{what}: polygon {i}");
        assert_eq!(a.face(), b.face(), "{what}: polygon {i}");
        let (ma, mb) = (
            original.material(a.material()),
            loaded.material(b.material()),
        );
        assert_eq!(ma.diffuse, mb.diffuse, "{what}: polygon {i}");
        assert_eq!(ma.opacity, mb.opacity, "{what}: polygon {i}");
    }
}

#[test]
fn built_in_and_generated_scenes_load_back_unchanged() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("export-built-in");
    for name in common::test_scenes() {
        let scene = common::scene(name);
        let case = dir.join(name.replace(':', "_"));
        std::fs::create_dir_all(&case).unwrap();
        assert_same_scene(&scene, &round_trip(&scene, &case), name);
    }
}

#[test]
fn triangulated_and_dropped_faces_keep_every_face_id_in_place() {
    // Face 0 concave (triangulated), face 1 degenerate (dropped), face 2 a translucent
    // quad in its own material: without care face 2 would come back as id 1 or 4.
    let obj = "mtllib m.mtl\n\
        v 0 0 0\nv 4 0 0\nv 4 4 0\nv 2 1 0\nv 0 4 0\n\
        v 0 0 1\nv 1 0 1\nv 2 0 1\n\
        v 0 0 2\nv 4 0 2\nv 4 4 2\nv 0 4 2\n\
        f 1 2 3 4 5\n\
        f 6 7 8\n\
        usemtl glass\n\
        f 9 10 11 12\n";
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("export-faces");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("m.mtl"), "newmtl glass\nKd 0.1 0.2 0.3\nd 0.25\n").unwrap();
    let scene = load_obj_str(obj, "faces", Some(&dir), &SceneOptions::default()).unwrap();
    let stats = scene.stats();
    assert_eq!((stats.faces, stats.dropped, stats.triangulated), (3, 1, 1));
    let loaded = round_trip(&scene, &dir);
    assert_same_scene(&scene, &loaded, "faces");
    let last = loaded.polygons().last().unwrap();
    assert_eq!(last.face().0, 2);
    assert_eq!(loaded.material(last.material()).opacity.get(), 0.25);
}

#[test]
fn shared_vertices_are_written_once() {
    let scene = common::scene("cube");
    let export = export_obj(&scene, "cube.mtl");
    // A cube's six quads share its eight corners.
    assert_eq!((export.vertices, export.faces), (8, 6));
    assert_eq!(
        export.obj.lines().filter(|l| l.starts_with("v ")).count(),
        8
    );
    assert_eq!(
        export.obj.lines().filter(|l| l.starts_with("f ")).count(),
        6
    );
}

#[cfg(feature = "cli")]
mod command_line {
    use super::common::cli::{assert_clean_failure, run_ok, scratch, summary};

    #[test]
    fn an_exported_scene_draws_the_same_face_id_and_flat_pictures() {
        let dir = scratch("export", "pictures");
        let o = run_ok(&["export", "glass", "-o", "glass.obj"], &dir);
        let s = summary(&o);
        assert_eq!(s["faces"], s["polygons"]);
        assert_eq!(s["materials_file"], "glass.mtl");
        for shade in ["id", "flat"] {
            run_ok(&["render", "glass", "--shade", shade, "-o", "a.png"], &dir);
            run_ok(
                &["render", "glass.obj", "--shade", shade, "-o", "b.png"],
                &dir,
            );
            let (a, b) = (dir.join("a.png"), dir.join("b.png"));
            assert_eq!(
                std::fs::read(a).unwrap(),
                std::fs::read(b).unwrap(),
                "{shade}"
            );
        }
    }

    #[test]
    fn an_export_that_cannot_be_written_fails_and_leaves_nothing() {
        let dir = scratch("export", "unwritable");
        let o = super::common::cli::bspaint(&["export", "cube", "-o", "missing/cube.obj"], &dir);
        assert_clean_failure(&o, &["missing/cube.mtl"]);
        let o = super::common::cli::bspaint(&["export", "cube", "-o", "cube.mtl"], &dir);
        assert_clean_failure(&o, &["cube.mtl"]);
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert!(left.is_empty(), "{left:?}");
    }
}
