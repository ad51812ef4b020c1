//! Static synergies: PCA against numpy's SVD, an exact low-rank structure, reconstruction.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

mod common;

use common::{run_python, temp_path};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_synergies::pca::{Pca, pattern_rmse};
use synergrasp_synergies::{NUM_CHANNELS, NUM_STEPS, Pattern};

const C: usize = NUM_CHANNELS;

/// Frames with a correlated structure: x = mu + A z + noise, with distinct scales per direction.
fn correlated_frames(m: usize, seed: u64) -> Vec<[f64; C]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let a: Vec<[f64; C]> = (0..C).map(|_| std::array::from_fn(|_| rng.random::<f64>() - 0.5)).collect();
    (0..m)
        .map(|_| {
            let z: Vec<f64> = (0..C).map(|j| (rng.random::<f64>() - 0.5) * 0.9f64.powi(j as i32 * 2)).collect();
            std::array::from_fn(|c| 0.3 + (0..C).map(|j| a[j][c] * z[j]).sum::<f64>())
        })
        .collect()
}

#[test]
fn matches_numpy_svd() {
    let frames = correlated_frames(700, 11);
    let p = temp_path("pca.txt");
    let text: String = frames.iter().map(|f| f.iter().map(|v| format!("{v:.17e}")).collect::<Vec<_>>().join(" ") + "\n").collect();
    std::fs::write(&p, text).unwrap();
    let out = run_python(
        r#"
import sys, json, numpy as np
x = np.loadtxt(sys.argv[1])
xc = x - x.mean(axis=0)
u, s, vt = np.linalg.svd(xc, full_matrices=False)
print(json.dumps({"mean": x.mean(axis=0).tolist(), "var": (s**2 / (len(x) - 1)).tolist(), "vt": vt.tolist()}))
"#,
        &[p.to_str().unwrap()],
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let mean: Vec<f64> = serde_json::from_value(v["mean"].clone()).unwrap();
    let var: Vec<f64> = serde_json::from_value(v["var"].clone()).unwrap();
    let vt: Vec<Vec<f64>> = serde_json::from_value(v["vt"].clone()).unwrap();

    let pca = Pca::fit_f64(&frames, 18).unwrap();
    for c in 0..C {
        assert!((pca.mean()[c] - mean[c]).abs() < 1e-14, "mean {c}");
    }
    // eigenvalues: relative to the largest (the covariance's rounding is ~1e-16 of it)
    for j in 0..C {
        assert!((pca.variances()[j] - var[j]).abs() < 1e-12 * var[0], "variance {j}: {} vs {}", pca.variances()[j], var[j]);
    }
    // eigenvectors up to sign; the error of a computed eigenvector scales like eps * lambda_1 / gap
    for j in 0..C {
        let gap = (0..C).filter(|&i| i != j).map(|i| (var[i] - var[j]).abs()).fold(f64::INFINITY, f64::min);
        let tol = 1e-13 * var[0] / gap;
        let dot: f64 = (0..C).map(|c| pca.all_components()[j][c] * vt[j][c]).sum();
        let sign = dot.signum();
        let err = (0..C).map(|c| (pca.all_components()[j][c] - sign * vt[j][c]).abs()).fold(0.0, f64::max);
        assert!(err < tol.max(1e-12), "component {j}: max error {err:e}, tolerance {tol:e}");
    }
    let ratio: f64 = pca.explained_variance_ratio().iter().sum();
    assert!((ratio - 1.0).abs() < 1e-12);
}

#[test]
fn recovers_an_exact_low_rank_subspace() {
    // frames on a 3-D affine subspace: exactly three non-zero variances, spanning it
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let basis: Vec<[f64; C]> = (0..3).map(|_| std::array::from_fn(|_| rng.random::<f64>() - 0.5)).collect();
    let mu: [f64; C] = std::array::from_fn(|c| 0.1 + 0.02 * c as f64);
    let frames: Vec<[f64; C]> = (0..400)
        .map(|_| {
            let z: [f64; 3] = std::array::from_fn(|_| rng.random::<f64>() - 0.5);
            std::array::from_fn(|c| mu[c] + (0..3).map(|j| z[j] * basis[j][c]).sum::<f64>())
        })
        .collect();
    let pca = Pca::fit_f64(&frames, 3).unwrap();
    let v = pca.variances();
    assert!(v[2] > 1e-3, "{v:?}");
    for &x in &v[3..] {
        assert!(x < 1e-14 * v[0], "{v:?}");
    }
    // each true basis vector lies in the span of the first 3 components
    for b in &basis {
        let proj: Vec<f64> = pca.components().iter().map(|w| (0..C).map(|c| w[c] * b[c]).sum::<f64>()).collect();
        let resid: f64 =
            (0..C).map(|c| (b[c] - (0..3).map(|j| proj[j] * pca.components()[j][c]).sum::<f64>()).powi(2)).sum::<f64>().sqrt();
        assert!(resid < 1e-10, "residual {resid}");
    }
    assert_eq!(pca.components_for(0.999999), 3);
}

fn random_patterns(n: usize, seed: u64) -> Vec<Pattern> {
    let frames = correlated_frames(n * NUM_STEPS, seed);
    frames
        .chunks(NUM_STEPS)
        .map(|ch| std::array::from_fn(|t| std::array::from_fn(|c| (ch[t][c] as f32).clamp(0.0, 1.0))))
        .collect()
}

#[test]
fn reconstruction_error_falls_with_k_and_vanishes_at_18() {
    let patterns = random_patterns(40, 3);
    let full = Pca::fit(patterns.iter().flat_map(|p| p.iter()), 18).unwrap();
    let mut last = f64::INFINITY;
    for k in 1..=18 {
        let pca = full.with_k(k).unwrap();
        let rmse: f64 = patterns.iter().map(|p| pattern_rmse(p, &pca.reconstruct(p))).sum::<f64>() / patterns.len() as f64;
        // the mean squared error of the frames is exactly the sum of the dropped variances (times (M-1)/M)
        let m = (patterns.len() * NUM_STEPS) as f64;
        let mse_theory: f64 = full.variances()[k..].iter().sum::<f64>() * (m - 1.0) / m / C as f64;
        let mse: f64 = patterns.iter().flat_map(|p| {
            let r = pca.reconstruct(p);
            (0..NUM_STEPS).flat_map(move |t| (0..C).map(move |c| (p[t][c] as f64 - r[t][c] as f64).powi(2))).collect::<Vec<_>>()
        }).sum::<f64>() / (m * C as f64);
        assert!((mse - mse_theory).abs() < 1e-6 * mse_theory.max(1e-9) + 1e-12, "k {k}: {mse} vs {mse_theory}");
        assert!(rmse <= last + 1e-12, "k {k}: {rmse} > {last}");
        last = rmse;
    }
    // k = 18 reproduces up to f32 rounding
    assert!(last < 1e-6, "{last}");
}

#[test]
fn encode_decode_are_inverse_in_the_span() {
    let patterns = random_patterns(10, 4);
    let pca = Pca::fit(patterns.iter().flat_map(|p| p.iter()), 8).unwrap();
    let s = pca.encode_pattern(&patterns[0]);
    assert_eq!(s.len(), 46 * 8);
    let back = pca.decode_pattern(&s);
    // encoding the decoded pattern gives the same coordinates
    let s2 = pca.encode_pattern(&back);
    for (a, b) in s.iter().zip(&s2) {
        assert!((a - b).abs() < 1e-5);
    }
    // decode_into is mean + W^T s
    let mut out = [0.0f32; C];
    let z = [0.5f32, -0.25, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    pca.decode_into(&z, &mut out);
    for c in 0..C {
        let want = pca.mean()[c] + 0.5 * pca.components()[0][c] - 0.25 * pca.components()[1][c] + pca.components()[7][c];
        assert!((out[c] as f64 - want).abs() < 1e-6);
    }
    assert!(Pca::fit(patterns.iter().flat_map(|p| p.iter()), 0).is_err());
    assert!(Pca::fit(patterns.iter().flat_map(|p| p.iter()), 19).is_err());
}
