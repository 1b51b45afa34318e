//! Anti-aliasing without seams: abutting polygons must not let the background (or a hidden
//! surface) show through their shared edges.
//!
//! Each check is also run on a naive painter (tiny-skia anti-aliased fills, one polygon at
//! a time, back to front) to show that the check does catch seams.

mod common;

use bspaint::raster::AaMethod;
use bspaint::scene::SceneBuilder;
use bspaint::{BspTree, BuildOptions, Camera, PaintOptions, Scene, SceneOptions};
use common::naive_paint;
use glam::DVec3;
use tiny_skia::Pixmap;

fn rgb(pixmap: &Pixmap, x: u32, y: u32) -> [u8; 3] {
    let p = pixmap.pixel(x, y).unwrap().demultiply();
    [p.red(), p.green(), p.blue()]
}

/// A flat square `[-1, 1]^2` at z = 0 cut into a grid of triangles, one dark material.
fn triangulated_square(cells: usize) -> Scene {
    let mut b = SceneBuilder::new("square");
    let dark = b.material("dark", [0.2, 0.2, 0.2]);
    let p = |i: usize, j: usize| {
        let s = 2.0 / cells as f64;
        DVec3::new(-1.0 + s * i as f64, -1.0 + s * j as f64, 0.0)
    };
    for i in 0..cells {
        for j in 0..cells {
            b.face(vec![p(i, j), p(i + 1, j), p(i + 1, j + 1)], dark);
            b.face(vec![p(i, j), p(i + 1, j + 1), p(i, j + 1)], dark);
        }
    }
    b.finish(&SceneOptions::default()).unwrap()
}

/// Pixels strictly inside the square's image, at least two pixels from its outline, that
/// differ from the face colour by more than rounding.
fn seam_pixels(pixmap: &Pixmap, camera: &Camera, expected: [u8; 3]) -> usize {
    let (lo, _) = camera.project_point(DVec3::new(-1.0, 1.0, 0.0)).unwrap();
    let (hi, _) = camera.project_point(DVec3::new(1.0, -1.0, 0.0)).unwrap();
    let mut bad = 0;
    for y in (lo.y as u32 + 2)..(hi.y as u32 - 2) {
        for x in (lo.x as u32 + 2)..(hi.x as u32 - 2) {
            let c = rgb(pixmap, x, y);
            if c.iter().zip(expected).any(|(&a, b)| a.abs_diff(b) > 1) {
                bad += 1;
            }
        }
    }
    bad
}

/// The seam-free ways of anti-aliasing opaque pictures: sample masks at every count (16
/// the default), and saturating exact-area coverage.
fn anti_aliasings() -> impl Iterator<Item = PaintOptions> {
    AaMethod::ALL
        .into_iter()
        .filter(|&method| method != AaMethod::TinySkia)
        .map(|aa_method| PaintOptions {
            aa_method,
            ..PaintOptions::default()
        })
}

/// The painter's picture anti-aliased by tiny-skia's own fill, back to front.
fn tiny_skia_aa(tree: &BspTree, scene: &Scene, camera: &Camera) -> Pixmap {
    let options = PaintOptions {
        aa_method: AaMethod::TinySkia,
        ..PaintOptions::default()
    };
    common::paint(tree, scene, camera, &options)
}

#[test]
fn a_triangulated_square_has_no_seams_on_white() {
    let scene = triangulated_square(8);
    let camera = common::camera([0.1, -0.05, 3.0], [0.0; 3], 50.0, (320, 240), (0.5, 10.0));
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene)).unwrap();
    tree.assert_well_formed();
    let face = bspaint::raster::Shader::new(&scene, &camera, &PaintOptions::DEFAULT)
        .colour(&scene.polygons()[0]);
    for options in anti_aliasings() {
        let ours = common::paint(&tree, &scene, &camera, &options);
        assert_eq!(seam_pixels(&ours, &camera, face), 0, "{options:?}");
    }
    // The naive painter leaks white through the 200-odd shared edges; the painter's
    // tiny-skia method is that painter, pixel for pixel.
    let naive = naive_paint(&tree, &scene, &camera, &PaintOptions::DEFAULT);
    assert!(
        seam_pixels(&naive, &camera, face) > 200,
        "the check must be able to fail"
    );
    assert!(tiny_skia_aa(&tree, &scene, &camera).data() == naive.data());
}

