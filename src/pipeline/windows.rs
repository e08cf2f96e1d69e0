//! The order in which the threads take the grid's row windows when a
//! pass sums each pair once (`pairs_once`).
//!
//! Window r is grid rows r and r + 1: the particles a of row r add their
//! pairs' shares to slots in rows r and r + 1 (the cells are as wide as
//! the list's radius). Windows r and r + 1 share a row, so they must not
//! run at once, and for the sums to be the same whatever the thread
//! count, every row's slots must receive the shares of its two windows in
//! one fixed order: the even window's first, then the odd one's.
//!
//! Until 24 December 2026 the even windows all ran, then the odd ones,
//! with a barrier between: with a dozen windows of unequal work per
//! parity, one thread often sat idle at each barrier. Here each odd
//! window waits only for its two even neighbours, and the windows are
//! handed out in an order in which those come first (E0, E2, O1, E4, O3,
//! ...), so a thread that finishes early takes the next window instead
//! of waiting for the slowest. Each row's slots receive their shares in
//! the same order as before: the same bits.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The order in which the `n` windows are handed out: the even windows
/// in turn, each odd window r right after the even window r + 1 (its
/// last dependency) has been handed out.
fn handing_order(n: usize) -> Vec<usize> {
    let mut order = Vec::with_capacity(n);
    for r in (0..n).step_by(2) {
        order.push(r);
        if r >= 1 {
            order.push(r - 1);
        }
    }
    if n > 0 && n.is_multiple_of(2) {
        order.push(n - 1);
    }
    order
}

/// Runs `window(r)` for every window r in 0..n on every thread of the
/// current pool: window r never runs at the same time as r - 1 or r + 1,
/// and an odd window only after its even neighbours have finished.
///
/// No deadlock: a thread waits only for windows handed out before its
/// own, to a thread that is running them (a window's body does not wait
/// or call into the pool), so the earliest unfinished window can always
/// proceed. A window that panics still counts as finished, so the others
/// end and the panic reaches the caller.
pub(super) fn each_row_window(n: usize, window: impl Fn(usize) + Sync) {
    let order = handing_order(n);
    let done: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
    let next = AtomicUsize::new(0);
    rayon::broadcast(|_| {
        while let Some(&r) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
            if r % 2 == 1 {
                for d in [r - 1, r + 1] {
                    if d < n {
                        wait_for(&done[d]);
                    }
                }
            }
            let _finished = Finished(&done[r]);
            window(r);
        }
    });
}

/// Sets its flag when dropped: at the end of a window, or while a panic
/// unwinds through it.
struct Finished<'f>(&'f AtomicBool);

impl Drop for Finished<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// Waits until `flag` is set: spinning a little, then yielding the core
/// (a pool with more threads than cores).
fn wait_for(flag: &AtomicBool) {
    let mut spins = 0u32;
    while !flag.load(Ordering::Acquire) {
        if spins < 1 << 10 {
            std::hint::spin_loop();
            spins += 1;
        } else {
            std::thread::yield_now();
        }
    }
}

/// A slice that the windows each borrow a part of, mutably: the parts of
/// windows that run at once are disjoint (`each_row_window`).
pub(super) struct Shared<T> {
    ptr: *mut T,
    len: usize,
}

// SAFETY: `Shared` hands out `&mut` parts of a slice of `T: Send`; the
// caller guarantees that parts in use at the same time are disjoint.
unsafe impl<T: Send> Sync for Shared<T> {}

impl<T> Shared<T> {
    pub(super) fn new(v: &mut [T]) -> Self {
        Shared {
            ptr: v.as_mut_ptr(),
            len: v.len(),
        }
    }

    /// The part start..end.
    ///
    /// # Safety
    /// No other part overlapping start..end may be in use until the
    /// returned one is dropped, and the slice `new` took must outlive it.
    #[allow(clippy::mut_from_ref)]
    pub(super) unsafe fn part(&self, start: usize, end: usize) -> &mut [T] {
        assert!(
            start <= end && end <= self.len,
            "a window outside its slice"
        );
        // SAFETY: in bounds (asserted); exclusive by the caller's promise.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(start), end - start) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn every_window_once_with_odd_ones_after_their_even_neighbours() {
        for n in 0..9 {
            let order = handing_order(n);
            let mut sorted = order.clone();
            sorted.sort();
            assert_eq!(sorted, (0..n).collect::<Vec<_>>(), "n = {n}");
            for (k, &r) in order.iter().enumerate() {
                if r % 2 == 1 {
                    for d in [r - 1, r + 1].into_iter().filter(|&d| d < n) {
                        let at = order.iter().position(|&x| x == d).unwrap();
                        assert!(at < k, "n = {n}: window {r} handed out before {d}");
                    }
                }
            }
        }
    }

    #[test]
    fn each_row_gets_its_even_window_first_on_any_pool() {
        for threads in [1, 2, 3, 5] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let n = 11;
            // Which windows touched each row, in the order they did.
            let rows: Vec<Mutex<Vec<usize>>> = (0..=n).map(|_| Mutex::new(Vec::new())).collect();
            let running: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
            pool.install(|| {
                each_row_window(n, |r| {
                    running[r].store(true, Ordering::SeqCst);
                    for d in [r.wrapping_sub(1), r + 1] {
                        if d < n {
                            assert!(!running[d].load(Ordering::SeqCst), "{r} beside {d}");
                        }
                    }
                    std::thread::sleep(std::time::Duration::from_micros(200 * (r as u64 % 3)));
                    rows[r].lock().unwrap().push(r);
                    rows[r + 1].lock().unwrap().push(r);
                    running[r].store(false, Ordering::SeqCst);
                })
            });
            for (row, w) in rows.iter().enumerate() {
                let w = w.lock().unwrap().clone();
                let mut expect: Vec<usize> = [row.wrapping_sub(1), row]
                    .into_iter()
                    .filter(|&r| r < n)
                    .collect();
                expect.sort_by_key(|r| r % 2);
                assert_eq!(w, expect, "row {row} on {threads} threads");
            }
        }
    }
}
