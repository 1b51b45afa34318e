//! Charts as SVG and PNG (plotters), with their data as CSV beside them.
//!
//! A [`Chart`] is a few named series of points on linear or logarithmic axes. Log axes
//! plot `log10` of the values on a linear axis and label the ticks with the values, so
//! both kinds go through one drawing path. [`write_figures`] draws the charts of
//! `bspaint chart` from the experiments' [`Measurements`](super::experiment::Measurements).

mod figures;

pub use figures::write_figures;

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::output::{OutputError, write_atomically};

/// The font charts are lettered in (Liberation Sans, SIL Open Font License; see
/// `data/fonts/`), embedded so that charts need no system fonts.
const FONT: &[u8] = include_bytes!("../../../data/fonts/LiberationSans-Regular.ttf");

/// One point, optionally labelled on the chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Horizontal value.
    pub x: f64,
    /// Vertical value.
    pub y: f64,
    /// Text drawn next to the point.
    pub label: Option<String>,
}

impl Point {
    /// A point without a label.
    #[must_use]
    pub fn new(x: f64, y: f64) -> Self {
        Self { x, y, label: None }
    }

    /// A point with a label.
    #[must_use]
    pub fn labelled(x: f64, y: f64, label: impl Into<String>) -> Self {
        Self {
            x,
            y,
            label: Some(label.into()),
        }
    }
}

/// A named set of points, drawn as markers, optionally joined by a line.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend entry.
    pub name: String,
    /// The points, in the order a joining line visits them.
    pub points: Vec<Point>,
    /// Join the points with a line.
    pub join: bool,
    /// Draw larger and in a strong colour (e.g. a Pareto front).
    pub emphasis: bool,
}

impl Series {
    /// Markers only.
    #[must_use]
    pub fn points(name: impl Into<String>, points: Vec<Point>) -> Self {
        Self {
            name: name.into(),
            points,
            join: false,
            emphasis: false,
        }
    }

    /// Markers joined by a line.
    #[must_use]
    pub fn line(name: impl Into<String>, points: Vec<Point>) -> Self {
        Self {
            join: true,
            ..Self::points(name, points)
        }
    }
}

/// A chart: title, axes and series.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// The caption.
    pub title: String,
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// The data.
    pub series: Vec<Series>,
    /// Lines of text drawn under the title (e.g. fitted slopes).
    pub notes: Vec<String>,
}

/// One axis of a chart: its name and scale.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The name written along it.
    pub label: String,
    /// Logarithmic (ticks labelled with the values, spaced by their logarithms).
    pub log: bool,
}

impl Axis {
    /// A linear axis.
    #[must_use]
    pub fn linear(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            log: false,
        }
    }

    /// A logarithmic axis.
    #[must_use]
    pub fn log(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            log: true,
        }
    }
}

impl Chart {
    /// A chart of `series` on the two axes, without notes.
    #[must_use]
    pub fn new(title: impl Into<String>, x: Axis, y: Axis, series: Vec<Series>) -> Self {
        Self {
            title: title.into(),
            x,
            y,
            series,
            notes: Vec::new(),
        }
    }

    /// The chart with these lines of text under its title.
    #[must_use]
    pub fn with_notes(mut self, notes: Vec<String>) -> Self {
        self.notes = notes;
        self
    }
}

/// A chart could not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum ChartError {
    /// Plotters failed.
    #[error("drawing {0}: {1}")]
    Draw(String, String),
    /// The file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

const SIZE: (u32, u32) = (1000, 640);

/// Series colours: matplotlib's ten, then six darker ones, so that a chart of every
/// heuristic (thirteen) repeats none.
const COLOURS: [RGBColor; 16] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(57, 59, 121),
    RGBColor(99, 121, 57),
    RGBColor(140, 109, 49),
    RGBColor(132, 60, 57),
    RGBColor(123, 65, 115),
    RGBColor(0, 110, 110),
];

