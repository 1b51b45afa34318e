//! `bspaint chart`: speed against accuracy, charted (SVG and PNG, with CSV beside them).

use std::path::{Path, PathBuf};

use clap::Args;

use bspaint::chart::{Chart, Point, Series, write_csv};
use bspaint::check::check_views;
use bspaint::experiment::{
    BuildRun, MethodRun, ScalingRun, ToleranceRun, build_runs, log_log_slope, method_runs,
    pareto_front, scaling_runs, tolerance_runs,
};
use bspaint::{Heuristic, Method};

use super::CliError;
use super::args::{load_scene, parse_size};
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

    /// Larger scaling runs (spheres to 20k triangles, soups to 6,400, terrains): minutes,
    /// not seconds.
    #[arg(long)]
    full: bool,
}

/// The scaling families and sizes, the small default set or the full one.
fn scaling_plan(full: bool) -> Vec<(&'static str, Vec<u32>)> {
    if full {
        vec![
            ("sphere", vec![1, 2, 3, 4, 5]),
            ("terrain", vec![8, 16, 32, 64]),
            ("soup", vec![100, 200, 400, 800, 1600, 3200, 6400]),
        ]
    } else {
        vec![
            ("sphere", vec![1, 2, 3, 4]),
            ("soup", vec![100, 200, 400, 800, 1600]),
        ]
    }
}

const SCALING_HEURISTICS: [Heuristic; 2] = [Heuristic::FewestSplits, Heuristic::Sampled { k: 32 }];

/// Relative tolerances for the sweep.
const TOLERANCES: [f64; 8] = [1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2];

/// Measures everything, then writes the charts and CSVs and lists them.
pub fn run(args: &ChartArgs) -> Result<(), CliError> {
    let names = if args.scenes.is_empty() {
        vec!["teapot".to_owned()]
    } else {
        args.scenes.clone()
    };
    std::fs::create_dir_all(&args.out).map_err(|source| bspaint::output::OutputError {
        path: args.out.clone(),
        source,
    })?;
    let heuristics = Heuristic::catalogue();
    let methods = Method::catalogue();
    let plan = scaling_plan(args.full);
    let scaling_steps: usize = plan
        .iter()
        .map(|(_, sizes)| sizes.len() * SCALING_HEURISTICS.len())
        .sum();
    let steps = names.len() * (heuristics.len() + methods.len()) + scaling_steps + TOLERANCES.len();
    let progress = bar(steps as u64, "measurements");
    let mut builds = Vec::new();
    let mut frames = Vec::new();
    for name in &names {
        let scene = load_scene(name, None)?;
        progress.set_message(format!("{name}: builds"));
        let runs = build_runs(&scene, &heuristics, 3, |_| progress.inc(1))?;
        let trees: Vec<_> = runs.iter().map(|(r, t)| (r.heuristic, t.clone())).collect();
        let planes: Vec<_> = trees
            .first()
            .map(|(_, t)| t.nodes().iter().map(|n| *n.plane()).collect())
            .unwrap_or_default();
        let views = check_views(&scene, &planes, args.views, args.size);
        progress.set_message(format!("{name}: methods"));
        frames.extend(method_runs(
            &scene,
            &methods,
            &trees,
            &views,
            args.frames,
            |_| progress.inc(1),
        )?);
        builds.extend(runs.into_iter().map(|(r, _)| r));
    }
    progress.set_message("scaling");
    let mut scaling = Vec::new();
    for (family, sizes) in &plan {
        scaling.extend(scaling_runs(family, sizes, &SCALING_HEURISTICS, |_| {
            progress.inc(1)
        })?);
    }
    progress.set_message("tolerance sweep");
    let first = load_scene(&names[0], None)?;
    let views = check_views(&first, &[], args.views, args.size);
    let tolerance = tolerance_runs(&names[0], &TOLERANCES, &views, |_| progress.inc(1))?;
    progress.finish_and_clear();

    let dir = &args.out;
    let mut written = Vec::new();
    written.extend(write_build_chart(dir, &builds)?);
    written.extend(write_method_charts(dir, &frames, args)?);
    written.extend(write_scaling_charts(dir, &scaling)?);
    written.extend(write_tolerance_charts(dir, &tolerance)?);
    for file in &written {
        println!("{}", dir.join(file).display());
    }
    println!("charts={} dir={}", written.len(), dir.display());
    Ok(())
}

fn chart_error(e: bspaint::chart::ChartError) -> CliError {
    CliError::Usage(e.to_string())
}

