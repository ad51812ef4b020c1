//! The dynamic decoder's step allocates nothing.

use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel};

use synergrasp_test_support::counting::{assert_counting, counted, run_tests};

synergrasp_test_support::counting_allocator!();

fn decoder_step_does_not_allocate() {
    let m = DynamicModel::init(&DynamicConfig::default(), 32.4);
    let mut dec = m.decoder();
    let mut out = [0.0f32; 18];
    assert_counting();
    let (acc, n) = counted(|| {
        let mut acc = 0.0f32;
        for ep in 0..20 {
            dec.reset();
            for i in 0..46 {
                let s = [0.01 * (i + ep) as f32; 8];
                let f = dec.step(&s);
                dec.step_into(&s, &mut out);
                acc += f[3] + out[7];
            }
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "allocations in reset/step");
}

// without libtest (harness = false): see counting_alloc.rs
fn main() {
    run_tests(&[("decoder_step_does_not_allocate", decoder_step_does_not_allocate)]);
}
