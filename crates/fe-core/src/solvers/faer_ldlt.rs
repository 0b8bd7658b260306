//! Direct solver: faer's supernodal sparse LDLᵀ with AMD ordering. The symbolic analysis is
//! done at the first `factorize` and reused (the pattern is fixed); the numeric factor storage
//! and scratch are kept between factorisations, so a Newton iteration allocates nothing here.
//!
//! The analysis also looks for two independent halves of the factor's elimination tree
//! ([`super::subtree_split`]) and factorises them on two threads ([`super::two_way`]) when
//! that takes less work on the longer thread than the whole factor on one. The choice is made
//! from the symbolic factor's work, so it is the same on every machine and thread count.

use super::ldlt_block::{amd_order, error, LdltBlock};
use super::two_way::TwoWay;
use crate::linear_solver::{LinearSolver, SolveStats, SolverError};
use crate::sparse::CscMatrix;

/// The two-way factor is chosen when its estimated work on the longer thread is at most this
/// share of the whole factor's. Its dense passes run faster per multiply-add than the sparse
/// ones, but its solve and its threads cost more than the estimate: at 0.98 (surface B under
/// `Fast`, 1 625 unknowns) it was 2 % slower to factorise and 1.6× slower to solve, at 0.75
/// (the default scene) 1.45× faster and 1.19× faster (`hysfric bench --passes`).
const TWO_WAY_MAX_WORK: f64 = 0.85;

/// faer sparse LDLᵀ (reads the lower triangle).
#[derive(Default)]
pub struct FaerLdlt {
    factor: Option<Factor>,
    /// Never split the factor (`FaerLdlt::whole`).
    whole_only: bool,
    /// Scratch: a right-hand side in the factor's order.
    rhs: Vec<f64>,
    n: usize,
    factorised: bool,
}

/// The whole factor, or the two-way one.
enum Factor {
    Whole(Box<LdltBlock>),
    TwoWay(Box<TwoWay>),
}

impl FaerLdlt {
    /// A solver that always factorises the whole matrix on one thread.
    pub fn whole() -> Self {
        Self {
            whole_only: true,
            ..Self::default()
        }
    }

    /// Whether the last analysis chose the two-way factorisation.
    pub fn is_two_way(&self) -> bool {
        matches!(self.factor, Some(Factor::TwoWay(_)))
    }

    /// The AMD-ordered whole factor, or the two-way one if it takes less work.
    fn analyse(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        let whole = LdltBlock::new(a, amd_order(a, &(0..a.n).collect::<Vec<_>>())?)?;
        let whole_work = whole.work();
        let split = match self.whole_only {
            true => None,
            false => whole.subtree_split().filter(|s| s.work < TWO_WAY_MAX_WORK * whole_work),
        };
        self.factor = Some(match split {
            Some(split) => {
                let global = |cols: &[usize]| cols.iter().map(|&c| whole.forward[c]).collect::<Vec<_>>();
                let (side0, side1, separator) = (
                    global(&split.sides[0]),
                    global(&split.sides[1]),
                    global(&split.separator),
                );
                tracing::debug!(
                    "two-way LDLᵀ: sides of {} and {} unknowns, separator {}; work {:.3e} on the longer thread against {:.3e} whole",
                    side0.len(),
                    side1.len(),
                    separator.len(),
                    split.work,
                    whole_work
                );
                Factor::TwoWay(Box::new(TwoWay::new(a, [&side0, &side1], &separator)?))
            }
            None => Factor::Whole(Box::new(whole)),
        });
        self.rhs = vec![0.0; a.n];
        self.n = a.n;
        Ok(())
    }
}

impl LinearSolver for FaerLdlt {
    fn name(&self) -> &str {
        "faer-ldlt"
    }

    fn factorize(&mut self, a: &CscMatrix) -> Result<(), SolverError> {
        if self.factor.is_none() || self.n != a.n {
            self.analyse(a)?;
        }
        if a.values.iter().any(|v| !v.is_finite()) {
            self.factorised = false;
            return Err(error("matrix has non-finite entries"));
        }
        // A failed numeric factorisation leaves a partly overwritten factor: no solve from it.
        self.factorised = false;
        match &mut self.factor {
            Some(Factor::Whole(block)) => block.factorize(a)?,
            Some(Factor::TwoWay(t)) => t.factorize(a)?,
            None => return Err(error("no symbolic factorisation")),
        }
        // A singular matrix leaves non-finite entries in the factor; they reach every solve,
        // whose result is checked, so the factor itself is not scanned (that scan took a
        // sixth of a factorisation's time on the default scene).
        self.factorised = true;
        Ok(())
    }

    fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolverError> {
        let (Some(factor), true) = (&mut self.factor, self.factorised) else {
            return Err(SolverError::Usage(
                "faer-ldlt: solve before a successful factorize".into(),
            ));
        };
        if b.len() != self.n || x.len() != self.n {
            return Err(SolverError::Usage(format!(
                "faer-ldlt: size {} expected, got {}",
                self.n,
                b.len()
            )));
        }
        match factor {
            Factor::Whole(block) => {
                for (r, &old) in self.rhs.iter_mut().zip(&block.forward) {
                    *r = b[old];
                }
                block.solve_in_place(&mut self.rhs);
                for (r, &old) in self.rhs.iter().zip(&block.forward) {
                    x[old] = *r;
                }
            }
            Factor::TwoWay(t) => t.solve(b, x),
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(error("solution has non-finite entries (singular matrix)"));
        }
        Ok(SolveStats {
            iterations: 1,
            relative_residual: 0.0,
        })
    }
}
