//! A synthetic data set of the paper's size for timing the dynamic model (the synergies crate's
//! `benches/dynamic.rs` and `examples/dynamic_epoch.rs`).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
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
                for (c, v) in f.iter_mut().enumerate() {
                    let on = g.channels.contains(c) as u8 as f64;
                    *v = (on * level * (1.0 - (-(6.0 * (t - 0.02 * c as f64)).max(0.0)).exp()) + 0.01 * rng.random::<f64>()) as f32;
                }
            }
            ds.forces.push(p);
            ds.grasp_type.push(g.feix_id);
            ds.object_id.push(ds.len() % 14);
        }
    }
    ds
}
