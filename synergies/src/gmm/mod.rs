//! Gaussian mixture models over (t, s) and Gaussian mixture regression (GMR).
//!
//! **Model.** p(x) = sum_j w_j N(x; mu_j, Sigma_j), x in R^D (here D = 1 + k: normalised time t and
//! the k synergy coordinates s).
//!
//! **Fit.** k-means++ seeding (seeded ChaCha8), Lloyd's k-means, then EM with full covariances. The
//! covariances are regularised by an inverse-Wishart-like prior
//! p(Sigma) ∝ |Sigma|^(-nu/2) exp(-(eps/2) tr Sigma^-1): EM maximises the penalised log-likelihood
//!
//!   L(theta) = sum_n log p(x_n) - sum_j [ (nu/2) log det Sigma_j + (eps/2) tr(Sigma_j^-1) ],
//!
//! whose M-step is Sigma_j = (N_j S_j + eps I) / (N_j + nu) (S_j the responsibility-weighted
//! scatter, N_j the component's effective count). That is an epsilon on the diagonal, about
//! eps / N_j for a well-supported component (with S_j shrunk by N_j / (N_j + nu)), and eps / nu for
//! one without support, so every Sigma_j stays positive definite and bounded; and as a proper EM
//! (MAP) step it makes L non-decreasing from iteration to iteration, up to rounding. (A fixed
//! S_j + eps I, as scikit-learn does, is not the maximiser of any fixed objective.)
//!
//! **GMR.** Splitting each component into the input t and the output s,
//!
//!   h_j(t) = w_j N(t; mu_t,j, sigma_tt,j) / sum_i w_i N(t; mu_t,i, sigma_tt,i),
//!   m_j(t) = mu_s,j + Sigma_st,j (t - mu_t,j) / sigma_tt,j,
//!   C_j    = Sigma_ss,j - Sigma_st,j Sigma_ts,j / sigma_tt,j,
//!   E(t)   = sum_j h_j(t) m_j(t),
//!   Var(t) = sum_j h_j(t) (C_j + m_j(t) m_j(t)^T) - E(t) E(t)^T   (law of total covariance),
//!
//! the mean and covariance of s given t under the mixture.

use nalgebra::DMatrix;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::{Result, SynergiesError};

mod gmr;
pub use gmr::{Gmr, SampleConfig, gaussian_conditional, standard_normal};

/// Largest number of mixture components (GMR keeps its weights on the stack).
pub const MAX_COMPONENTS: usize = 32;

/// Settings of a GMM fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GmmConfig {
    /// Number of Gaussians. Default 5 (the paper's), at most [`MAX_COMPONENTS`].
    pub num_components: usize,
    /// Most EM iterations. Default 500.
    pub max_iter: usize,
    /// EM stops when the penalised log-likelihood grows by at most `tol * |L|` in one iteration.
    /// Default 1e-10.
    pub tol: f64,
    /// The regularisation eps of Sigma_j = (N_j S_j + eps I) / (N_j + nu). Default 1e-4: with ~300
    /// points per component about 3e-7 on the diagonal (the data are normalised forces and
    /// normalised time, variances 1e-5..1e-1); a component without support gets eps / nu = 1e-4.
    pub reg_covar: f64,
    /// The prior's degrees of freedom nu (> 0). Default 1.
    pub reg_dof: f64,
    /// Most Lloyd iterations of the k-means initialisation. Default 100.
    pub kmeans_iter: usize,
    /// Seed of the k-means++ seeding. Default 0.
    pub seed: u64,
}

impl Default for GmmConfig {
    fn default() -> Self {
        GmmConfig { num_components: 5, max_iter: 500, tol: 1e-10, reg_covar: 1e-4, reg_dof: 1.0, kmeans_iter: 100, seed: 0 }
    }
}

/// What a fit did.
#[derive(Clone, Debug, PartialEq)]
pub struct FitReport {
    /// EM iterations run.
    pub iterations: usize,
    /// Whether the tolerance was reached before `max_iter`.
    pub converged: bool,
    /// The penalised log-likelihood L before each M-step (non-decreasing).
    pub objective: Vec<f64>,
    /// The plain log-likelihood sum_n log p(x_n) of the final model.
    pub log_likelihood: f64,
}

/// A Gaussian mixture with full covariances.
#[derive(Clone, Debug, PartialEq)]
pub struct Gmm {
    dim: usize,
    weights: Vec<f64>,
    /// Row-major [K, D].
    means: Vec<f64>,
    /// Row-major [K, D, D].
    covariances: Vec<f64>,
}

