//! Moving objects merged into a static tree: every frame's order checked against the
//! z-buffer, centre placement shown wrong, and the fragment limit kept.

use std::sync::Arc;

use bspaint::bsp::{BuildError, MovingFrame, MovingScene, Placement};
use bspaint::geom::Aabb;
use bspaint::lab::check::Comparison;
use bspaint::lab::method::Renderer;
use bspaint::raster::{Canvas, DepthPrecision, FrameDrawer, PaintOptions, RasterSink};
use bspaint::scene::{AnimatedScene, ORBIT_PERIOD, STRADDLE_DURATION, load_animated};
use bspaint::{BuildOptions, Camera, CameraSettings, Heuristic, Scene, SceneOptions};
use glam::DVec3;

fn animated(name: &str) -> AnimatedScene {
    load_animated(name, &SceneOptions::default())
        .unwrap()
        .unwrap()
}

/// The trees of a moving scene, built with a fast heuristic (tests check order, not
/// fragment counts).
fn moving(animated: &AnimatedScene) -> (Arc<MovingScene>, BuildOptions) {
    let rest = animated.pose(0.0, &SceneOptions::default()).unwrap();
    let options = BuildOptions::for_scene(&rest).with_heuristic(Heuristic::Sampled { k: 8 });
    let moving = MovingScene::build(animated, &options).unwrap();
    (Arc::new(moving), options)
}

/// Cameras around, above and inside the region the objects move through.
fn cameras(scene: &Scene, size: (u32, u32)) -> Vec<Camera> {
    let settings = |eye: Option<DVec3>, target: Option<DVec3>, ortho: Option<f64>| CameraSettings {
        eye,
        target,
        ortho,
        size: Some(size),
        ..CameraSettings::default()
    };
    let centre = Some(DVec3::new(0.0, 2.0, 0.0));
    [
        settings(None, None, None),
        settings(Some(DVec3::new(3.5, 3.0, 4.5)), centre, None),
        settings(Some(DVec3::new(-0.6, 7.0, 0.4)), centre, None),
        settings(Some(DVec3::new(-4.0, 2.5, -3.0)), centre, Some(6.0)),
    ]
    .iter()
    .map(|s| s.resolve(scene.bounds()).unwrap())
    .collect()
}

/// Each moving object's bounding box in the posed scene, found by its face ids.
fn object_boxes(animated: &AnimatedScene, scene: &Scene) -> Vec<Aabb> {
    let mut ranges = Vec::new();
    let mut first = 0u32;
    for part in animated.parts() {
        let count = part.scene.stats().faces as u32;
        if part.moving {
            ranges.push(first..first + count);
        }
        first += count;
    }
    ranges
        .iter()
        .map(|range| {
            let points = scene
                .polygons()
                .iter()
                .filter(|p| range.contains(&p.face().0))
                .flat_map(|p| p.vertices().iter().copied());
            Aabb::from_points(points).unwrap()
        })
        .collect()
}

fn overlap(a: &Aabb, b: &Aabb) -> bool {
    a.min().cmple(b.max()).all() && b.min().cmple(a.max()).all()
}

/// The frame's face-id picture and the z-buffer's of the posed scene.
fn compare(frame: &MovingFrame, scene: &Scene, camera: &Camera) -> Comparison {
    let mut canvas = Canvas::blank();
    FrameDrawer::new().draw(frame, scene, camera, &PaintOptions::face_ids(), &mut canvas);
    let mut zbuffer = Renderer::zbuffer(DepthPrecision::F64);
    Comparison::new(&canvas.id_image(), &zbuffer.ids(scene, camera))
}

