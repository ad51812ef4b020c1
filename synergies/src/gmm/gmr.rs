//! Gaussian mixture regression of s on t, and sampling of trajectories within its variance (the
//! maths: the [parent module](super)).

use nalgebra::{DMatrix, DVector};
use rand::RngExt;
use serde::{Deserialize, Serialize};

use super::{Gmm, MAX_COMPONENTS};
use crate::error::{Result, SynergiesError};

/// One component of a [`Gmr`].
#[derive(Clone, Debug, PartialEq)]
struct GmrComponent {
    log_w: f64,
    mu_t: f64,
    var_t: f64,
    mu_s: Vec<f64>,
    /// Sigma_st / sigma_tt.
    slope: Vec<f64>,
    /// C_j = Sigma_ss - Sigma_st Sigma_ts / sigma_tt, row-major k x k.
    cond_cov: Vec<f64>,
}

/// Gaussian mixture regression of s (dimensions 1..D) on t (dimension 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Gmr {
    out_dim: usize,
    comps: Vec<GmrComponent>,
}

impl Gmr {
    /// The regression of a mixture's dimensions 1..D on its dimension 0.
    pub fn new(g: &Gmm) -> Result<Gmr> {
        let d = g.dim;
        if d < 2 {
            return Err(SynergiesError::invalid("gmm", "a regression needs dim >= 2 (t and at least one output)"));
        }
        let k = d - 1;
        let comps = (0..g.num_components())
            .map(|j| {
                let mu = g.mean(j);
                let cov = g.covariance(j);
                let var_t = cov[0];
                let slope: Vec<f64> = (0..k).map(|a| cov[(a + 1) * d] / var_t).collect();
                let mut cond = vec![0.0; k * k];
                for a in 0..k {
                    for b in 0..k {
                        cond[a * k + b] = cov[(a + 1) * d + b + 1] - cov[(a + 1) * d] * cov[b + 1] / var_t;
                    }
                }
                GmrComponent { log_w: g.weights[j].ln(), mu_t: mu[0], var_t, mu_s: mu[1..].to_vec(), slope, cond_cov: cond }
            })
            .collect();
        Ok(Gmr { out_dim: k, comps })
    }

    /// Output dimension k.
    pub fn out_dim(&self) -> usize {
        self.out_dim
    }

    /// The weights h_j(t), in `h[..K]`; returns K.
    fn weights_at(&self, t: f64, h: &mut [f64; MAX_COMPONENTS]) -> usize {
        let kc = self.comps.len();
        let mut m = f64::NEG_INFINITY;
        for (j, c) in self.comps.iter().enumerate() {
            let z = t - c.mu_t;
            h[j] = c.log_w - 0.5 * (2.0 * std::f64::consts::PI * c.var_t).ln() - 0.5 * z * z / c.var_t;
            m = m.max(h[j]);
        }
        let mut sum = 0.0;
        for v in h.iter_mut().take(kc) {
            *v = (*v - m).exp();
            sum += *v;
        }
        for v in h.iter_mut().take(kc) {
            *v /= sum;
        }
        kc
    }

    /// E(t) into `mean` (length k). Allocation-free.
    pub fn mean_into(&self, t: f64, mean: &mut [f64]) {
        assert_eq!(mean.len(), self.out_dim, "mean_into: output holds {} values, k = {}", mean.len(), self.out_dim);
        let mut h = [0.0; MAX_COMPONENTS];
        let kc = self.weights_at(t, &mut h);
        mean.iter_mut().for_each(|v| *v = 0.0);
        for (j, c) in self.comps.iter().enumerate().take(kc) {
            let dt = t - c.mu_t;
            for a in 0..self.out_dim {
                mean[a] += h[j] * (c.mu_s[a] + c.slope[a] * dt);
            }
        }
    }

    /// E(t) into `mean` (length k) and Var(t) into `cov` (row-major k x k). Allocation-free.
    pub fn mean_cov_into(&self, t: f64, mean: &mut [f64], cov: &mut [f64]) {
        let k = self.out_dim;
        assert_eq!(cov.len(), k * k, "mean_cov_into: covariance holds {} values, k x k = {}", cov.len(), k * k);
        self.mean_into(t, mean);
        let mut h = [0.0; MAX_COMPONENTS];
        self.weights_at(t, &mut h);
        cov.iter_mut().for_each(|v| *v = 0.0);
        for (j, c) in self.comps.iter().enumerate() {
            let dt = t - c.mu_t;
            for a in 0..k {
                let ma = c.mu_s[a] + c.slope[a] * dt - mean[a];
                for b in 0..=a {
                    let mb = c.mu_s[b] + c.slope[b] * dt - mean[b];
                    // sum_j h_j (C_j + (m_j - E)(m_j - E)^T), the same as the formula with E E^T but without cancellation
                    cov[a * k + b] += h[j] * (c.cond_cov[a * k + b] + ma * mb);
                }
            }
        }
        for a in 0..k {
            for b in 0..a {
                cov[b * k + a] = cov[a * k + b];
            }
        }
    }

