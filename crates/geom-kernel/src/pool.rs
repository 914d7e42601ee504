//! Worker threads that live across calls, and the thread count of the current call.
//!
//! A parallel loop ([`for_each_index`]) runs on the calling thread and on up to
//! `threads - 1` workers of a rayon pool of that many threads, all taking the next index
//! from a shared counter one at a time (work stealing at the finest grain: the items'
//! costs may differ by orders of magnitude). A pool is started the first time its
//! thread count is asked for and kept for the life of the process, its workers asleep
//! between loops, so a loop pays a wake-up, not a thread start.
//!
//! The calling thread takes indexes too: where the workers are slow to come (every
//! core busy), it has done most of the work by the time they wake, and they find little
//! or none left.
//!
//! Every index runs exactly once, whatever thread runs it, so a loop whose items write
//! only their own results gives the same answer on any number of threads.
//!
//! The thread count of a single operation is set for the call by [`with_threads`] and
//! read by the parallel phases through [`threads`]; inside a loop's items it is 1 (the
//! items of a loop never start loops of their own on other threads).

use rayon::{ThreadPool, ThreadPoolBuilder};

use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

thread_local! {
    /// The thread count the current call may use (1 outside [`with_threads`]).
    static THREADS: Cell<usize> = const { Cell::new(1) };
}

/// `f()` with the current call allowed `threads` threads (0 counts as 1): the parallel
/// phases of an operation run inside it spread their work over that many.
///
/// # Examples
/// ```
/// use geom_kernel::{boolean, with_threads, BoolOp, Operand, Options, RingsView};
/// const A: [[f64; 2]; 4] = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
/// const B: [[f64; 2]; 4] = [[1.0, 0.0], [3.0, 0.0], [3.0, 2.0], [1.0, 2.0]];
/// let ring = |c: &'static [[f64; 2]]| Operand::new(RingsView { coords: c, ring_offsets: &[0, 4], polygon_offsets: &[0, 1] });
/// let two = with_threads(2, || boolean(BoolOp::Union, &ring(&A), &ring(&B), &Options::default())).unwrap();
/// let one = boolean(BoolOp::Union, &ring(&A), &ring(&B), &Options::default()).unwrap();
/// assert_eq!(two, one, "the same answer on any thread count");
/// ```
pub fn with_threads<T>(threads: usize, f: impl FnOnce() -> T) -> T {
    let before = THREADS.with(|t| t.replace(threads.max(1)));
    // Restored on unwinding too: a caught panic must not leave the count behind.
    let _restore = Restore(before);
    f()
}

/// The thread count the current call may use: 1 unless inside [`with_threads`], and 1
/// inside the items of a parallel loop.
pub(crate) fn threads() -> usize {
    THREADS.with(Cell::get)
}

/// Puts the thread count back when dropped.
struct Restore(usize);

impl Drop for Restore {
    fn drop(&mut self) {
        THREADS.with(|t| t.set(self.0));
    }
}

/// `f(i)` for every `i` in `0..count`, on the calling thread and up to `threads - 1`
/// workers, each index once; returns when all have run. A panic in an item is raised
/// again on the calling thread once the loop has stopped (the remaining items may or
/// may not have run).
pub(crate) fn for_each_index(count: usize, threads: usize, f: impl Fn(usize) + Sync) {
    let threads = threads.min(count);
    let next = AtomicUsize::new(0);
    let body = || {
        let _one = with_one_thread();
        loop {
            // One index at a time: items' costs differ by orders of magnitude, so fixed
            // chunks would leave a thread idle behind a big one.
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= count {
                break;
            }
            f(i);
        }
    };
    let Some(pool) = (threads > 1).then(|| pool_of(threads)).flatten() else {
        return body();
    };
    pool.in_place_scope(|scope| {
        for _ in 1..threads {
            scope.spawn(|_| body());
        }
        // The caller takes indexes too: where the workers are slow to wake (every core
        // busy), it has done the work by the time they come, and they find none left.
        body();
    });
}

/// `f(i)` for every `i` in `0..count` over `threads` threads (see [`for_each_index`]),
/// the results in index order.
pub(crate) fn map_indexed<T: Send>(
    count: usize,
    threads: usize,
    f: impl Fn(usize) -> T + Sync,
) -> Vec<T> {
    if threads.min(count) <= 1 {
        let _one = with_one_thread();
        return (0..count).map(f).collect();
    }
    let slots: Vec<Mutex<Option<T>>> = (0..count).map(|_| Mutex::new(None)).collect();
    for_each_index(count, threads, |i| {
        let value = f(i);
        *lock(&slots[i]) = Some(value);
    });
    slots
        .into_iter()
        .filter_map(|slot| slot.into_inner().unwrap_or_else(|p| p.into_inner()))
        .collect()
}

