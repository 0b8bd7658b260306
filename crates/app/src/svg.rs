//! Minimal SVG line plots with a logarithmic x axis and stacked panels (no fonts or native
//! libraries needed): used for master curves, fits and friction curves.

use std::fmt::Write as _;

/// One line.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points; x > 0.
    pub points: Vec<(f64, f64)>,
}

/// One panel of stacked plots sharing the x axis.
#[derive(Debug, Clone)]
pub struct Panel {
    /// y-axis label.
    pub y_label: String,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Lines.
    pub series: Vec<Series>,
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
        .map(|&t| Series {
            label: format!("{t} °C"),
            points: items.iter().filter(|i| temperature(i) == t).map(&xy).collect(),
        })
        .collect()
}

const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
];
const W: f64 = 900.0;
const PANEL_H: f64 = 300.0;
const LEFT: f64 = 80.0;
const RIGHT: f64 = 160.0;
const TOP: f64 = 40.0;
const GAP: f64 = 60.0;

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi - lo < 1e-12 * hi.abs().max(1e-300) {
        (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0))
    } else {
        (lo, hi)
    }
}

/// Grid lines and labels at the decades of the log10 range `(x0, x1)` of a panel at `top`,
/// `pw` wide (at most about 12 labels).
fn x_ticks(s: &mut String, top: f64, (x0, x1): (f64, f64), pw: f64) {
    let step = ((x1 - x0) / 12.0).ceil().max(1.0) as i32;
    let mut d = x0.ceil() as i32;
    while (d as f64) <= x1 {
        let x = LEFT + (d as f64 - x0) / (x1 - x0) * pw;
        let _ = writeln!(
            s,
            r##"<line x1="{x}" y1="{top}" x2="{x}" y2="{}" stroke="#ddd"/>"##,
            top + PANEL_H
        );
        let _ = writeln!(
            s,
            r#"<text x="{x}" y="{}" text-anchor="middle">1e{d}</text>"#,
            top + PANEL_H + 15.0
        );
        d += step;
    }
}

/// Five grid lines and labels over the y range `(y0, y1)` (log10 values when `log_y`).
fn y_ticks(s: &mut String, top: f64, (y0, y1): (f64, f64), log_y: bool, pw: f64) {
    for k in 0..=4 {
        let v = y0 + (y1 - y0) * k as f64 / 4.0;
        let y = top + PANEL_H - PANEL_H * k as f64 / 4.0;
        let text = if log_y {
            format!("{:.3e}", 10f64.powf(v))
        } else {
            format!("{v:.4}")
        };
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{y}" x2="{}" y2="{y}" stroke="#eee"/><text x="{}" y="{}" text-anchor="end">{text}</text>"##,
            LEFT + pw,
            LEFT - 4.0,
            y + 4.0
        );
    }
}

/// Stacked panels over a logarithmic x axis, with vertical markers `(x, label)`.
pub fn log_x_plot(title: &str, x_label: &str, panels: &[Panel], markers: &[(f64, String)]) -> String {
    let height = TOP + panels.len() as f64 * (PANEL_H + GAP) + 20.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="100%" height="100%" fill="white"/><text x="{}" y="22" font-size="15" text-anchor="middle">{title}</text>"#,
        W / 2.0
    );
    let all_x = panels
        .iter()
        .flat_map(|p| p.series.iter().flat_map(|l| l.points.iter().map(|q| q.0.log10())));
    let (x0, x1) = bounds(all_x);
    let pw = W - LEFT - RIGHT;
    let sx = |x: f64| LEFT + (x.log10() - x0) / (x1 - x0) * pw;
    for (pi, panel) in panels.iter().enumerate() {
        let top = TOP + pi as f64 * (PANEL_H + GAP);
        let ty = |y: f64| if panel.log_y { y.max(1e-300).log10() } else { y };
        let (y0, y1) = bounds(panel.series.iter().flat_map(|l| l.points.iter().map(|q| ty(q.1))));
        let sy = |y: f64| top + PANEL_H - (ty(y) - y0) / (y1 - y0) * PANEL_H;
        let _ = writeln!(
            s,
            r#"<rect x="{LEFT}" y="{top}" width="{pw}" height="{PANEL_H}" fill="none" stroke="black"/>"#
        );
        x_ticks(&mut s, top, (x0, x1), pw);
        y_ticks(&mut s, top, (y0, y1), panel.log_y, pw);
        let _ = writeln!(
            s,
            r#"<text transform="translate(16,{}) rotate(-90)" text-anchor="middle">{}</text>"#,
            top + PANEL_H / 2.0,
            panel.y_label
        );
        for (mi, (mx, label)) in markers.iter().enumerate() {
            if mx.log10() >= x0 && mx.log10() <= x1 {
                let x = sx(*mx);
                let _ = writeln!(
                    s,
                    r##"<line x1="{x}" y1="{top}" x2="{x}" y2="{}" stroke="#555" stroke-dasharray="5,4"/><text x="{}" y="{}" fill="#555">{label}</text>"##,
                    top + PANEL_H,
                    x + 3.0,
                    top + 12.0 + 14.0 * mi as f64
                );
            }
        }
        for (li, line) in panel.series.iter().enumerate() {
            let color = COLORS[li % COLORS.len()];
            let pts: Vec<String> = line
                .points
                .iter()
                .filter(|q| q.0 > 0.0 && q.1.is_finite() && (!panel.log_y || q.1 > 0.0))
                .map(|q| format!("{:.2},{:.2}", sx(q.0), sy(q.1)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline fill="none" stroke="{color}" stroke-width="1.6" points="{}"/>"#,
                pts.join(" ")
            );
            let ly = top + 16.0 + 16.0 * li as f64;
            let _ = writeln!(
                s,
                r#"<line x1="{}" y1="{ly}" x2="{}" y2="{ly}" stroke="{color}" stroke-width="2"/><text x="{}" y="{}">{}</text>"#,
                LEFT + pw + 10.0,
                LEFT + pw + 30.0,
                LEFT + pw + 35.0,
                ly + 4.0,
                line.label
            );
        }
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{x_label}</text>"#,
        LEFT + pw / 2.0,
        height - 8.0
    );
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plot_is_well_formed() {
        let p = Panel {
            y_label: "E'".into(),
            log_y: true,
            series: vec![Series {
                label: "25 °C".into(),
                points: vec![(1.0, 10.0), (100.0, 20.0)],
            }],
        };
        let svg = log_x_plot("t", "f (Hz)", &[p], &[(10.0, "10 Hz".into())]);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("polyline") && svg.contains("10 Hz") && svg.contains("25 °C"));
    }
}