impl Chart {
    /// Writes the chart as `<stem>.svg` and `<stem>.png` in `dir`.
    pub fn write(&self, dir: &Path, stem: &str) -> Result<(), ChartError> {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
        let svg_path = dir.join(format!("{stem}.svg"));
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
            self.draw(&root)
                .map_err(|e| ChartError::Draw(svg_path.display().to_string(), e))?;
        }
        write_atomically(&svg_path, svg.as_bytes())?;
        let png_path = dir.join(format!("{stem}.png"));
        let mut rgb = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
            self.draw(&root)
                .map_err(|e| ChartError::Draw(png_path.display().to_string(), e))?;
        }
        let image = image::RgbImage::from_raw(SIZE.0, SIZE.1, rgb)
            .ok_or_else(|| ChartError::Draw(png_path.display().to_string(), "bad buffer".into()))?;
        let mut png = Vec::new();
        image::DynamicImage::ImageRgb8(image)
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .map_err(|e| ChartError::Draw(png_path.display().to_string(), e.to_string()))?;
        write_atomically(&png_path, &png)?;
        Ok(())
    }

    fn axis(value: f64, log: bool) -> f64 {
        if log {
            value.max(f64::MIN_POSITIVE).log10()
        } else {
            value
        }
    }

    /// The plotted range of one axis, padded by 6%.
    fn range(&self, log: bool, pick: impl Fn(&Point) -> f64) -> std::ops::Range<f64> {
        let values = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .map(|p| Self::axis(pick(p), log))
            .filter(|v| v.is_finite());
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if !lo.is_finite() {
            return 0.0..1.0;
        }
        if !log && hi - lo <= 1e-12 * hi.abs().max(1.0) {
            // One value only (every method exact, say): a unit span around it, so that the
            // ticks read as plain numbers and not as rounding noise.
            return if lo >= 0.0 {
                (lo - 1.0).max(0.0)..hi + 1.0
            } else {
                lo - 1.0..hi + 1.0
            };
        }
        let pad = ((hi - lo) * 0.06).max(if log { 0.1 } else { hi.abs().max(1e-9) * 0.05 });
        let lo = if !log && lo >= 0.0 {
            (lo - pad).max(0.0)
        } else {
            lo - pad
        };
        lo..hi + pad
    }

    /// The corner of the plot with the fewest points near it, for the legend.
    fn emptiest_corner(
        &self,
        x_range: &std::ops::Range<f64>,
        y_range: &std::ops::Range<f64>,
    ) -> SeriesLabelPosition {
        // Where each point sits, as fractions of the axes (0 left or bottom, 1 right or top).
        let spots: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .map(|p| {
                let x = Self::axis(p.x, self.x.log);
                let y = Self::axis(p.y, self.y.log);
                (
                    (x - x_range.start) / (x_range.end - x_range.start),
                    (y - y_range.start) / (y_range.end - y_range.start),
                )
            })
            .collect();
        // A legend takes about a third of the width and a third of the height.
        let corners = [
            (SeriesLabelPosition::UpperRight, 0.62..=1.0, 0.6..=1.0),
            (SeriesLabelPosition::UpperLeft, 0.0..=0.38, 0.6..=1.0),
            (SeriesLabelPosition::LowerRight, 0.62..=1.0, 0.0..=0.4),
            (SeriesLabelPosition::LowerLeft, 0.0..=0.38, 0.0..=0.4),
        ];
        corners
            .into_iter()
            .min_by_key(|(_, xs, ys)| {
                spots
                    .iter()
                    .filter(|(x, y)| xs.contains(x) && ys.contains(y))
                    .count()
            })
            .map_or(SeriesLabelPosition::UpperRight, |(corner, _, _)| corner)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: &dyn std::fmt::Display| e.to_string();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        // A header band for the title and the notes, the chart below it.
        let header = 48 + 18 * self.notes.len() as u32;
        let (head, body) = root.split_vertically(header);
        head.draw(&Text::new(
            self.title.as_str(),
            (20, 14),
            ("sans-serif", 24).into_font(),
        ))
        .map_err(|e| err(&e))?;
        for (i, note) in self.notes.iter().enumerate() {
            let at = (22, 44 + 18 * i as i32);
            head.draw(&Text::new(
                note.as_str(),
                at,
                ("sans-serif", 14).into_font().color(&BLACK.mix(0.7)),
            ))
            .map_err(|e| err(&e))?;
        }
        let (x_range, y_range) = (
            self.range(self.x.log, |p| p.x),
            self.range(self.y.log, |p| p.y),
        );
        let legend = self.emptiest_corner(&x_range, &y_range);
        let (x_span, y_span) = (x_range.end - x_range.start, y_range.end - y_range.start);
        let mut chart = ChartBuilder::on(&body)
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(x_range, y_range)
            .map_err(|e| err(&e))?;
        let label = |log: bool| move |v: &f64| tick_label(*v, log);
        let (x_fmt, y_fmt) = (label(self.x.log), label(self.y.log));
        chart
            .configure_mesh()
            .x_desc(&self.x.label)
            .y_desc(&self.y.label)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|e| err(&e))?;
        // Point labels are skipped where they would overprint one already placed (in
        // fractions of the axes); the CSV beside the chart has every point.
        let mut placed: Vec<(f64, f64)> = Vec::new();
        for (i, series) in self.series.iter().enumerate() {
            let colour = if series.emphasis {
                BLACK
            } else {
                COLOURS[i % COLOURS.len()]
            };
            let size = if series.emphasis { 6 } else { 4 };
            let points: Vec<(f64, f64, Option<String>)> = series
                .points
                .iter()
                .map(|p| {
                    (
                        Self::axis(p.x, self.x.log),
                        Self::axis(p.y, self.y.log),
                        p.label.clone(),
                    )
                })
                .filter(|(x, y, _)| x.is_finite() && y.is_finite())
                .map(|(x, y, label)| {
                    let spot = (x / x_span, y / y_span);
                    let free = !placed
                        .iter()
                        .any(|(a, b)| (a - spot.0).abs() < 0.09 && (b - spot.1).abs() < 0.035);
                    let label = label.filter(|_| free);
                    if label.is_some() {
                        placed.push(spot);
                    }
                    (x, y, label)
                })
                .collect();
            if series.join {
                let line = LineSeries::new(
                    points.iter().map(|(x, y, _)| (*x, *y)),
                    colour.stroke_width(2),
                );
                chart.draw_series(line).map_err(|e| err(&e))?;
            }
            let marks = points.iter().map(|(x, y, label)| {
                let text = Text::new(
                    label.clone().unwrap_or_default(),
                    (6, -14),
                    ("sans-serif", 12).into_font(),
                );
                EmptyElement::at((*x, *y)) + Circle::new((0, 0), size, colour.filled()) + text
            });
            chart
                .draw_series(marks)
                .map_err(|e| err(&e))?
                .label(&series.name)
                .legend(move |(x, y)| Circle::new((x + 8, y), 5, colour.filled()));
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .position(legend)
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))
    }
}

/// A tick's text: the value, or `10^v` (to two significant digits) on a log axis.
fn tick_label(v: f64, log: bool) -> String {
    let value = if log { two_digits(10f64.powf(v)) } else { v };
    let a = value.abs();
    if a == 0.0 {
        "0".to_owned()
    } else if !(1e-3..1e6).contains(&a) {
        format!("{value:.0e}")
    } else if a >= 100.0 || (log && a >= 10.0) {
        format!("{value:.0}")
    } else if a >= 1.0 {
        format!("{value:.1}")
    } else {
        format!("{value:.3}")
    }
}

/// `v` rounded to two significant digits.
fn two_digits(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(1 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}
