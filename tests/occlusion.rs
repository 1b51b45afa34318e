//! The front-to-back painter with occlusion culling (`--order front-to-back`), checked
//! against the z-buffer and against the back-to-front painter it is measured against.

mod common;

use bspaint::lab::check::{Comparison, check_views};
use bspaint::raster::Canvas;
use bspaint::raster::{AaMethod, CullingStats, DepthPrecision, FrameDrawer, IdImage, PaintOrder};
use bspaint::{BspTree, Camera, Heuristic, PaintOptions, Scene};
use common::{checked_tree, reference_ids, scene, test_scenes};

const SIZE: (u32, u32) = (240, 180);

/// One frame of `tree` drawn with `options` onto a fresh canvas: its picture and what the
/// walk left out (if it was drawn front to back).
fn draw(
    tree: &BspTree,
    scene: &Scene,
    camera: &Camera,
    options: &PaintOptions,
) -> (tiny_skia::Pixmap, Option<CullingStats>) {
    let mut drawer = FrameDrawer::new();
    let mut canvas = Canvas::blank();
    drawer.draw(tree, scene, camera, options, &mut canvas);
    (canvas.pixmap().clone(), drawer.culling())
}

fn front_to_back(options: PaintOptions) -> PaintOptions {
    PaintOptions {
        order: PaintOrder::FrontToBack,
        ..options
    }
}

fn back_to_front(options: PaintOptions) -> PaintOptions {
    PaintOptions {
        order: PaintOrder::BackToFront,
        ..options
    }
}

/// The front-to-back face-id image, and what the walk left out.
fn culled_ids(tree: &BspTree, scene: &Scene, camera: &Camera) -> (IdImage, CullingStats) {
    let (pixmap, stats) = draw(
        tree,
        scene,
        camera,
        &front_to_back(PaintOptions::face_ids()),
    );
    let stats = stats.expect("a face-id frame is drawn front to back when asked");
    (IdImage::from_pixmap(&pixmap), stats)
}

#[test]
fn front_to_back_draws_the_back_to_front_pictures_on_every_test_scene() {
    for name in test_scenes() {
        let scene = scene(name);
        let tree = checked_tree(&scene, Heuristic::FewestSplits);
        let planes: Vec<_> = tree.node_planes().copied().collect();
        let views = check_views(&scene, &planes, 20, SIZE);
        assert!(views.len() >= 20, "{name}: only {} views", views.len());
        let (mut drawn, mut fragments) = (0, 0);
        for (i, view) in views.iter().enumerate() {
            let (ids, stats) = culled_ids(&tree, &scene, &view.camera);
            let reference = back_to_front(PaintOptions::face_ids());
            let (painted, none) = draw(&tree, &scene, &view.camera, &reference);
            assert!(none.is_none(), "back to front culls nothing");
            assert!(
                ids == IdImage::from_pixmap(&painted),
                "{name}, view {i} ({:?}): the face ids differ from the back-to-front painter's",
                view.kind
            );
            let zbuffer = Comparison::new(
                &ids,
                &reference_ids(&scene, &view.camera, DepthPrecision::F64),
            );
            assert_eq!(
                zbuffer.interior_differing, 0,
                "{name}, view {i} ({:?}): {} interior pixels differ from the z-buffer",
                view.kind, zbuffer.interior_differing
            );
            assert_eq!(
                stats.pixel_writes, stats.covered_pixels,
                "{name}, view {i}: each pixel written once"
            );
            // The colours too, without anti-aliasing, where each pixel is written once.
            let flat = PaintOptions::HARD_EDGES;
            let (culled, _) = draw(&tree, &scene, &view.camera, &front_to_back(flat));
            let (whole, _) = draw(&tree, &scene, &view.camera, &back_to_front(flat));
            assert!(
                culled.data() == whole.data(),
                "{name}, view {i}: colours differ"
            );
            drawn += stats.drawn;
            fragments += tree.fragments().len();
        }
        println!("{name}: drew {drawn} of {fragments} fragments over the views");
    }
}

