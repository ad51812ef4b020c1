//! The hot path allocates nothing after warm-up (a counting global allocator).
mod quality_common;
use quality_common::*;
use synergrasp_quality::{QualityParams, QualitySolver};

use synergrasp_test_support::counting::{assert_counting, counted, run_tests};

synergrasp_test_support::counting_allocator!();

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
    assert_counting();
    let (sum, n) = counted(|| {
        let mut sum = 0.0;
        for (c, p) in &probs {
            let q = s.evaluate(c, p).unwrap();
            sum += q.epsilon + q.epsilon_cone;
        }
        sum
    });
    assert!(sum > 0.0);
    assert_eq!(n, 0, "allocations in {} warm calls", probs.len());
}

// without libtest (harness = false): see synergrasp_test_support::counting
fn main() {
    run_tests(&[("epsilon_allocates_nothing_after_warm_up", epsilon_allocates_nothing_after_warm_up)]);
}
