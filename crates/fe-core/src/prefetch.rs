//! Cache-line prefetch of the element passes' history reads: a hint, with no effect on results.
//!
//! A Gauss point's history starts with what every pass reads (for the viscoelastic law 13
//! values: `S_iso`, the strain state and the folded branch stress; the booking also reads the
//! next 5), and the points lie a whole history apart (1.4 kB, 22 cache lines, for 40 Prony
//! terms), so a stress-only pass reads two or three lines of every 22 and waits for each: on the
//! default scene 72 % of the samples of the fold check, the pass's first read of a point, were
//! that load. Each pass asks for the next element's lines, committed and trial, while it
//! computes the current one.

use crate::state::CellState;

/// The bytes asked for at the start of each point's history (and of its trial): 18 values,
/// which a point that does not start on a cache line spreads over three lines.
const HOT_BYTES: usize = 8 * 18;

/// Where the next elements' histories are: the two buffers' addresses and their layout.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HistoryAhead {
    committed: usize,
    trial: usize,
    /// Bytes from one element's history to the next.
    element_bytes: usize,
    /// Bytes from one Gauss point's history to the next (0: no history).
    point_bytes: usize,
    /// Bytes in each buffer.
    len_bytes: usize,
}

impl HistoryAhead {
    /// For the histories of `state`, `element_len` values an element (4 Gauss points).
    pub(crate) fn of(state: &CellState, element_len: usize) -> Self {
        Self {
            committed: state.history_committed.as_ptr() as usize,
            trial: state.history_trial.as_ptr() as usize,
            element_bytes: 8 * state.history_slot,
            point_bytes: 8 * element_len / 4,
            len_bytes: 8 * state.history_committed.len().min(state.history_trial.len()),
        }
    }

    /// Asks for the lines of the first 18 values of element `e`'s four points, committed and
    /// trial (nothing past the buffers' ends, nothing without a history).
    #[inline]
    pub(crate) fn prefetch(&self, e: usize) {
        if self.point_bytes == 0 || (e + 1) * self.element_bytes > self.len_bytes {
            return;
        }
        for p in 0..4 {
            let at = e * self.element_bytes + p * self.point_bytes;
            for offset in [0, 64, HOT_BYTES - 1] {
                prefetch(self.committed + at + offset);
                prefetch(self.trial + at + offset);
            }
        }
    }
}

/// Asks the processor to start loading the cache line holding the address `at`: a hint,
/// which never faults whatever the address, and a no-op off x86-64.
#[inline(always)]
fn prefetch(at: usize) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: `_mm_prefetch` is a hint: it reads nothing architecturally and cannot fault,
    // whatever the address, and it has no other precondition.
    unsafe {
        core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(at as *const i8)
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = at;
}