#[test]
fn culling_leaves_anti_aliased_pictures_exactly_as_they_were() {
    // With anti-aliasing the canvas takes fragments front to back in any case (but for
    // tiny-skia's fill, which never culls); skipping what is hidden must change no pixel,
    // with any kind of coverage.
    for name in ["bunny", "teapot", "city:2"] {
        let scene = scene(name);
        let tree = checked_tree(&scene, Heuristic::FewestSplits);
        for view in check_views(&scene, &[], 6, SIZE) {
            for aa_method in AaMethod::ALL {
                let options = PaintOptions {
                    aa_method,
                    ..PaintOptions::DEFAULT
                };
                let (whole, none) = draw(&tree, &scene, &view.camera, &back_to_front(options));
                assert!(none.is_none(), "culled when asked to draw back to front");
                let (culled, stats) = draw(&tree, &scene, &view.camera, &front_to_back(options));
                assert!(
                    whole.data() == culled.data(),
                    "{name} ({:?}), {aa_method:?}: culling changed the picture",
                    view.kind
                );
                if aa_method.is_front_to_back() {
                    let stats = stats.expect("culled");
                    assert_eq!(stats.covered_pixels, 0, "no pixel count with AA");
                } else {
                    assert!(stats.is_none(), "{aa_method:?} cannot go front to back");
                }
            }
        }
    }
}

#[test]
fn a_street_hides_most_of_the_city_and_each_pixel_is_written_once() {
    let scene = scene("city:6");
    let tree = checked_tree(&scene, Heuristic::Sampled { k: 8 });
    let (eye, target) = scene.default_view().expect("the city has a street camera");
    let camera = bspaint::CameraSettings {
        eye: Some(eye),
        target: Some(target),
        size: Some((320, 240)),
        ..Default::default()
    }
    .resolve(scene.bounds())
    .expect("camera");
    let (ids, stats) = culled_ids(&tree, &scene, &camera);
    let fragments = tree.fragments().len();
    assert!(
        stats.drawn * 4 < fragments,
        "drew {} of {fragments} fragments from the street",
        stats.drawn
    );
    assert!(stats.subtrees_skipped > 0 && stats.skipped > 0, "{stats:?}");
    assert_eq!(stats.pixel_writes, stats.covered_pixels, "{stats:?}");
    let zbuffer = Comparison::new(&ids, &reference_ids(&scene, &camera, DepthPrecision::F64));
    assert_eq!(zbuffer.interior_differing, 0);
}

#[test]
fn translucent_frames_and_edges_stay_back_to_front() {
    let scene = scene("glass");
    let tree = checked_tree(&scene, Heuristic::FewestSplits);
    let camera = check_views(&scene, &[], 1, SIZE)[0].camera;
    let (_, stats) = draw(
        &tree,
        &scene,
        &camera,
        &front_to_back(PaintOptions::DEFAULT),
    );
    assert!(
        stats.is_none(),
        "a translucent scene is composited back to front"
    );
    let bunny = common::scene("bunny");
    let bunny_tree = checked_tree(&bunny, Heuristic::FewestSplits);
    let edges = PaintOptions {
        edges: Some(bspaint::raster::EdgeStyle {
            colour: [0, 0, 0],
            width: 1.0,
        }),
        ..front_to_back(PaintOptions::HARD_EDGES)
    };
    let camera = check_views(&bunny, &[], 1, SIZE)[0].camera;
    let (_, stats) = draw(&bunny_tree, &bunny, &camera, &edges);
    assert!(
        stats.is_none(),
        "outlines come after their faces: back to front"
    );
}

#[test]
fn bands_walked_on_their_own_draw_the_one_picture() {
    // From 200,000 pixels on the canvas has four bands of rows and each band walks the
    // tree on its own, asking only its rows what is hidden. The pictures must still be
    // the back-to-front painter's, with and without anti-aliasing, and each pixel written
    // once.
    let size = (640, 400);
    for name in ["bunny", "city:4"] {
        let scene = scene(name);
        let tree = checked_tree(&scene, Heuristic::Sampled { k: 8 });
        for view in check_views(&scene, &[], 4, size) {
            let camera = view.camera;
            let (ids, stats) = culled_ids(&tree, &scene, &camera);
            let (painted, _) = draw(
                &tree,
                &scene,
                &camera,
                &back_to_front(PaintOptions::face_ids()),
            );
            assert!(
                ids == IdImage::from_pixmap(&painted),
                "{name} ({:?}): face ids differ from back to front",
                view.kind
            );
            assert_eq!(
                stats.pixel_writes, stats.covered_pixels,
                "{name}: {stats:?}"
            );
            let zbuffer =
                Comparison::new(&ids, &reference_ids(&scene, &camera, DepthPrecision::F64));
            assert_eq!(zbuffer.interior_differing, 0, "{name} ({:?})", view.kind);
            for options in [PaintOptions::HARD_EDGES, PaintOptions::DEFAULT] {
                let (whole, _) = draw(&tree, &scene, &camera, &back_to_front(options));
                let (culled, _) = draw(&tree, &scene, &camera, &front_to_back(options));
                assert!(
                    whole.data() == culled.data(),
                    "{name} ({:?}), anti-aliased {}: culling in bands changed the picture",
                    view.kind,
                    options.anti_alias
                );
            }
        }
    }
}
