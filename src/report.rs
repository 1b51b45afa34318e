//! Split-count and balance reports: one row per scene and heuristic, as a text table,
//! JSON or CSV.
//!
//! The JSON keys (and CSV columns) are stable; see [`TreeReport`] and the README.

use std::io::{self, Write};
use std::time::Duration;

use serde::Serialize;

use crate::bsp::BspTree;
use crate::scene::Scene;

/// The figures of one tree built over one scene.
///
/// Field names are the JSON keys and CSV columns, and do not change.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TreeReport {
    /// The scene's name.
    pub scene: String,
    /// The heuristic, as `--heuristic` spells it.
    pub heuristic: String,
    /// The seed of the randomised heuristics.
    pub seed: u64,
    /// The "on the plane" tolerance, in scene units.
    pub tolerance: f64,
    /// Polygons given to the build (after triangulating non-convex or non-planar faces).
    pub input_polygons: usize,
    /// Degenerate input faces dropped before the build.
    pub dropped: usize,
    /// Fragments in the tree.
    pub fragments: usize,
    /// `fragments - input_polygons`.
    pub splits: usize,
    /// Nodes (each holds at least one fragment).
    pub nodes: usize,
    /// Nodes without children.
    pub leaves: usize,
    /// The deepest node's depth (root = 0).
    pub max_depth: u32,
    /// The mean depth of the fragments' nodes.
    pub mean_depth: f64,
    /// Mean over internal nodes of `min(front, back) / max(front, back)` in fragments.
    pub balance: f64,
    /// `mean_depth / log2(nodes)`.
    pub depth_ratio: f64,
    /// The most fragments in one node's plane.
    pub max_coplanar: usize,
    /// Mean fragments per node.
    pub mean_coplanar: f64,
    /// Build time in milliseconds; `null` when timing is left out for reproducible output.
    pub build_ms: Option<f64>,
    /// Bytes the tree holds.
    pub memory_bytes: usize,
}

impl TreeReport {
    /// The report for a tree over a scene; `build_time` is left out (`None`) to make the
    /// output reproducible byte for byte.
    #[must_use]
    pub fn new(scene: &Scene, tree: &BspTree, seed: u64, build_time: Option<Duration>) -> Self {
        let s = tree.stats();
        Self {
            scene: scene.name().to_owned(),
            heuristic: tree.heuristic().to_string(),
            seed,
            tolerance: tree.tolerance().get(),
            input_polygons: s.input_polygons,
            dropped: scene.stats().dropped,
            fragments: s.fragments,
            splits: s.splits,
            nodes: s.nodes,
            leaves: s.leaves,
            max_depth: s.max_depth,
            mean_depth: round(s.mean_depth, 4),
            balance: round(s.balance, 4),
            depth_ratio: round(s.depth_ratio, 4),
            max_coplanar: s.max_coplanar,
            mean_coplanar: round(s.mean_coplanar, 4),
            build_ms: build_time.map(|t| round(t.as_secs_f64() * 1e3, 3)),
            memory_bytes: s.memory_bytes,
        }
    }

    /// Fragments per input polygon.
    #[must_use]
    pub fn growth(&self) -> f64 {
        self.fragments as f64 / self.input_polygons.max(1) as f64
    }
}

fn round(v: f64, digits: i32) -> f64 {
    let scale = 10f64.powi(digits);
    (v * scale).round() / scale
}

/// Which heuristic did best on each criterion among reports of one scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Best<'a> {
    /// Fewest fragments.
    pub fragments: &'a TreeReport,
    /// Shortest build (when timed).
    pub build: Option<&'a TreeReport>,
    /// Highest balance.
    pub balance: &'a TreeReport,
}

/// The best report on fragments, build time and balance; `None` for no reports.
#[must_use]
pub fn best(reports: &[TreeReport]) -> Option<Best<'_>> {
    let fragments = reports.iter().min_by_key(|r| r.fragments)?;
    let build = reports
        .iter()
        .filter(|r| r.build_ms.is_some())
        .min_by(|a, b| {
            a.build_ms
                .partial_cmp(&b.build_ms)
                .unwrap_or(std::cmp::Ordering::Equal)
        });
    let balance = reports.iter().max_by(|a, b| {
        a.balance
            .partial_cmp(&b.balance)
            .unwrap_or(std::cmp::Ordering::Equal)
    })?;
    Some(Best {
        fragments,
        build,
        balance,
    })
}

