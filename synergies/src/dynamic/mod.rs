//! Dynamic synergies: the paper's LSTM autoencoder, trained and run on the CPU in plain Rust.
//!
//! **Architecture.** A pattern f (46 steps x 18 channels) runs through the encoder
//! LSTM(18 units) -> LSTM(13 units) -> two per-step dense layers to the latent mean mu_i and
//! log-variance lv_i in R^8; the sample is s_i = mu_i + eps_i * exp(lv_i / 2), eps_i ~ N(0, I).
//! The decoder mirrors the encoder: s -> LSTM(13) -> LSTM(18) -> per-step dense(18), linear.
//!
//! An LSTM layer with H units, input x_t and state (h, c), gates in PyTorch's order i, f, g, o:
//! z_t = W_ih x_t + W_hh h_(t-1) + b (one bias vector of 4H), i = sigma(z_i), f = sigma(z_f),
//! g = a(z_g), o = sigma(z_o), c_t = f c_(t-1) + i g, h_t = o a(c_t), from h = c = 0.
//!
//! **"Sigmoid activations on all layers but the last".** We read it as Keras' `activation=` of
//! the LSTM layers: a = sigmoid in place of tanh for the candidate g and the cell output a(c)
//! (the gates are sigmoids anyway), on all four LSTM layers ([`Activation::Sigmoid`], the default;
//! [`Activation::Tanh`] gives the textbook LSTM). The two latent dense layers stay **linear**: they
//! parametrise a Gaussian, and a sigmoid on the log-variance would force exp(lv) into (1, e), i.e.
//! noise of at least unit standard deviation on every latent, which the decoder could never undo;
//! a sigmoid on the mean would only cap the latent space to (0, 1)^8 and make the variance the
//! larger of the two. The output dense layer is linear, as the paper says.
//!
//! **Loss** of a batch of B grasps, per step i with t_i = i/45, averaged over the B x 46 steps:
//! alpha MSE(f_i, f_hat_i) + beta t_i MSE(s_i, s'_i) + gamma max(0, d - t_i MSE(s_i, s''_i)),
//! MSE the mean over 18 channels / 8 latents, s' the sampled latent sequence of another grasp of the
//! same type and s'' of a grasp of another type, both drawn (seeded) from the same batch; the
//! encoder runs on them in the same pass, so the gradient reaches both sides of each pair. A grasp
//! without a same-type (other-type) partner in its batch has no such term. The first
//! [`DynamicConfig::epochs_pretrain`] epochs use alpha only, the next [`DynamicConfig::epochs_full`]
//! the full loss.
//!
//! **Optimiser.** Adam (PyTorch's form, bias-corrected) on the gradient clipped to a global L2
//! norm of [`DynamicConfig::clip_norm`] (PyTorch's `clip_grad_norm_`: scale clip / (norm + 1e-6)
//! when the norm exceeds it). Initialisation: LSTM weights U(-1/sqrt(H), 1/sqrt(H)) (PyTorch's),
//! biases 0 with the forget gate's at [`DynamicConfig::forget_bias`] (Keras' `unit_forget_bias`),
//! dense weights Glorot-uniform.
//!
//! **Implementation.** The network is generic over the float ([`Real`]: f32 for training and
//! decoding, f64 for the finite-difference gradient check), on flat slices: per layer, one
//! `sgemm` for the input projections of all steps, one per step for the recurrent product, fused
//! loops for the gates, and backward through time with the weight gradients as two `sgemm` over all
//! steps. A batch is cut into [`DynamicConfig::batch_chunks`] fixed pieces that run in parallel
//! (rayon) and whose gradients are summed in piece order, so the result depends on the seed and the
//! number of pieces, never on the number of threads.
//!
//! Submodules: [`net`] (layers, forward, backward, loss), [`train`] (split, Adam, epochs),
//! [`decoder`] (step-wise decoding for the environment), [`io`] (the model file), [`temporal`]
//! (per-type GMR in the dynamic space, generation from the pooled mean and variance).

pub mod decoder;
pub mod io;
pub mod net;
pub mod real;
pub mod temporal;
pub mod train;

use serde::{Deserialize, Serialize};

use crate::channels::NUM_CHANNELS;
use crate::dataset::{Frame, NUM_STEPS, Pattern};

pub use decoder::DynamicDecoder;
pub use io::{DYNAMIC_FORMAT, DYNAMIC_VERSION, DynamicHeader};
pub use net::{LossParts, LossWeights, ParamInfo, Partners, Work, loss_and_grad, param_infos};
pub use real::Real;
pub use temporal::{DynamicTemporal, DynamicTypeModel};
pub use train::{EpochReport, Split, Trainer};