/// (a) Build time against fragments per heuristic, the Pareto front marked.
fn write_build_chart(dir: &Path, runs: &[BuildRun]) -> Result<Vec<String>, CliError> {
    let mut scenes: Vec<&str> = runs.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    let mut series = Vec::new();
    for scene in &scenes {
        let mine: Vec<BuildRun> = runs.iter().filter(|r| r.scene == *scene).cloned().collect();
        let points = mine
            .iter()
            .map(|r| Point::labelled(r.build_ms, r.fragments as f64, r.heuristic.to_string()))
            .collect();
        series.push(Series::points(
            format!("{scene} ({} polygons)", mine[0].polygons),
            points,
        ));
        let front = pareto_front(&mine)
            .into_iter()
            .map(|i| Point::new(mine[i].build_ms, mine[i].fragments as f64))
            .collect();
        let mut line = Series::line(format!("{scene}: Pareto front"), front);
        line.emphasis = true;
        series.push(line);
    }
    let chart = Chart {
        title: "Build time against fragments, per splitter heuristic".into(),
        x_label: "build time (ms, log)".into(),
        y_label: "fragments (log)".into(),
        log_x: true,
        log_y: true,
        series,
        notes: vec![
            "lower left is better; the black line joins the heuristics no other beats on both"
                .into(),
        ],
    };
    chart
        .write(dir, "build_vs_fragments")
        .map_err(chart_error)?;
    let rows = runs
        .iter()
        .map(|r| {
            vec![
                r.scene.clone(),
                r.heuristic.to_string(),
                r.polygons.to_string(),
                r.fragments.to_string(),
                format!("{:.3}", r.build_ms),
            ]
        })
        .collect::<Vec<_>>();
    write_csv(
        &dir.join("build_vs_fragments.csv"),
        &["scene", "heuristic", "polygons", "fragments", "build_ms"],
        &rows,
    )?;
    Ok(vec![
        "build_vs_fragments.svg".into(),
        "build_vs_fragments.png".into(),
        "build_vs_fragments.csv".into(),
    ])
}

/// (b) Frame time against interior mismatch per method, one chart per scene.
fn write_method_charts(
    dir: &Path,
    runs: &[MethodRun],
    args: &ChartArgs,
) -> Result<Vec<String>, CliError> {
    let mut written = Vec::new();
    let mut scenes: Vec<&str> = runs.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    for scene in scenes {
        let mine: Vec<&MethodRun> = runs.iter().filter(|r| r.scene == scene).collect();
        let family = |m: &Method| match m {
            Method::Bsp(_) => "BSP painter",
            Method::DepthSort(_) | Method::Newell => "depth sorts (no splitting)",
            Method::ZBuffer(_) => "z-buffer",
        };
        let mut series: Vec<Series> = Vec::new();
        for name in ["BSP painter", "depth sorts (no splitting)", "z-buffer"] {
            let points = mine
                .iter()
                .filter(|r| family(&r.method) == name)
                .map(|r| {
                    Point::labelled(
                        r.frame_ms,
                        r.interior_mismatch * 100.0,
                        r.method.to_string(),
                    )
                })
                .collect();
            series.push(Series::points(name, points));
        }
        let stem = format!("frame_vs_mismatch_{}", file_safe(scene));
        let chart = Chart {
            title: format!("{scene}: frame time against accuracy"),
            x_label: format!(
                "median frame time, {}x{}, no anti-aliasing (ms)",
                args.size.0, args.size.1
            ),
            y_label: "mean interior mismatch (% of interior pixels)".into(),
            log_x: false,
            log_y: false,
            series,
            notes: vec![format!(
                "{} views; reference: z-buffer with 64-bit depth; 0 % means every interior pixel shows the right face",
                args.views
            )],
        };
        chart.write(dir, &stem).map_err(chart_error)?;
        written.extend([format!("{stem}.svg"), format!("{stem}.png")]);
    }
    let rows = runs
        .iter()
        .map(|r| {
            vec![
                r.scene.clone(),
                r.method.to_string(),
                format!("{:.3}", r.frame_ms),
                format!("{:.6}", r.interior_mismatch),
                format!("{:.6}", r.worst_interior),
                format!("{:.6}", r.total_mismatch),
            ]
        })
        .collect::<Vec<_>>();
    write_csv(
        &dir.join("frame_vs_mismatch.csv"),
        &[
            "scene",
            "method",
            "frame_ms",
            "interior_mismatch",
            "worst_interior_mismatch",
            "total_mismatch",
        ],
        &rows,
    )?;
    written.push("frame_vs_mismatch.csv".into());
    Ok(written)
}

