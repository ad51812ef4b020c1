//! The static model: fit, reproduction, generation, and its safetensors file.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

mod common;

use common::{synthetic_dataset, temp_path};
use synergrasp_synergies::static_model::{StaticConfig, StaticModel};
use synergrasp_synergies::taxonomy::grasp_by_name;
use synergrasp_synergies::{NUM_CHANNELS, NUM_STEPS, SynergiesError};

const TYPES: [&str; 3] = ["palmar_pinch", "tripod", "small_diameter"];

fn fitted() -> (synergrasp_synergies::Dataset, StaticModel) {
    let ds = synthetic_dataset(&TYPES, 30, 1);
    let (m, reports) = StaticModel::fit(&ds, &StaticConfig::default()).unwrap();
    assert_eq!(reports.len(), 3);
    for (_, r) in &reports {
        for w in r.objective.windows(2) {
            assert!(w[1] >= w[0] - 1e-12 * w[0].abs(), "{} -> {} ({:e}), {} iterations", w[0], w[1], w[1] - w[0], r.objective.len());
        }
    }
    (ds, m)
}

#[test]
fn save_load_is_bitwise_identical() {
    let (ds, m) = fitted();
    assert_eq!(m.dataset_hash, ds.content_hash());
    let p = temp_path("model.safetensors");
    m.save(&p).unwrap();
    let back = StaticModel::load(&p).unwrap();
    assert_eq!(back, m);
    // bit for bit: every f64 and the file's bytes
    let bits = |m: &StaticModel| {
        let mut v: Vec<u64> = m.pca.all_components().as_flattened().iter().chain(m.pca.mean()).chain(m.pca.variances()).map(|x| x.to_bits()).collect();
        v.push(m.max_force_n.to_bits());
        for t in &m.types {
            v.extend(t.gmm.weights().iter().chain(t.gmm.means()).chain(t.gmm.covariances()).map(|x| x.to_bits()));
        }
        v.extend([m.config.gmm.tol.to_bits(), m.config.gmm.reg_covar.to_bits(), m.config.sample.correlation_time.to_bits()]);
        v
    };
    assert_eq!(bits(&back), bits(&m));
    assert_eq!(back.to_bytes().unwrap(), std::fs::read(&p).unwrap());
    // and the generated patterns agree
    assert_eq!(back.generate(9, 3, 5).unwrap(), m.generate(9, 3, 5).unwrap());
}

#[test]
fn corrupt_and_truncated_files_are_errors_naming_the_file() {
    let (_, m) = fitted();
    let p = temp_path("model.safetensors");
    m.save(&p).unwrap();
    let b = std::fs::read(&p).unwrap();
    let check = |bytes: &[u8], what: &str| {
        let t = temp_path("bad.safetensors");
        std::fs::write(&t, bytes).unwrap();
        match StaticModel::load(&t) {
            Ok(_) => panic!("{what}: loaded a bad file"),
            Err(e) => assert!(e.to_string().contains(t.to_str().unwrap()), "{what}: {e}"),
        }
    };
    for cut in [0, 4, 8, 100, b.len() / 2, b.len() - 8, b.len() - 1] {
        check(&b[..cut], &format!("truncated at {cut}"));
    }
    let header_len = u64::from_le_bytes(b[..8].try_into().unwrap()) as usize;
    // a flipped bit in the header, in the first tensor, in the middle and at the end
    for off in [20, 8 + header_len + 3, 8 + header_len + (b.len() - header_len) / 2, b.len() - 2] {
        let mut c = b.clone();
        c[off] ^= 0x10;
        check(&c, &format!("flip at {off}"));
    }
    check(b"not a model", "text");
    let e = StaticModel::load(temp_path("absent.safetensors")).unwrap_err();
    assert!(matches!(e, SynergiesError::Io { .. }));
}

