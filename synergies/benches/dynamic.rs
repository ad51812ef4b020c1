//! The dynamic model's hot paths: one decoder step (the environment's), one training epoch.
//!
//! `cargo bench -p synergrasp-synergies --bench dynamic`

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel, Trainer};
use synergrasp_synergies::taxonomy::GRASP_TYPES;
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, Pattern};

/// `per_type` smooth rising patterns for each of 7 grasp types (the paper's data set size: 466).
pub fn synthetic(per_type: usize, seed: u64) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut ds = Dataset::new(32.4);
    for g in GRASP_TYPES.iter().take(7) {
        for _ in 0..per_type {
            let level = 0.2 + 0.5 * rng.random::<f64>();
            let mut p: Pattern = [[0.0; NUM_CHANNELS]; NUM_STEPS];
            for (i, f) in p.iter_mut().enumerate() {
                let t = i as f64 / 45.0;
                for c in 0..NUM_CHANNELS {
                    let on = g.channels.contains(c) as u8 as f64;
                    f[c] = (on * level * (1.0 - (-(6.0 * (t - 0.02 * c as f64)).max(0.0)).exp()) + 0.01 * rng.random::<f64>()) as f32;
                }
            }
            ds.forces.push(p);
            ds.grasp_type.push(g.feix_id);
            ds.object_id.push(ds.len() % 14);
        }
    }
    ds
}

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
        g.bench_function(format!("full_loss_469_grasps_batch32_chunks{chunks}"), |b| b.iter(|| black_box(t.epoch(true))));
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