    /// E(t) and Var(t) at the given times: means row-major [T, k], covariances [T, k, k].
    pub fn evaluate(&self, times: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let k = self.out_dim;
        let mut means = vec![0.0; times.len() * k];
        let mut covs = vec![0.0; times.len() * k * k];
        for (i, &t) in times.iter().enumerate() {
            self.mean_cov_into(t, &mut means[i * k..(i + 1) * k], &mut covs[i * k * k..(i + 1) * k * k]);
        }
        (means, covs)
    }

    /// Samples one trajectory of s at the given times, within Var(t): s_i = E(t_i) + scale L_i z_i,
    /// with L_i the Cholesky factor of Var(t_i) and z_i an AR(1) sequence of standard normal
    /// vectors, z_i = rho z_(i-1) + sqrt(1 - rho^2) e_i, rho = exp(-(t_i - t_(i-1)) / tau). Each s_i
    /// is thus distributed N(E(t_i), scale^2 Var(t_i)) exactly, and successive steps are correlated
    /// over the time `tau` (tau = infinity: one z per trajectory; tau = 0: independent steps).
    /// Output row-major [T, k].
    pub fn sample(&self, times: &[f64], cfg: &SampleConfig, rng: &mut impl rand::Rng) -> Vec<f64> {
        let k = self.out_dim;
        let mut out = vec![0.0; times.len() * k];
        let mut mean = vec![0.0; k];
        let mut cov = vec![0.0; k * k];
        let mut z = vec![0.0; k];
        for (i, &t) in times.iter().enumerate() {
            let rho = if i == 0 {
                0.0
            } else {
                let dt = (t - times[i - 1]).abs();
                if cfg.correlation_time.is_infinite() {
                    1.0
                } else if cfg.correlation_time <= 0.0 {
                    0.0
                } else {
                    (-dt / cfg.correlation_time).exp()
                }
            };
            let innov = (1.0 - rho * rho).max(0.0).sqrt();
            for v in z.iter_mut() {
                *v = rho * *v + innov * standard_normal(rng);
            }
            self.mean_cov_into(t, &mut mean, &mut cov);
            let l = cholesky_psd(&cov, k);
            for a in 0..k {
                let lz: f64 = (0..=a).map(|b| l[a * k + b] * z[b]).sum();
                out[i * k + a] = mean[a] + cfg.scale * lz;
            }
        }
        out
    }
}

/// Settings of trajectory sampling ([`Gmr::sample`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SampleConfig {
    /// Correlation time tau of the AR(1) noise, in normalised time (the grasp lasts 1). Default
    /// 0.25: neighbouring steps (1/45 apart) correlate by 0.915, the start and the end by 0.02.
    pub correlation_time: f64,
    /// Standard deviations of Var(t) to sample within. Default 1.
    pub scale: f64,
}

impl Default for SampleConfig {
    fn default() -> Self {
        SampleConfig { correlation_time: 0.25, scale: 1.0 }
    }
}

/// A standard normal draw (Box-Muller).
pub fn standard_normal(rng: &mut impl rand::Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// Lower Cholesky factor of a symmetric positive semi-definite matrix; directions with a
/// non-positive pivot (rounding) get a zero column.
fn cholesky_psd(a: &[f64], k: usize) -> Vec<f64> {
    let mut l = vec![0.0; k * k];
    let scale = (0..k).map(|i| a[i * k + i].abs()).fold(0.0, f64::max);
    for j in 0..k {
        let mut d = a[j * k + j];
        for p in 0..j {
            d -= l[j * k + p] * l[j * k + p];
        }
        if d <= 1e-14 * scale {
            continue;
        }
        let djj = d.sqrt();
        l[j * k + j] = djj;
        for i in j + 1..k {
            let mut v = a[i * k + j];
            for p in 0..j {
                v -= l[i * k + p] * l[j * k + p];
            }
            l[i * k + j] = v / djj;
        }
    }
    l
}

/// The conditional mean and covariance of a joint Gaussian, s given t, computed with nalgebra's
/// matrix inverse (a second, direct path for tests and checks): returns (mean, cov) at `t`.
pub fn gaussian_conditional(mean: &[f64], cov: &[f64], t: f64) -> (Vec<f64>, Vec<f64>) {
    let d = mean.len();
    let full = DMatrix::from_row_slice(d, d, cov);
    let s_tt = full.view((0, 0), (1, 1)).into_owned();
    let s_st = full.view((1, 0), (d - 1, 1)).into_owned();
    let s_ss = full.view((1, 1), (d - 1, d - 1)).into_owned();
    let inv = s_tt.try_inverse().expect("sigma_tt > 0");
    let m = DVector::from_column_slice(&mean[1..]) + &s_st * &inv * DVector::from_element(1, t - mean[0]);
    let c = s_ss - &s_st * inv * s_st.transpose();
    (m.as_slice().to_vec(), (0..d - 1).flat_map(|a| (0..d - 1).map(move |b| (a, b))).map(|(a, b)| c[(a, b)]).collect())
}
