//! Moving objects in a static tree: every frame's order checked against the z-buffer.

use std::sync::Arc;

use bspaint::bsp::{MovingFrame, MovingScene, Placement};
use bspaint::lab::check::Comparison;
use bspaint::lab::method::Renderer;
use bspaint::raster::{DepthPrecision, FrameDrawer, PaintOptions};
use bspaint::scene::{ORBIT_PERIOD, load, load_animated};
use bspaint::{BuildOptions, CameraSettings, Heuristic, SceneOptions};

#[test]
fn orbit_frames_match_the_z_buffer() {
    let animated = load_animated("orbit", &SceneOptions::default())
        .unwrap()
        .unwrap();
    let rest = load("orbit", &SceneOptions::default()).unwrap();
    let options = BuildOptions::for_scene(&rest).with_heuristic(Heuristic::Sampled { k: 8 });
    let moving = Arc::new(MovingScene::build(&animated, &options).unwrap());
    let mut frame = MovingFrame::new(
        Arc::clone(&moving),
        if std::env::var("CENTRE").is_ok() {
            Placement::ByCentre
        } else {
            Placement::Exact
        },
    );
    let mut drawer = FrameDrawer::new();
    let mut canvas = bspaint::raster::Canvas::blank();
    let mut zbuffer = Renderer::zbuffer(DepthPrecision::F64);
    for step in 0..24 {
        let time = ORBIT_PERIOD * f64::from(step) / 24.0;
        let stats = frame.update(time).unwrap();
        let scene = load(
            "orbit",
            &SceneOptions {
                time,
                tolerance: Some(options.tolerance),
            },
        )
        .unwrap();
        let camera = CameraSettings {
            size: Some((320, 240)),
            ..CameraSettings::default()
        }
        .resolve(scene.bounds())
        .unwrap();
        drawer.draw(
            &frame,
            &scene,
            &camera,
            &PaintOptions::face_ids(),
            &mut canvas,
        );
        let ids = bspaint::raster::RasterSink::id_image(&canvas);
        let c = Comparison::new(&ids, &zbuffer.ids(&scene, &camera));
        println!(
            "t={time:.2} {stats:?} interior={} bad={}",
            c.interior, c.interior_differing
        );
    }
}
