//! `bspaint render`: a scene to a PNG.

use std::time::Instant;

use clap::Args;

use bspaint::output::write_png;
use bspaint::raster::{paint_bsp, render_zbuffer};
use bspaint::{PaintOptions, Shading};

use super::CliError;
use super::args::{BuildArgs, CameraArgs, DepthArg, OutputArg, SceneArgs, ShadeArg, parse_colour};
use super::progress::build_tree;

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

    /// How to colour the polygons.
    #[arg(long, value_enum, default_value = "flat")]
    shade: ShadeArg,

    /// Anti-aliased edges (the default for flat shading; never for id images).
    #[arg(long, overrides_with = "no_aa")]
    aa: bool,

    /// Hard edges, no anti-aliasing.
    #[arg(long, overrides_with = "aa")]
    no_aa: bool,

    /// Background colour as RRGGBB hex (id images are always on black).
    #[arg(long, value_name = "RRGGBB", value_parser = parse_colour, default_value = "FFFFFF")]
    background: [u8; 3],

    /// Skip polygons facing away from the eye.
    #[arg(long)]
    cull_back_faces: bool,

    /// Drawing method: the BSP painter, or the z-buffer reference (no anti-aliasing).
    #[arg(long, value_enum, default_value = "bsp")]
    method: MethodArg,

    /// Depth precision for --method zbuffer.
    #[arg(long, value_enum, default_value = "f32")]
    depth: DepthArg,
}

/// `--method`.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum MethodArg {
    /// Painter's algorithm over the BSP tree.
    Bsp,
    /// Software z-buffer over the scene's polygons (the reference).
    Zbuffer,
}

/// Loads, builds, paints, writes, and prints the summary line.
pub fn run(args: &RenderArgs) -> Result<(), CliError> {
    let scene = args.scene.load()?;
    let camera = args.camera.camera(&scene)?;
    let (tree, build_time) = build_tree(&scene, &args.build.options(&scene))?;
    let shading = Shading::from(args.shade);
    let options = PaintOptions {
        shading,
        anti_alias: !args.no_aa,
        background: args.background,
        cull_back_faces: args.cull_back_faces,
    };
    let start = Instant::now();
    let pixmap = match args.method {
        MethodArg::Bsp => paint_bsp(&tree, &scene, &camera, &options),
        MethodArg::Zbuffer => {
            let zbuffer = render_zbuffer(&scene, &camera, shading, args.depth.into());
            match shading {
                Shading::Flat => zbuffer.colour_pixmap(args.background),
                Shading::FaceId => zbuffer.ids().to_pixmap(),
            }
        }
    };
    let draw_time = start.elapsed();
    write_png(&pixmap, &args.output.output)?;
    let stats = tree.stats();
    println!(
        "scene={} polygons={} dropped={} fragments={} splits={} nodes={} max_depth={} \
         build_ms={:.1} draw_ms={:.1} output={}",
        scene.name(),
        stats.input_polygons,
        scene.stats().dropped,
        stats.fragments,
        stats.splits,
        stats.nodes,
        stats.max_depth,
        build_time.as_secs_f64() * 1e3,
        draw_time.as_secs_f64() * 1e3,
        args.output.output.display(),
    );
    Ok(())
}
