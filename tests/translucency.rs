//! Translucent scenes: the BSP painter against the A-buffer by colour, no seams where
//! pieces of one surface meet, and opaque pictures untouched by the translucent path.

mod common;

use bspaint::lab::check::{Reference, Truth, check_views, evaluate};
use bspaint::lab::method::{Method, Renderer};
use bspaint::scene::Opacity;
use bspaint::{PaintOptions, Shading};
use common::{checked_tree, naive_paint, paint, scene};
use tiny_skia::Pixmap;

const SIZE: (u32, u32) = (320, 240);

/// The translucent built-in scenes.
const GLASS_SCENES: [&str; 3] = ["glass", "glass-cyclic", "teapot-in-glass"];

#[test]
fn the_built_in_glass_scenes_are_translucent_and_the_rest_opaque() {
    for (name, _) in bspaint::scene::BUILTIN_SCENES {
        assert_eq!(
            !scene(name).is_opaque(),
            GLASS_SCENES.contains(name),
            "{name}"
        );
    }
}

#[test]
fn every_translucent_scene_matches_the_a_buffer_on_every_view() {
    // Unlit, no anti-aliasing: at most 0.1 % of interior pixels more than 3/255 off.
    for name in GLASS_SCENES {
        let scene = scene(name);
        let tree = checked_tree(&scene, bspaint::Heuristic::FewestSplits);
        let planes: Vec<_> = tree.node_planes().copied().collect();
        let views = check_views(&scene, &planes, 24, SIZE);
        assert!(views.len() >= 20, "{name}: {} views", views.len());
        let truth = Truth::new(Reference::ABuffer, &scene, views.iter().map(|v| v.camera));
        let mut renderer = Renderer::bsp(tree);
        let evaluation = evaluate(
            &mut renderer,
            &scene,
            &truth,
            bspaint::lab::check::Timing::NONE,
            |_| {},
        );
        let interior: usize = evaluation.views.iter().map(|v| v.comparison.interior).sum();
        assert!(interior > 100_000, "{name}: {interior} interior pixels");
        for (i, view) in evaluation.views.iter().enumerate() {
            let c = &view.comparison;
            assert!(
                c.interior_mismatch() <= 0.001,
                "{name} view {i} ({:?}): {} of {} interior pixels off, max error {:?}",
                views[i].kind,
                c.interior_differing,
                c.interior,
                c.max_error
            );
        }
        println!(
            "{name}: worst {:.5} %, max error {:?}",
            evaluation.worst_interior() * 100.0,
            evaluation.max_error()
        );
    }
}

#[test]
fn the_check_catches_an_order_that_is_wrong_for_translucency() {
    // The centroid sort draws the glass rectangles in a wrong order from most views.
    let scene = scene("glass");
    let views = check_views(&scene, &[], 10, SIZE);
    let truth = Truth::new(Reference::ABuffer, &scene, views.iter().map(|v| v.camera));
    let mut renderer = Renderer::new(
        Method::DepthSort(bspaint::lab::baselines::SortKey::Centroid),
        &scene,
        &bspaint::BuildOptions::for_scene(&scene),
    )
    .unwrap();
    let evaluation = evaluate(
        &mut renderer,
        &scene,
        &truth,
        bspaint::lab::check::Timing::NONE,
        |_| {},
    );
    assert!(
        evaluation.worst_interior() > 0.1,
        "{}",
        evaluation.worst_interior()
    );
    assert!(evaluation.max_error().unwrap_or(0) > 20);
}

/// Every pixel at least `inset` pixels inside the silhouette (the pixels whose whole
/// neighbourhood of that radius differs from the background), with its colour.
fn inside_silhouette(picture: &Pixmap, background: [u8; 3], inset: i64) -> Vec<[u8; 3]> {
    let (w, h) = (i64::from(picture.width()), i64::from(picture.height()));
    let colour = |x: i64, y: i64| {
        let p = picture.pixel(x as u32, y as u32).unwrap();
        [p.red(), p.green(), p.blue()]
    };
    let mut out = Vec::new();
    for y in inset..h - inset {
        for x in inset..w - inset {
            let covered = (-inset..=inset)
                .all(|dy| (-inset..=inset).all(|dx| colour(x + dx, y + dy) != background));
            if covered {
                out.push(colour(x, y));
            }
        }
    }
    out
}

