//! The charts of `bspaint chart`, each from one kind of measurement, with its data as CSV.

use std::path::Path;

use super::{Axis, Chart, ChartError, Point, Series};
use crate::lab::experiment::{
    BuildRun, Measurements, MethodRun, MovingRun, Plan, ScalingRun, ToleranceRun, log_log_slope,
    pareto_front,
};
use crate::lab::frames::{AaRun, DepthRun};
use crate::lab::method::Method;
use crate::lab::optimal::GapRow;
use crate::lab::table;
use crate::output::write_atomically;

/// Draws every chart of the measurements into `dir` (SVG and PNG, and a CSV of each kind
/// of row) and returns the names of the files written, in order.
pub fn write_figures(
    dir: &Path,
    plan: &Plan,
    measured: &Measurements,
) -> Result<Vec<String>, ChartError> {
    let mut written = Vec::new();
    written.extend(build_chart(dir, &measured.builds)?);
    written.extend(method_charts(dir, plan, &measured.methods)?);
    written.extend(scaling_charts(dir, &measured.scaling)?);
    written.extend(tolerance_charts(dir, &measured.tolerance)?);
    written.extend(translucent_charts(dir, plan, &measured.translucent)?);
    written.extend(depth_chart(dir, &measured.depth)?);
    written.extend(antialias_chart(dir, &measured.antialias)?);
    written.extend(moving_chart(dir, &measured.moving)?);
    written.extend(gap_chart(dir, &measured.gaps)?);
    Ok(written)
}

/// Writes the rows as `<stem>.csv` in `dir`; returns the file's name.
fn write_table<T: serde::Serialize>(
    dir: &Path,
    stem: &str,
    rows: &[T],
) -> Result<String, ChartError> {
    let name = format!("{stem}.csv");
    let path = dir.join(&name);
    let mut bytes = Vec::new();
    table::write_csv(rows, &mut bytes)
        .map_err(|e| ChartError::Draw(path.display().to_string(), e.to_string()))?;
    write_atomically(&path, &bytes)?;
    Ok(name)
}

/// Writes the chart as `<stem>.svg` and `<stem>.png`; returns their names.
fn write_chart(dir: &Path, stem: &str, chart: &Chart) -> Result<[String; 2], ChartError> {
    chart.write(dir, stem)?;
    Ok([format!("{stem}.svg"), format!("{stem}.png")])
}

/// Writes a chart of one kind of rows with its data beside it, all as `<stem>.svg`,
/// `<stem>.png` and `<stem>.csv`; returns their names.
fn write_chart_and_table<T: serde::Serialize>(
    dir: &Path,
    stem: &str,
    chart: &Chart,
    rows: &[T],
) -> Result<Vec<String>, ChartError> {
    let mut written = write_chart(dir, stem, chart)?.to_vec();
    written.push(write_table(dir, stem, rows)?);
    Ok(written)
}

/// A line through the points, its fitted log-log slope noted as `name: slope S`.
fn sloped_line(name: String, points: &[(f64, f64)], notes: &mut Vec<String>) -> Series {
    if let Some(slope) = log_log_slope(points) {
        notes.push(format!("{name}: slope {slope:.2}"));
    }
    Series::line(
        name,
        points.iter().map(|&(x, y)| Point::new(x, y)).collect(),
    )
}

