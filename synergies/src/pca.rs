//! Static force synergies: a principal component analysis over force frames.
//!
//! With frames f_n (n = 1..M, 18 channels each, normalised forces) and their mean mu, the sample
//! covariance is C = 1/(M-1) sum_n (f_n - mu)(f_n - mu)^T. Its eigen-decomposition
//! C = sum_j lambda_j w_j w_j^T (lambda_1 >= ... >= lambda_18 >= 0, w_j orthonormal) gives the
//! synergies w_j; the explained variance ratio of component j is lambda_j / sum lambda. A frame
//! is encoded by s = W_k (f - mu) and decoded by f = mu + W_k^T s, with W_k the first k rows.
//!
//! The full 18 x 18 basis is kept, so that [`Pca::with_k`] changes k without refitting and
//! k = 18 reproduces exactly. Each component's sign is fixed so that its entry of largest magnitude
//! is positive (the eigenvectors are only defined up to sign).
//!
//! Fitting is in f64 through nalgebra's symmetric eigen-decomposition of the 18 x 18 covariance,
//! which costs O(M 18^2) for any M.

use nalgebra::{SMatrix, SymmetricEigen};

use crate::channels::NUM_CHANNELS;
use crate::dataset::{Dataset, Frame, NUM_STEPS, Pattern};
use crate::error::{Result, SynergiesError};

/// The number of static synergies the paper uses.
pub const DEFAULT_K: usize = 8;

const C: usize = NUM_CHANNELS;

/// A fitted PCA with k active components.
#[derive(Clone, Debug, PartialEq)]
pub struct Pca {
    k: usize,
    mean: [f64; C],
    /// All 18 components, as rows, by decreasing variance.
    components: [[f64; C]; C],
    /// All 18 eigenvalues (variances along the components), decreasing.
    variances: [f64; C],
    /// Number of frames fitted.
    num_frames: usize,
}

