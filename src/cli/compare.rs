//! `bspaint compare`: a method's face-id image (the BSP painter's by default) against the
//! z-buffer reference's; on a translucent scene its colours against the A-buffer's.

use std::time::Duration;

use clap::Args;

use bspaint::camera::Projection;
use bspaint::lab::check::{Reference, Timing, Truth, ViewCheck, aa_error, check_views, evaluate};
use bspaint::output::write_png;
use bspaint::raster::AaMethod;
use bspaint::scene::Opacity;
use bspaint::{Camera, Method, PaintOptions, Renderer};

use super::CliError;
use super::args::{BuildArgs, CameraArgs, DepthArg, SceneArgs, parse_opacity};
use super::progress::{bar, prepare_method};

/// Arguments of `bspaint compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    scene: SceneArgs,

    #[command(flatten)]
    camera: CameraArgs,

    #[command(flatten)]
    build: BuildArgs,

    /// The method under test (as `render --method`): bsp (with --heuristic),
    /// centroid-sort, farthest-sort, newell, zbuffer or zbuffer/f64; on an animated scene
    /// also moving or centre-placement.
    #[arg(long, default_value = "bsp", value_name = "METHOD")]
    method: String,

    /// Depth precision of the z-buffer reference.
    #[arg(long, value_enum, default_value = "f32")]
    depth: DepthArg,

    /// Write the (worst) view in grey with mismatches marked: interior in red, edge-only
    /// differences in light red.
    #[arg(long, value_name = "FILE")]
    diff: Option<std::path::PathBuf>,

    /// Check N deterministic views (orbiting outside, inside the bounding box, on a
    /// splitting plane, close to a polygon, with polygons crossing the near plane) instead
    /// of the camera flags, and report the worst.
    #[arg(long, value_name = "N")]
    views: Option<usize>,

    /// Also judge the method's anti-aliasing: its flat anti-aliased picture of the (worst)
    /// view (by the default 16-sample masks, `aa_`) against the z-buffer with S x S samples
    /// a pixel, box-filtered, on the edge pixels (whose samples show more than one face):
    /// mean, 99th percentile and largest channel error in 1/255 steps, beside the same for
    /// its pictures by tiny-skia's fill back to front (`tinyskia_`), saturating coverage
    /// (`saturate_`), 4- and 64-sample masks (`masks4_`, `masks64_`) and without
    /// anti-aliasing (`noaa_`). Opaque scenes only.
    #[arg(long, value_name = "S", value_parser = clap::value_parser!(u8).range(2..=16))]
    supersample: Option<u8>,

    /// Exit with status 1 if the (worst) interior mismatch is above F.
    #[arg(long, value_name = "F")]
    max_interior: Option<f64>,

    /// Every material's opacity replaced by A (0 to 1). Where anything is translucent the
    /// pictures are compared by colour (unlit, no anti-aliasing) with the A-buffer's: an
    /// interior pixel (3x3 of one colour in the A-buffer's picture) differs when a channel
    /// is more than 3/255 off.
    #[arg(long, value_name = "A", value_parser = parse_opacity, allow_hyphen_values = true)]
    opacity: Option<Opacity>,
}

/// Runs the comparison(s), prints the figures, and fails above `--max-interior`.
pub fn run(args: &CompareArgs) -> Result<(), CliError> {
    let (scene, animated) = args.scene.load_with_animation()?;
    let (mut renderer, _) = prepare_method(
        (&scene, animated.as_ref()),
        args.scene.time,
        &args.method,
        &args.build,
    )?;
    let (labels, cameras): (Vec<String>, Vec<Camera>) = match args.views {
        None => (vec!["camera".into()], vec![args.camera.camera(&scene)?]),
        Some(n) => {
            let planes: Vec<_> = renderer
                .tree()
                .map(|tree| tree.node_planes().copied().collect())
                .unwrap_or_default();
            check_views(&scene, &planes, n, args.camera.size)
                .into_iter()
                .enumerate()
                .map(|(i, view)| (format!("{i} {}", view.kind.name()), view.camera))
                .unzip()
        }
    };
    let progress = bar(2 * cameras.len() as u64, "views");
    progress.set_message("reference");
    let colours = PaintOptions {
        opacity: args.opacity,
        ..Reference::COLOUR_OPTIONS
    };
    let reference = Reference::for_scene(&scene, &colours, args.depth.into());
    let truth = Truth::with_options(
        reference,
        &scene,
        cameras.into_iter().inspect(|_| progress.inc(1)),
        &colours,
    );
    progress.set_message("comparing");
    let evaluation = evaluate(&mut renderer, &scene, &truth, Timing::NONE, |_| {
        progress.inc(1)
    });
    progress.finish_and_clear();
    let index = evaluation
        .worst_index()
        .ok_or_else(|| CliError::Usage("no views to compare".into()))?;
    let worst = &evaluation.views[index];
    if evaluation.views.len() > 1 {
        print_table(&labels, &evaluation.views);
        println!(
            "worst view: {} ({})",
            labels[index],
            camera_flags(&worst.camera)
        );
    }
    print_figures(
        worst,
        renderer.method(),
        reference,
        reference.by_colour(&scene, &colours),
    );
    if let Some(path) = &args.diff {
        let shown = PaintOptions {
            opacity: args.opacity,
            ..PaintOptions::default()
        };
        let picture = renderer.draw(&scene, &worst.camera, &shown);
        write_png(&worst.comparison.diff_image(&picture), path)?;
    }
    if let Some(samples) = args.supersample {
        print_aa_error(&mut renderer, &scene, &worst.camera, samples, args)?;
    }
    let interior = worst.comparison.interior_mismatch();
    println!("interior_mismatch={interior}");
    match args.max_interior {
        Some(limit) if interior > limit => Err(CliError::Check(format!(
            "interior mismatch {interior} is above --max-interior {limit}"
        ))),
        _ => Ok(()),
    }
}

