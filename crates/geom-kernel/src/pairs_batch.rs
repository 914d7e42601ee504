//! One boolean operation on many pairs of operands, spread over threads.
//!
//! Each pair is an independent [`boolean`] call: the pairs share nothing, so the
//! threads only share a counter of the next pair to take, and every answer is the one a
//! call of its own gives, bit for bit, whatever the number of threads or the order the
//! pairs finish in. A failing pair (bad input, a broken invariant, a panic) fails alone:
//! its slot holds the error and the other pairs are still computed.

use crate::{boolean, BoolOp, GeomError, Operand, Options, Output, Result};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// One pair of a batch: the subject and the clip of one operation.
#[derive(Debug, Clone, Copy)]
pub struct Pair<'a> {
    pub subject: Operand<'a>,
    pub clip: Operand<'a>,
}

/// `op(subject, clip)` for every pair, on up to `threads` threads (0 or 1: on the
/// calling thread), one answer per pair in the pairs' order.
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
    let threads = threads.min(pairs.len());
    if threads <= 1 {
        return pairs.iter().map(one).collect();
    }
    let next = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<Result<Output>>>> =
        Mutex::new((0..pairs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                // Pairs are taken one at a time: their costs differ by orders of
                // magnitude, so fixed chunks would leave a thread idle behind a big one.
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(pair) = pairs.get(i) else { break };
                let answer = one(pair);
                if let Ok(mut slots) = slots.lock() {
                    slots[i] = Some(answer);
                }
            });
        }
    });
    let slots = slots
        .into_inner()
        .unwrap_or_else(|poison| poison.into_inner());
    slots
        .into_iter()
        .map(|slot| {
            slot.unwrap_or_else(|| Err(GeomError::Internal("a pair was not computed".into())))
        })
        .collect()
}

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