/// Writes the reports as JSON: an array of objects with the [`TreeReport`] keys.
pub fn write_json(reports: &[TreeReport], out: &mut impl Write) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *out, reports).map_err(io::Error::other)?;
    writeln!(out)
}

/// Writes the reports as CSV, one header row then one row per report.
pub fn write_csv(reports: &[TreeReport], out: &mut impl Write) -> io::Result<()> {
    writeln!(out, "{}", CSV_COLUMNS.join(","))?;
    for r in reports {
        let build = r.build_ms.map_or(String::new(), |b| b.to_string());
        writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            csv_field(&r.scene),
            csv_field(&r.heuristic),
            r.seed,
            r.tolerance,
            r.input_polygons,
            r.dropped,
            r.fragments,
            r.splits,
            r.nodes,
            r.leaves,
            r.max_depth,
            r.mean_depth,
            r.balance,
            r.depth_ratio,
            r.max_coplanar,
            r.mean_coplanar,
            build,
            r.memory_bytes
        )?;
    }
    Ok(())
}

/// The CSV header, the same names as the JSON keys.
pub const CSV_COLUMNS: [&str; 18] = [
    "scene",
    "heuristic",
    "seed",
    "tolerance",
    "input_polygons",
    "dropped",
    "fragments",
    "splits",
    "nodes",
    "leaves",
    "max_depth",
    "mean_depth",
    "balance",
    "depth_ratio",
    "max_coplanar",
    "mean_coplanar",
    "build_ms",
    "memory_bytes",
];

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// Writes a text table per scene (rows in the given order), each followed by which
/// heuristic is best on fragments, build time and balance when there are several rows.
pub fn write_text(reports: &[TreeReport], out: &mut impl Write) -> io::Result<()> {
    let mut scenes: Vec<&str> = reports.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    for (i, scene) in scenes.iter().enumerate() {
        let rows: Vec<&TreeReport> = reports.iter().filter(|r| r.scene == *scene).collect();
        let Some(first) = rows.first() else { continue };
        if i > 0 {
            writeln!(out)?;
        }
        writeln!(
            out,
            "{scene}: {} polygons in ({} degenerate faces dropped), tolerance {:.3e}",
            first.input_polygons, first.dropped, first.tolerance
        )?;
        writeln!(
            out,
            "{:<15} {:>9} {:>7} {:>8} {:>7} {:>6} {:>7} {:>7} {:>6} {:>9} {:>9} {:>10}",
            "heuristic",
            "fragments",
            "growth",
            "splits",
            "nodes",
            "leaves",
            "depth",
            "mean",
            "bal",
            "coplanar",
            "build_ms",
            "memory_kib"
        )?;
        for r in &rows {
            let build = r.build_ms.map_or("-".to_owned(), |b| format!("{b:.1}"));
            writeln!(
                out,
                "{:<15} {:>9} {:>7.3} {:>8} {:>7} {:>6} {:>7} {:>7.1} {:>6.3} {:>4}/{:<4.2} {:>9} {:>10.1}",
                r.heuristic,
                r.fragments,
                r.growth(),
                r.splits,
                r.nodes,
                r.leaves,
                r.max_depth,
                r.mean_depth,
                r.balance,
                r.max_coplanar,
                r.mean_coplanar,
                build,
                r.memory_bytes as f64 / 1024.0
            )?;
        }
        if rows.len() > 1 {
            let owned: Vec<TreeReport> = rows.iter().map(|r| (*r).clone()).collect();
            if let Some(b) = best(&owned) {
                let build = b.build.map_or("untimed".to_owned(), |r| {
                    format!("{} ({} ms)", r.heuristic, r.build_ms.unwrap_or(0.0))
                });
                writeln!(
                    out,
                    "best: fragments {} ({}), build {}, balance {} ({:.3})",
                    b.fragments.heuristic,
                    b.fragments.fragments,
                    build,
                    b.balance.heuristic,
                    b.balance.balance
                )?;
            }
        }
    }
    Ok(())
}
