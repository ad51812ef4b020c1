//! The dynamic model's hot paths: one decoder step (the environment's), one training epoch.
//!
//! `cargo bench -p synergrasp-synergies --bench dynamic`

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel, Trainer};
use synergrasp_test_support::synthetic::synthetic;
use synergrasp_synergies::NUM_STEPS;


fn bench(c: &mut Criterion) {
    let m = DynamicModel::init(&DynamicConfig::default(), 32.4);
    let mut dec = m.decoder();
    let mut s = [0.1f32; 8];
    let mut out = [0.0f32; 18];
    c.bench_function("dynamic_decoder_step", |b| {
        b.iter(|| {
            if dec.steps() == NUM_STEPS {
                dec.reset();
            }
            s[0] += 1e-3;
            dec.step_into(black_box(&s), &mut out);
            black_box(&out);
        })
    });
    let ds = synthetic(67, 1);
    for chunks in [1usize, 2] {
        let cfg = DynamicConfig { batch_chunks: chunks, ..DynamicConfig::default() };
        let mut t = Trainer::new(&ds, &cfg).unwrap();
        let mut g = c.benchmark_group("dynamic_epoch");
        g.sample_size(10);
        g.bench_function(format!("full_loss_469_grasps_batch{}_chunks{chunks}", cfg.batch_size), |b| b.iter(|| black_box(t.epoch(true))));
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
