//! Element widths along the contact face: uniform, or fine over given zones (the contact
//! patches, for the steady state in the surface frame, where they do not move) and growing
//! geometrically away from them to a coarse size.
//!
//! A graded face is a sequence of column widths `w_j` (µm) closing around the period, its seam
//! in the middle of a coarse gap: per zone `n_f` columns of the fine size `h`,
//! then `h g, h g², …` (every size below the coarse size `H`) on each side, and equal coarse
//! columns of about `H` filling each gap between zones. Zones closer than their two
//! transitions are merged. Only a handful of distinct widths occur, which keeps the
//! steady-state row kernels ([`crate::procedures`]) small.

use crate::error::FeError;

/// Where the contact face is refined.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum FaceSpacing {
    /// Equal columns of the contact size everywhere.
    #[default]
    Uniform,
    /// Fine columns over the zones, coarse in between.
    Graded(FaceGrading),
}

/// A face refined over `zones`.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceGrading {
    /// Fine zones `[left, right]` in reference `x` (µm), `right > left`; they may extend past
    /// the cell and wrap around it.
    pub zones: Vec<[f64; 2]>,
    /// Column width away from the zones, µm (≥ the fine contact size).
    pub coarse_size: f64,
    /// Ratio of neighbouring column widths in the transitions (> 1).
    pub growth: f64,
}

/// The face columns: the reference `x` of the first column's left edge and every width.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceColumns {
    /// Left edge of column 0, µm.
    pub start: f64,
    /// Column widths, µm; they sum to the cell width.
    pub widths: Vec<f64>,
}

impl FaceGrading {
    /// The columns over a cell of `width` (µm) with fine size `fine` (µm); `None` when the zones
    /// and their transitions leave no coarse gap (the face is then uniform).
    pub fn columns(&self, width: f64, fine: f64) -> Result<Option<FaceColumns>, FeError> {
        self.validate(fine)?;
        let transition: Vec<f64> = transition_sizes(fine, self.coarse_size, self.growth);
        let ramp: f64 = transition.iter().sum();
        let Some(zones) = merged_zones(&self.zones, width, 2.0 * ramp + self.coarse_size) else {
            return Ok(None);
        };
        // Fine runs (each zone rounded up to whole fine columns about its centre) and the gaps.
        let runs: Vec<(f64, usize)> = zones
            .iter()
            .map(|z| {
                let n = ((z[1] - z[0]) / fine).ceil().max(1.0) as usize;
                (0.5 * (z[0] + z[1]) - 0.5 * n as f64 * fine, n)
            })
            .collect();
        let gaps: Vec<f64> = (0..runs.len())
            .map(|i| {
                let (start, n) = runs[i];
                let next = runs[(i + 1) % runs.len()].0 + if i + 1 == runs.len() { width } else { 0.0 };
                next - (start + n as f64 * fine) - 2.0 * ramp
            })
            .collect();
        if gaps.iter().any(|&g| g < 0.5 * self.coarse_size) {
            return Ok(None);
        }
        let coarse: Vec<usize> = gaps
            .iter()
            .map(|&g| ((g / self.coarse_size).round() as usize).max(1))
            .collect();
        let count =
            runs.iter().map(|r| r.1).sum::<usize>() + coarse.iter().sum::<usize>() + 2 * transition.len() * runs.len();
        let mut widths = Vec::with_capacity(count);
        for (i, &(_, n)) in runs.iter().enumerate() {
            widths.extend(std::iter::repeat_n(fine, n));
            widths.extend(transition.iter().copied());
            let g = gaps[i];
            widths.extend(std::iter::repeat_n(g / coarse[i] as f64, coarse[i]));
            widths.extend(transition.iter().rev().copied());
        }
        // Put the seam in the middle of the last coarse gap, so that its columns are coarse ones
        // (the meshes' coarsening pairs columns left to right, up to the seam; a gap of one
        // coarse column puts a transition column beside it).
        let last = runs.len() - 1;
        let back = transition.len() + coarse[last] - coarse[last] / 2;
        widths.rotate_right(back);
        let start = runs[0].0 - widths[..back].iter().sum::<f64>();
        Ok(Some(FaceColumns { start, widths }))
    }

    fn validate(&self, fine: f64) -> Result<(), FeError> {
        if !(self.coarse_size.is_finite() && self.coarse_size >= fine) {
            return Err(FeError::Mesh(format!(
                "the coarse face size {} µm must be at least the contact size {fine} µm",
                self.coarse_size
            )));
        }
        if !(self.growth.is_finite() && self.growth > 1.0 && self.growth <= 2.0) {
            return Err(FeError::Mesh(format!(
                "the face grading's growth {} must lie in (1, 2]",
                self.growth
            )));
        }
        if self.zones.is_empty() {
            return Err(FeError::Mesh("a graded face needs at least one fine zone".into()));
        }
        for z in &self.zones {
            if !(z[0].is_finite() && z[1].is_finite() && z[1] > z[0]) {
                return Err(FeError::Mesh(format!(
                    "a fine zone of the face must have right > left, got [{}, {}] µm",
                    z[0], z[1]
                )));
            }
        }
        Ok(())
    }
}

