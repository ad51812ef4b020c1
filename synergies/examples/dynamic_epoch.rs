//! Times training epochs of the dynamic model (the Rust half of bench/dynamic_epoch.py).
//!
//! `cargo run --release -p synergrasp-synergies --example dynamic_epoch -- DATA.npz [EPOCHS] [--synthetic]`
//!
//! With `--synthetic`, first writes a synthetic data set of the paper's size (7 grasp types x 67
//! smooth rising patterns = 469 grasps) to DATA.npz. Then, for batch pieces 1 and 2 and rayon pools
//! of 1 and 2 threads, runs one warm-up and EPOCHS timed full-loss epochs (the default batch size and
//! split) and prints one JSON line: the seconds per epoch (median) of each setting and the training
//! indices, so that the PyTorch side runs on the same grasps.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

use std::time::Instant;

use synergrasp_synergies::dynamic::{DynamicConfig, Trainer};
use synergrasp_test_support::synthetic::synthetic;
use synergrasp_synergies::Dataset;


fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().expect("usage: dynamic_epoch DATA.npz [EPOCHS] [--synthetic]").clone();
    let epochs: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(5);
    if args.iter().any(|a| a == "--synthetic") {
        synthetic(67, 1).save(&path).unwrap();
    }
    let ds = Dataset::load(&path).unwrap();
    let mut results = Vec::new();
    let mut train = Vec::new();
    for chunks in [1usize, 2] {
        for threads in [1usize, 2] {
            let cfg = DynamicConfig { batch_chunks: chunks, ..DynamicConfig::default() };
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let mut t = Trainer::new(&ds, &cfg).unwrap();
            train = t.model().split.train.clone();
            let mut times = pool.install(|| {
                t.epoch(true);
                (0..epochs)
                    .map(|_| {
                        let s = Instant::now();
                        std::hint::black_box(t.epoch(true));
                        s.elapsed().as_secs_f64()
                    })
                    .collect::<Vec<f64>>()
            });
            times.sort_by(f64::total_cmp);
            let med = times[times.len() / 2];
            eprintln!("rust: batch pieces {chunks}, threads {threads}: {:.4} s per epoch (median of {epochs}; min {:.4})", med, times[0]);
            results.push(serde_json::json!({"batch_chunks": chunks, "threads": threads, "epoch_s": med, "epoch_s_min": times[0]}));
        }
    }
    println!("{}", serde_json::json!({"rust": results, "train": train, "batch_size": DynamicConfig::default().batch_size}));
}