/// The distinct values of `key` over the rows, in the order they first appear.
fn distinct<T, K: PartialEq>(rows: &[T], key: impl Fn(&T) -> K) -> Vec<K> {
    let mut out: Vec<K> = Vec::new();
    for row in rows {
        let k = key(row);
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

/// Build time against fragments per heuristic, the Pareto front marked.
fn build_chart(dir: &Path, runs: &[BuildRun]) -> Result<Vec<String>, ChartError> {
    let mut series = Vec::new();
    for scene in distinct(runs, |r| r.scene.clone()) {
        let mine: Vec<BuildRun> = runs.iter().filter(|r| r.scene == scene).cloned().collect();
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
    let x = Axis::log("build time (ms, log)");
    let title = "Build time against fragments, per splitter heuristic";
    let chart = Chart::new(title, x, Axis::log("fragments (log)"), series).with_notes(vec![
        "lower left is better; the black line joins the heuristics no other beats on both".into(),
    ]);
    write_chart_and_table(dir, "build_vs_fragments", &chart, runs)
}

/// Frame time against interior mismatch per method, one chart per scene.
fn method_charts(dir: &Path, plan: &Plan, runs: &[MethodRun]) -> Result<Vec<String>, ChartError> {
    const FAMILIES: [&str; 3] = ["BSP painter", "depth sorts (no splitting)", "references"];
    let family = |m: &Method| match m {
        Method::Bsp(_) | Method::Moving(_) => FAMILIES[0],
        Method::DepthSort(_) | Method::Newell | Method::CentrePlacement(_) => FAMILIES[1],
        Method::ZBuffer(_) | Method::ABuffer | Method::SupersampledZBuffer(_) => FAMILIES[2],
    };
    let mut written = Vec::new();
    for scene in distinct(runs, |r| r.scene.clone()) {
        let mine: Vec<&MethodRun> = runs.iter().filter(|r| r.scene == scene).collect();
        let series = FAMILIES
            .iter()
            .map(|&name| {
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
                Series::points(name, points)
            })
            .collect();
        let (w, h) = plan.size;
        let x = Axis::linear(format!("median frame time, {w}x{h}, no anti-aliasing (ms)"));
        let y = Axis::linear("mean interior mismatch (% of interior pixels)");
        let note = format!(
            "{} views; reference: z-buffer with 64-bit depth; 0 % means every interior pixel shows the right face",
            plan.views
        );
        let title = format!("{scene}: frame time against accuracy");
        let chart = Chart::new(title, x, y, series).with_notes(vec![note]);
        let stem = format!("frame_vs_mismatch_{}", file_safe(&scene));
        written.extend(write_chart(dir, &stem, &chart)?);
    }
    written.push(write_table(dir, "frame_vs_mismatch", runs)?);
    Ok(written)
}

/// For translucent scenes: frame time against colour error per method, one chart per
/// scene (the z-buffer, which keeps one surface a pixel, and the sorts against the BSP
/// painter, all checked by colour against the A-buffer).
fn translucent_charts(
    dir: &Path,
    plan: &Plan,
    runs: &[MethodRun],
) -> Result<Vec<String>, ChartError> {
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    let mut written = Vec::new();
    for scene in distinct(runs, |r| r.scene.clone()) {
        let points = runs
            .iter()
            .filter(|r| r.scene == scene && r.method != Method::ABuffer)
            .map(|r| {
                let label = format!("{} (max {})", r.method, r.max_error.unwrap_or(0));
                Point::labelled(r.frame_ms, r.interior_mismatch * 100.0, label)
            })
            .collect();
        let (w, h) = plan.size;
        let x = Axis::linear(format!("median frame time, {w}x{h}, no anti-aliasing (ms)"));
        let y = Axis::linear("interior pixels more than 3/255 off the A-buffer (%)");
        let note = format!(
            "{} views, unlit; labels give the largest channel error (1/255 steps); 0 % means every interior pixel right",
            plan.views
        );
        let title = format!("{scene} (translucent): frame time against colour error");
        let chart =
            Chart::new(title, x, y, vec![Series::points("methods", points)]).with_notes(vec![note]);
        let stem = format!("frame_vs_colour_{}", file_safe(&scene));
        written.extend(write_chart(dir, &stem, &chart)?);
    }
    written.push(write_table(dir, "frame_vs_colour", runs)?);
    Ok(written)
}

/// Build time, fragments and memory against polygon count, log-log, with fitted slopes.
fn scaling_charts(dir: &Path, runs: &[ScalingRun]) -> Result<Vec<String>, ChartError> {
    let keys = distinct(runs, |r| (r.family.clone(), r.heuristic));
    let mut written = Vec::new();
    type Pick = fn(&ScalingRun) -> f64;
    let figures: [(&str, &str, Pick); 3] = [
        ("scaling_build", "build time (ms)", |r| r.build_ms),
        ("scaling_fragments", "fragments", |r| r.fragments as f64),
        ("scaling_tree_memory", "tree memory (bytes)", |r| {
            r.tree_bytes as f64
        }),
    ];
    for (stem, what, pick) in figures {
        let mut series = Vec::new();
        let mut notes = Vec::new();
        for (family, heuristic) in &keys {
            let points: Vec<(f64, f64)> = runs
                .iter()
                .filter(|r| r.family == *family && r.heuristic == *heuristic)
                .map(|r| (r.polygons as f64, pick(r)))
                .filter(|&(_, y)| y > 0.0)
                .collect();
            let name = format!("{family}, {heuristic}");
            series.push(sloped_line(name, &points, &mut notes));
        }
        let title = format!("Scaling: {what} against polygons (log-log)");
        let chart = Chart::new(title, Axis::log("input polygons"), Axis::log(what), series)
            .with_notes(notes);
        written.extend(write_chart(dir, stem, &chart)?);
    }
    written.push(write_table(dir, "scaling", runs)?);
    Ok(written)
}

/// Frame time against depth complexity, one line per drawing order, log-log with fitted
/// slopes.
fn depth_chart(dir: &Path, runs: &[DepthRun]) -> Result<Vec<String>, ChartError> {
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    let mut series = Vec::new();
    let mut notes = Vec::new();
    for order in distinct(runs, |r| r.order.clone()) {
        let points: Vec<(f64, f64)> = runs
            .iter()
            .filter(|r| r.order == order)
            .map(|r| (r.depth_complexity, r.frame_ms))
            .collect();
        series.push(sloped_line(order, &points, &mut notes));
    }
    let scenes = distinct(runs, |r| r.scene.clone()).join(", ");
    notes.push(format!(
        "{scenes}, each from its default camera, no anti-aliasing"
    ));
    let chart = Chart::new(
        "Frame time against depth complexity (log-log)",
        Axis::log("depth complexity (surfaces per covered pixel)"),
        Axis::log("frame time (ms)"),
        series,
    )
    .with_notes(notes);
    write_chart_and_table(dir, "depth_complexity", &chart, runs)
}

/// Anti-aliasing error (99th percentile on edge pixels) against frame time, a colour per
/// scene, each point labelled with its way of anti-aliasing.
fn antialias_chart(dir: &Path, runs: &[AaRun]) -> Result<Vec<String>, ChartError> {
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    let series = distinct(runs, |r| r.scene.clone())
        .into_iter()
        .map(|scene| {
            let points = runs
                .iter()
                .filter(|r| r.scene == scene)
                .map(|r| Point::labelled(r.frame_ms, f64::from(r.p99), &r.anti_aliasing))
                .collect();
            Series::points(scene, points)
        })
        .collect();
    let notes = vec![
        "against the z-buffer with 8x8 samples a pixel, box-filtered, on edge pixels; \
         default tree, default order, each scene from its default camera"
            .to_owned(),
        "masks:N = N-sample masks, saturate = saturating coverage (both take the frame \
         front to back), tiny-skia = its anti-aliased fill back to front, none = hard edges"
            .to_owned(),
    ];
    let chart = Chart::new(
        "Anti-aliasing error against frame time",
        Axis::log("frame time (ms, log)"),
        Axis::linear("99th-percentile channel error on edge pixels (of 255)"),
        series,
    )
    .with_notes(notes);
    write_chart_and_table(dir, "antialias_error", &chart, runs)
}

/// A moving scene's update time against the number of objects, per object size, with the
/// full rebuild of the same scenes beside it.
fn moving_chart(dir: &Path, runs: &[MovingRun]) -> Result<Vec<String>, ChartError> {
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    let mut series = Vec::new();
    let mut notes = Vec::new();
    for size in distinct(runs, |r| r.object_polygons) {
        let mine: Vec<&MovingRun> = runs.iter().filter(|r| r.object_polygons == size).collect();
        let points = |pick: fn(&MovingRun) -> f64| -> Vec<(f64, f64)> {
            mine.iter().map(|r| (r.objects as f64, pick(r))).collect()
        };
        let (update, rebuild) = (points(|r| r.update_ms), points(|r| r.rebuild_ms));
        if let Some(slope) = log_log_slope(&update) {
            notes.push(format!("update, {size}-triangle objects: slope {slope:.2}"));
        }
        let line =
            |points: Vec<(f64, f64)>| points.iter().map(|&(x, y)| Point::new(x, y)).collect();
        series.push(Series::line(
            format!("update, objects of {size} triangles"),
            line(update),
        ));
        series.push(Series::line(
            format!("full rebuild, {size} triangles"),
            line(rebuild),
        ));
    }
    let heuristic = runs[0].heuristic;
    notes.push(format!(
        "swarm:N:S, trees by {heuristic}; update = objects posed and merged into the static tree"
    ));
    let chart = Chart::new(
        "Moving objects: per-frame update against a full rebuild",
        Axis::log("moving objects (log)"),
        Axis::log("milliseconds (log)"),
        series,
    )
    .with_notes(notes);
    write_chart_and_table(dir, "moving_update", &chart, runs)
}

/// Each heuristic's gap to the fewest fragments possible, scene by scene.
fn gap_chart(dir: &Path, rows: &[GapRow]) -> Result<Vec<String>, ChartError> {
    if rows.is_empty() {
        return Ok(Vec::new());
    }
    let scenes = distinct(rows, |r| r.scene.clone());
    let series = distinct(rows, |r| r.heuristic)
        .into_iter()
        .map(|heuristic| {
            let points = rows
                .iter()
                .filter(|r| r.heuristic == heuristic)
                .filter_map(|r| {
                    let x = scenes.iter().position(|s| *s == r.scene)? as f64 + 1.0;
                    Some(Point::new(x, r.gap_percent))
                })
                .collect();
            Series::points(heuristic.to_string(), points)
        })
        .collect();
    let notes = vec![
        format!("scenes 1 to {}: {}", scenes.len(), scenes.join(", ")),
        "optimum: the fewest fragments of any auto-partition, by branch and bound".into(),
    ];
    let chart = Chart::new(
        "Each heuristic's fragments above the optimum",
        Axis::linear("scene (see the notes)"),
        Axis::linear("gap to the optimum (%)"),
        series,
    )
    .with_notes(notes);
    write_chart_and_table(dir, "gap_to_optimal", &chart, rows)
}

/// The tolerance against splits and against mismatch.
fn tolerance_charts(dir: &Path, runs: &[ToleranceRun]) -> Result<Vec<String>, ChartError> {
    let scene = runs.first().map(|r| r.scene.clone()).unwrap_or_default();
    let splits = runs
        .iter()
        .map(|r| Point::labelled(r.relative, r.splits as f64, format!("{}", r.splits)))
        .collect();
    let worst = runs
        .iter()
        .map(|r| Point::new(r.relative, r.worst_interior * 100.0))
        .collect();
    let mean = runs
        .iter()
        .map(|r| Point::new(r.relative, r.interior_mismatch * 100.0))
        .collect();
    let charts = [
        (
            "tolerance_splits",
            "splits",
            "splits (fewest-splits)",
            vec![Series::line("splits", splits)],
        ),
        (
            "tolerance_mismatch",
            "accuracy",
            "interior mismatch (%)",
            vec![
                Series::line("worst view", worst),
                Series::line("mean over views", mean),
            ],
        ),
    ];
    let mut written = Vec::new();
    for (stem, against, y_label, series) in charts {
        let x = Axis::log("tolerance (fraction of the bounding-box diagonal, log)");
        let title = format!("{scene}: the tolerance against {against}");
        let chart = Chart::new(title, x, Axis::linear(y_label), series)
            .with_notes(vec!["the default is 1e-6".into()]);
        written.extend(write_chart(dir, stem, &chart)?);
    }
    written.push(write_table(dir, "tolerance", runs)?);
    Ok(written)
}

/// A scene name as a file name: anything but letters and digits becomes `_`.
fn file_safe(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lab::experiment::moving_runs;

    #[test]
    fn the_moving_chart_and_its_table_are_written() {
        let runs = moving_runs(&[1, 2, 4], &[1], 3, |_| {}).unwrap();
        assert_eq!(runs.len(), 3);
        assert!(
            runs.iter()
                .all(|r| r.object_polygons == 80 && r.update_ms > 0.0)
        );
        let dir = std::env::temp_dir().join(format!("bspaint-moving-chart-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let written = moving_chart(&dir, &runs).unwrap();
        assert_eq!(
            written,
            [
                "moving_update.svg",
                "moving_update.png",
                "moving_update.csv"
            ]
        );
        let csv = std::fs::read_to_string(dir.join("moving_update.csv")).unwrap();
        assert_eq!(csv.lines().count(), 4, "{csv}");
        assert!(csv.starts_with("scene,objects,object_polygons"), "{csv}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_gap_chart_has_a_series_per_heuristic() {
        use crate::bsp::Heuristic;
        let heuristics = [Heuristic::FewestSplits, Heuristic::Balanced];
        let rows = crate::lab::optimal::gap_rows(&heuristics, |_| {}).unwrap();
        let dir = std::env::temp_dir().join(format!("bspaint-gap-chart-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let written = gap_chart(&dir, &rows).unwrap();
        assert_eq!(
            written,
            [
                "gap_to_optimal.svg",
                "gap_to_optimal.png",
                "gap_to_optimal.csv"
            ]
        );
        let csv = std::fs::read_to_string(dir.join("gap_to_optimal.csv")).unwrap();
        assert_eq!(csv.lines().count(), rows.len() + 1);
        let svg = std::fs::read_to_string(dir.join("gap_to_optimal.svg")).unwrap();
        assert!(svg.contains("fewest-splits") && svg.contains("balanced"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
