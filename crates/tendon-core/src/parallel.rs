//! An ordered parallel map on scoped threads in which the calling thread works too.
//!
//! Why not rayon's pool for short batches: after the pool has been idle while the caller was
//! busy (a Python loop, say), its woken workers were seen to share one core for the whole of a
//! few-millisecond batch (the measurement: benches/README.md, "Choices these benches settled").
//! A fresh thread is placed on the idlest core when it is spawned, and the caller, already
//! running, takes its share at once.

use std::sync::atomic::{AtomicUsize, Ordering};

/// `f(0), …, f(count − 1)` on `threads` threads (the caller one of them, at most `count`),
/// each taking the next index from a shared counter; the results in index order, whatever the
/// thread count. A panic in `f` is resumed in the caller.
pub fn ordered_map<T: Send>(count: usize, threads: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let threads = threads.clamp(1, count.max(1));
    if threads == 1 {
        return (0..count).map(f).collect();
    }
    let next = AtomicUsize::new(0);
    let run = || {
        let mut out = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= count {
                return out;
            }
            out.push((i, f(i)));
        }
    };
    let parts: Vec<Vec<(usize, T)>> = std::thread::scope(|s| {
        let helpers: Vec<_> = (1..threads).map(|_| s.spawn(run)).collect();
        let mut parts = vec![run()];
        for h in helpers {
            match h.join() {
                Ok(part) => parts.push(part),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        parts
    });
    let mut slots: Vec<Option<T>> = (0..count).map(|_| None).collect();
    for (i, t) in parts.into_iter().flatten() {
        slots[i] = Some(t);
    }
    slots
        .into_iter()
        .map(|t| t.expect("every index was taken once"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_are_in_index_order_for_any_thread_count() {
        let want: Vec<usize> = (0..1000).map(|i| i * i).collect();
        for threads in [1, 2, 3, 8, 2000] {
            assert_eq!(ordered_map(1000, threads, |i| i * i), want);
        }
        assert!(ordered_map(0, 4, |i| i).is_empty());
    }

    #[test]
    #[should_panic(expected = "index 7")]
    fn a_panic_reaches_the_caller() {
        ordered_map(100, 2, |i| {
            if i == 7 {
                panic!("index 7");
            }
            i
        });
    }
}
