//! Every plot hysfric writes, on one plotting crate (`plotters`, SVG backend, no system
//! fonts needed): stacked panels sharing the x axis, linear or decade (log) axes, lines,
//! dashed lines and points, labelled vertical markers and shaded x ranges, one legend per
//! panel. Master curves, fits, spectral µ(v), the run plots ([`run`]) and the sweep's µ(T)
//! ([`sweep`]) are all [`Figure`]s.
//!
//! A log axis is drawn as a linear axis of `log10` values with `1e{k}` tick labels, so that
//! every panel has one coordinate type.

use plotters::coord::Shift;
use plotters::prelude::*;

pub mod run;
pub mod sweep;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// A solid line.
    #[default]
    Line,
    /// A dashed line (references, closed forms).
    Dashed,
    /// Points (measurements, another study's values).
    Points,
}

/// One series.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points (x > 0 and y > 0 on log axes; others are left out).
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: Style,
    /// Colour index in the palette (default: the series' place in its panel), so that a
    /// line and its reference points can share a colour.
    pub color: Option<usize>,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Line,
            color: None,
        }
    }

    /// This series in palette colour `k`.
    pub fn with_color(mut self, k: usize) -> Self {
        self.color = Some(k);
        self
    }

    /// A dashed line.
    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            style: Style::Dashed,
            ..Self::line(label, points)
        }
    }

    /// Points.
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            style: Style::Points,
            ..Self::line(label, points)
        }
    }
}

/// One panel of stacked plots sharing the x axis.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// y-axis label with its unit.
    pub y_label: String,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// The series.
    pub series: Vec<Series>,
    /// Shaded x ranges with a label (e.g. the steady window).
    pub spans: Vec<(f64, f64, String)>,
    /// The y range (plotted values; default: the data's with a margin), e.g. with headroom
    /// for the legend.
    pub y_range: Option<(f64, f64)>,
}

/// A figure: a title, the shared x axis and its panels.
#[derive(Debug, Clone, Default)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// x-axis label with its unit.
    pub x_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Vertical markers across every panel, with labels.
    pub markers: Vec<(f64, String)>,
    /// Where the legends go.
    pub legend: LegendAt,
}

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendAt {
    /// Top right.
    #[default]
    UpperRight,
    /// Top centre.
    UpperMiddle,
    /// Bottom right.
    LowerRight,
}

/// One series per temperature: the items at temperature `t` (by `temperature`) as `(x, y)`.
pub fn per_temperature<T>(
    temps: &[f64],
    items: &[T],
    temperature: impl Fn(&T) -> f64,
    xy: impl Fn(&T) -> (f64, f64),
) -> Vec<Series> {
    temps
        .iter()
        .map(|&t| {
            Series::line(
                format!("{t} °C"),
                items.iter().filter(|i| temperature(i) == t).map(&xy).collect(),
            )
        })
        .collect()
}

/// The master-curve style plot: log x, stacked panels, vertical markers.
pub fn log_x_plot(title: &str, x_label: &str, panels: &[Panel], markers: &[(f64, String)]) -> String {
    render(&Figure {
        title: title.into(),
        x_label: x_label.into(),
        log_x: true,
        panels: panels.to_vec(),
        markers: markers.to_vec(),
        legend: LegendAt::UpperRight,
    })
}

const COLORS: [RGBColor; 8] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x17, 0xbe, 0xcf),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
];
const WIDTH: u32 = 900;
const PANEL_HEIGHT: u32 = 320;
const TITLE_HEIGHT: u32 = 40;

/// The SVG text of `figure`. A figure that cannot be drawn (no finite point) gives an SVG
/// that says so, and a warning: a plot never stops a run.
pub fn render(figure: &Figure) -> String {
    let height = TITLE_HEIGHT + PANEL_HEIGHT * figure.panels.len().max(1) as u32;
    let mut text = String::new();
    let drawn = {
        let root = SVGBackend::with_string(&mut text, (WIDTH, height)).into_drawing_area();
        draw(&root, figure).and_then(|()| root.present().map_err(|e| e.to_string()))
    };
    match drawn {
        Ok(()) => text,
        Err(e) => {
            tracing::warn!("plot '{}' not drawn: {e}", figure.title);
            format!(
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"60\"><text x=\"10\" y=\"30\">{}: \
                 not drawn ({})</text></svg>\n",
                postproc::vtk::escape(&figure.title),
                postproc::vtk::escape(&e)
            )
        }
    }
}

/// The plotted coordinate of `v` on a linear or log axis (`None`: not drawable).
fn axis_value(v: f64, log: bool) -> Option<f64> {
    let a = if log { (v > 0.0).then(|| v.log10())? } else { v };
    a.is_finite().then_some(a)
}

/// The range of `values` with a margin; a single value gets a unit-wide range.
fn range(values: impl Iterator<Item = f64>, margin: f64) -> Option<(f64, f64)> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return None;
    }
    let pad = if hi - lo > 1e-12 * hi.abs().max(1e-300) {
        margin * (hi - lo)
    } else {
        0.5 * hi.abs().max(1e-12)
    };
    Some((lo - pad, hi + pad))
}

