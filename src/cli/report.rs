//! `bspaint report`: how much a scene grows under the BSP, and how balanced the tree is.

use std::time::Instant;

use clap::{Args, ValueEnum};

use bspaint::lab::memory::PeakMeter;
use bspaint::lab::optimal::{GapRow, gap_rows};
use bspaint::lab::report::{TreeReport, best, of_scene, write_json, write_text};
use bspaint::lab::table::write_csv;
use bspaint::output::write_atomically;
use bspaint::{BspTree, Heuristic};

use super::CliError;
use super::args::{BuildArgs, load_scene, parse_positive};
use super::progress::bar;

/// Arguments of `bspaint report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// OBJ files or built-in scenes [default: teapot].
    #[arg(value_name = "SCENE")]
    scenes: Vec<String>,

    #[command(flatten)]
    build: BuildArgs,

    /// The "on the plane" tolerance in scene units [default: 1e-6 of each scene's
    /// bounding-box diagonal].
    #[arg(long, value_name = "EPS", value_parser = parse_positive)]
    tolerance: Option<f64>,

    /// One row per heuristic (with several K and W), sorted by fragments, and which is
    /// best on fragments, build time and balance.
    #[arg(long)]
    all_heuristics: bool,

    /// Output format. JSON keys and CSV columns are stable (see the README).
    #[arg(long, value_enum, default_value = "text")]
    format: Format,

    /// Also write the tree (first scene, --heuristic) as Graphviz DOT to FILE.
    #[arg(long, value_name = "FILE")]
    dot: Option<std::path::PathBuf>,

    /// Leave build times out (build_ms = null) so that the output is reproducible byte
    /// for byte.
    #[arg(long)]
    no_timing: bool,

    /// Instead of the scenes given: each heuristic's gap to the fewest fragments any
    /// auto-partition has (found by branch and bound), on the small hard cases and on
    /// 20-triangle patches of the teapot and the bunny. Text or CSV.
    #[arg(long, conflicts_with_all = ["scenes", "dot"])]
    gaps: bool,
}

/// `--format`.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    /// Aligned tables, one per scene, ending with a key=value line.
    Text,
    /// An array of objects, one per scene and heuristic.
    Json,
    /// A header row and one row per scene and heuristic.
    Csv,
}

/// Builds every requested tree, then prints the reports.
pub fn run(args: &ReportArgs) -> Result<(), CliError> {
    if args.gaps {
        return gaps(args.format);
    }
    let names = if args.scenes.is_empty() {
        vec!["teapot".to_owned()]
    } else {
        args.scenes.clone()
    };
    let heuristics = if args.all_heuristics {
        Heuristic::catalogue()
    } else {
        vec![args.build.heuristic]
    };
    let progress = bar((names.len() * heuristics.len()) as u64, "builds");
    let mut reports = Vec::new();
    for (scene_index, name) in names.iter().enumerate() {
        let scene = load_scene(name, args.tolerance)?;
        let mut rows = Vec::new();
        for heuristic in &heuristics {
            let options = args.build.options(&scene).with_heuristic(*heuristic);
            let meter = (!args.no_timing).then(PeakMeter::start).flatten();
            let start = Instant::now();
            let tree = BspTree::build_with_progress(scene.polygons().to_vec(), &options, |p| {
                progress.set_message(format!(
                    "{} {heuristic}: {}/{} fragments",
                    scene.name(),
                    p.placed,
                    p.total
                ));
            })?;
            let elapsed = (!args.no_timing).then(|| start.elapsed());
            progress.inc(1);
            if let (0, Some(path)) = (scene_index, &args.dot)
                && *heuristic == args.build.heuristic
            {
                let mut dot = Vec::new();
                tree.write_dot(scene.name(), &mut dot).map_err(|source| {
                    bspaint::output::OutputError {
                        path: path.clone(),
                        source,
                    }
                })?;
                write_atomically(path, &dot)?;
            }
            rows.push(TreeReport {
                peak_bytes: meter.and_then(|m| m.peak_bytes()),
                ..TreeReport::new(&scene, &tree, options.seed, elapsed)
            });
        }
        // Stable: equal fragment counts keep the catalogue's order.
        rows.sort_by_key(|r| r.tree.fragments);
        reports.extend(rows);
    }
    progress.finish_and_clear();
    print(args.format, &reports)
}

