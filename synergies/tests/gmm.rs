//! GMM/EM and GMR: known mixtures, a known linear-Gaussian relation, sampling statistics.

#![allow(clippy::needless_range_loop, reason = "index loops mirror the subscripts of the maths")]

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use synergrasp_synergies::gmm::{Gmm, GmmConfig, SampleConfig, gaussian_conditional, standard_normal};

/// n draws of N(mu, L L^T), row-major.
fn gaussian(rng: &mut ChaCha8Rng, n: usize, mu: &[f64], l: &[f64]) -> Vec<f64> {
    let d = mu.len();
    let mut out = Vec::with_capacity(n * d);
    for _ in 0..n {
        let z: Vec<f64> = (0..d).map(|_| standard_normal(rng)).collect();
        for a in 0..d {
            out.push(mu[a] + (0..=a).map(|b| l[a * d + b] * z[b]).sum::<f64>());
        }
    }
    out
}

fn assert_monotone(obj: &[f64]) {
    for w in obj.windows(2) {
        // EM cannot decrease L; allow only the rounding of a sum of ~1e4 log-densities
        assert!(w[1] >= w[0] - 1e-12 * w[0].abs(), "objective fell: {} -> {}", w[0], w[1]);
    }
}

#[test]
fn em_recovers_the_means_of_a_known_mixture() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mus = [[0.0, 0.0, 0.0], [3.0, 1.0, -1.0], [-1.0, 4.0, 2.0]];
    let sd = [0.5, 0.8, 0.3];
    let counts = [3000usize, 2000, 1000];
    let mut data = Vec::new();
    for j in 0..3 {
        // a correlated covariance: L = sd * [[1,0,0],[0.5,1,0],[-0.3,0.2,1]]
        let l: Vec<f64> = [1.0, 0.0, 0.0, 0.5, 1.0, 0.0, -0.3, 0.2, 1.0].iter().map(|v| v * sd[j]).collect();
        data.extend(gaussian(&mut rng, counts[j], &mus[j], &l));
    }
    let cfg = GmmConfig { num_components: 3, ..GmmConfig::default() };
    let (g, rep) = Gmm::fit(&data, 3, &cfg).unwrap();
    assert!(rep.converged && rep.objective.len() > 2, "{rep:?}");
    assert_monotone(&rep.objective);
    for j in 0..3 {
        // match by nearest fitted mean
        let (best, _) = (0..3)
            .map(|i| (i, g.mean(i).iter().zip(&mus[j]).map(|(a, b)| (a - b).powi(2)).sum::<f64>()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        // standard error of a mean coordinate: sd_max / sqrt(n), sd_max <= 1.2 sd; 5 standard errors
        let se = 1.2 * sd[j] / (counts[j] as f64).sqrt();
        for d in 0..3 {
            assert!((g.mean(best)[d] - mus[j][d]).abs() < 5.0 * se, "component {j} dim {d}: {} vs {}", g.mean(best)[d], mus[j][d]);
        }
        let w = counts[j] as f64 / 6000.0;
        // binomial standard error of a weight
        assert!((g.weights()[best] - w).abs() < 5.0 * (w * (1.0 - w) / 6000.0).sqrt(), "weight {j}");
        // and the covariance: entry (0,0) = sd^2, relative standard error sqrt(2/n)
        let c00 = g.covariance(best)[0];
        assert!((c00 / sd[j].powi(2) - 1.0).abs() < 5.0 * (2.0 / counts[j] as f64).sqrt(), "cov {j}: {c00}");
    }
    // the same seed gives the same fit
    let (g2, _) = Gmm::fit(&data, 3, &cfg).unwrap();
    assert_eq!(g, g2);
}

/// t uniform in 0..1, s = a + b t + N(0, Sigma) in 2-D.
fn linear_gaussian(n: usize, seed: u64) -> (Vec<f64>, [f64; 2], [f64; 2], [f64; 4]) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let a = [0.2, -0.1];
    let b = [0.5, 0.3];
    let l = [0.05, 0.0, 0.02, 0.03];
    let sigma = [l[0] * l[0], l[0] * l[2], l[0] * l[2], l[2] * l[2] + l[3] * l[3]];
    let mut data = Vec::with_capacity(3 * n);
    for i in 0..n {
        let t = (i as f64 + 0.5) / n as f64;
        let z = [standard_normal(&mut rng), standard_normal(&mut rng)];
        data.extend_from_slice(&[t, a[0] + b[0] * t + l[0] * z[0], a[1] + b[1] * t + l[2] * z[0] + l[3] * z[1]]);
    }
    (data, a, b, sigma)
}