fn tick_label(v: f64, log: bool) -> String {
    if log {
        // Decades only: the grid lines between them stay unlabelled.
        let k = v.round();
        if (v - k).abs() < 1e-6 {
            format!("1e{}", k as i64)
        } else {
            String::new()
        }
    } else if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".into()
        } else {
            s.to_string()
        }
    }
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, figure: &Figure) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let root = root.titled(&figure.title, ("sans-serif", 18)).map_err(e)?;
    let xs = figure
        .panels
        .iter()
        .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0)))
        .chain(figure.markers.iter().map(|m| m.0))
        .filter_map(|x| axis_value(x, figure.log_x));
    let (x0, x1) = range(xs, 0.02).ok_or("no finite point to plot")?;
    let areas = root.split_evenly((figure.panels.len().max(1), 1));
    for (k, (panel, area)) in figure.panels.iter().zip(&areas).enumerate() {
        let ys = panel
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|q| axis_value(q.0, figure.log_x).is_some())
            .filter_map(|q| axis_value(q.1, panel.log_y));
        let (y0, y1) = panel.y_range.or_else(|| range(ys, 0.05)).unwrap_or((0.0, 1.0));
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .margin_right(30)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        let (log_x, log_y) = (figure.log_x, panel.log_y);
        chart
            .configure_mesh()
            .x_desc(if k + 1 == figure.panels.len() {
                figure.x_label.as_str()
            } else {
                ""
            })
            .y_desc(panel.y_label.as_str())
            .x_label_formatter(&|v| tick_label(*v, log_x))
            .y_label_formatter(&|v| tick_label(*v, log_y))
            .light_line_style(RGBColor(0xee, 0xee, 0xee))
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(e)?;
        for (a, b, label) in &panel.spans {
            let (Some(a), Some(b)) = (axis_value(*a, log_x), axis_value(*b, log_x)) else {
                continue;
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(a, y0), (b, y1)],
                    RGBColor(0x1f, 0x77, 0xb4).mix(0.08).filled(),
                )))
                .map_err(e)?
                .label(label.as_str())
                .legend(|(x, y)| {
                    Rectangle::new(
                        [(x, y - 5), (x + 20, y + 5)],
                        RGBColor(0x1f, 0x77, 0xb4).mix(0.2).filled(),
                    )
                });
        }
        for (m, (x, label)) in figure.markers.iter().enumerate() {
            let Some(x) = axis_value(*x, log_x) else { continue };
            // Neighbouring markers' labels alternate in height so that they do not overlap.
            let label_y = y1 - (m % 2) as f64 * 0.06 * (y1 - y0);
            chart
                .draw_series(LineSeries::new([(x, y0), (x, y1)], BLACK.mix(0.4)))
                .map_err(e)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    label.clone(),
                    (x, label_y),
                    ("sans-serif", 11).into_font().color(&BLACK.mix(0.7)),
                )))
                .map_err(e)?;
        }
        for (i, s) in panel.series.iter().enumerate() {
            let color = COLORS[s.color.unwrap_or(i) % COLORS.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter_map(|&(x, y)| Some((axis_value(x, log_x)?, axis_value(y, log_y)?)))
                .collect();
            let anno = match s.style {
                Style::Line => chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                    .map_err(e)?,
                Style::Dashed => chart
                    .draw_series(DashedLineSeries::new(pts, 6, 4, color.stroke_width(2)))
                    .map_err(e)?,
                Style::Points => chart
                    .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, color.filled())))
                    .map_err(e)?,
            };
            if !s.label.is_empty() {
                // A dot for points, a line for lines (one element type for both).
                let points = s.style == Style::Points;
                anno.label(s.label.as_str()).legend(move |(x, y)| {
                    let line = if points { vec![] } else { vec![(0, 0), (20, 0)] };
                    EmptyElement::at((x, y))
                        + Circle::new((10, 0), if points { 4 } else { 0 }, color.filled())
                        + PathElement::new(line, color.stroke_width(2))
                });
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(match figure.legend {
                LegendAt::UpperRight => SeriesLabelPosition::UpperRight,
                LegendAt::UpperMiddle => SeriesLabelPosition::UpperMiddle,
                LegendAt::LowerRight => SeriesLabelPosition::LowerRight,
            })
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_has_its_title_axes_series_and_markers() {
        let svg = log_x_plot(
            "master curve",
            "frequency (Hz)",
            &[Panel {
                y_label: "E' (MPa)".into(),
                log_y: true,
                series: vec![Series::line("25 °C", vec![(1.0, 10.0), (100.0, 20.0)])],
                spans: vec![],
                y_range: None,
            }],
            &[(10.0, "10 Hz".into())],
        );
        for text in [
            "master curve",
            "frequency (Hz)",
            "E&apos; (MPa)",
            "25 °C",
            "10 Hz",
            "1e1",
            "<polyline",
        ] {
            assert!(
                svg.contains(text) || svg.contains(&text.replace("&apos;", "'")),
                "{text} missing"
            );
        }
    }

    #[test]
    fn a_figure_without_points_says_so() {
        let svg = render(&Figure {
            title: "empty".into(),
            panels: vec![Panel::default()],
            ..Figure::default()
        });
        assert!(svg.contains("not drawn"));
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(3.0, true), "1e3");
        assert_eq!(tick_label(0.25, false), "0.25");
        assert_eq!(tick_label(2e-5, false), "2.0e-5");
    }
}
