//! The real-time tension distribution performs no heap allocation per call: a counting global
//! allocator (this test binary only) sees zero allocations across many calls.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use tendon_core::inverse::RealtimeDistributor;
use tendon_core::{NormalizedMatrix, StructureMatrix};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn realtime_distribute_does_not_allocate() {
    // Ludvig (34) for n = 6: a feasible 6×7 structure.
    let n = 6;
    let a = StructureMatrix::from(&NormalizedMatrix::family_34(n).unwrap());
    let mut rt = RealtimeDistributor::new(&a, 0.1, Some(1e6)).unwrap();
    let mut out = [0.0; 7];
    let mut tau = [0.0; 6];
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let mut checksum = 0.0;
    for k in 0..10_000 {
        for (i, t) in tau.iter_mut().enumerate() {
            *t = ((k * 7 + i * 13) % 17) as f64 / 8.0 - 1.0;
        }
        checksum += rt.distribute(&tau, &mut out).unwrap();
        // Bad lengths are reported without allocating too.
        assert!(rt.distribute(&tau[..5], &mut out).is_err());
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations during 20000 calls");
    assert!(checksum.is_finite() && out.iter().all(|&f| f >= 0.1 - 1e-12));
}
