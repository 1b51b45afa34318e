//! `bspaint compare`: the BSP painter's face-id image against the z-buffer's.

use std::time::Instant;

use clap::Args;

use bspaint::check::{Comparison, View, bsp_ids, check_views, reference_ids};
use bspaint::output::write_png;
use bspaint::raster::paint_bsp;
use bspaint::{BspTree, Camera, PaintOptions, Scene};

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
    bsp_ms: f64,
    zbuffer_ms: f64,
}

/// Compares one view.
fn check(
    tree: &BspTree,
    scene: &Scene,
    camera: &Camera,
    depth: DepthArg,
    label: String,
) -> Checked {
    let start = Instant::now();
    let painted = bsp_ids(tree, scene, camera);
    let bsp_ms = start.elapsed().as_secs_f64() * 1e3;
    let start = Instant::now();
    let reference = reference_ids(scene, camera, depth.into());
    let zbuffer_ms = start.elapsed().as_secs_f64() * 1e3;
    let comparison = Comparison::new(&painted, &reference);
    Checked {
        label,
        camera: *camera,
        comparison,
        bsp_ms,
        zbuffer_ms,
    }
}

/// Runs the comparison(s), prints the figures, and fails above `--max-interior`.
pub fn run(args: &CompareArgs) -> Result<(), CliError> {
    let scene = args.scene.load()?;
    let (tree, _) = build_tree(&scene, &args.build.options(&scene))?;
    let results = match args.views {
        None => vec![check(
            &tree,
            &scene,
            &args.camera.camera(&scene)?,
            args.depth,
            "camera".into(),
        )],
        Some(n) => check_all_views(&tree, &scene, args, n),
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
    print_figures(worst);
    if let Some(path) = &args.diff {
        let picture = paint_bsp(&tree, &scene, &worst.camera, &PaintOptions::default());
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

fn check_all_views(tree: &BspTree, scene: &Scene, args: &CompareArgs, n: usize) -> Vec<Checked> {
    let planes: Vec<_> = tree.nodes().iter().map(|node| *node.plane()).collect();
    let views: Vec<View> = check_views(scene, &planes, n, args.camera.size);
    let progress = bar(views.len() as u64, "views");
    progress.set_message("comparing");
    let results = views
        .iter()
        .enumerate()
        .map(|(i, view)| {
            progress.inc(1);
            let label = format!("{i} {}", view.kind.name());
            check(tree, scene, &view.camera, args.depth, label)
        })
        .collect();
    progress.finish_and_clear();
    results
}

fn print_table(results: &[Checked]) {
    println!(
        "{:<18} {:>10} {:>10} {:>9} {:>9} {:>8} {:>8}",
        "view", "covered", "differing", "interior", "total", "bsp_ms", "zbuf_ms"
    );
    for r in results {
        let c = &r.comparison;
        println!(
            "{:<18} {:>10} {:>10} {:>9.6} {:>9.6} {:>8.2} {:>8.2}",
            r.label,
            c.covered_reference,
            c.differing,
            c.interior_mismatch(),
            c.total_mismatch(),
            r.bsp_ms,
            r.zbuffer_ms
        );
    }
}

fn print_figures(r: &Checked) {
    let c = &r.comparison;
    println!(
        "covered_bsp={} covered_zbuffer={} differing={} interior_pixels={} interior_differing={} total_mismatch={:.6} bsp_ms={:.2} zbuffer_ms={:.2}",
        c.covered_test,
        c.covered_reference,
        c.differing,
        c.interior,
        c.interior_differing,
        c.total_mismatch(),
        r.bsp_ms,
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