#[test]
fn orbit_matches_the_z_buffer_at_120_times_from_four_cameras() {
    let animated = animated("orbit");
    let (moving, options) = moving(&animated);
    let mut frame = MovingFrame::new(Arc::clone(&moving), Placement::Exact);
    let (mut cut_frames, mut meeting_frames) = (0, 0);
    for step in 0..120 {
        let time = ORBIT_PERIOD * f64::from(step) / 120.0;
        let stats = frame.update(time).unwrap();
        let scene_options = SceneOptions {
            tolerance: Some(options.tolerance),
            time,
        };
        let scene = animated.pose(time, &scene_options).unwrap();
        cut_frames += usize::from(stats.splits > 0);
        let boxes = object_boxes(&animated, &scene);
        let meets =
            (0..boxes.len()).any(|i| (i + 1..boxes.len()).any(|j| overlap(&boxes[i], &boxes[j])));
        meeting_frames += usize::from(meets);
        for (view, camera) in cameras(&scene, (240, 180)).iter().enumerate() {
            let c = compare(&frame, &scene, camera);
            assert!(
                c.interior > 2_000,
                "t={time} view {view}: {} interior",
                c.interior
            );
            assert_eq!(c.interior_differing, 0, "t={time} view {view}");
        }
    }
    // The objects cross static planes in every frame and each other in many.
    assert_eq!(cut_frames, 120);
    assert!(
        meeting_frames >= 10,
        "objects met in {meeting_frames} frames"
    );
}

#[test]
fn centre_placement_misorders_straddling_objects_and_merging_does_not() {
    let animated = animated("straddle");
    let (moving, options) = moving(&animated);
    let mut exact = MovingFrame::new(Arc::clone(&moving), Placement::Exact);
    let mut by_centre = MovingFrame::new(Arc::clone(&moving), Placement::ByCentre);
    let mut worst_by_centre = 0;
    for step in 0..=8 {
        let time = STRADDLE_DURATION * f64::from(step) / 8.0;
        exact.update(time).unwrap();
        by_centre.update(time).unwrap();
        let scene_options = SceneOptions {
            tolerance: Some(options.tolerance),
            time,
        };
        let scene = animated.pose(time, &scene_options).unwrap();
        for camera in cameras(&scene, (320, 240)) {
            assert_eq!(
                compare(&exact, &scene, &camera).interior_differing,
                0,
                "t={time}"
            );
            let wrong = compare(&by_centre, &scene, &camera).interior_differing;
            worst_by_centre = worst_by_centre.max(wrong);
        }
    }
    assert!(worst_by_centre > 500, "centre placement: {worst_by_centre}");
}

#[test]
fn a_frame_that_needs_too_many_fragments_stops_with_the_limit() {
    let animated = animated("straddle");
    let rest = animated.pose(0.0, &SceneOptions::default()).unwrap();
    let base = MovingScene::build(&animated, &BuildOptions::for_scene(&rest)).unwrap();
    let options = BuildOptions {
        max_fragments: base.base_fragments() + 2,
        ..BuildOptions::for_scene(&rest)
    };
    let limited = Arc::new(MovingScene::build(&animated, &options).unwrap());
    let mut frame = MovingFrame::new(limited, Placement::Exact);
    // At time 0 the bars are cut by the wall and by each other: more than two splits.
    assert_eq!(
        frame.update(0.0),
        Err(BuildError::TooManyFragments {
            limit: options.max_fragments
        })
    );
    let mut unlimited = MovingFrame::new(Arc::new(base), Placement::Exact);
    assert!(unlimited.update(0.0).unwrap().splits > 2);
}

#[test]
fn a_convex_object_a_thousand_levels_deep_merges_on_a_small_stack() {
    // A sphere's tree is a chain (every face has all the others behind it): cutting it
    // by a plane walks 1,280 levels, which must not take 1,280 frames of the call stack.
    let animated = animated("swarm:3:3");
    let (moving, _) = moving(&animated);
    assert!(moving.object_trees().all(|t| t.stats().max_depth >= 1_000));
    let worker = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || {
            let mut frame = MovingFrame::new(moving, Placement::Exact);
            let mut drawn = 0;
            for step in 0..8 {
                let stats = frame.update(f64::from(step) * 0.7).unwrap();
                let mut order = Vec::new();
                frame.back_to_front(DVec3::new(3.0, 4.0, 5.0).into(), false, &mut order);
                assert_eq!(order.len(), stats.fragments);
                drawn += usize::from(stats.splits > 0);
            }
            drawn
        })
        .unwrap();
    assert!(worker.join().unwrap() > 0, "no frame cut an object");
}
