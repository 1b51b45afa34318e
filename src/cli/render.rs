//! `bspaint render`: a scene to a PNG, SVG or PDF, by any method (vectors by a painter's),
//! optionally timed over many frames.

use std::time::Duration;

use clap::Args;

use bspaint::Renderer;
use bspaint::output::{write_png, write_vector};
use bspaint::raster::FrameTimes;
use bspaint::vector::{VectorFormat, VectorSink};

use super::CliError;
use super::args::{BuildArgs, CameraArgs, OutputArg, SceneArgs, StyleArgs};
use super::progress::prepare_method;

/// Arguments of `bspaint render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    scene: SceneArgs,

    #[command(flatten)]
    output: OutputArg,

    #[command(flatten)]
    camera: CameraArgs,

    #[command(flatten)]
    build: BuildArgs,

    #[command(flatten)]
    style: StyleArgs,

    /// Drawing method: bsp (painter over the BSP tree, --heuristic chooses the tree),
    /// centroid-sort or farthest-sort (painter over a depth sort, no tree), newell
    /// (Newell-Newell-Sancha, no splitting), zbuffer or zbuffer/f64 (the reference; no
    /// anti-aliasing), abuffer (the translucency reference). On an animated scene also
    /// moving (the static tree built once, the posed objects merged into it: what the
    /// viewer animates with; bsp rebuilds the posed scene's tree) or centre-placement
    /// (objects placed whole by their centres: misorders objects straddling a plane).
    /// SVG, PDF and --edges need a painter's order: any method but the z-buffer and the
    /// A-buffer.
    #[arg(long, default_value = "bsp", value_name = "METHOD")]
    method: String,

    /// Draw N frames and print the minimum and median frame time and its split into
    /// ordering (BSP walk or sort), clipping/projection and fill.
    #[arg(long, value_name = "N")]
    repeat: Option<usize>,
}

/// Loads, builds, draws, writes, and prints the summary line (then the timing line).
pub fn run(args: &RenderArgs) -> Result<(), CliError> {
    let format = args.output.format()?.vector();
    let (scene, animated) = args.scene.load_with_animation()?;
    let camera = args.camera.camera(&scene)?;
    let (mut renderer, build_time) = prepare_method(
        (&scene, animated.as_ref()),
        args.scene.time,
        &args.method,
        &args.build,
    )?;
    let options = args.style.options();
    let needs_order = format.is_some() || options.edges.is_some();
    if needs_order && !renderer.method().is_painter() {
        return Err(CliError::Usage(format!(
            "{} has no drawing order to write as vectors or to draw edges in: use a painter's \
             method (bsp, centroid-sort, farthest-sort, newell)",
            renderer.method()
        )));
    }
    let written = match format {
        None => {
            let pixmap = renderer.draw(&scene, &camera, &options);
            write_png(&pixmap, &args.output.output)?;
            String::new()
        }
        Some(format) => write_vectors(&mut renderer, &scene, &camera, &options, format, args)?,
    };
    let draw_time = renderer.times().total();
    let (fragments, splits, nodes, depth) = match (renderer.tree(), renderer.update_stats()) {
        (Some(tree), _) => {
            let s = tree.stats();
            (s.fragments, s.splits, s.nodes, s.max_depth)
        }
        (None, Some(update)) => (update.fragments, update.splits, update.nodes, 0),
        (None, None) => (scene.polygons().len(), 0, 0, 0),
    };
    let update = renderer.update_stats().map_or_else(String::new, |u| {
        format!(
            " update_ms={:.2} separators={}",
            u.duration.as_secs_f64() * 1e3,
            u.separators
        )
    });
    // What a front-to-back frame left out: fragments drawn, skipped, subtrees skipped,
    // and pixel writes per covered pixel where they are counted (not with anti-aliasing,
    // whose resolve writes every pixel once: a 0 there would read as nothing drawn).
    let culling = renderer.culling().map_or_else(String::new, |c| {
        let writes = c.overdraw().map_or_else(String::new, |o| {
            format!(" pixel_writes={} overdraw={o:.3}", c.pixel_writes)
        });
        format!(
            " drawn={} skipped={} subtrees_skipped={}{writes}",
            c.drawn, c.skipped, c.subtrees_skipped
        )
    });
    println!(
        "scene={} method={} polygons={} dropped={} fragments={fragments} splits={splits} \
         nodes={nodes} max_depth={depth} build_ms={:.1}{update}{culling} draw_ms={:.1}{written} output={}",
        scene.name(),
        renderer.method(),
        scene.polygons().len(),
        scene.stats().dropped,
        build_time.as_secs_f64() * 1e3,
        draw_time.as_secs_f64() * 1e3,
        args.output.output.display(),
    );
    if let Some(n) = args.repeat {
        let frames: Vec<FrameTimes> = (0..n.max(1))
            .map(|_| renderer.time_frame(&scene, &camera, &options))
            .collect();
        print_timing(&frames);
    }
    Ok(())
}

/// Draws into a vector sink and writes the file; returns the summary's extra keys: the
/// fragments written and the file's size.
fn write_vectors(
    renderer: &mut Renderer,
    scene: &bspaint::Scene,
    camera: &bspaint::Camera,
    options: &bspaint::PaintOptions,
    format: VectorFormat,
    args: &RenderArgs,
) -> Result<String, CliError> {
    let mut sink = VectorSink::new();
    renderer.render_into(scene, camera, options, &mut sink);
    let picture = sink.picture();
    write_vector(picture, format, &args.output.output)?;
    let bytes = std::fs::metadata(&args.output.output).map_or(0, |m| m.len());
    Ok(format!(
        " written={} bytes={bytes}",
        picture.polygons().len()
    ))
}

fn print_timing(frames: &[FrameTimes]) {
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let median = |f: &dyn Fn(&FrameTimes) -> Duration| {
        let mut v: Vec<Duration> = frames.iter().map(f).collect();
        v.sort_unstable();
        v[v.len() / 2]
    };
    let min = frames
        .iter()
        .map(FrameTimes::total)
        .min()
        .unwrap_or_default();
    println!(
        "frames={} min_ms={:.3} median_ms={:.3} order_ms={:.3} project_ms={:.3} fill_ms={:.3}",
        frames.len(),
        ms(min),
        ms(median(&|t| t.total())),
        ms(median(&|t| t.order)),
        ms(median(&|t| t.project)),
        ms(median(&|t| t.fill)),
    );
}