/// Inputs and outputs per step: the 18 channels.
pub const NUM_INPUT: usize = NUM_CHANNELS;
/// Units of the encoder's two LSTM layers.
pub const ENC_UNITS: [usize; 2] = [18, 13];
/// Dimension of the dynamic synergy space.
pub const LATENT: usize = 8;
/// Units of the decoder's two LSTM layers.
pub const DEC_UNITS: [usize; 2] = [13, 18];
/// Number of parameters.
pub const NUM_PARAMS: usize = net::ARCH.num_params;

/// A latent (synergy) vector.
pub type Latent = [f32; LATENT];

/// The activation of the LSTM layers' candidate and cell output (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Activation {
    /// sigma(x) = 1 / (1 + e^-x): the paper's reading (default).
    #[default]
    Sigmoid,
    /// tanh: the textbook LSTM.
    Tanh,
}

/// Configuration of the dynamic model and its training. Every default is the paper's value where
/// the paper gives one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DynamicConfig {
    /// Activation of the LSTM layers (default sigmoid, the paper's).
    pub activation: Activation,
    /// Weight of the reconstruction term (default 1.0).
    pub alpha: f64,
    /// Weight of the same-type latent distance term (default 0.05).
    pub beta: f64,
    /// Weight of the other-type hinge term (default 0.005).
    pub gamma: f64,
    /// Margin d of the hinge (default 0.15).
    pub margin: f64,
    /// Epochs with the reconstruction term only (default 1500).
    pub epochs_pretrain: usize,
    /// Epochs with the full loss after those (default 1500).
    pub epochs_full: usize,
    /// Grasps per batch (default 8; the paper does not give it). Chosen on the validation split
    /// of the default demonstrations among 8, 16 and 32: validation RMSE (pooled) 2.27, 2.60 and
    /// 2.92 % of the max force (`synergrasp train-dynamic --batch-size B`). (On the data set of
    /// before the power disk and the wider pre-shape calibration, 10 grasp types, it was 16:
    /// 3.10, 2.88 and 3.71 %; the choice follows the data.)
    pub batch_size: usize,
    /// Adam's learning rate (default 1e-3).
    pub learning_rate: f64,
    /// Adam's beta1 (default 0.9).
    pub adam_beta1: f64,
    /// Adam's beta2 (default 0.999).
    pub adam_beta2: f64,
    /// Adam's epsilon (default 1e-8, PyTorch's).
    pub adam_eps: f64,
    /// Global L2 norm the gradient is clipped to (default 0.5).
    pub clip_norm: f64,
    /// Initial bias of the LSTM forget gates (default 1.0).
    pub forget_bias: f64,
    /// Fraction of each grasp type for training (default 0.8).
    pub train_fraction: f64,
    /// Fraction of each grasp type for validation (default 0.1; the rest, 0.1, is the test split).
    pub val_fraction: f64,
    /// Seed of the stratified split (default 0).
    pub split_seed: u64,
    /// Seed of the initialisation, the batch order, the noise and the partners (default 0).
    pub seed: u64,
    /// Pieces a batch is cut into for the threads (default 2: this machine's cores). Results depend
    /// on it (summation order), not on the number of threads.
    pub batch_chunks: usize,
    /// Epochs between validation RMSE evaluations (default 10).
    pub val_every: usize,
    /// Stop when the validation RMSE has not improved for this many evaluations and keep the best
    /// weights; `None` (default) trains the full schedule.
    pub early_stopping_patience: Option<usize>,
}

impl Default for DynamicConfig {
    fn default() -> Self {
        DynamicConfig {
            activation: Activation::Sigmoid,
            alpha: 1.0,
            beta: 0.05,
            gamma: 0.005,
            margin: 0.15,
            epochs_pretrain: 1500,
            epochs_full: 1500,
            batch_size: 8,
            learning_rate: 1e-3,
            adam_beta1: 0.9,
            adam_beta2: 0.999,
            adam_eps: 1e-8,
            clip_norm: 0.5,
            forget_bias: 1.0,
            train_fraction: 0.8,
            val_fraction: 0.1,
            split_seed: 0,
            seed: 0,
            batch_chunks: 2,
            val_every: 10,
            early_stopping_patience: None,
        }
    }
}

impl DynamicConfig {
    /// The loss weights of a phase (`full` false: reconstruction only).
    pub fn loss_weights(&self, full: bool) -> LossWeights {
        LossWeights {
            alpha: self.alpha,
            beta: if full { self.beta } else { 0.0 },
            gamma: if full { self.gamma } else { 0.0 },
            margin: self.margin,
        }
    }
}

