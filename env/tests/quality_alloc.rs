//! The hot path allocates nothing after warm-up (a counting global allocator).
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

mod quality_common;
use quality_common::*;
use synergrasp_env::quality::{QualityParams, QualitySolver};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(p, l, n) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

fn epsilon_allocates_nothing_after_warm_up() {
    let mut rng = rng(11);
    let probs: Vec<_> = (0..16)
        .map(|_| (cylinder_contacts(&mut rng, 18, [0.0; 3], 0.03, 0.06, (0.5, 10.0)), QualityParams { torque_scale: 15.0, ..QualityParams::default() }))
        .collect();
    let mut s = QualitySolver::new();
    for _ in 0..2 {
        for (c, p) in &probs {
            s.evaluate(c, p).unwrap();
        }
    }
    let before = ALLOCS.load(Ordering::Relaxed);
    let mut sum = 0.0;
    for (c, p) in &probs {
        let q = s.evaluate(c, p).unwrap();
        sum += q.epsilon + q.epsilon_cone;
    }
    let after = ALLOCS.load(Ordering::Relaxed);
    assert!(sum > 0.0);
    assert_eq!(after - before, 0, "allocations in {} warm calls", probs.len());
}

// harness = false (Cargo.toml): libtest's main thread allocates while it waits for a test
// (4 allocations, seen in CI), and the counter counts every thread
fn main() {
    epsilon_allocates_nothing_after_warm_up();
    println!("test epsilon_allocates_nothing_after_warm_up ... ok");
}
