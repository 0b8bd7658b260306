//! The slide increment: snapped to the face mesh, cut back after a failed step, grown back
//! after clean ones.

/// The slide increment actually used for a `requested` one (µm) on a contact face of node
/// spacing `spacing` (µm): a whole number of spacings when `requested` is at least one, else
/// the nearest whole fraction `spacing/m` of one.
///
/// Why whole spacings: translating the field by whole node spacings is a re-indexing of the
/// face nodes, so the predictor puts every contact node exactly on the moved surface. A
/// fractional shift interpolates the face row across the contact edges, where the curvature
/// of the deformed face jumps; the interpolant rings (surface B, λ = 11.11 µm, mesh 0.5 µm:
/// gaps off by ±0.01 µm, alternating node by node, 15× the penalty penetration), and the
/// penalty turns that into residuals of four times the load before the first iteration.
///
/// Why fractions below one: the node-to-surface contact force has a component that repeats
/// with every node entering the contact ("cogging", period one spacing). Steps of whole
/// spacings sample it at one phase only and alias it into the mean: surface B at mesh 0.5 µm
/// (six nodes in contact) gives µ_force 0.0263 with one-spacing steps and 0.0269 with a half
/// or a quarter (penalty factor 10; 0.0273 and 0.0274 at factor 100, docs/paper-study.md). A step of
/// `spacing/m` cycles the surface through m phases relative to the nodes.
pub fn snapped_increment(requested: f64, spacing: f64) -> f64 {
    if !(spacing > 0.0 && requested > 0.0) {
        return requested;
    }
    if requested >= spacing {
        (requested / spacing).round() * spacing
    } else {
        spacing / (spacing / requested).round()
    }
}

/// Whether `ds` is a whole number (≥ 1) of face node spacings.
pub(crate) fn whole_spacings(ds: f64, spacing: f64) -> bool {
    let n = (ds / spacing).round();
    n >= 1.0 && (ds - n * spacing).abs() <= 1e-9 * spacing
}

/// The next attempt after a failed one of `ds` µm solved in `stages` (µm, stages): cut back
/// to whole spacings while there are two or more (the predictor stays exact); a single
/// spacing is first relaxed in 2 and 4 stages; only then does the increment go below a
/// spacing, by halving.
pub(crate) fn cut_back(ds: f64, spacing: f64, stages: usize) -> (f64, usize) {
    let (whole, spacings) = (whole_spacings(ds, spacing), (ds / spacing).round());
    if whole && spacings >= 2.0 {
        ((0.5 * spacings).floor() * spacing, 1)
    } else if whole && stages < 4 {
        (ds, stages * 2)
    } else {
        (ds * 0.5, 1)
    }
}

/// The current increment: the one of a step that needed cut-backs is kept, and it is doubled
/// back (up to the nominal one) after four steps in a row that converged at the first
/// attempt.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct IncrementControl {
    /// The nominal increment, µm.
    nominal: f64,
    /// The current one, µm.
    pub(crate) current: f64,
    clean_steps: usize,
}

impl IncrementControl {
    pub(crate) fn new(nominal: f64) -> Self {
        Self {
            nominal,
            current: nominal,
            clean_steps: 0,
        }
    }

    /// After a converged step of `ds` µm that took `attempts` failed attempts first.
    pub(crate) fn converged(&mut self, ds: f64, attempts: usize) {
        if attempts > 0 {
            self.current = ds;
            self.clean_steps = 0;
        } else {
            self.clean_steps += 1;
            if self.clean_steps >= 4 && self.current < self.nominal {
                self.current = (2.0 * self.current).min(self.nominal);
                self.clean_steps = 0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn increments_snap_to_whole_face_spacings_or_fractions() {
        let h = 11.11 / 23.0;
        assert!((snapped_increment(2.0, 0.25) - 2.0).abs() < 1e-15);
        assert!((snapped_increment(2.1, 0.25) - 2.0).abs() < 1e-12);
        assert!((snapped_increment(2.2, 0.25) - 2.25).abs() < 1e-12);
        // Below one spacing: the nearest whole fraction (B's λ/50 on a 0.5 µm mesh: h/2).
        assert!((snapped_increment(11.11 / 50.0, h) - 0.5 * h).abs() < 1e-15);
        assert!((snapped_increment(0.4, h) - h).abs() < 1e-15);
        assert!((snapped_increment(0.1, 0.25) - 0.25 / 3.0).abs() < 1e-15);
        assert!(whole_spacings(3.0 * h, h) && !whole_spacings(0.5 * h, h) && !whole_spacings(1.5 * h, h));
    }

    #[test]
    fn cut_backs_keep_whole_spacings_then_stage_then_halve() {
        let h = 0.5;
        assert_eq!(cut_back(5.0 * h, h, 1), (2.0 * h, 1));
        assert_eq!(cut_back(h, h, 1), (h, 2));
        assert_eq!(cut_back(h, h, 2), (h, 4));
        assert_eq!(cut_back(h, h, 4), (0.5 * h, 1));
        assert_eq!(cut_back(0.5 * h, h, 1), (0.25 * h, 1));
    }

    #[test]
    fn increment_grows_back_after_four_clean_steps() {
        let mut c = IncrementControl::new(2.0);
        c.converged(0.5, 2);
        assert_eq!(c.current, 0.5);
        for _ in 0..3 {
            c.converged(0.5, 0);
        }
        assert_eq!(c.current, 0.5);
        c.converged(0.5, 0);
        assert_eq!(c.current, 1.0);
        for _ in 0..8 {
            c.converged(1.0, 0);
        }
        assert_eq!(c.current, 2.0, "never beyond the nominal increment");
    }
}
