//! Frame time against what a frame shows and how well: depth complexity for both drawing
//! orders, and the error of each way of anti-aliasing.
//!
//! A scene's depth complexity from a camera is how many surfaces lie, on average, along
//! the ray through a covered pixel: every fragment's pixels over the pixels covered, which
//! is what the back-to-front painter writes per covered pixel (it fills every fragment).
//! The front-to-back walk writes each pixel once and skips what is hidden, so its frame
//! should grow far more slowly with depth complexity: these runs measure by how much.
//!
//! Anti-aliasing is judged as `compare --supersample 8` judges it: each picture against the
//! z-buffer with 8x8 samples a pixel, box-filtered, on the edge pixels.

use std::sync::Arc;
use std::time::Duration;

use serde::Serialize;

use super::check::aa_error;
use super::method::{Method, Renderer};
use crate::bsp::{BspTree, BuildError, BuildOptions};
use crate::camera::{Camera, CameraError, CameraSettings};
use crate::raster::{
    ABuffer, AaMethod, FrameDrawer, PaintOptions, PaintOrder, RasterSink, SceneOrder,
};
use crate::scene::{LoadError, Scene, SceneOptions};

/// Why a frame run could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FrameRunError {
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
) -> Result<Vec<DepthRun>, FrameRunError> {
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
            let frame_ms = median_frame_ms(&mut renderer, (&scene, &camera), &options, frames);
            let run = DepthRun {
                scene: name.clone(),
                polygons: scene.polygons().len(),
                depth_complexity,
                order: order_name.to_owned(),
                frame_ms,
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

/// One way of anti-aliasing on one scene: its error and its frame time.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AaRun {
    /// The scene's name.
    pub scene: String,
    /// `none`, or the method's name ([`AaMethod::name`]): `tiny-skia`, `saturate`,
    /// `masks:4`, `masks:16`, `masks:64`.
    pub anti_aliasing: String,
    /// The median frame time, milliseconds.
    pub frame_ms: f64,
    /// Edge pixels judged: those whose reference samples show more than one face.
    pub edge_pixels: usize,
    /// The mean channel error on edge pixels, in 1/255 steps.
    pub mean: f64,
    /// The 99th-percentile channel error on edge pixels.
    pub p99: u8,
    /// The largest channel error on an edge pixel.
    pub max: u8,
}

/// The runs [`aa_runs`] makes per opaque scene: no anti-aliasing, and every [`AaMethod`].
pub const AA_RUNS_PER_SCENE: usize = 1 + AaMethod::ALL.len();

/// The ways of anti-aliasing an opaque picture (none, and every [`AaMethod`]), with their
/// names in the runs.
fn anti_aliasings() -> impl Iterator<Item = (PaintOptions, String)> {
    let methods = AaMethod::ALL.into_iter().map(|aa_method| {
        let options = PaintOptions {
            aa_method,
            ..PaintOptions::DEFAULT
        };
        (options, aa_method.name())
    });
    std::iter::once((PaintOptions::HARD_EDGES, "none".to_owned())).chain(methods)
}

/// Samples per pixel side of the anti-aliasing reference.
const REFERENCE_SAMPLES: u8 = 8;

/// Each opaque scene from its default camera at `size`: every way of anti-aliasing's error
/// against the 8x8-supersampled z-buffer and its median frame time over `frames` frames
/// (default tree, back to front). Translucent scenes are left out: their reference is the
/// A-buffer. `progress` is called after each run.
pub fn aa_runs(
    scenes: &[String],
    size: (u32, u32),
    frames: usize,
    mut progress: impl FnMut(&AaRun),
) -> Result<Vec<AaRun>, FrameRunError> {
    let mut out = Vec::new();
    for name in scenes {
        let scene = crate::scene::load(name, &SceneOptions::default())?;
        if !scene.is_opaque() {
            continue;
        }
        let camera = default_camera(&scene, size)?;
        let options = BuildOptions::for_scene(&scene);
        let method = Method::SupersampledZBuffer(REFERENCE_SAMPLES);
        let mut reference = Renderer::new(method, &scene, &options)?;
        let truth = reference.draw(&scene, &camera, &PaintOptions::DEFAULT);
        let edges = reference.edge_pixels().unwrap_or_default().to_vec();
        let mut bsp = Renderer::bsp(BspTree::build_scene(&scene, &options)?);
        for (paint, anti_aliasing) in anti_aliasings() {
            let error = aa_error(&bsp.draw(&scene, &camera, &paint), &truth, &edges);
            let run = AaRun {
                scene: name.clone(),
                anti_aliasing,
                frame_ms: median_frame_ms(&mut bsp, (&scene, &camera), &paint, frames),
                edge_pixels: error.edge_pixels,
                mean: error.mean,
                p99: error.p99,
                max: error.max,
            };
            progress(&run);
            out.push(run);
        }
    }
    Ok(out)
}

/// The median of `frames` frames (after one that warms the buffers), milliseconds.
fn median_frame_ms(
    renderer: &mut Renderer,
    (scene, camera): (&Scene, &Camera),
    options: &PaintOptions,
    frames: usize,
) -> f64 {
    renderer.time_frame(scene, camera, options);
    let mut times: Vec<Duration> = (0..frames.max(1))
        .map(|_| renderer.time_frame(scene, camera, options).total())
        .collect();
    times.sort_unstable();
    times[times.len() / 2].as_secs_f64() * 1e3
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

    #[test]
    fn sample_masks_beat_the_other_methods_at_the_worst_edge_pixels() {
        let scenes = ["teapot".to_owned(), "glass".to_owned()];
        let runs = aa_runs(&scenes, (160, 120), 1, |_| {}).expect("runs");
        // The translucent glass is left out; the teapot has a run per anti-aliasing.
        assert_eq!(runs.len(), AA_RUNS_PER_SCENE, "{runs:?}");
        let run = |name: &str| runs.iter().find(|r| r.anti_aliasing == name).expect("run");
        let p99 = |name: &str| run(name).p99;
        for others in ["none", "saturate", "tiny-skia", "masks:4"] {
            assert!(
                p99("masks:16") < p99(others),
                "masks:16 against {others}: {runs:?}"
            );
        }
        // More samples, finer coverage: 64 samples are at least as close as 16 on average.
        assert!(run("masks:64").mean <= run("masks:16").mean, "{runs:?}");
        assert!(run("masks:16").mean < run("masks:4").mean, "{runs:?}");
        assert!(runs.iter().all(|r| r.edge_pixels > 0 && r.frame_ms > 0.0));
    }
}