#[test]
fn a_translucent_closed_mesh_shows_no_seam_along_any_split_or_shared_edge() {
    // An icosphere of 1,280 triangles at opacity 0.5 in one colour: every pixel two in
    // from the silhouette holds the front and the back surface, so one colour.
    let scene = scene("sphere:3");
    let tree = checked_tree(&scene, bspaint::Heuristic::FewestSplits);
    let half = Opacity::new(0.5).unwrap();
    for (eye, up) in [
        ([0.3, 0.2, 3.2], [0.0, 1.0, 0.0]),
        ([2.1, 1.7, 1.4], [0.0, 0.0, 1.0]),
    ] {
        let camera = bspaint::Camera::new(
            eye.into(),
            glam::DVec3::ZERO,
            up.into(),
            40.0,
            (300, 300),
            0.5,
            10.0,
        )
        .unwrap();
        for shading in [Shading::Unlit, Shading::Flat] {
            let options = PaintOptions {
                shading,
                opacity: Some(half),
                ..PaintOptions::default()
            };
            let picture = paint(&tree, &scene, &camera, &options);
            let inside = inside_silhouette(&picture, [255; 3], 2);
            assert!(inside.len() > 20_000, "{} pixels inside", inside.len());
            if shading == Shading::Unlit {
                assert!(
                    spread(&inside) <= 2,
                    "{eye:?}: {}/255 apart inside",
                    spread(&inside)
                );
                // Filled one polygon at a time with its own coverage, the shared edges
                // blend twice: the check sees the seams.
                let naive = naive_paint(&tree, &scene, &camera, &options);
                let naive_inside = inside_silhouette(&naive, [255; 3], 2);
                assert!(spread(&naive_inside) > 10, "{}", spread(&naive_inside));
            }
        }
    }
}

/// How far apart the colours are: the largest channel difference from the first.
fn spread(colours: &[[u8; 3]]) -> u8 {
    let first = colours[0];
    colours
        .iter()
        .map(|c| (0..3).map(|i| c[i].abs_diff(first[i])).max().unwrap_or(0))
        .max()
        .unwrap_or(0)
}

#[test]
fn split_pieces_of_a_translucent_polygon_composite_as_the_whole() {
    // The glass rectangles are split by each other (8 fragments of 4 polygons): along the
    // split lines no pixel may differ from the A-buffer (which never splits) by more than
    // what anti-aliasing of the pierce lines themselves can change.
    let scene = scene("glass");
    let tree = checked_tree(&scene, bspaint::Heuristic::FewestSplits);
    assert!(tree.splits() > 0, "the glass pierces itself");
    let camera = bspaint::Camera::new(
        [2.2, 1.6, 3.6].into(),
        glam::DVec3::ZERO,
        glam::DVec3::Y,
        45.0,
        SIZE,
        0.5,
        20.0,
    )
    .unwrap();
    let unlit = PaintOptions {
        shading: Shading::Unlit,
        anti_alias: false,
        ..PaintOptions::default()
    };
    let ours = paint(&tree, &scene, &camera, &unlit);
    let (reference, _) = Reference::ABuffer.picture(&scene, &camera, &unlit);
    let c = bspaint::lab::check::Comparison::of_colours(&ours, &reference, [255; 3]);
    assert_eq!(c.interior_differing, 0, "max error {:?}", c.max_error);
    assert!(c.interior > 20_000);
}

/// The scene's default camera at the tests' size.
fn default_camera(scene: &bspaint::Scene) -> bspaint::Camera {
    bspaint::CameraSettings {
        size: Some(SIZE),
        ..Default::default()
    }
    .resolve(scene.bounds())
    .unwrap()
}

#[test]
fn opacity_one_everywhere_draws_the_opaque_picture_byte_for_byte() {
    // Overriding every opacity with 1 takes the opaque path: the very same pixels.
    let opaque = Some(Opacity::OPAQUE);
    for name in ["teapot", "cube", "cyclic", "glass", "teapot-in-glass"] {
        let scene = scene(name);
        let tree = checked_tree(&scene, bspaint::Heuristic::FewestSplits);
        let camera = default_camera(&scene);
        for options in [PaintOptions::default(), PaintOptions::HARD_EDGES] {
            let forced = PaintOptions {
                opacity: opaque,
                ..options
            };
            let picture = paint(&tree, &scene, &camera, &forced);
            if scene.is_opaque() {
                assert_eq!(picture, paint(&tree, &scene, &camera, &options), "{name}");
            }
            // Opaque, the A-buffer is the z-buffer (but for ties).
            let mut zbuffer = Renderer::zbuffer(bspaint::raster::DepthPrecision::F64);
            let mut abuffer = Renderer::abuffer();
            let ids = abuffer.ids(&scene, &camera);
            let c = bspaint::lab::check::Comparison::new(&ids, &zbuffer.ids(&scene, &camera));
            assert_eq!(c.interior_differing, 0, "{name}");
        }
    }
}

#[test]
fn back_faces_are_drawn_where_translucency_is_seen() {
    // Culling asked for, but the glass box's far side must show through its near side.
    let scene = scene("teapot-in-glass");
    let tree = checked_tree(&scene, bspaint::Heuristic::FewestSplits);
    let camera = default_camera(&scene);
    let plain = PaintOptions::HARD_EDGES;
    let culling = PaintOptions {
        cull_back_faces: true,
        ..plain
    };
    assert_eq!(
        paint(&tree, &scene, &camera, &culling),
        paint(&tree, &scene, &camera, &plain)
    );
}
