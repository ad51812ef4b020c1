//! The dynamic decoder's step allocates nothing.

use std::sync::atomic::Ordering;

use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel};

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::ALLOCS;

fn decoder_step_does_not_allocate() {
    let m = DynamicModel::init(&DynamicConfig::default(), 32.4);
    let mut dec = m.decoder();
    let mut out = [0.0f32; 18];
    let mut acc = 0.0f32;
    let before = ALLOCS.load(Ordering::Relaxed);
    for ep in 0..20 {
        dec.reset();
        for i in 0..46 {
            let s = [0.01 * (i + ep) as f32; 8];
            let f = dec.step(&s);
            dec.step_into(&s, &mut out);
            acc += f[3] + out[7];
        }
    }
    let after = ALLOCS.load(Ordering::Relaxed);
    assert!(acc.is_finite());
    assert!(before > 0, "the counting allocator is in use");
    assert_eq!(after - before, 0, "allocations in reset/step");
}

// harness = false (Cargo.toml): libtest's main thread allocates while it waits for a test
// (4 allocations, seen in CI), and the counter counts every thread
fn main() {
    decoder_step_does_not_allocate();
    println!("test decoder_step_does_not_allocate ... ok");
}