/// Cholesky factor and constants of one component, for densities.
struct Factor {
    /// Lower triangle, row-major D x D.
    l: Vec<f64>,
    /// log w - D/2 log(2 pi) - 1/2 log det Sigma.
    log_norm: f64,
    /// tr(Sigma^-1).
    trace_inv: f64,
    /// log det Sigma.
    log_det: f64,
}

impl Gmm {
    /// A mixture from its parts; checks shapes, weights and that every covariance is positive definite.
    pub fn from_parts(dim: usize, weights: Vec<f64>, means: Vec<f64>, covariances: Vec<f64>) -> Result<Gmm> {
        let k = weights.len();
        if dim == 0 || k == 0 || k > MAX_COMPONENTS {
            return Err(SynergiesError::invalid("gmm", format!("dim {dim}, {k} components; need dim >= 1 and 1..={MAX_COMPONENTS} components")));
        }
        if means.len() != k * dim || covariances.len() != k * dim * dim {
            return Err(SynergiesError::invalid(
                "gmm",
                format!("{} means and {} covariance values for {k} components of dim {dim}", means.len(), covariances.len()),
            ));
        }
        let sum: f64 = weights.iter().sum();
        if weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) || (sum - 1.0).abs() > 1e-9 {
            return Err(SynergiesError::invalid("gmm weights", format!("{weights:?}; weights must be >= 0 and sum to 1")));
        }
        if means.iter().chain(&covariances).any(|v| !v.is_finite()) {
            return Err(SynergiesError::invalid("gmm", "means and covariances must be finite"));
        }
        let g = Gmm { dim, weights, means, covariances };
        g.factors().map_err(|j| SynergiesError::invalid("gmm covariances", format!("component {j} is not symmetric positive definite")))?;
        Ok(g)
    }

    /// Dimension D.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of components K.
    pub fn num_components(&self) -> usize {
        self.weights.len()
    }

    /// Mixture weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Means, row-major [K, D].
    pub fn means(&self) -> &[f64] {
        &self.means
    }

    /// Mean of component j.
    pub fn mean(&self, j: usize) -> &[f64] {
        &self.means[j * self.dim..(j + 1) * self.dim]
    }

    /// Covariances, row-major [K, D, D].
    pub fn covariances(&self) -> &[f64] {
        &self.covariances
    }

    /// Covariance of component j, row-major D x D.
    pub fn covariance(&self, j: usize) -> &[f64] {
        let d2 = self.dim * self.dim;
        &self.covariances[j * d2..(j + 1) * d2]
    }

    fn factors(&self) -> std::result::Result<Vec<Factor>, usize> {
        let d = self.dim;
        (0..self.num_components())
            .map(|j| {
                let m = DMatrix::from_row_slice(d, d, self.covariance(j));
                let ch = m.cholesky().ok_or(j)?;
                let l = ch.l();
                let log_det: f64 = 2.0 * (0..d).map(|i| l[(i, i)].ln()).sum::<f64>();
                let inv = ch.inverse();
                let trace_inv = inv.trace();
                let lrow: Vec<f64> = (0..d).flat_map(|r| (0..d).map(move |c| (r, c))).map(|(r, c)| l[(r, c)]).collect();
                let log_norm = self.weights[j].ln() - 0.5 * d as f64 * (2.0 * std::f64::consts::PI).ln() - 0.5 * log_det;
                Ok(Factor { l: lrow, log_norm, trace_inv, log_det })
            })
            .collect()
    }

    /// log p(x) for one point.
    pub fn log_pdf(&self, x: &[f64]) -> f64 {
        let f = self.factors().expect("a Gmm's covariances are positive definite");
        let mut buf = vec![0.0; self.dim];
        let mut lj = vec![0.0; self.num_components()];
        for (j, fj) in f.iter().enumerate() {
            lj[j] = log_component(fj, x, self.mean(j), &mut buf);
        }
        log_sum_exp(&lj)
    }

    /// sum_n log p(x_n) over row-major points of dimension D.
    pub fn log_likelihood(&self, data: &[f64]) -> f64 {
        data.chunks_exact(self.dim).map(|x| self.log_pdf(x)).sum()
    }

    /// Fits a mixture to row-major points of dimension `dim` (k-means++, k-means, EM).
    pub fn fit(data: &[f64], dim: usize, cfg: &GmmConfig) -> Result<(Gmm, FitReport)> {
        let k = cfg.num_components;
        if dim == 0 || !data.len().is_multiple_of(dim) {
            return Err(SynergiesError::invalid("data", format!("{} values are not a whole number of points of dim {dim}", data.len())));
        }
        let n = data.len() / dim;
        if !(1..=MAX_COMPONENTS).contains(&k) {
            return Err(SynergiesError::invalid("num_components", format!("{k}; valid: 1..={MAX_COMPONENTS}")));
        }
        if n < k {
            return Err(SynergiesError::invalid("data", format!("{n} points for {k} components; need at least as many points as components")));
        }
        if data.iter().any(|v| !v.is_finite()) {
            return Err(SynergiesError::invalid("data", "holds a value that is not finite"));
        }
        if !(cfg.reg_covar > 0.0 && cfg.reg_covar.is_finite()) {
            return Err(SynergiesError::invalid("reg_covar", format!("{}; must be > 0", cfg.reg_covar)));
        }
        if !(cfg.reg_dof > 0.0 && cfg.reg_dof.is_finite()) {
            return Err(SynergiesError::invalid("reg_dof", format!("{}; must be > 0", cfg.reg_dof)));
        }
        let (eps, nu) = (cfg.reg_covar, cfg.reg_dof);
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let labels = kmeans(data, dim, k, cfg.kmeans_iter, &mut rng);

        // initial parameters from the clusters (hard responsibilities)
        let mut resp = vec![0.0; n * k];
        for (i, &l) in labels.iter().enumerate() {
            resp[i * k + l] = 1.0;
        }
        let mut gmm = Gmm { dim, weights: vec![1.0 / k as f64; k], means: vec![0.0; k * dim], covariances: vec![0.0; k * dim * dim] };
        m_step(&mut gmm, data, &resp, eps, nu);

        let mut objective = Vec::new();
        let mut converged = false;
        let mut iterations = 0;
        let mut buf = vec![0.0; dim];
        let mut lj = vec![0.0; k];
        for it in 0..cfg.max_iter {
            let f = gmm.factors().map_err(|j| SynergiesError::Numerical {
                context: "gmm fit".into(),
                message: format!("covariance of component {j} lost positive definiteness at iteration {it}"),
            })?;
            // E-step and objective
            let mut ll = 0.0;
            for i in 0..n {
                let x = &data[i * dim..(i + 1) * dim];
                for j in 0..k {
                    lj[j] = log_component(&f[j], x, gmm.mean(j), &mut buf);
                }
                let lse = log_sum_exp(&lj);
                ll += lse;
                for j in 0..k {
                    resp[i * k + j] = (lj[j] - lse).exp();
                }
            }
            let obj = ll - f.iter().map(|f| 0.5 * nu * f.log_det + 0.5 * eps * f.trace_inv).sum::<f64>();
            iterations = it + 1;
            let done = objective.last().is_some_and(|&prev: &f64| obj - prev <= cfg.tol * obj.abs());
            objective.push(obj);
            if done {
                converged = true;
                break;
            }
            m_step(&mut gmm, data, &resp, eps, nu);
        }
        let log_likelihood = gmm.log_likelihood(data);
        Ok((gmm, FitReport { iterations, converged, objective, log_likelihood }))
    }

    /// The regression of the other dimensions on dimension 0 (t).
    pub fn regression(&self) -> Result<Gmr> {
        Gmr::new(self)
    }
}

