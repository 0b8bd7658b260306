//! A sweep's µ against temperature (`mu_temperature.svg`): one line per scene family (the
//! task name without its temperature, e.g. `A_joint40` from `A_25C_joint40`), with the
//! reference study's Table 3 values beside as points where a family is one of its cells,
//! like the study's Figure 12.

use std::collections::BTreeMap;

use super::{Figure, Panel, Series};

/// One finished task of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Task name.
    pub name: String,
    /// Temperature, °C.
    pub temperature_c: f64,
    /// µ_force (or the spectral µ).
    pub mu: f64,
}

/// Pálfi et al. (2012), Table 3 (EPDM v2, 40 terms, µ_interface = 0, Marc): µ_Force at −50,
/// 25 and 150 °C for A, B and A+B; hysfric's `storage40` stands in for their fit to E' and
/// `joint40` for their fit to tan δ.
pub const STUDY_TABLE_3: [(&str, [f64; 3]); 6] = [
    ("A_storage40", [0.025, 0.044, 0.038]),
    ("B_storage40", [0.028, 0.062, 0.059]),
    ("AB_storage40", [0.028, 0.092, 0.075]),
    ("A_joint40", [0.028, 0.054, 0.046]),
    ("B_joint40", [0.026, 0.071, 0.085]),
    ("AB_joint40", [0.030, 0.119, 0.111]),
];
const STUDY_TEMPERATURES: [f64; 3] = [-50.0, 25.0, 150.0];

/// The family of a task name: the name without a `_<T>C` token (`m` for minus), e.g.
/// `AB_m50C_joint40` → `AB_joint40`; a name without one is its own family.
pub fn family(name: &str) -> String {
    let is_temperature = |t: &str| {
        let t = t.strip_prefix('m').unwrap_or(t);
        t.len() > 1 && t.ends_with('C') && t[..t.len() - 1].chars().all(|c| c.is_ascii_digit() || c == '.')
    };
    let kept: Vec<&str> = name.split('_').filter(|t| !is_temperature(t)).collect();
    if kept.is_empty() {
        name.to_string()
    } else {
        kept.join("_")
    }
}

/// µ(T) per family, with the study's Table 3 points for the families it has; `None` when no
/// family has two temperatures (nothing to draw a curve of).
pub fn mu_temperature(points: &[SweepPoint]) -> Option<Figure> {
    let mut families: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for p in points
        .iter()
        .filter(|p| p.mu.is_finite() && p.temperature_c.is_finite())
    {
        families
            .entry(family(&p.name))
            .or_default()
            .push((p.temperature_c, p.mu));
    }
    if families.values().all(|v| v.len() < 2) {
        return None;
    }
    let mut series = Vec::new();
    for (k, (name, mut v)) in families.into_iter().enumerate() {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((_, study)) = STUDY_TABLE_3.iter().find(|(f, _)| *f == name) {
            series.push(Series::line(format!("{name} (hysfric)"), v).with_color(k));
            series.push(
                Series::points(
                    format!("{name} (study, Table 3)"),
                    STUDY_TEMPERATURES.iter().copied().zip(study.iter().copied()).collect(),
                )
                .with_color(k),
            );
        } else {
            series.push(Series::line(name, v).with_color(k));
        }
    }
    // Headroom above the highest point for the legend.
    let top = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0, f64::max);
    Some(Figure {
        title: "µ against temperature".into(),
        x_label: "temperature (°C)".into(),
        log_x: false,
        panels: vec![Panel {
            y_label: "µ_force".into(),
            log_y: false,
            series,
            spans: Vec::new(),
            y_range: Some((0.0, 1.75 * top.max(1e-6))),
        }],
        markers: Vec::new(),
        legend: super::LegendAt::UpperRight,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_drop_the_temperature() {
        assert_eq!(family("AB_m50C_joint40"), "AB_joint40");
        assert_eq!(family("A_25C_storage40"), "A_storage40");
        assert_eq!(family("A_150C"), "A");
        assert_eq!(family("default"), "default");
    }

    #[test]
    fn a_study_family_gets_the_table_3_points() {
        let p = |t: f64, mu: f64| SweepPoint {
            name: format!(
                "A_{}C_joint40",
                if t < 0.0 { format!("m{}", -t) } else { t.to_string() }
            ),
            temperature_c: t,
            mu,
        };
        let f = mu_temperature(&[p(-50.0, 0.02), p(25.0, 0.019), p(150.0, 0.01)]).unwrap();
        let s = &f.panels[0].series;
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].points.len(), 3);
        assert_eq!(s[1].points[1], (25.0, 0.054));
        assert!(mu_temperature(&[p(25.0, 0.019)]).is_none(), "one temperature: no curve");
    }
}