/// Below this many items, a phase of one operation runs on the calling thread whatever
/// [`threads`] allows: the work is a few hundred microseconds at most, about what waking
/// a worker can cost on a busy machine.
pub(crate) const MIN_PARALLEL_ITEMS: usize = 1 << 15;

/// The threads a phase of `items` items (vertices, entries) of the current call may
/// use: [`threads`], or 1 below [`MIN_PARALLEL_ITEMS`].
pub(crate) fn threads_for(items: usize) -> usize {
    if items < MIN_PARALLEL_ITEMS {
        1
    } else {
        threads()
    }
}

/// `v` sorted by `key`, stably: `v.sort_by_key(key)`, over the current call's threads
/// where `v` is long. The halves are sorted on threads of their own and merged in two
/// parts split at a median, recursively: a stable sort's result is the only stable order
/// of the keys, so it is the same on any number of threads. Each half keeps the standard
/// sort's run detection, so input in long sorted runs still costs a few merges.
pub(crate) fn sort_by_key<T, K, F>(v: &mut [T], key: F)
where
    T: Copy + Send + Sync,
    K: Ord,
    F: Fn(&T) -> K + Sync,
{
    let threads = threads_for(v.len());
    let Some(pool) = (threads > 1).then(|| pool_of(threads)).flatten() else {
        return v.sort_by_key(key);
    };
    let depth = usize::BITS - (threads - 1).leading_zeros();
    let mut buffer = v.to_vec();
    pool.install(|| merge_sort(v, &mut buffer, depth, &key));
}

/// Sorts `v` (stably), splitting `depth` times over the pool; `buffer` has `v`'s length.
fn merge_sort<T, K, F>(v: &mut [T], buffer: &mut [T], depth: u32, key: &F)
where
    T: Copy + Send + Sync,
    K: Ord,
    F: Fn(&T) -> K + Sync,
{
    if depth == 0 || v.len() < MIN_PARALLEL_ITEMS / 4 {
        return v.sort_by_key(key);
    }
    let mid = v.len() / 2;
    {
        let (left, right) = v.split_at_mut(mid);
        let (left_buffer, right_buffer) = buffer.split_at_mut(mid);
        rayon::join(
            || merge_sort(left, left_buffer, depth - 1, key),
            || merge_sort(right, right_buffer, depth - 1, key),
        );
    }
    let (left, right) = v.split_at(mid);
    merge(left, right, buffer, depth, key);
    v.copy_from_slice(buffer);
}

/// The stable merge of sorted `left` and `right` (on equal keys `left`'s first) into
/// `out`, in two parts on two threads, `depth` times: `left` is split at its middle
/// element `m`, `right` before its first key not below `m`'s, and every item of the
/// first parts comes before every item of the second in the merge.
fn merge<T, K, F>(left: &[T], right: &[T], out: &mut [T], depth: u32, key: &F)
where
    T: Copy + Send + Sync,
    K: Ord,
    F: Fn(&T) -> K + Sync,
{
    if depth == 0 || left.len() + right.len() < MIN_PARALLEL_ITEMS / 4 || left.is_empty() {
        let (mut i, mut j) = (0, 0);
        for slot in out.iter_mut() {
            let take_left = j == right.len() || (i < left.len() && key(&right[j]) >= key(&left[i]));
            if take_left {
                *slot = left[i];
                i += 1;
            } else {
                *slot = right[j];
                j += 1;
            }
        }
        return;
    }
    let i = left.len() / 2;
    let pivot = key(&left[i]);
    let j = right.partition_point(|r| key(r) < pivot);
    let (first, second) = out.split_at_mut(i + j);
    rayon::join(
        || merge(&left[..i], &right[..j], first, depth - 1, key),
        || merge(&left[i..], &right[j..], second, depth - 1, key),
    );
}

/// The calling thread's count set to 1 until the guard drops: items of a loop run
/// their own phases on their own thread.
fn with_one_thread() -> Restore {
    Restore(THREADS.with(|t| t.replace(1)))
}

/// `mutex` locked; a poisoned lock is taken as it is (what it guards is only ever
/// written whole, so a panic elsewhere cannot leave it half-written).
fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(|poison| poison.into_inner())
}

/// The pools of the process, by thread count, and the process that started them.
struct Pools {
    process: u32,
    pools: Vec<(usize, Arc<ThreadPool>)>,
}