/// log(w_j N(x; mu_j, Sigma_j)).
fn log_component(f: &Factor, x: &[f64], mu: &[f64], y: &mut [f64]) -> f64 {
    let d = mu.len();
    // forward substitution L y = x - mu
    let mut maha = 0.0;
    for r in 0..d {
        let mut v = x[r] - mu[r];
        for c in 0..r {
            v -= f.l[r * d + c] * y[c];
        }
        v /= f.l[r * d + r];
        y[r] = v;
        maha += v * v;
    }
    f.log_norm - 0.5 * maha
}

fn log_sum_exp(v: &[f64]) -> f64 {
    let m = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if m == f64::NEG_INFINITY {
        return m;
    }
    m + v.iter().map(|x| (x - m).exp()).sum::<f64>().ln()
}

fn mean_of(data: &[f64], dim: usize, w: Option<&[f64]>) -> Vec<f64> {
    let mut m = vec![0.0; dim];
    let mut total = 0.0;
    for (i, x) in data.chunks_exact(dim).enumerate() {
        let wi = w.map_or(1.0, |w| w[i]);
        total += wi;
        for d in 0..dim {
            m[d] += wi * x[d];
        }
    }
    m.iter_mut().for_each(|v| *v /= total);
    m
}

/// Weighted scatter sum_n w_n (x_n - m)(x_n - m)^T / sum w, row-major.
fn scatter(data: &[f64], dim: usize, w: Option<&[f64]>, m: &[f64]) -> Vec<f64> {
    let mut s = vec![0.0; dim * dim];
    let mut total = 0.0;
    for (i, x) in data.chunks_exact(dim).enumerate() {
        let wi = w.map_or(1.0, |w| w[i]);
        total += wi;
        for a in 0..dim {
            let da = x[a] - m[a];
            for b in 0..=a {
                s[a * dim + b] += wi * da * (x[b] - m[b]);
            }
        }
    }
    for a in 0..dim {
        for b in 0..=a {
            let v = s[a * dim + b] / total;
            s[a * dim + b] = v;
            s[b * dim + a] = v;
        }
    }
    s
}

