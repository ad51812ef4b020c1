//! The hot paths allocate nothing: the static decoder and the GMR mean/covariance.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

mod common;

use synergrasp_synergies::static_model::{StaticConfig, StaticModel};

use synergrasp_test_support::counting::{assert_counting, counted, run_tests};

synergrasp_test_support::counting_allocator!();

fn decoder_and_gmr_do_not_allocate() {
    let ds = common::synthetic_dataset(&["tripod", "lateral"], 10, 2);
    let (m, _) = StaticModel::fit(&ds, &StaticConfig::default()).unwrap();
    let gmr = &m.type_model(14).unwrap().gmr;
    let s = [0.1f32; 8];
    let mut f = [0.0f32; 18];
    let mut mean = [0.0f64; 8];
    let mut cov = [0.0f64; 64];
    assert_counting();
    let (acc, n) = counted(|| {
        let mut acc = 0.0f32;
        for i in 0..1000 {
            m.pca.decode_into(&s, &mut f);
            gmr.mean_cov_into(i as f64 / 999.0, &mut mean, &mut cov);
            gmr.mean_into(i as f64 / 999.0, &mut mean);
            acc += f[3] + mean[0] as f32;
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "allocations on the hot path");
}

// without libtest (harness = false): see counting_alloc.rs
fn main() {
    run_tests(&[("decoder_and_gmr_do_not_allocate", decoder_and_gmr_do_not_allocate)]);
}
