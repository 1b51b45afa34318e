//! `bspaint compare`: a method's face-id image (the BSP painter's by default) against the
//! z-buffer reference's.

use std::time::Instant;

use clap::Args;

use bspaint::check::{Comparison, View, check_views, reference_ids};
use bspaint::output::write_png;
use bspaint::{Camera, Method, PaintOptions, Renderer, Scene};

use super::CliError;
use super::args::{BuildArgs, CameraArgs, DepthArg, SceneArgs};
use super::progress::{bar, build_tree};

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
    /// centroid-sort, farthest-sort, newell, zbuffer or zbuffer/f64.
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

    /// Exit with status 1 if the (worst) interior mismatch is above F.
    #[arg(long, value_name = "F")]
    max_interior: Option<f64>,
}

/// One compared view and its figures.
struct Checked {
    label: String,
    camera: Camera,
    comparison: Comparison,
    method_ms: f64,
    zbuffer_ms: f64,
}

/// Compares one view.
fn check(
    renderer: &mut Renderer,
    scene: &Scene,
    camera: &Camera,
    depth: DepthArg,
    label: String,
) -> Checked {
    let start = Instant::now();
    let painted = renderer.ids(scene, camera);
    let method_ms = start.elapsed().as_secs_f64() * 1e3;
    let start = Instant::now();
    let reference = reference_ids(scene, camera, depth.into());
    let zbuffer_ms = start.elapsed().as_secs_f64() * 1e3;
    Checked {
        label,
        camera: *camera,
        comparison: Comparison::new(&painted, &reference),
        method_ms,
        zbuffer_ms,
    }
}

/// Runs the comparison(s), prints the figures, and fails above `--max-interior`.
pub fn run(args: &CompareArgs) -> Result<(), CliError> {
    let scene = args.scene.load()?;
    let method = match args.method.as_str() {
        "bsp" => Method::Bsp(args.build.heuristic),
        other => other
            .parse()
            .map_err(|e: bspaint::method::ParseMethodError| CliError::Usage(e.to_string()))?,
    };
    let mut renderer = match method {
        Method::Bsp(heuristic) => {
            let (tree, _) = build_tree(
                &scene,
                &args.build.options(&scene).with_heuristic(heuristic),
            )?;
            Renderer::bsp(tree)
        }
        _ => Renderer::new(method, &scene, &args.build.options(&scene))?,
    };
    let results = match args.views {
        None => vec![check(
            &mut renderer,
            &scene,
            &args.camera.camera(&scene)?,
            args.depth,
            "camera".into(),
        )],
        Some(n) => check_all_views(&mut renderer, &scene, args, n),
    };
    let worst = results
        .iter()
        .max_by(|a, b| {
            let key = |c: &Checked| {
                (
                    c.comparison.interior_mismatch(),
                    c.comparison.total_mismatch(),
                )
            };
            key(a)
                .partial_cmp(&key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .ok_or_else(|| CliError::Usage("no views to compare".into()))?;
    if results.len() > 1 {
        print_table(&results);
        println!(
            "worst view: {} ({})",
            worst.label,
            camera_flags(&worst.camera)
        );
    }
    print_figures(worst, renderer.method());
    if let Some(path) = &args.diff {
        let picture = renderer.draw(&scene, &worst.camera, &PaintOptions::default());
        write_png(&worst.comparison.diff_image(&picture), path)?;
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

fn check_all_views(
    renderer: &mut Renderer,
    scene: &Scene,
    args: &CompareArgs,
    n: usize,
) -> Vec<Checked> {
    let planes: Vec<_> = renderer
        .tree()
        .map(|tree| tree.nodes().iter().map(|node| *node.plane()).collect())
        .unwrap_or_default();
    let views: Vec<View> = check_views(scene, &planes, n, args.camera.size);
    let progress = bar(views.len() as u64, "views");
    progress.set_message("comparing");
    let results = views
        .iter()
        .enumerate()
        .map(|(i, view)| {
            progress.inc(1);
            let label = format!("{i} {}", view.kind.name());
            check(renderer, scene, &view.camera, args.depth, label)
        })
        .collect();
    progress.finish_and_clear();
    results
}

fn print_table(results: &[Checked]) {
    println!(
        "{:<18} {:>10} {:>10} {:>9} {:>9} {:>9} {:>8}",
        "view", "covered", "differing", "interior", "total", "method_ms", "zbuf_ms"
    );
    for r in results {
        let c = &r.comparison;
        println!(
            "{:<18} {:>10} {:>10} {:>9.6} {:>9.6} {:>9.2} {:>8.2}",
            r.label,
            c.covered_reference,
            c.differing,
            c.interior_mismatch(),
            c.total_mismatch(),
            r.method_ms,
            r.zbuffer_ms
        );
    }
}

fn print_figures(r: &Checked, method: Method) {
    let c = &r.comparison;
    println!(
        "method={method} covered_method={} covered_zbuffer={} differing={} interior_pixels={} \
         interior_differing={} total_mismatch={:.6} method_ms={:.2} zbuffer_ms={:.2}",
        c.covered_test,
        c.covered_reference,
        c.differing,
        c.interior,
        c.interior_differing,
        c.total_mismatch(),
        r.method_ms,
        r.zbuffer_ms
    );
}

/// The camera as flags that reproduce it.
pub fn camera_flags(c: &Camera) -> String {
    let v = |p: glam::DVec3| format!("{},{},{}", p.x, p.y, p.z);
    format!(
        "--eye {} --target {} --up {} --fov {} --size {}x{} --near {} --far {}",
        v(c.eye()),
        v(c.target()),
        v(c.up()),
        c.fov_y_degrees(),
        c.width(),
        c.height(),
        c.near(),
        c.far()
    )
}