/// The pool of `threads` workers, started the first time that count is asked for and
/// kept for the life of the process (its workers sleep between loops); `None` where the
/// system refuses the threads, and the loop then runs on the calling thread.
fn pool_of(threads: usize) -> Option<Arc<ThreadPool>> {
    static POOLS: Mutex<Pools> = Mutex::new(Pools {
        process: 0,
        pools: Vec::new(),
    });
    let mut guard = lock(&POOLS);
    let process = std::process::id();
    if guard.process != process {
        // A child forked from a process with pools has their records but not their
        // threads: a loop posted to them would wait for ever. They are forgotten (not
        // dropped: dropping signals threads that are not there) and started anew.
        std::mem::forget(std::mem::take(&mut guard.pools));
        guard.process = process;
    }
    let pools = &mut guard.pools;
    if let Some((_, pool)) = pools.iter().find(|(n, _)| *n == threads) {
        return Some(Arc::clone(pool));
    }
    let pool = ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(move |i| format!("geom-{threads}-{i}"))
        .build()
        .ok()?;
    let pool = Arc::new(pool);
    pools.push((threads, Arc::clone(&pool)));
    Some(pool)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::panic::catch_unwind;

    #[test]
    fn every_index_runs_once_on_any_thread_count() {
        for threads in [0, 1, 2, 3, 8] {
            for count in [0, 1, 2, 7, 100] {
                let runs: Vec<AtomicUsize> = (0..count).map(|_| AtomicUsize::new(0)).collect();
                for_each_index(count, threads, |i| {
                    runs[i].fetch_add(1, Ordering::Relaxed);
                });
                assert!(runs.iter().all(|r| r.load(Ordering::Relaxed) == 1));
            }
        }
    }

    #[test]
    fn results_come_in_index_order() {
        let squares = map_indexed(50, 4, |i| i * i);
        assert_eq!(squares, (0..50).map(|i| i * i).collect::<Vec<_>>());
    }

    #[test]
    fn a_panic_in_an_item_reaches_the_caller_and_the_pool_goes_on() {
        let outcome = catch_unwind(|| {
            for_each_index(64, 3, |i| {
                if i == 40 {
                    panic!("item 40");
                }
            })
        });
        assert!(outcome.is_err());
        assert_eq!(map_indexed(10, 3, |i| i + 1)[9], 10);
    }

    #[test]
    fn items_see_one_thread_and_the_count_is_restored() {
        with_threads(4, || {
            assert_eq!(threads(), 4);
            let inside = map_indexed(8, 4, |_| threads());
            assert!(inside.iter().all(|&t| t == 1));
            assert_eq!(threads(), 4);
        });
        assert_eq!(threads(), 1);
    }

    #[test]
    fn the_parallel_sort_is_the_stable_sort() {
        // Few distinct keys (many ties, which a stable sort must keep in order) and long
        // sorted runs, as the grid conversion's points come.
        let mut next = crate::test_rng::uniform(7);
        let items: Vec<(u32, u32)> = (0..300_000u32)
            .map(|i| {
                let k = if i % 3 == 0 {
                    i / 50
                } else {
                    next(1000) as u32
                };
                (k, i)
            })
            .collect();
        let mut expected = items.clone();
        expected.sort_by_key(|&(k, _)| k);
        for threads in [1, 2, 3, 8] {
            let mut sorted = items.clone();
            with_threads(threads, || sort_by_key(&mut sorted, |&(k, _)| k));
            assert_eq!(sorted, expected, "{threads} threads");
        }
    }

    #[test]
    fn a_large_operation_is_the_same_on_any_thread_count() {
        use crate::{boolean, BoolOp, Operand, Options, RingsView};
        // Two circles of 20,000 vertices whose coordinates mostly round on the grid: the
        // grid conversion, the sort of rounded vertices and the exact-vertex lookup all
        // run over the threads.
        let circle = |cx: f64| -> Vec<[f64; 2]> {
            (0..20_000)
                .map(|i| {
                    let t = i as f64 * std::f64::consts::TAU / 20_000.0;
                    [cx + t.cos(), 0.3 * t.sin()]
                })
                .collect()
        };
        let (a, b) = (circle(0.0), circle(0.7));
        fn view(c: &[[f64; 2]]) -> Operand<'_> {
            Operand::new(RingsView {
                coords: c,
                ring_offsets: &[0, 20_000],
                polygon_offsets: &[0, 1],
            })
        }
        let (a, b) = (view(&a), view(&b));
        for op in [BoolOp::Union, BoolOp::Xor] {
            let one = boolean(op, &a, &b, &Options::default()).unwrap();
            assert!(one.polygons.area() > 0.0);
            for threads in [2, 3, 8] {
                let many = with_threads(threads, || boolean(op, &a, &b, &Options::default()));
                assert_eq!(many.unwrap(), one, "{op:?} on {threads} threads");
            }
        }
    }

    #[test]
    fn loops_from_many_callers_at_once() {
        std::thread::scope(|scope| {
            for k in 0..4 {
                scope.spawn(move || {
                    for _ in 0..20 {
                        let sum: usize = map_indexed(30, 3, |i| i * k).iter().sum();
                        assert_eq!(sum, k * 435);
                    }
                });
            }
        });
    }
}