#[test]
fn gmr_recovers_a_linear_gaussian_relation() {
    let n = 50_000;
    let (data, a, b, sigma) = linear_gaussian(n, 2);
    let (g, rep) = Gmm::fit(&data, 3, &GmmConfig::default()).unwrap();
    assert_monotone(&rep.objective);
    let gmr = g.regression().unwrap();
    // each of 5 components sees about n/5 points: the conditional mean's standard error is
    // sd / sqrt(n/5); the variance's relative standard error sqrt(2 / (n/5)). 5 standard errors.
    let nj = n as f64 / 5.0;
    let mut mean = [0.0; 2];
    let mut cov = [0.0; 4];
    for i in 1..10 {
        let t = i as f64 / 10.0;
        gmr.mean_cov_into(t, &mut mean, &mut cov);
        for d in 0..2 {
            let sd = sigma[d * 3].sqrt();
            assert!((mean[d] - (a[d] + b[d] * t)).abs() < 5.0 * sd / nj.sqrt(), "t {t} dim {d}: {} vs {}", mean[d], a[d] + b[d] * t);
        }
        for e in 0..4 {
            let scale = (sigma[0] * sigma[3]).sqrt().max(sigma[e]);
            assert!((cov[e] - sigma[e]).abs() < 5.0 * (2.0 / nj).sqrt() * scale, "t {t} cov {e}: {} vs {}", cov[e], sigma[e]);
        }
    }
    // slope from the ends of the range
    let mut m1 = [0.0; 2];
    let mut m9 = [0.0; 2];
    gmr.mean_into(0.1, &mut m1);
    gmr.mean_into(0.9, &mut m9);
    for d in 0..2 {
        let sd = sigma[d * 3].sqrt();
        let slope = (m9[d] - m1[d]) / 0.8;
        assert!((slope - b[d]).abs() < 2.0 * 5.0 * sd / nj.sqrt() / 0.8, "slope {d}: {slope} vs {}", b[d]);
    }
}

#[test]
fn gmr_of_one_component_is_the_gaussian_conditional() {
    let mean = vec![0.4, 1.0, -2.0, 0.5];
    // a random SPD covariance: A A^T + I/10
    let a = [0.3, 0.1, -0.2, 0.05, 0.0, 0.4, 0.1, -0.3, 0.2, 0.0, 0.5, 0.1, -0.1, 0.2, 0.3, 0.6];
    let mut cov = vec![0.0; 16];
    for r in 0..4 {
        for c in 0..4 {
            cov[r * 4 + c] = (0..4).map(|k| a[r * 4 + k] * a[c * 4 + k]).sum::<f64>() + if r == c { 0.1 } else { 0.0 };
        }
    }
    let g = Gmm::from_parts(4, vec![1.0], mean.clone(), cov.clone()).unwrap();
    let gmr = g.regression().unwrap();
    for t in [-1.0, 0.0, 0.37, 2.0] {
        let (m_ref, c_ref) = gaussian_conditional(&mean, &cov, t);
        let mut m = [0.0; 3];
        let mut c = [0.0; 9];
        gmr.mean_cov_into(t, &mut m, &mut c);
        for i in 0..3 {
            assert!((m[i] - m_ref[i]).abs() < 1e-12);
        }
        for i in 0..9 {
            assert!((c[i] - c_ref[i]).abs() < 1e-12);
        }
    }
}

