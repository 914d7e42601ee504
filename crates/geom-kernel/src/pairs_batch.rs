//! One boolean operation on many pairs of operands, spread over the threads of the
//! process's pool (`pool`).
//!
//! Each pair is an independent [`boolean`] call: the pairs share nothing, so the
//! threads only share a counter of the next pair to take, and every answer is the one a
//! call of its own gives, bit for bit, whatever the number of threads or the order the
//! pairs finish in. A failing pair (bad input, a broken invariant, a panic) fails alone:
//! its slot holds the error and the other pairs are still computed.

use crate::pool::{map_indexed, with_threads};
use crate::{boolean, BoolOp, GeomError, Operand, Options, Output, Result};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// One pair of a batch: the subject and the clip of one operation.
#[derive(Debug, Clone, Copy)]
pub struct Pair<'a> {
    pub subject: Operand<'a>,
    pub clip: Operand<'a>,
}

/// `op(subject, clip)` for every pair, on up to `threads` threads (0 or 1: on the
/// calling thread), one answer per pair in the pairs' order. A batch of fewer than
/// [`MIN_PARALLEL_VERTICES`] vertices runs on the calling thread; a single pair runs
/// its operation's own phases over the threads ([`with_threads`]).
///
/// # Examples
/// ```
/// use geom_kernel::{boolean_pairs, BoolOp, Operand, Options, Pair, RingsView};
/// const A: [[f64; 2]; 4] = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
/// const B: [[f64; 2]; 4] = [[1.0, 0.0], [3.0, 0.0], [3.0, 2.0], [1.0, 2.0]];
/// const BAD: [[f64; 2]; 4] = [[0.0, 0.0], [f64::NAN, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let ring = |c: &'static [[f64; 2]]| Operand::new(RingsView { coords: c, ring_offsets: &[0, 4], polygon_offsets: &[0, 1] });
/// let pairs = [
///     Pair { subject: ring(&A), clip: ring(&B) },
///     Pair { subject: ring(&B), clip: ring(&BAD) },
///     Pair { subject: ring(&B), clip: ring(&A) },
/// ];
/// let outs = boolean_pairs(BoolOp::Intersection, &pairs, &Options::default(), 2);
/// assert_eq!(outs[0].as_ref().unwrap().polygons.area(), 2.0);
/// assert!(outs[1].is_err(), "the bad pair fails alone");
/// assert_eq!(outs[2].as_ref().unwrap().polygons.area(), 2.0);
/// ```
pub fn boolean_pairs(
    op: BoolOp,
    pairs: &[Pair<'_>],
    options: &Options,
    threads: usize,
) -> Vec<Result<Output>> {
    let one = |pair: &Pair<'_>| caught(|| boolean(op, &pair.subject, &pair.clip, options));
    if let [pair] = pairs {
        // One pair alone: its operation may spread its own phases over the threads.
        return vec![with_threads(threads, || one(pair))];
    }
    let vertices: usize = pairs
        .iter()
        .map(|p| p.subject.rings.coords.len() + p.clip.rings.coords.len())
        .sum();
    let threads = if vertices < MIN_PARALLEL_VERTICES {
        1
    } else {
        threads
    };
    map_indexed(pairs.len(), threads, |i| one(&pairs[i]))
}

/// Below this many vertices in all, a batch runs on the calling thread: its pairs
/// together take well under a millisecond, about what waking a second thread can cost
/// on a busy machine.
pub const MIN_PARALLEL_VERTICES: usize = 4096;

/// `f()`, a panic in it turned into an internal error (its message kept), so that none
/// unwinds into the caller: in a batch, the error of that pair alone.
///
/// # Examples
/// ```
/// use geom_kernel::{caught, GeomError};
/// let out: Result<u8, GeomError> = caught(|| panic!("broken invariant"));
/// assert!(matches!(out, Err(GeomError::Internal(m)) if m == "broken invariant"));
/// ```
pub fn caught<T>(f: impl FnOnce() -> Result<T>) -> Result<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panic".into());
        Err(GeomError::Internal(what))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RingsView;

    fn square(x: f64, y: f64, side: f64) -> Vec<[f64; 2]> {
        vec![[x, y], [x + side, y], [x + side, y + side], [x, y + side]]
    }

    #[test]
    fn answers_equal_single_calls_on_any_thread_count() {
        let coords: Vec<Vec<[f64; 2]>> = (0..40)
            .map(|i| {
                square(
                    i as f64 * 0.37,
                    (i % 7) as f64 * 0.11,
                    1.0 + i as f64 * 0.01,
                )
            })
            .collect();
        let clip_coords = square(0.5, 0.25, 9.0);
        fn view(c: &[[f64; 2]]) -> RingsView<'_> {
            RingsView {
                coords: c,
                ring_offsets: &[0, 4],
                polygon_offsets: &[0, 1],
            }
        }
        let clip = Operand::new(view(&clip_coords));
        let pairs: Vec<Pair<'_>> = coords
            .iter()
            .map(|c| Pair {
                subject: Operand::new(view(c)),
                clip,
            })
            .collect();
        for op in [BoolOp::Union, BoolOp::Xor] {
            let alone: Vec<Output> = pairs
                .iter()
                .map(|p| boolean(op, &p.subject, &p.clip, &Options::default()).unwrap())
                .collect();
            for threads in [0, 1, 2, 3, 64] {
                let batch = boolean_pairs(op, &pairs, &Options::default(), threads);
                let batch: Vec<Output> = batch.into_iter().map(|o| o.unwrap()).collect();
                assert_eq!(batch, alone, "{op:?} on {threads} threads");
            }
        }
    }

    #[test]
    fn no_pairs_no_answers() {
        assert!(boolean_pairs(BoolOp::Union, &[], &Options::default(), 4).is_empty());
    }
}
