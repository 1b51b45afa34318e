//! Frame time against depth complexity, for both drawing orders.
//!
//! A scene's depth complexity from a camera is how many surfaces lie, on average, along
//! the ray through a covered pixel: every fragment's pixels over the pixels covered, which
//! is what the back-to-front painter writes per covered pixel (it fills every fragment).
//! The front-to-back walk writes each pixel once and skips what is hidden, so its frame
//! should grow far more slowly with depth complexity: these runs measure by how much.

use std::sync::Arc;
use std::time::Duration;

use serde::Serialize;

use super::method::Renderer;
use crate::bsp::{BspTree, BuildError, BuildOptions};
use crate::camera::{Camera, CameraError, CameraSettings};
use crate::raster::{ABuffer, FrameDrawer, PaintOptions, PaintOrder, RasterSink, SceneOrder};
use crate::scene::{LoadError, Scene, SceneOptions};

/// Why a depth-complexity run could not be made.
#[derive(Debug, thiserror::Error)]
pub enum DepthError {
    /// A scene did not load.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A tree could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A scene's camera could not be set up.
    #[error(transparent)]
    Camera(#[from] CameraError),
}

/// One scene drawn from its default camera in one order.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DepthRun {
    /// The scene's name.
    pub scene: String,
    /// Polygons in the scene.
    pub polygons: usize,
    /// Surfaces per covered pixel along the view rays.
    pub depth_complexity: f64,
    /// `back-to-front` or `front-to-back`.
    pub order: String,
    /// The median frame time, no anti-aliasing, milliseconds.
    pub frame_ms: f64,
    /// Pixel writes per covered pixel, where the order counts them (front to back).
    pub overdraw: Option<f64>,
}

/// The orders each scene is drawn in, with their names in the runs.
const ORDERS: [(PaintOrder, &str); 2] = [
    (PaintOrder::BackToFront, "back-to-front"),
    (PaintOrder::FrontToBack, "front-to-back"),
];

/// Each scene's depth complexity from its default camera (a street of `city:N`, say) and
/// the median of `frames` frames in each order, at `size`, from one default tree.
/// `progress` is called after each run.
pub fn depth_runs(
    scenes: &[String],
    size: (u32, u32),
    frames: usize,
    mut progress: impl FnMut(&DepthRun),
) -> Result<Vec<DepthRun>, DepthError> {
    let mut out = Vec::with_capacity(scenes.len() * ORDERS.len());
    for name in scenes {
        let scene = crate::scene::load(name, &SceneOptions::default())?;
        let camera = default_camera(&scene, size)?;
        let depth_complexity = depth_complexity(&scene, &camera);
        let tree = Arc::new(BspTree::build_scene(
            &scene,
            &BuildOptions::for_scene(&scene),
        )?);
        for (order, order_name) in ORDERS {
            let options = PaintOptions {
                order,
                ..PaintOptions::HARD_EDGES
            };
            let mut renderer = Renderer::bsp(Arc::clone(&tree));
            renderer.time_frame(&scene, &camera, &options); // warm the buffers
            let mut times: Vec<Duration> = (0..frames.max(1))
                .map(|_| renderer.time_frame(&scene, &camera, &options).total())
                .collect();
            times.sort_unstable();
            let run = DepthRun {
                scene: name.clone(),
                polygons: scene.polygons().len(),
                depth_complexity,
                order: order_name.to_owned(),
                frame_ms: times[times.len() / 2].as_secs_f64() * 1e3,
                overdraw: renderer.culling().and_then(|c| c.overdraw()),
            };
            progress(&run);
            out.push(run);
        }
    }
    Ok(out)
}

/// The scene's own camera (where it has one) or the framing default, at `size`.
fn default_camera(scene: &Scene, size: (u32, u32)) -> Result<Camera, CameraError> {
    let (eye, target) = scene.default_view().unzip();
    let settings = CameraSettings {
        eye,
        target,
        size: Some(size),
        ..CameraSettings::default()
    };
    settings.resolve(scene.bounds())
}

/// Surfaces per covered pixel: the A-buffer keeps every fragment of every pixel.
fn depth_complexity(scene: &Scene, camera: &Camera) -> f64 {
    let mut abuffer = ABuffer::new(camera.width(), camera.height());
    FrameDrawer::new().draw(
        &SceneOrder,
        scene,
        camera,
        &PaintOptions::face_ids(),
        &mut abuffer,
    );
    let covered = abuffer
        .id_image()
        .raw()
        .iter()
        .filter(|&&id| id != 0)
        .count();
    abuffer.fragment_count() as f64 / covered.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_city_is_deeper_than_one_block_and_front_to_back_writes_each_pixel_once() {
        let scenes = ["city:1".to_owned(), "city:3".to_owned()];
        let runs = depth_runs(&scenes, (160, 120), 1, |_| {}).expect("runs");
        assert_eq!(runs.len(), 4);
        let depth = |name: &str| {
            runs.iter()
                .find(|r| r.scene == name)
                .map(|r| r.depth_complexity)
                .expect("run")
        };
        // Seen down a street, more blocks put more facades behind each pixel.
        assert!(depth("city:1") >= 1.0, "{runs:?}");
        assert!(depth("city:3") > depth("city:1"), "{runs:?}");
        for run in &runs {
            match run.order.as_str() {
                "front-to-back" => {
                    let overdraw = run.overdraw.expect("counted front to back");
                    assert!((1.0..1.05).contains(&overdraw), "{run:?}");
                }
                _ => assert_eq!(run.overdraw, None, "{run:?}"),
            }
        }
    }
}