/// (c) Build time and fragments against polygon count, log-log, with fitted slopes.
fn write_scaling_charts(dir: &Path, runs: &[ScalingRun]) -> Result<Vec<String>, CliError> {
    let mut keys: Vec<(String, Heuristic)> = Vec::new();
    for r in runs {
        if !keys
            .iter()
            .any(|(f, h)| *f == r.family && *h == r.heuristic)
        {
            keys.push((r.family.clone(), r.heuristic));
        }
    }
    let mut written = Vec::new();
    for (stem, what, pick) in [
        (
            "scaling_build",
            "build time (ms)",
            (|r: &ScalingRun| r.build_ms) as fn(&ScalingRun) -> f64,
        ),
        ("scaling_fragments", "fragments", |r: &ScalingRun| {
            r.fragments as f64
        }),
    ] {
        let mut series = Vec::new();
        let mut notes = Vec::new();
        for (family, heuristic) in &keys {
            let points: Vec<(f64, f64)> = runs
                .iter()
                .filter(|r| r.family == *family && r.heuristic == *heuristic)
                .map(|r| (r.polygons as f64, pick(r)))
                .collect();
            let slope = log_log_slope(&points);
            let name = format!("{family}, {heuristic}");
            if let Some(s) = slope {
                notes.push(format!("{name}: slope {s:.2}"));
            }
            series.push(Series::line(
                name,
                points.iter().map(|&(x, y)| Point::new(x, y)).collect(),
            ));
        }
        let chart = Chart {
            title: format!("Scaling: {what} against polygons (log-log)"),
            x_label: "input polygons".into(),
            y_label: what.into(),
            log_x: true,
            log_y: true,
            series,
            notes,
        };
        chart.write(dir, stem).map_err(chart_error)?;
        written.extend([format!("{stem}.svg"), format!("{stem}.png")]);
    }
    let rows = runs
        .iter()
        .map(|r| {
            vec![
                r.family.clone(),
                r.scene.clone(),
                r.heuristic.to_string(),
                r.polygons.to_string(),
                r.fragments.to_string(),
                format!("{:.3}", r.build_ms),
            ]
        })
        .collect::<Vec<_>>();
    write_csv(
        &dir.join("scaling.csv"),
        &[
            "family",
            "scene",
            "heuristic",
            "polygons",
            "fragments",
            "build_ms",
        ],
        &rows,
    )?;
    written.push("scaling.csv".into());
    Ok(written)
}

/// (d) The tolerance against splits and against mismatch.
fn write_tolerance_charts(dir: &Path, runs: &[ToleranceRun]) -> Result<Vec<String>, CliError> {
    let scene = runs.first().map(|r| r.scene.clone()).unwrap_or_default();
    let mut written = Vec::new();
    let splits = runs
        .iter()
        .map(|r| Point::labelled(r.relative, r.splits as f64, format!("{}", r.splits)))
        .collect();
    let mismatch = runs
        .iter()
        .map(|r| Point::new(r.relative, r.worst_interior * 100.0))
        .collect();
    let mean = runs
        .iter()
        .map(|r| Point::new(r.relative, r.interior_mismatch * 100.0))
        .collect();
    for (stem, y_label, series) in [
        (
            "tolerance_splits",
            "splits (fewest-splits)",
            vec![Series::line("splits", splits)],
        ),
        (
            "tolerance_mismatch",
            "interior mismatch (%)",
            vec![
                Series::line("worst view", mismatch),
                Series::line("mean over views", mean),
            ],
        ),
    ] {
        let chart = Chart {
            title: format!(
                "{scene}: the tolerance against {}",
                if stem.ends_with("splits") {
                    "splits"
                } else {
                    "accuracy"
                }
            ),
            x_label: "tolerance (fraction of the bounding-box diagonal, log)".into(),
            y_label: y_label.into(),
            log_x: true,
            log_y: false,
            series,
            notes: vec!["the default is 1e-6".into()],
        };
        chart.write(dir, stem).map_err(chart_error)?;
        written.extend([format!("{stem}.svg"), format!("{stem}.png")]);
    }
    let rows = runs
        .iter()
        .map(|r| {
            vec![
                r.scene.clone(),
                format!("{:e}", r.relative),
                format!("{:e}", r.tolerance),
                r.splits.to_string(),
                r.fragments.to_string(),
                format!("{:.6}", r.interior_mismatch),
                format!("{:.6}", r.worst_interior),
            ]
        })
        .collect::<Vec<_>>();
    write_csv(
        &dir.join("tolerance.csv"),
        &[
            "scene",
            "relative",
            "tolerance",
            "splits",
            "fragments",
            "interior_mismatch",
            "worst_interior_mismatch",
        ],
        &rows,
    )?;
    written.push("tolerance.csv".into());
    Ok(written)
}

fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}
