//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh path in a per-process temporary folder.
pub fn temp_path(name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("synergrasp-synergies-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{}-{}", N.fetch_add(1, Ordering::Relaxed), name))
}

/// The project's Python (scripts/setup creates `.venv` with numpy).
pub fn python() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python");
    assert!(p.exists(), "{} is missing: run scripts/setup, which creates the project's Python environment with numpy", p.display());
    p
}

/// Runs a Python snippet with numpy; returns its stdout; panics with its stderr on failure.
pub fn run_python(code: &str, args: &[&str]) -> String {
    let out = Command::new(python()).arg("-c").arg(code).args(args).output().expect("cannot start python");
    assert!(out.status.success(), "python failed:\n{}\n--- code ---\n{code}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_synergies::taxonomy::grasp_by_name;
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, Pattern};

/// A synthetic data set with human-like structure: per grasp type, its loaded channels rise
/// smoothly (staggered onsets, random plateau and speed) to a plateau; the others stay near zero.
pub fn synthetic_dataset(types: &[&str], per_type: usize, seed: u64) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut ds = Dataset::new(32.4);
    for name in types {
        let g = grasp_by_name(name).unwrap();
        for _ in 0..per_type {
            let level = 0.3 + 0.3 * rng.random::<f64>();
            let speed = 4.0 + 4.0 * rng.random::<f64>();
            let onset: Vec<f64> = (0..NUM_CHANNELS).map(|c| 0.05 * (c % 5) as f64 + 0.05 * rng.random::<f64>()).collect();
            let share: Vec<f64> = (0..NUM_CHANNELS).map(|_| 0.6 + 0.4 * rng.random::<f64>()).collect();
            let mut p: Pattern = [[0.0; NUM_CHANNELS]; NUM_STEPS];
            for (i, f) in p.iter_mut().enumerate() {
                let t = i as f64 / 45.0;
                for c in 0..NUM_CHANNELS {
                    let v = if g.channels.contains(c) {
                        let x = ((t - onset[c]) * speed).max(0.0);
                        level * share[c] * (1.0 - (-x).exp())
                    } else {
                        0.0
                    };
                    f[c] = (v + 0.003 * rng.random::<f64>()).clamp(0.0, 1.0) as f32;
                }
            }
            ds.forces.push(p);
            ds.grasp_type.push(g.feix_id);
            ds.object_id.push(ds.len() % 14);
        }
    }
    ds
}
