//! Direct solver: faer's supernodal sparse LDLᵀ with AMD ordering. The symbolic analysis is
//! done at the first `factorize` and reused (the pattern is fixed); the numeric factor storage
//! and scratch are kept between factorisations, so a whole factor's Newton iteration allocates
//! nothing here (the two-way solve allocates a few supernode-sized buffers).
//!
//! The analysis also looks for two independent halves of the factor's elimination tree
//! ([`super::subtree_split`]) and factorises them on two threads ([`super::two_way`]) when
//! that takes less than 0.85 of the whole factor's work on the longer thread. The choice is
//! made from the symbolic factor's work, so it is the same on every machine and thread count.
//! Without pivoting, the two-way factor also needs each side's trailing block `Tₖ` to
//! factorise, which the whole factor does not (an indefinite matrix may have a singular `Tₖ`
//! and a regular `S`): when it fails, or leaves a non-finite pivot, that matrix is factorised
//! whole, which the analysis keeps for this.

use super::ldlt_block::{amd_order, error, LdltBlock};
use super::two_way::TwoWay;
use crate::linear_solver::{LinearSolver, SolveStats, SolverError};
use crate::sparse::CscMatrix;

/// The two-way factor is chosen when its estimated work on the longer thread is below this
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

/// The whole factor, or the two-way one with the whole one behind it (`on_whole`: the last
/// factorisation fell back on it).
enum Factor {
    Whole(Box<LdltBlock>),
    TwoWay {
        two_way: Box<TwoWay>,
        whole: Box<LdltBlock>,
        on_whole: bool,
    },
}

impl FaerLdlt {
    /// A solver that always factorises the whole matrix on one thread.
    pub fn whole() -> Self {
        Self {
            whole_only: true,
            ..Self::default()
        }
    }

    /// A two-way solver with a given split of `a`'s unknowns (sides and separator in their
    /// elimination order), whatever its work.
    #[cfg(test)]
    pub(super) fn forced_two_way(a: &CscMatrix, sides: [&[usize]; 2], separator: &[usize]) -> Self {
        let whole = LdltBlock::new(a, amd_order(a, &(0..a.n).collect::<Vec<_>>()).unwrap()).unwrap();
        Self {
            factor: Some(Factor::TwoWay {
                two_way: Box::new(TwoWay::new(a, sides, separator).unwrap()),
                whole: Box::new(whole),
                on_whole: false,
            }),
            rhs: vec![0.0; a.n],
            n: a.n,
            ..Self::default()
        }
    }

    /// Whether the last factorisation fell back from the two-way factor on the whole one.
    #[cfg(test)]
    pub(super) fn fell_back(&self) -> bool {
        matches!(self.factor, Some(Factor::TwoWay { on_whole: true, .. }))
    }

    /// The two-way factor, if the analysis chose it.
    #[cfg(test)]
    pub(super) fn split_for_test(&self) -> Option<&TwoWay> {
        match &self.factor {
            Some(Factor::TwoWay { two_way, .. }) => Some(two_way),
            _ => None,
        }
    }

    /// Whether the last analysis chose the two-way factorisation.
    pub fn is_two_way(&self) -> bool {
        matches!(self.factor, Some(Factor::TwoWay { .. }))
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
                Factor::TwoWay {
                    two_way: Box::new(TwoWay::new(a, [&side0, &side1], &separator)?),
                    whole: Box::new(whole),
                    on_whole: false,
                }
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
            Some(Factor::TwoWay {
                two_way,
                whole,
                on_whole,
            }) => {
                *on_whole = false;
                if let Err(e) = two_way.factorize(a) {
                    tracing::debug!("two-way LDLᵀ failed ({e}); the whole factor instead");
                    whole.factorize(a)?;
                    *on_whole = true;
                }
            }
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
            Factor::Whole(block)
            | Factor::TwoWay {
                whole: block,
                on_whole: true,
                ..
            } => {
                for (r, &old) in self.rhs.iter_mut().zip(&block.forward) {
                    *r = b[old];
                }
                block.solve_in_place(&mut self.rhs);
                for (r, &old) in self.rhs.iter().zip(&block.forward) {
                    x[old] = *r;
                }
            }
            Factor::TwoWay { two_way, .. } => two_way.solve(b, x)?,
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