/// The gap table: per small scene, the optimum and each heuristic's fragments.
fn gaps(format: Format) -> Result<(), CliError> {
    let heuristics = Heuristic::catalogue();
    let progress = bar(0, "trees");
    let rows = gap_rows(&heuristics, |row| {
        progress.set_message(format!("{} {}", row.scene, row.heuristic));
        progress.inc(1);
    })
    .map_err(|e| CliError::Check(e.to_string()))?;
    progress.finish_and_clear();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match format {
        Format::Csv => write_csv(&rows, &mut out).map_err(CliError::Stdout),
        Format::Json => Err(CliError::Usage(
            "--gaps writes text or CSV (--format text or csv)".into(),
        )),
        Format::Text => write_gap_table(&rows, &heuristics, &mut out).map_err(CliError::Stdout),
    }
}

/// One row per small scene: polygons, the optimum, and each heuristic's gap in percent.
fn write_gap_table(
    rows: &[GapRow],
    heuristics: &[Heuristic],
    out: &mut impl std::io::Write,
) -> std::io::Result<()> {
    write!(out, "{:<16} {:>8} {:>8}", "scene", "polygons", "optimal")?;
    for h in heuristics {
        write!(out, " {:>14}", h.to_string())?;
    }
    writeln!(out)?;
    let mut scenes: Vec<&str> = rows.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    for scene in scenes {
        let mine: Vec<&GapRow> = rows.iter().filter(|r| r.scene == scene).collect();
        write!(
            out,
            "{scene:<16} {:>8} {:>8}",
            mine[0].polygons, mine[0].optimal
        )?;
        for h in heuristics {
            match mine.iter().find(|r| r.heuristic == *h) {
                Some(r) => write!(
                    out,
                    " {:>14}",
                    format!("{} +{:.0}%", r.fragments, r.gap_percent)
                )?,
                None => write!(out, " {:>14}", "-")?,
            }
        }
        writeln!(out)?;
    }
    let worst = |h: &Heuristic| {
        rows.iter()
            .filter(|r| r.heuristic == *h)
            .map(|r| r.gap_percent)
            .fold(0.0, f64::max)
    };
    write!(out, "{:<16} {:>8} {:>8}", "worst gap", "", "")?;
    for h in heuristics {
        write!(out, " {:>14}", format!("+{:.0}%", worst(h)))?;
    }
    writeln!(out)
}

fn print(format: Format, reports: &[TreeReport]) -> Result<(), CliError> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match format {
        Format::Json => write_json(reports, &mut out).map_err(CliError::Stdout),
        Format::Csv => write_csv(reports, &mut out).map_err(CliError::Stdout),
        Format::Text => {
            write_text(reports, &mut out).map_err(CliError::Stdout)?;
            let last_scene = reports.last().map(|r| r.scene.as_str()).unwrap_or_default();
            let rows = of_scene(reports, last_scene);
            if let (Some(b), true) = (best(&rows), rows.len() > 1) {
                let build = b.build.map_or("untimed", |r| r.heuristic.as_str());
                println!(
                    "best_fragments={} best_build={build} best_balance={}",
                    b.fragments.heuristic, b.balance.heuristic
                );
            } else if let Some(r) = rows.first() {
                let build = r.build_ms.map_or("null".to_owned(), |b| b.to_string());
                println!(
                    "fragments={} splits={} nodes={} max_depth={} balance={} build_ms={build}",
                    r.tree.fragments, r.tree.splits, r.tree.nodes, r.tree.max_depth, r.tree.balance
                );
            }
            Ok(())
        }
    }
}