/// The widths `h g^k` (k ≥ 1) below the coarse size `coarse`.
fn transition_sizes(fine: f64, coarse: f64, growth: f64) -> Vec<f64> {
    let mut sizes = Vec::new();
    let mut s = fine * growth;
    while s < coarse * (1.0 - 1e-9) {
        sizes.push(s);
        s *= growth;
    }
    sizes
}

/// The zones moved into one period (left ends in `[−W/2, W/2)`), sorted, with those closer
/// than `min_gap` merged; `None` when they cover the period.
fn merged_zones(zones: &[[f64; 2]], width: f64, min_gap: f64) -> Option<Vec<[f64; 2]>> {
    let mut z: Vec<[f64; 2]> = zones
        .iter()
        .map(|&[a, b]| {
            let a0 = (a + 0.5 * width).rem_euclid(width) - 0.5 * width;
            [a0, a0 + (b - a)]
        })
        .collect();
    z.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let mut merged: Vec<[f64; 2]> = Vec::new();
    for zone in z {
        match merged.last_mut() {
            Some(last) if zone[0] - last[1] < min_gap => last[1] = last[1].max(zone[1]),
            _ => merged.push(zone),
        }
    }
    // Around the seam: the last zone may reach the first one, one period on.
    while merged.len() > 1 {
        let (first, last) = (merged[0], merged[merged.len() - 1]);
        if first[0] + width - last[1] < min_gap {
            merged.pop();
            merged[0] = [last[0] - width, first[1].max(last[1] - width)];
        } else {
            break;
        }
    }
    match merged.as_slice() {
        [] => None,
        [only] if only[1] - only[0] + min_gap > width => None,
        _ => Some(merged),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grading(zones: Vec<[f64; 2]>) -> FaceGrading {
        FaceGrading {
            zones,
            coarse_size: 1.0,
            growth: 1.25,
        }
    }

    #[test]
    fn graded_columns_close_the_period_and_stay_fine_over_the_zones() {
        let g = grading(vec![[-2.0, -1.0], [20.0, 20.5]]);
        let c = g.columns(100.0, 0.05).unwrap().unwrap();
        let total: f64 = c.widths.iter().sum();
        assert!((total - 100.0).abs() < 1e-9, "{total}");
        // Every point of a zone lies in a fine column.
        let mut x = c.start;
        for &w in &c.widths {
            let (l, r) = (x, x + w);
            for z in &g.zones {
                let overlap = r.min(z[1]) - l.max(z[0]);
                if overlap > 1e-9 {
                    assert!(
                        (w - 0.05).abs() < 1e-12,
                        "column [{l}, {r}] over zone {z:?} is {w} wide"
                    );
                }
            }
            x = r;
        }
        // Neighbours differ at most by the growth (the coarse gaps' rounding aside).
        for k in 0..c.widths.len() {
            let (a, b) = (c.widths[k], c.widths[(k + 1) % c.widths.len()]);
            assert!(a.max(b) / a.min(b) <= 1.25 * 1.2 + 1e-9, "{a} next to {b}");
        }
        // Far fewer columns than the uniform fine face (2000).
        assert!(c.widths.len() < 250, "{} columns", c.widths.len());
    }

    #[test]
    fn zones_that_wrap_or_touch_are_merged() {
        // A zone across the seam and one just beside it make one fine run.
        let g = grading(vec![[49.0, 51.0], [-48.9, -48.5]]);
        let c = g.columns(100.0, 0.1).unwrap().unwrap();
        let fine_runs = c
            .widths
            .windows(2)
            .filter(|w| (w[0] - 0.1).abs() < 1e-12 && (w[1] - 0.1).abs() > 1e-12)
            .count();
        assert_eq!(fine_runs, 1);
        // Zones covering the period: no grading.
        assert_eq!(grading(vec![[-50.0, 49.0]]).columns(100.0, 0.1).unwrap(), None);
    }

    #[test]
    fn bad_gradings_are_refused() {
        let mut g = grading(vec![[0.0, 1.0]]);
        g.coarse_size = 0.01;
        assert!(g.columns(100.0, 0.1).is_err());
        assert!(grading(vec![[1.0, 0.0]]).columns(100.0, 0.1).is_err());
        assert!(grading(vec![]).columns(100.0, 0.1).is_err());
    }
}
