//! The dynamic model: determinism, training on synthetic patterns, step-wise decoding, the file.

mod common;

use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel, LATENT, Split, Trainer};
use synergrasp_synergies::{Dataset, NUM_STEPS, Pattern, SynergiesError};

fn data() -> Dataset {
    common::synthetic_dataset(&["tripod", "lateral", "power_disk"], 10, 5)
}

fn short(epochs_pretrain: usize, epochs_full: usize) -> DynamicConfig {
    DynamicConfig { epochs_pretrain, epochs_full, batch_size: 8, ..DynamicConfig::default() }
}

#[test]
fn split_is_stratified_disjoint_and_seeded() {
    let ds = common::synthetic_dataset(&["tripod", "lateral", "power_disk"], 20, 1);
    let s = Split::stratified(&ds, 0.8, 0.1, 3).unwrap();
    let mut all: Vec<usize> = s.train.iter().chain(&s.val).chain(&s.test).copied().collect();
    all.sort_unstable();
    assert_eq!(all, (0..ds.len()).collect::<Vec<_>>());
    for g in ds.grasp_types_present() {
        let count = |v: &[usize]| v.iter().filter(|&&i| ds.grasp_type[i] == g).count();
        assert_eq!((count(&s.train), count(&s.val), count(&s.test)), (16, 2, 2));
    }
    assert_eq!(s, Split::stratified(&ds, 0.8, 0.1, 3).unwrap());
    assert_ne!(s, Split::stratified(&ds, 0.8, 0.1, 4).unwrap());
    assert!(Split::stratified(&ds, 0.8, 0.3, 3).is_err());
}

#[test]
fn training_is_deterministic_for_a_seed_and_independent_of_threads() {
    let ds = data();
    let cfg = short(2, 2);
    let run = |threads: usize, cfg: &DynamicConfig| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| DynamicModel::train(&ds, cfg, |_| {}).unwrap())
    };
    let a = run(2, &cfg);
    let b = run(2, &cfg);
    let c = run(1, &cfg);
    assert_eq!(a.params, b.params, "same seed, same weights");
    assert_eq!(a.params, c.params, "one thread or two: same weights");
    assert_eq!(a.to_bytes().unwrap(), c.to_bytes().unwrap());
    let d = run(2, &DynamicConfig { seed: 1, ..cfg.clone() });
    assert_ne!(a.params, d.params, "another seed, other weights");
    assert_eq!(a.epochs_trained, 4);
}

#[test]
fn training_lowers_the_loss_and_reconstructs_synthetic_patterns() {
    let ds = data();
    // A larger step than the paper's 1e-3 so that a few seconds of training suffice.
    let cfg = DynamicConfig { batch_size: 6, learning_rate: 5e-3, ..DynamicConfig::default() };
    let mut t = Trainer::new(&ds, &cfg).unwrap();
    let train: Vec<Pattern> = t.model().split.train.iter().map(|&i| ds.forces[i]).collect();
    let rmse0 = t.model().reconstruction_rmse(&train);
    let first = t.epoch(false).recon;
    let mut last = first;
    for _ in 0..299 {
        last = t.epoch(false).recon;
    }
    let full_first = t.epoch(true);
    let mut full_last = full_first;
    for _ in 0..49 {
        full_last = t.epoch(true);
    }
    let rmse = t.model().reconstruction_rmse(&train);
    // The patterns' own spread: RMSE of predicting every value by the data set's mean frame.
    let mut mean = [0.0f64; 18];
    for p in &train {
        for f in p {
            for c in 0..18 {
                mean[c] += f[c] as f64 / (train.len() * NUM_STEPS) as f64;
            }
        }
    }
    let spread = (train.iter().flat_map(|p| p.iter()).map(|f| (0..18).map(|c| (f[c] as f64 - mean[c]).powi(2)).sum::<f64>()).sum::<f64>()
        / (train.len() * NUM_STEPS * 18) as f64)
        .sqrt();
    eprintln!(
        "recon loss {first:.5} -> {last:.5}; full loss {:.5} -> {:.5}; train RMSE {rmse0:.4} -> {rmse:.4} (mean-frame RMSE {spread:.4})",
        full_first.total(),
        full_last.total()
    );
    assert!(last < 0.2 * first, "reconstruction loss {first} -> {last}");
    assert!(full_last.total() < full_first.total());
    assert!(rmse < 0.05, "reconstruction RMSE {rmse} of the max force");
    assert!(rmse < 0.4 * spread, "RMSE {rmse} against the mean-frame RMSE {spread}");
}

#[test]
fn step_decoder_matches_the_batched_decoder() {
    let ds = data();
    let m = DynamicModel::train(&ds, &short(3, 0), |_| {}).unwrap();
    let lat = m.encode_means(&ds.forces[..2]);
    let seqs: Vec<Vec<[f32; LATENT]>> = lat.iter().map(|l| l.to_vec()).collect();
    let batched = m.decode(&seqs);
    let rec = m.reconstruct(&ds.forces[..2]);
    let mut dec = m.decoder();
    for (k, seq) in seqs.iter().enumerate() {
        dec.reset();
        for (t, s) in seq.iter().enumerate() {
            let f = dec.step(s);
            for c in 0..18 {
                assert!((f[c] - batched[k][t][c]).abs() < 1e-5, "step {t} channel {c}: {} vs {}", f[c], batched[k][t][c]);
                assert!((f[c] - rec[k][t][c]).abs() < 1e-5);
            }
        }
        assert_eq!(dec.steps(), NUM_STEPS);
    }
}

#[test]
fn model_file_round_trips_bitwise_and_corruption_names_the_file() {
    let ds = data();
    let m = DynamicModel::train(&ds, &short(1, 1), |_| {}).unwrap();
    let path = common::temp_path("dynamic.safetensors");
    m.save(&path).unwrap();
    let back = DynamicModel::load(&path).unwrap();
    assert_eq!(back, m);
    assert!(back.params.iter().zip(&m.params).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert_eq!(back.to_bytes().unwrap(), std::fs::read(&path).unwrap());
    let h = back.header();
    assert_eq!(h.dataset_hash, ds.content_hash());
    assert_eq!(h.split_seed, 0);
    assert_eq!(h.architecture.encoder_units, vec![18, 13]);

    let mut bytes = std::fs::read(&path).unwrap();
    let n = bytes.len();
    bytes[n - 10] ^= 0x55;
    let bad = common::temp_path("corrupt.safetensors");
    std::fs::write(&bad, &bytes).unwrap();
    let e = DynamicModel::load(&bad).unwrap_err();
    assert!(matches!(e, SynergiesError::Format { .. }), "{e}");
    assert!(e.to_string().contains(&bad.display().to_string()) && e.to_string().contains("corrupt"), "{e}");
    std::fs::write(&bad, &bytes[..n / 2]).unwrap();
    let e = DynamicModel::load(&bad).unwrap_err();
    assert!(e.to_string().contains(&bad.display().to_string()), "{e}");
    let e = DynamicModel::load(common::temp_path("missing.safetensors")).unwrap_err();
    assert!(matches!(e, SynergiesError::Io { .. }), "{e}");
}