/// A trained (or freshly initialised) dynamic model.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicModel {
    /// All parameters, flat, in the order of [`param_infos`].
    pub params: Vec<f32>,
    /// The configuration it was built and trained with.
    pub config: DynamicConfig,
    /// Newtons per 1.0.
    pub max_force_n: f64,
    /// [`crate::Dataset::content_hash`] of the training data (empty for an untrained model).
    pub dataset_hash: String,
    /// The split of the data set it was trained on (empty for an untrained model).
    pub split: Split,
    /// Epochs trained.
    pub epochs_trained: usize,
}

impl DynamicModel {
    /// A freshly initialised model (seeded by `config.seed`).
    pub fn init(config: &DynamicConfig, max_force_n: f64) -> DynamicModel {
        DynamicModel {
            params: train::init_params(config),
            config: config.clone(),
            max_force_n,
            dataset_hash: String::new(),
            split: Split::default(),
            epochs_trained: 0,
        }
    }

    fn run_batches(&self, patterns: &[Pattern], mut f: impl FnMut(usize, &Work<f32>)) {
        const CHUNK: usize = 64;
        let mut w = Work::<f32>::default();
        for (ci, chunk) in patterns.chunks(CHUNK).enumerate() {
            w.resize(NUM_STEPS, chunk.len());
            for (bi, p) in chunk.iter().enumerate() {
                w.set_input(bi, p);
            }
            w.forward(&self.params, self.config.activation, false);
            f(ci * CHUNK, &w);
        }
    }

    /// The latent means of each pattern, per step (the deterministic encoding used for evaluation).
    pub fn encode_means(&self, patterns: &[Pattern]) -> Vec<[Latent; NUM_STEPS]> {
        let mut out = vec![[[0.0; LATENT]; NUM_STEPS]; patterns.len()];
        self.run_batches(patterns, |start, w| {
            for bi in 0..w.b {
                for t in 0..NUM_STEPS {
                    let r = (t * w.b + bi) * LATENT;
                    out[start + bi][t].copy_from_slice(&w.mu[r..r + LATENT]);
                }
            }
        });
        out
    }

    /// Reconstructions from the latent means (no noise), not clipped.
    pub fn reconstruct(&self, patterns: &[Pattern]) -> Vec<Pattern> {
        let mut out = vec![[[0.0; NUM_CHANNELS]; NUM_STEPS]; patterns.len()];
        self.run_batches(patterns, |start, w| {
            for bi in 0..w.b {
                for t in 0..NUM_STEPS {
                    let r = (t * w.b + bi) * NUM_INPUT;
                    out[start + bi][t].copy_from_slice(&w.y[r..r + NUM_INPUT]);
                }
            }
        });
        out
    }

    /// Decodes latent sequences (any length) in one batched pass.
    pub fn decode(&self, latents: &[Vec<Latent>]) -> Vec<Vec<Frame>> {
        latents
            .iter()
            .map(|seq| {
                let mut w = Work::<f32>::new(seq.len(), 1);
                for (t, s) in seq.iter().enumerate() {
                    w.s[t * LATENT..(t + 1) * LATENT].copy_from_slice(s);
                }
                w.forward_decoder(&self.params, self.config.activation);
                (0..seq.len())
                    .map(|t| {
                        let mut f = [0.0; NUM_CHANNELS];
                        f.copy_from_slice(&w.y[t * NUM_INPUT..(t + 1) * NUM_INPUT]);
                        f
                    })
                    .collect()
            })
            .collect()
    }

    /// RMSE over all values of `patterns` against their reconstructions from the latent means, in
    /// units of the max force (multiply by [`Self::max_force_n`] for newtons).
    pub fn reconstruction_rmse(&self, patterns: &[Pattern]) -> f64 {
        if patterns.is_empty() {
            return 0.0;
        }
        let rec = self.reconstruct(patterns);
        let mut acc = 0.0f64;
        for (p, r) in patterns.iter().zip(&rec) {
            for (fp, fr) in p.iter().zip(r) {
                for c in 0..NUM_CHANNELS {
                    let e = (fp[c] - fr[c]) as f64;
                    acc += e * e;
                }
            }
        }
        (acc / (patterns.len() * NUM_STEPS * NUM_CHANNELS) as f64).sqrt()
    }

    /// A step-wise decoder with this model's weights.
    pub fn decoder(&self) -> DynamicDecoder {
        DynamicDecoder::new(&self.params, self.config.activation)
    }
}