#[test]
fn reproduction_error_obeys_the_dropped_variance_and_vanishes_at_18() {
    let (ds, m) = fitted();
    let mut last = f64::INFINITY;
    for k in [1, 2, 4, 8, 12, 18] {
        let mk = StaticModel { pca: m.pca.with_k(k).unwrap(), ..m.clone() };
        let rmse: f64 = ds.forces.iter().map(|p| mk.reproduction_rmse_n(p)).sum::<f64>() / ds.len() as f64;
        // mean of per-grasp RMSEs <= RMSE over all values (Jensen) = sqrt(dropped variance per value)
        let frames = (ds.len() * NUM_STEPS) as f64;
        let dropped: f64 = m.pca.variances()[k..].iter().sum::<f64>() * (frames - 1.0) / frames / NUM_CHANNELS as f64;
        // (+ f32 rounding of the stored patterns and of the decoder, ~1e-6 of the max force)
        assert!(rmse <= dropped.sqrt() * ds.max_force_n * (1.0 + 1e-5) + 1e-6 * ds.max_force_n, "k {k}: {rmse} > {}", dropped.sqrt() * ds.max_force_n);
        assert!(rmse < last, "k {k}");
        last = rmse;
    }
    assert!(last < 1e-5 * ds.max_force_n, "k = 18: {last}");
}

#[test]
fn generated_patterns_stay_in_range_load_their_channels_and_average_to_the_gmr_mean() {
    let (_, m) = fitted();
    for name in TYPES {
        let g = grasp_by_name(name).unwrap();
        let n = 2000;
        let pats = m.generate(g.feix_id, n, 7).unwrap();
        assert_eq!(pats, m.generate(g.feix_id, n, 7).unwrap(), "deterministic");
        assert!(pats.iter().flatten().flatten().all(|v| (0.0..=1.0).contains(v)));
        let tm = m.type_model(g.feix_id).unwrap();
        let k = m.k();
        let w = m.pca.components();
        let mean_pat = m.mean_pattern(g.feix_id).unwrap();
        let mut mean = vec![0.0; k];
        let mut cov = vec![0.0; k * k];
        let mut compared = 0;
        for i in 0..NUM_STEPS {
            tm.gmr.mean_cov_into(i as f64 / 45.0, &mut mean, &mut cov);
            for c in 0..NUM_CHANNELS {
                // the decoded value is Gaussian with mean mu + W^T E and variance w_c^T Var w_c
                let var: f64 = (0..k).flat_map(|a| (0..k).map(move |b| (a, b))).map(|(a, b)| w[a][c] * cov[a * k + b] * w[b][c]).sum();
                let sd = var.sqrt();
                let centre = m.pca.mean()[c] + (0..k).map(|a| w[a][c] * mean[a]).sum::<f64>();
                // where clipping is improbable (4 sd inside 0..1), the sample mean must approach it
                if centre - 4.0 * sd > 0.0 && centre + 4.0 * sd < 1.0 {
                    let avg: f64 = pats.iter().map(|p| p[i][c] as f64).sum::<f64>() / n as f64;
                    assert!((avg - centre).abs() < 5.0 * sd / (n as f64).sqrt() + 1e-6, "{name} step {i} ch {c}: {avg} vs {centre}");
                    assert!((mean_pat[i][c] as f64 - centre).abs() < 1e-6);
                    compared += 1;
                }
            }
        }
        assert!(compared >= 40, "{name}: only {compared} values compared");
        // loaded channels carry the force at the end, unloaded ones stay near zero
        let end: Vec<f64> = (0..NUM_CHANNELS).map(|c| pats.iter().map(|p| p[45][c] as f64).sum::<f64>() / n as f64).collect();
        let loaded = g.channels.iter().map(|c| end[c]).fold(f64::INFINITY, f64::min);
        let other = (0..NUM_CHANNELS).filter(|&c| !g.channels.contains(c)).map(|c| end[c]).fold(0.0, f64::max);
        assert!(loaded > 0.1 && other < 0.05, "{name}: loaded min {loaded}, others max {other}");
    }
    assert!(m.generate(22, 1, 0).is_err(), "parallel_extension is not in the model");
}