/// The anti-aliased and the aliased flat pictures against the supersampled z-buffer.
fn print_aa_error(
    renderer: &mut Renderer,
    scene: &bspaint::Scene,
    camera: &Camera,
    samples: u8,
    args: &CompareArgs,
) -> Result<(), CliError> {
    let flat = PaintOptions {
        opacity: args.opacity,
        ..PaintOptions::default()
    };
    if flat.is_translucent(scene) {
        return Err(CliError::Usage(
            "--supersample judges opaque pictures against a z-buffer; a translucent scene's \
             reference is the A-buffer"
                .into(),
        ));
    }
    let pixels = u64::from(camera.width()) * u64::from(camera.height());
    if pixels * u64::from(samples).pow(2) > bspaint::raster::MAX_SAMPLES {
        return Err(CliError::Usage(format!(
            "--supersample {samples} at {}x{} would take more than {} samples; use a smaller \
             --size or fewer samples",
            camera.width(),
            camera.height(),
            bspaint::raster::MAX_SAMPLES
        )));
    }
    let method = Method::SupersampledZBuffer(samples);
    let mut reference = Renderer::new(method, scene, &args.build.options(scene))?;
    let truth = reference.draw(scene, camera, &flat);
    let edges = reference.edge_pixels().unwrap_or_default();
    // The default first (`aa_`), then every other method under its name without
    // punctuation (`tinyskia_`, `saturate_`, `masks4_`, `masks64_`), then none (`noaa_`).
    let others = AaMethod::ALL
        .into_iter()
        .filter(|&aa_method| aa_method != flat.aa_method)
        .map(|aa_method| {
            let key = aa_method.name().replace([':', '-'], "");
            (key, PaintOptions { aa_method, ..flat })
        });
    let aliased = PaintOptions {
        anti_alias: false,
        ..flat
    };
    let methods = std::iter::once(("aa".to_owned(), flat))
        .chain(others)
        .chain(std::iter::once(("noaa".to_owned(), aliased)));
    let edge_pixels = edges.iter().filter(|&&edge| edge).count();
    let mut line = format!("reference={method} edge_pixels={edge_pixels}");
    for (key, options) in methods {
        let error = aa_error(&renderer.draw(scene, camera, &options), &truth, edges);
        line += &format!(
            " {key}_mean={:.1} {key}_p99={} {key}_max={}",
            error.mean, error.p99, error.max
        );
    }
    println!("{line}");
    Ok(())
}

fn print_table(labels: &[String], views: &[ViewCheck]) {
    println!(
        "{:<18} {:>10} {:>10} {:>9} {:>9} {:>9} {:>8}",
        "view", "covered", "differing", "interior", "total", "method_ms", "zbuf_ms"
    );
    for (label, view) in labels.iter().zip(views) {
        let c = &view.comparison;
        println!(
            "{:<18} {:>10} {:>10} {:>9.6} {:>9.6} {:>9.2} {:>8.2}",
            label,
            c.covered_reference,
            c.differing,
            c.interior_mismatch(),
            c.total_mismatch(),
            ms(view.method_time),
            ms(view.reference_time)
        );
    }
}

fn print_figures(view: &ViewCheck, method: Method, reference: Reference, by_colour: bool) {
    let c = &view.comparison;
    if by_colour {
        println!(
            "method={method} reference={reference} covered_method={} covered_reference={} \
             differing={} interior_pixels={} interior_differing={} max_error={} \
             total_mismatch={:.6} method_ms={:.2} reference_ms={:.2}",
            c.covered_test,
            c.covered_reference,
            c.differing,
            c.interior,
            c.interior_differing,
            c.max_error.unwrap_or(0),
            c.total_mismatch(),
            ms(view.method_time),
            ms(view.reference_time)
        );
        return;
    }
    println!(
        "method={method} covered_method={} covered_zbuffer={} differing={} interior_pixels={} \
         interior_differing={} total_mismatch={:.6} method_ms={:.2} zbuffer_ms={:.2}",
        c.covered_test,
        c.covered_reference,
        c.differing,
        c.interior,
        c.interior_differing,
        c.total_mismatch(),
        ms(view.method_time),
        ms(view.reference_time)
    );
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The camera as flags that reproduce it.
pub fn camera_flags(c: &Camera) -> String {
    let v = |p: glam::DVec3| format!("{},{},{}", p.x, p.y, p.z);
    let projection = match c.projection_kind() {
        Projection::Perspective { fov_y_degrees } => format!("--fov {fov_y_degrees}"),
        Projection::Orthographic { height } => format!("--ortho {height}"),
    };
    format!(
        "--eye {} --target {} --up {} {projection} --size {}x{} --near {} --far {}",
        v(c.eye()),
        v(c.target()),
        v(c.up()),
        c.width(),
        c.height(),
        c.near(),
        c.far()
    )
}