#[test]
fn gmr_of_two_components_obeys_the_law_of_total_covariance() {
    // two components with different lines: at t the mixture is exactly a two-Gaussian mixture
    // with weights from the t-marginals; compare with the formula evaluated by hand
    let means = vec![0.2, 0.0, 0.8, 1.0];
    let covs = vec![0.01, 0.002, 0.002, 0.01, 0.02, -0.004, -0.004, 0.02];
    let g = Gmm::from_parts(2, vec![0.3, 0.7], means.clone(), covs.clone()).unwrap();
    let gmr = g.regression().unwrap();
    for t in [0.1, 0.5, 0.65, 0.9] {
        let comps: Vec<(f64, f64, f64)> = (0..2)
            .map(|j| {
                let (mt, vt) = (means[2 * j], covs[4 * j]);
                let w = [0.3, 0.7][j] * (-(t - mt) * (t - mt) / (2.0 * vt)).exp() / (2.0 * std::f64::consts::PI * vt).sqrt();
                let (m, c) = gaussian_conditional(&means[2 * j..2 * j + 2], &covs[4 * j..4 * j + 4], t);
                (w, m[0], c[0])
            })
            .collect();
        let wsum: f64 = comps.iter().map(|c| c.0).sum();
        let e: f64 = comps.iter().map(|c| c.0 * c.1).sum::<f64>() / wsum;
        let v: f64 = comps.iter().map(|c| c.0 * (c.2 + c.1 * c.1)).sum::<f64>() / wsum - e * e;
        let mut m = [0.0];
        let mut c = [0.0];
        gmr.mean_cov_into(t, &mut m, &mut c);
        assert!((m[0] - e).abs() < 1e-12 && (c[0] - v).abs() < 1e-12, "t {t}: {m:?} {c:?} vs {e} {v}");
    }
}

#[test]
fn samples_have_the_gmr_mean_and_covariance_and_the_ar1_correlation() {
    let (data, ..) = linear_gaussian(5000, 3);
    let (g, _) = Gmm::fit(&data, 3, &GmmConfig::default()).unwrap();
    let gmr = g.regression().unwrap();
    let times: Vec<f64> = (0..46).map(|i| i as f64 / 45.0).collect();
    let (e, v) = gmr.evaluate(&times);
    let cfg = SampleConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let n = 4000;
    let mut sum = vec![0.0; 46 * 2];
    let mut sq = vec![0.0; 46 * 2];
    let mut lag = 0.0;
    for _ in 0..n {
        let s = gmr.sample(&times, &cfg, &mut rng);
        for i in 0..46 * 2 {
            sum[i] += s[i];
            sq[i] += (s[i] - e[i]).powi(2);
        }
        // standardised lag-1 product of dimension 0 between steps 20 and 21
        lag += (s[40] - e[40]) / v[20 * 4].sqrt() * (s[42] - e[42]) / v[21 * 4].sqrt();
    }
    for i in 0..46 {
        for d in 0..2 {
            let var = v[i * 4 + d * 3];
            let m = sum[i * 2 + d] / n as f64;
            // standard error sqrt(var / n); 5 of them
            assert!((m - e[i * 2 + d]).abs() < 5.0 * (var / n as f64).sqrt(), "step {i} dim {d}");
            let sv = sq[i * 2 + d] / n as f64;
            assert!((sv / var - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt(), "step {i} dim {d} var {sv} vs {var}");
        }
    }
    // correlation of neighbouring steps: rho = exp(-(1/45) / 0.25); standard error about 1/sqrt(n)
    let rho = (-(1.0 / 45.0) / 0.25f64).exp();
    assert!((lag / n as f64 - rho).abs() < 5.0 / (n as f64).sqrt(), "{} vs {rho}", lag / n as f64);
}

#[test]
fn bad_input_is_an_error() {
    assert!(Gmm::fit(&[0.0, 1.0, 2.0], 2, &GmmConfig::default()).is_err());
    assert!(Gmm::fit(&[0.0; 8], 2, &GmmConfig::default()).is_err(), "4 points for 5 components");
    assert!(Gmm::fit(&[f64::NAN; 20], 2, &GmmConfig { num_components: 2, ..GmmConfig::default() }).is_err());
    assert!(Gmm::from_parts(2, vec![1.0], vec![0.0, 0.0], vec![1.0, 2.0, 2.0, 1.0]).is_err(), "not positive definite");
    assert!(Gmm::from_parts(1, vec![0.5], vec![0.0], vec![1.0]).is_err(), "weights do not sum to 1");
}
