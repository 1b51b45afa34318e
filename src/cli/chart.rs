//! `bspaint chart`: speed against accuracy, charted (SVG and PNG, with CSV beside them).

use std::path::PathBuf;

use clap::Args;

use bspaint::lab::chart::write_figures;
use bspaint::lab::experiment::{Plan, Progress, measure};

use super::CliError;
use super::args::parse_size;
use super::progress::bar;

/// Arguments of `bspaint chart`.
#[derive(Args, Debug)]
pub struct ChartArgs {
    /// OBJ files or built-in scenes [default: teapot].
    #[arg(value_name = "SCENE")]
    scenes: Vec<String>,

    /// The directory to write the charts and their CSV data into (created if missing).
    #[arg(short, long, default_value = "charts", value_name = "DIR")]
    out: PathBuf,

    /// Check views per scene for the accuracy figures.
    #[arg(long, default_value_t = 8, value_name = "N")]
    views: usize,

    /// Image size for the timed and checked frames.
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "640x480")]
    size: (u32, u32),

    /// Timed frames per view (the median is kept).
    #[arg(long, default_value_t = 3, value_name = "N")]
    frames: usize,

    /// Larger scaling runs (spheres to 20k triangles, soups to 6,400, terrains and cities
    /// to a million polygons): minutes, not seconds.
    #[arg(long)]
    full: bool,
}

/// Measures everything, then writes the charts and CSVs and lists them.
pub fn run(args: &ChartArgs) -> Result<(), CliError> {
    let plan = Plan {
        scenes: if args.scenes.is_empty() {
            vec!["teapot".to_owned()]
        } else {
            args.scenes.clone()
        },
        views: args.views,
        size: args.size,
        frames: args.frames,
        scaling: Plan::scaling_sizes(args.full),
        depth: Plan::depth_scenes(args.full),
        translucent: Plan::translucent_scenes(),
        moving: Plan::moving_runs(),
    };
    // Every scene loads (and says what is wrong with it) before minutes of measuring.
    for scene in &plan.scenes {
        super::args::load_scene(scene, None)?;
    }
    std::fs::create_dir_all(&args.out).map_err(|source| bspaint::output::OutputError {
        path: args.out.clone(),
        source,
    })?;
    let progress = bar(plan.steps() as u64, "measurements");
    let measured = measure(&plan, |event| match event {
        Progress::Stage(what) => progress.set_message(what),
        Progress::Step => progress.inc(1),
    })?;
    progress.finish_and_clear();
    let written = write_figures(&args.out, &plan, &measured)?;
    for file in &written {
        println!("{}", args.out.join(file).display());
    }
    println!("charts={} dir={}", written.len(), args.out.display());
    Ok(())
}