/// A closed sphere in front of a blue wall, on white.
fn sphere_before_a_wall() -> Scene {
    let mut b = bspaint::scene::sphere(3);
    let blue = b.material("wall", [0.1, 0.2, 0.95]);
    b.face(
        vec![
            DVec3::new(-3.0, -3.0, -2.0),
            DVec3::new(3.0, -3.0, -2.0),
            DVec3::new(3.0, 3.0, -2.0),
            DVec3::new(-3.0, 3.0, -2.0),
        ],
        blue,
    );
    b.finish(&SceneOptions::default()).unwrap()
}

/// Pixels inside the sphere's silhouette (its id image covers their 3x3 neighbourhood)
/// whose anti-aliased colour leaves the range of the hard-edged colours around them: a
/// seam of background or of the hidden wall.
fn leaks(aa: &Pixmap, hard: &Pixmap, ids: &Pixmap, wall_id: u32) -> usize {
    let (w, h) = (aa.width(), aa.height());
    let mut bad = 0;
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let neighbourhood: Vec<(u32, u32)> =
                (0..9).map(|k| (x + k % 3 - 1, y + k / 3 - 1)).collect();
            let on_sphere = neighbourhood.iter().all(|&(i, j)| {
                let face = bspaint::raster::face_at(rgb(ids, i, j));
                face.is_some_and(|f| f.0 != wall_id)
            });
            if !on_sphere {
                continue;
            }
            let c = rgb(aa, x, y);
            let outside = (0..3).any(|ch| {
                let values = neighbourhood.iter().map(|&(i, j)| rgb(hard, i, j)[ch]);
                let (lo, hi) = values.fold((255u8, 0u8), |(lo, hi), v| (lo.min(v), hi.max(v)));
                c[ch] + 2 < lo || c[ch] > hi.saturating_add(2)
            });
            bad += usize::from(outside);
        }
    }
    bad
}

#[test]
fn a_closed_mesh_shows_neither_background_nor_hidden_surfaces_through_its_edges() {
    let scene = sphere_before_a_wall();
    let wall_id = scene.polygons().last().unwrap().face().0;
    let camera = common::camera([0.4, 0.3, 3.5], [0.0; 3], 45.0, (400, 300), (0.5, 20.0));
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene)).unwrap();
    tree.assert_well_formed();
    let hard_options = PaintOptions {
        anti_alias: false,
        ..PaintOptions::default()
    };
    let hard = common::paint(&tree, &scene, &camera, &hard_options);
    let ids = common::paint(&tree, &scene, &camera, &PaintOptions::face_ids());
    for options in anti_aliasings() {
        let aa = common::paint(&tree, &scene, &camera, &options);
        assert_eq!(leaks(&aa, &hard, &ids, wall_id), 0, "{options:?}");
    }
    let naive = naive_paint(&tree, &scene, &camera, &PaintOptions::DEFAULT);
    assert!(
        leaks(&naive, &hard, &ids, wall_id) > 100,
        "the check must be able to fail"
    );
    assert!(tiny_skia_aa(&tree, &scene, &camera).data() == naive.data());
}

#[test]
fn silhouettes_are_still_anti_aliased() {
    let scene = triangulated_square(2);
    let camera = Camera::new(
        DVec3::new(0.1, -0.05, 3.0),
        DVec3::ZERO,
        DVec3::new(0.2, 1.0, 0.0),
        50.0,
        (320, 240),
        0.5,
        10.0,
    )
    .unwrap();
    let tree = BspTree::build_scene(&scene, &BuildOptions::for_scene(&scene)).unwrap();
    tree.assert_well_formed();
    let aa = common::paint(&tree, &scene, &camera, &PaintOptions::default());
    // A tilted square's outline crosses pixels partially: some must be in between the
    // face colour and white.
    let face = bspaint::raster::Shader::new(&scene, &camera, &PaintOptions::DEFAULT)
        .colour(&scene.polygons()[0]);
    let partial = (0..aa.height())
        .flat_map(|y| (0..aa.width()).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let c = rgb(&aa, x, y)[0];
            c > face[0] + 10 && c < 245
        })
        .count();
    assert!(partial > 100, "only {partial} partially covered pixels");
}