/// M-step: weights, means, Sigma_j = (N_j S_j + eps I) / (N_j + nu). A component without any
/// support (N_j = 0) keeps its mean (it has weight 0, so the objective does not depend on it).
fn m_step(g: &mut Gmm, data: &[f64], resp: &[f64], eps: f64, nu: f64) {
    let (dim, k) = (g.dim, g.weights.len());
    let n = data.len() / dim;
    let mut w = vec![0.0; n];
    for j in 0..k {
        for i in 0..n {
            w[i] = resp[i * k + j];
        }
        let nj: f64 = w.iter().sum();
        g.weights[j] = nj / n as f64;
        let d2 = dim * dim;
        let mut s = vec![0.0; d2];
        if nj > 0.0 {
            let m = mean_of(data, dim, Some(&w));
            // scatter() divides by N_j; the M-step wants N_j S_j / (N_j + nu)
            s = scatter(data, dim, Some(&w), &m);
            let shrink = nj / (nj + nu);
            s.iter_mut().for_each(|v| *v *= shrink);
            g.means[j * dim..(j + 1) * dim].copy_from_slice(&m);
        }
        for a in 0..dim {
            s[a * dim + a] += eps / (nj + nu);
        }
        g.covariances[j * d2..(j + 1) * d2].copy_from_slice(&s);
    }
    let total: f64 = g.weights.iter().sum();
    g.weights.iter_mut().for_each(|w| *w /= total);
}

fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// k-means++ seeding and Lloyd iterations; returns the label of each point.
fn kmeans(data: &[f64], dim: usize, k: usize, iters: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let n = data.len() / dim;
    let pt = |i: usize| &data[i * dim..(i + 1) * dim];
    let mut centers: Vec<f64> = Vec::with_capacity(k * dim);
    centers.extend_from_slice(pt(rng.random_range(0..n)));
    let mut d2: Vec<f64> = (0..n).map(|i| dist2(pt(i), &centers[0..dim])).collect();
    while centers.len() < k * dim {
        let total: f64 = d2.iter().sum();
        let pick = if total > 0.0 {
            let mut u = rng.random::<f64>() * total;
            let mut pick = n - 1;
            for (i, &v) in d2.iter().enumerate() {
                if u < v {
                    pick = i;
                    break;
                }
                u -= v;
            }
            pick
        } else {
            rng.random_range(0..n)
        };
        let c = pt(pick).to_vec();
        for i in 0..n {
            d2[i] = d2[i].min(dist2(pt(i), &c));
        }
        centers.extend_from_slice(&c);
    }
    let mut labels = vec![usize::MAX; n];
    for _ in 0..iters.max(1) {
        let mut changed = false;
        for i in 0..n {
            let best = (0..k)
                .min_by(|&a, &b| dist2(pt(i), &centers[a * dim..(a + 1) * dim]).total_cmp(&dist2(pt(i), &centers[b * dim..(b + 1) * dim])))
                .unwrap_or(0);
            if labels[i] != best {
                labels[i] = best;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        let mut sums = vec![0.0; k * dim];
        let mut counts = vec![0usize; k];
        for i in 0..n {
            counts[labels[i]] += 1;
            for d in 0..dim {
                sums[labels[i] * dim + d] += pt(i)[d];
            }
        }
        for j in 0..k {
            if counts[j] > 0 {
                for d in 0..dim {
                    centers[j * dim + d] = sums[j * dim + d] / counts[j] as f64;
                }
            } else {
                // empty cluster: move it to the point farthest from its centre
                let far = (0..n)
                    .max_by(|&a, &b| {
                        let da = dist2(pt(a), &centers[labels[a] * dim..(labels[a] + 1) * dim]);
                        let db = dist2(pt(b), &centers[labels[b] * dim..(labels[b] + 1) * dim]);
                        da.total_cmp(&db)
                    })
                    .unwrap_or(0);
                let p = pt(far).to_vec();
                centers[j * dim..(j + 1) * dim].copy_from_slice(&p);
                labels[far] = j;
            }
        }
    }
    labels
}