impl Pca {
    /// Fits a PCA to force frames with `k` active components (1..=18). Needs at least 2 frames.
    pub fn fit<'a>(frames: impl IntoIterator<Item = &'a Frame>, k: usize) -> Result<Pca> {
        check_k(k)?;
        // two passes over an in-memory copy: mean, then covariance (numerically safer than one pass)
        let frames: Vec<[f64; C]> = frames.into_iter().map(|f| f.map(|v| v as f64)).collect();
        Self::fit_f64(&frames, k)
    }

    /// Fits a PCA to frames given in f64.
    pub fn fit_f64(frames: &[[f64; C]], k: usize) -> Result<Pca> {
        check_k(k)?;
        let m = frames.len();
        if m < 2 {
            return Err(SynergiesError::invalid("frames", format!("{m} frame(s); a PCA needs at least 2")));
        }
        if let Some(i) = frames.iter().position(|f| f.iter().any(|v| !v.is_finite())) {
            return Err(SynergiesError::invalid("frames", format!("frame {i} holds a value that is not finite")));
        }
        let mut mean = [0.0; C];
        for f in frames {
            for c in 0..C {
                mean[c] += f[c];
            }
        }
        mean.iter_mut().for_each(|v| *v /= m as f64);
        let mut cov = SMatrix::<f64, C, C>::zeros();
        for f in frames {
            let d: [f64; C] = std::array::from_fn(|c| f[c] - mean[c]);
            for a in 0..C {
                for b in a..C {
                    cov[(a, b)] += d[a] * d[b];
                }
            }
        }
        for a in 0..C {
            for b in a..C {
                let v = cov[(a, b)] / (m - 1) as f64;
                cov[(a, b)] = v;
                cov[(b, a)] = v;
            }
        }
        let eig = SymmetricEigen::new(cov);
        let mut order: [usize; C] = std::array::from_fn(|i| i);
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let mut components = [[0.0; C]; C];
        let mut variances = [0.0; C];
        for (j, &o) in order.iter().enumerate() {
            let mut w: [f64; C] = std::array::from_fn(|c| eig.eigenvectors[(c, o)]);
            let imax = (0..C).max_by(|&a, &b| w[a].abs().total_cmp(&w[b].abs())).unwrap_or(0);
            if w[imax] < 0.0 {
                w.iter_mut().for_each(|v| *v = -*v);
            }
            components[j] = w;
            variances[j] = eig.eigenvalues[o].max(0.0);
        }
        Ok(Pca { k, mean, components, variances, num_frames: m })
    }

    /// Fits a PCA to all force frames of a data set (N x 46 frames).
    pub fn fit_dataset(ds: &Dataset, k: usize) -> Result<Pca> {
        Self::fit(ds.frames(), k)
    }

    /// Rebuilds a PCA from its parts (as stored in a model file); checks shapes and orthonormality.
    pub fn from_parts(k: usize, mean: [f64; C], components: [[f64; C]; C], variances: [f64; C], num_frames: usize) -> Result<Pca> {
        check_k(k)?;
        for a in 0..C {
            for b in 0..C {
                let dot: f64 = (0..C).map(|c| components[a][c] * components[b][c]).sum();
                let want = if a == b { 1.0 } else { 0.0 };
                if (dot - want).abs() >= 1e-9 || dot.is_nan() {
                    return Err(SynergiesError::invalid("pca components", format!("rows {a} and {b} have dot product {dot}; the basis must be orthonormal")));
                }
            }
        }
        if mean.iter().chain(variances.iter()).any(|v| !v.is_finite()) || variances.iter().any(|&v| v < 0.0) {
            return Err(SynergiesError::invalid("pca", "mean and variances must be finite, variances >= 0"));
        }
        Ok(Pca { k, mean, components, variances, num_frames })
    }

    /// The same fit with another number of active components (1..=18).
    pub fn with_k(&self, k: usize) -> Result<Pca> {
        check_k(k)?;
        Ok(Pca { k, ..self.clone() })
    }

    /// Number of active components k.
    pub fn k(&self) -> usize {
        self.k
    }

    /// Number of frames the PCA was fitted to.
    pub fn num_frames(&self) -> usize {
        self.num_frames
    }

    /// The mean frame mu.
    pub fn mean(&self) -> &[f64; C] {
        &self.mean
    }

    /// The k active components (synergies) as rows, by decreasing variance.
    pub fn components(&self) -> &[[f64; C]] {
        &self.components[..self.k]
    }

    /// All 18 components as rows.
    pub fn all_components(&self) -> &[[f64; C]; C] {
        &self.components
    }

    /// Variances along all 18 components (eigenvalues of the covariance), decreasing.
    pub fn variances(&self) -> &[f64; C] {
        &self.variances
    }

    /// Explained variance ratio of all 18 components (sums to 1; all zero for constant data).
    pub fn explained_variance_ratio(&self) -> [f64; C] {
        let total: f64 = self.variances.iter().sum();
        if total > 0.0 { self.variances.map(|v| v / total) } else { [0.0; C] }
    }

    /// Cumulative explained variance of the first 1..=18 components.
    pub fn cumulative_explained_variance(&self) -> [f64; C] {
        let r = self.explained_variance_ratio();
        let mut acc = 0.0;
        r.map(|v| {
            acc += v;
            acc
        })
    }

    /// The smallest number of components whose cumulative explained variance reaches `fraction`.
    pub fn components_for(&self, fraction: f64) -> usize {
        let cum = self.cumulative_explained_variance();
        cum.iter().position(|&c| c >= fraction - 1e-12).map_or(C, |i| i + 1)
    }

    /// Encodes a frame: `out[j] = w_j . (f - mu)` for the k active components.
    /// Panics if `out.len() != k`.
    pub fn encode_into(&self, f: &Frame, out: &mut [f32]) {
        assert_eq!(out.len(), self.k, "encode_into: output holds {} values, k = {}", out.len(), self.k);
        for (j, o) in out.iter_mut().enumerate() {
            let w = &self.components[j];
            *o = (0..C).map(|c| w[c] * (f[c] as f64 - self.mean[c])).sum::<f64>() as f32;
        }
    }

    /// Decodes synergy coordinates: `out = mu + W_k^T s`, without clipping. Allocation-free, for the
    /// environment's action space. Panics if `s.len() != k`.
    pub fn decode_into(&self, s: &[f32], out: &mut [f32; C]) {
        assert_eq!(s.len(), self.k, "decode_into: {} synergy values, k = {}", s.len(), self.k);
        let mut acc = self.mean;
        for (j, &sj) in s.iter().enumerate() {
            let w = &self.components[j];
            let sj = sj as f64;
            for c in 0..C {
                acc[c] += sj * w[c];
            }
        }
        for c in 0..C {
            out[c] = acc[c] as f32;
        }
    }

    /// Encodes a pattern into its synergy trajectory, row-major `[46][k]`.
    pub fn encode_pattern(&self, p: &Pattern) -> Vec<f32> {
        let mut out = vec![0.0f32; NUM_STEPS * self.k];
        for (t, f) in p.iter().enumerate() {
            self.encode_into(f, &mut out[t * self.k..(t + 1) * self.k]);
        }
        out
    }

    /// Decodes a synergy trajectory (row-major `[46][k]`) into a pattern, without clipping.
    /// Panics if the trajectory does not hold 46 x k values.
    pub fn decode_pattern(&self, s: &[f32]) -> Pattern {
        assert_eq!(s.len(), NUM_STEPS * self.k, "decode_pattern: {} values, 46 x k = {}", s.len(), NUM_STEPS * self.k);
        let mut p = [[0.0f32; C]; NUM_STEPS];
        for (t, f) in p.iter_mut().enumerate() {
            self.decode_into(&s[t * self.k..(t + 1) * self.k], f);
        }
        p
    }

    /// A pattern's reconstruction through k synergies (encode, then decode).
    pub fn reconstruct(&self, p: &Pattern) -> Pattern {
        self.decode_pattern(&self.encode_pattern(p))
    }
}

fn check_k(k: usize) -> Result<()> {
    if (1..=C).contains(&k) {
        Ok(())
    } else {
        Err(SynergiesError::invalid("k", format!("{k}; the number of synergies must be in 1..=18")))
    }
}

/// RMSE between two patterns over their 46 x 18 values, in the patterns' unit (multiply by
/// `max_force_n` for newtons).
pub fn pattern_rmse(a: &Pattern, b: &Pattern) -> f64 {
    let mut acc = 0.0;
    for (fa, fb) in a.iter().zip(b) {
        for (x, y) in fa.iter().zip(fb) {
            let d = *x as f64 - *y as f64;
            acc += d * d;
        }
    }
    (acc / (NUM_STEPS * C) as f64).sqrt()
}
