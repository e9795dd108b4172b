//! Proof that `TensionOptimizer::solve` performs no heap allocation after construction: a
//! counting global allocator records every allocation made by the solving thread.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use tendon_core::tension::synthetic::{Shape, instance};
use tendon_core::tension::{Settings, Status, TensionOptimizer, WarmStartMode};

struct Counting;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    COUNT.with(|c| c.get())
}

#[test]
fn solve_does_not_allocate() {
    for mode in [WarmStartMode::Parameters, WarmStartMode::Forces] {
        let mut shape = Shape::hand();
        shape.disturbance = 0.5;
        // Several instances of the same dimensions, as a control loop would pass them.
        let instances: Vec<_> = (0..6).map(|seed| instance(&shape, seed)).collect();
        let settings = Settings {
            warm_start_mode: mode,
            ..Settings::default()
        };
        let mut opt = TensionOptimizer::new(&instances[0].0, settings).unwrap();
        let mut statuses = Vec::with_capacity(64);
        let before = allocations();
        for round in 0..3 {
            for (_, p, basis) in &instances {
                let sol = opt.solve(p, basis.as_view(), round > 0).unwrap();
                statuses.push(sol.status);
            }
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "solve allocated {} times",
            after - before
        );
        // The solves did real work and finished.
        assert!(statuses.contains(&Status::Converged), "{statuses:?}");
        assert!(
            statuses.iter().all(|s| *s != Status::IterationCap),
            "{statuses:?}"
        );
    }
}
