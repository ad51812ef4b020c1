//! The dynamic model: determinism, training on synthetic patterns, step-wise decoding, the file.
#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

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

#[test]
fn separation_accuracy_by_hand() {
    use synergrasp_synergies::metrics::separation_accuracy;
    // A at 0, 0.1, 0.2; B at 1.0, 1.1, 5.0. Left out, B's 1.0 sees B's centroid at 3.05 and A's at
    // 0.1 (wrong), B's 1.1 sees 3.0 and 0.1 (wrong); all others are right: 4 / 6.
    let x = [0.0, 0.1, 0.2, 1.0, 1.1, 5.0];
    let l = [1u8, 1, 1, 2, 2, 2];
    assert!((separation_accuracy(&x, 1, &l).unwrap() - 4.0 / 6.0).abs() < 1e-12);
    // Two well separated 2-D clusters and a singleton class (which counts as wrong).
    let x = [0.0, 0.0, 0.1, 0.0, 0.0, 0.1, 5.0, 5.0, 5.1, 5.0, 9.0, 9.0];
    let l = [1u8, 1, 1, 2, 2, 3];
    assert!((separation_accuracy(&x, 2, &l).unwrap() - 5.0 / 6.0).abs() < 1e-12);
    assert!(separation_accuracy(&x, 3, &l).is_err());
}

#[test]
fn dynamic_space_per_type_models_and_generation() {
    use synergrasp_synergies::dynamic::{DynamicTemporal, temporal::final_latents};
    use synergrasp_synergies::gmm::{GmmConfig, SampleConfig};
    let ds = data();
    let m = DynamicModel::train(&ds, &short(20, 0), |_| {}).unwrap();
    let tm = DynamicTemporal::fit(&m, &ds, &GmmConfig::default(), &SampleConfig::default()).unwrap();
    assert_eq!(tm.types.len(), 3);
    let enc = m.encode_means(&ds.forces);
    for t in &tm.types {
        let idx = ds.indices_of_type(t.feix_id);
        assert_eq!(t.num_grasps, idx.len());
        for i in [0, 20, 45] {
            for k in 0..LATENT {
                let mean = idx.iter().map(|&g| enc[g][i][k] as f64).sum::<f64>() / idx.len() as f64;
                assert!((t.pooled_mean[i][k] - mean).abs() < 1e-6);
                assert!(t.pooled_var[i][k] >= 0.0);
            }
        }
        assert_eq!(tm.mean_trajectory(t.feix_id).unwrap().len(), NUM_STEPS);
        let a = tm.generate(&m, t.feix_id, 3, 9).unwrap();
        assert_eq!(a, tm.generate(&m, t.feix_id, 3, 9).unwrap());
        assert_ne!(a, tm.generate(&m, t.feix_id, 3, 10).unwrap());
        assert!(a.iter().flatten().flatten().all(|v| (0.0..=1.0).contains(v)));
    }
    assert!(tm.type_model(99).is_err());
    assert_eq!(final_latents(&m, &ds.forces[..2]).len(), 2 * LATENT);
}

#[test]
fn early_stopping_keeps_the_best_validation_weights() {
    let ds = data();
    let cfg = DynamicConfig { val_every: 1, early_stopping_patience: Some(2), learning_rate: 0.05, ..short(40, 0) };
    let mut reports = Vec::new();
    let m = DynamicModel::train(&ds, &cfg, |r| reports.push(r.clone())).unwrap();
    let vals: Vec<f64> = reports.iter().map(|r| r.val_rmse.unwrap()).collect();
    let (best_epoch, best) = vals.iter().enumerate().fold((0, f64::INFINITY), |a, (i, &v)| if v < a.1 { (i + 1, v) } else { a });
    eprintln!("ran {} epochs, best {best:.4} at {best_epoch}", reports.len());
    assert!(reports.len() < 40, "a large step overshoots, so validation stops improving before epoch 40");
    assert_eq!(reports.len(), best_epoch + 2, "stops after 2 evaluations without improvement");
    assert_eq!(m.epochs_trained, best_epoch);
    let val: Vec<Pattern> = m.split.val.iter().map(|&i| ds.forces[i]).collect();
    assert_eq!(m.reconstruction_rmse(&val), best);
}
