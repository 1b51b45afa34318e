//! Split-count and balance reports: one row per scene and heuristic, as a text table,
//! JSON or CSV.
//!
//! The JSON keys (and CSV columns) are stable; see [`TreeReport`] and the README.

use std::io::{self, Write};
use std::time::Duration;

use serde::Serialize;

use crate::bsp::{BspTree, TreeStats};
use crate::scene::Scene;

/// The figures of one tree built over one scene.
///
/// Field names (with those of the flattened [`TreeStats`]) are the JSON keys and CSV
/// columns, in this order, and do not change.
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
    /// The tree's size and shape, fractions rounded to four places.
    #[serde(flatten)]
    pub tree: TreeStats,
    /// Build time in milliseconds; `null` when timing is left out for reproducible output.
    pub build_ms: Option<f64>,
    /// Bytes the tree holds.
    pub memory_bytes: usize,
    /// The process's peak resident memory during the build (the scene included), in
    /// bytes; `null` where the system does not tell, or when timing is left out.
    pub peak_bytes: Option<usize>,
}

impl TreeReport {
    /// The report for a tree over a scene; `build_time` is left out (`None`) to make the
    /// output reproducible byte for byte.
    #[must_use]
    pub fn new(scene: &Scene, tree: &BspTree, seed: u64, build_time: Option<Duration>) -> Self {
        Self {
            scene: scene.name().to_owned(),
            heuristic: tree.heuristic().to_string(),
            seed,
            tolerance: tree.tolerance().get(),
            input_polygons: tree.input_polygons(),
            dropped: scene.stats().dropped,
            tree: tree.stats().rounded(4),
            build_ms: build_time.map(|t| round(t.as_secs_f64() * 1e3, 3)),
            memory_bytes: tree.memory_bytes(),
            peak_bytes: None,
        }
    }

    /// Fragments per input polygon.
    #[must_use]
    pub fn growth(&self) -> f64 {
        self.tree.fragments as f64 / self.input_polygons.max(1) as f64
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
pub fn best<'a>(reports: &[&'a TreeReport]) -> Option<Best<'a>> {
    let fragments = *reports.iter().min_by_key(|r| r.tree.fragments)?;
    let build = reports
        .iter()
        .filter(|r| r.build_ms.is_some())
        .min_by(|a, b| {
            a.build_ms
                .partial_cmp(&b.build_ms)
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .copied();
    let balance = *reports.iter().max_by(|a, b| {
        a.tree
            .balance
            .partial_cmp(&b.tree.balance)
            .unwrap_or(std::cmp::Ordering::Equal)
    })?;
    Some(Best {
        fragments,
        build,
        balance,
    })
}

/// The reports of one scene, in the given order.
#[must_use]
pub fn of_scene<'a>(reports: &'a [TreeReport], scene: &str) -> Vec<&'a TreeReport> {
    reports.iter().filter(|r| r.scene == scene).collect()
}

/// Writes the reports as JSON: an array of objects with the [`TreeReport`] keys.
pub fn write_json(reports: &[TreeReport], out: &mut impl Write) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *out, reports).map_err(io::Error::other)?;
    writeln!(out)
}

/// Writes a text table per scene (rows in the given order), each followed by which
/// heuristic is best on fragments, build time and balance when there are several rows.
pub fn write_text(reports: &[TreeReport], out: &mut impl Write) -> io::Result<()> {
    let mut scenes: Vec<&str> = reports.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    for (i, scene) in scenes.iter().enumerate() {
        let rows = of_scene(reports, scene);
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
            "{:<15} {:>9} {:>7} {:>8} {:>7} {:>6} {:>6} {:>7} {:>7} {:>6} {:>9} {:>9} {:>8} {:>8}",
            "heuristic",
            "fragments",
            "growth",
            "splits",
            "nodes",
            "leaves",
            "free",
            "depth",
            "mean",
            "bal",
            "coplanar",
            "build_ms",
            "tree_mib",
            "peak_mib"
        )?;
        for r in &rows {
            let build = r.build_ms.map_or("-".to_owned(), |b| format!("{b:.1}"));
            let mib = |bytes: usize| bytes as f64 / f64::from(1 << 20);
            let peak = r
                .peak_bytes
                .map_or("-".to_owned(), |b| format!("{:.1}", mib(b)));
            writeln!(
                out,
                "{:<15} {:>9} {:>7.3} {:>8} {:>7} {:>6} {:>6} {:>7} {:>7.1} {:>6.3} {:>4}/{:<4.2} {:>9} {:>8.1} {:>8}",
                r.heuristic,
                r.tree.fragments,
                r.growth(),
                r.tree.splits,
                r.tree.nodes,
                r.tree.leaves,
                r.tree.free_planes,
                r.tree.max_depth,
                r.tree.mean_depth,
                r.tree.balance,
                r.tree.max_coplanar,
                r.tree.mean_coplanar,
                build,
                mib(r.memory_bytes),
                peak
            )?;
        }
        if rows.len() > 1
            && let Some(b) = best(&rows)
        {
            let build = b.build.map_or("untimed".to_owned(), |r| {
                format!("{} ({} ms)", r.heuristic, r.build_ms.unwrap_or(0.0))
            });
            writeln!(
                out,
                "best: fragments {} ({}), build {}, balance {} ({:.3})",
                b.fragments.heuristic,
                b.fragments.tree.fragments,
                build,
                b.balance.heuristic,
                b.balance.tree.balance
            )?;
        }
    }
    Ok(())
}
