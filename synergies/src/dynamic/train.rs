//! Training: the stratified split, initialisation, batches, Adam with gradient clipping.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::net::{ARCH, DenseSpec, LossParts, LstmSpec, Partners, Work, loss_and_output_grads};
use super::{DynamicConfig, DynamicModel};
use crate::dataset::{Dataset, NUM_STEPS, Pattern};
use crate::error::{Result, SynergiesError};
use crate::gmm::standard_normal;

/// A stratified split of a data set: grasp indices, each list ascending.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Split {
    /// Training grasps.
    pub train: Vec<usize>,
    /// Validation grasps.
    pub val: Vec<usize>,
    /// Test grasps.
    pub test: Vec<usize>,
}

impl Split {
    /// Per grasp type (in the order of [`Dataset::grasp_types_present`]), its grasps shuffled by
    /// `seed` (one ChaCha8 stream for all types), then round(n val_fraction) to validation,
    /// round(n (1 - train_fraction - val_fraction)) to test and the rest (at least one) to training.
    pub fn stratified(ds: &Dataset, train_fraction: f64, val_fraction: f64, seed: u64) -> Result<Split> {
        if !(0.0..=1.0).contains(&train_fraction) || !(0.0..=1.0).contains(&val_fraction) || train_fraction + val_fraction > 1.0 + 1e-12 {
            return Err(SynergiesError::invalid("split fractions", format!("train {train_fraction} + val {val_fraction} must lie in 0..1 each and sum to at most 1")));
        }
        let test_fraction = (1.0 - train_fraction - val_fraction).max(0.0);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut sp = Split::default();
        for g in ds.grasp_types_present() {
            let mut idx = ds.indices_of_type(g);
            shuffle(&mut idx, &mut rng);
            let n = idx.len();
            let mut n_val = (n as f64 * val_fraction).round() as usize;
            let mut n_test = (n as f64 * test_fraction).round() as usize;
            while n_val + n_test >= n && n_val + n_test > 0 {
                if n_test >= n_val && n_test > 0 {
                    n_test -= 1;
                } else {
                    n_val -= 1;
                }
            }
            sp.val.extend_from_slice(&idx[..n_val]);
            sp.test.extend_from_slice(&idx[n_val..n_val + n_test]);
            sp.train.extend_from_slice(&idx[n_val + n_test..]);
        }
        sp.train.sort_unstable();
        sp.val.sort_unstable();
        sp.test.sort_unstable();
        Ok(sp)
    }
}

fn shuffle<T>(v: &mut [T], rng: &mut ChaCha8Rng) {
    for i in (1..v.len()).rev() {
        let j = rng.random_range(0..=i);
        v.swap(i, j);
    }
}

type Fill<'a> = &'a mut dyn FnMut(std::ops::Range<usize>, f64, &mut [f32]);

/// Initial parameters (see the module docs), seeded.
pub(crate) fn init_params(cfg: &DynamicConfig) -> Vec<f32> {
    let a = ARCH;
    let mut p = vec![0.0f32; a.num_params];
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x5eed_1a17);
    let mut uniform = |r: std::ops::Range<usize>, lim: f64, p: &mut [f32]| {
        for v in &mut p[r] {
            *v = (lim * (2.0 * rng.random::<f64>() - 1.0)) as f32;
        }
    };
    let lstm = |s: LstmSpec, p: &mut [f32], uniform: Fill<'_>| {
        let lim = 1.0 / (s.hidden as f64).sqrt();
        uniform(s.w_ih(), lim, p);
        uniform(s.w_hh(), lim, p);
        let b = s.b();
        for j in 0..s.hidden {
            p[b.start + s.hidden + j] = cfg.forget_bias as f32;
        }
    };
    let dense = |s: DenseSpec, p: &mut [f32], uniform: Fill<'_>| {
        uniform(s.w(), (6.0 / (s.input + s.output) as f64).sqrt(), p);
    };
    lstm(a.enc1, &mut p, &mut uniform);
    lstm(a.enc2, &mut p, &mut uniform);
    dense(a.mu, &mut p, &mut uniform);
    dense(a.logvar, &mut p, &mut uniform);
    lstm(a.dec1, &mut p, &mut uniform);
    lstm(a.dec2, &mut p, &mut uniform);
    dense(a.out, &mut p, &mut uniform);
    p
}

/// One epoch's figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochReport {
    /// 1-based epoch.
    pub epoch: usize,
    /// Whether it used the full loss (false: reconstruction only).
    pub full_loss: bool,
    /// The loss terms, averaged over the epoch's batches.
    pub loss: LossParts,
    /// Validation RMSE (units of the max force, from the latent means), on evaluation epochs.
    pub val_rmse: Option<f64>,
}

/// Adam's state.
pub(crate) struct Adam {
    m: Vec<f32>,
    v: Vec<f32>,
    t: i32,
}

/// The training state: model, data, optimiser, scratch.
pub struct Trainer {
    model: DynamicModel,
    patterns: Vec<Pattern>,
    types: Vec<u8>,
    adam: Adam,
    rng: ChaCha8Rng,
    works: Vec<Work<f32>>,
    grad: Vec<f32>,
    order: Vec<usize>,
    partners: Vec<Partners>,
    epoch: usize,
    best: Option<(f64, Vec<f32>, usize)>,
    since_best: usize,
}

impl Trainer {
    /// Splits the data set (stratified, seeded) and initialises the model.
    pub fn new(ds: &Dataset, cfg: &DynamicConfig) -> Result<Trainer> {
        ds.validate()?;
        if cfg.batch_size == 0 || cfg.batch_chunks == 0 {
            return Err(SynergiesError::invalid("batch_size / batch_chunks", "must be at least 1"));
        }
        if !(cfg.learning_rate.is_finite() && cfg.learning_rate > 0.0) {
            return Err(SynergiesError::invalid("learning_rate", format!("is {}; valid: a finite number > 0", cfg.learning_rate)));
        }
        let split = Split::stratified(ds, cfg.train_fraction, cfg.val_fraction, cfg.split_seed)?;
        if split.train.is_empty() {
            return Err(SynergiesError::invalid("data set", "no grasp for training"));
        }
        let mut model = DynamicModel::init(cfg, ds.max_force_n);
        model.dataset_hash = ds.content_hash();
        model.split = split;
        let n = model.params.len();
        Ok(Trainer {
            patterns: ds.forces.clone(),
            types: ds.grasp_type.clone(),
            model,
            adam: Adam { m: vec![0.0; n], v: vec![0.0; n], t: 0 },
            rng: ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x7a1_0bad),
            works: (0..cfg.batch_chunks).map(|_| Work::default()).collect(),
            grad: vec![0.0; n],
            order: Vec::new(),
            partners: Vec::new(),
            epoch: 0,
            best: None,
            since_best: 0,
        })
    }

    /// The model as trained so far.
    pub fn model(&self) -> &DynamicModel {
        &self.model
    }

    /// Epochs run.
    pub fn epochs_run(&self) -> usize {
        self.epoch
    }

    /// One pass over the training grasps in shuffled batches; `full` selects the full loss.
    pub fn epoch(&mut self, full: bool) -> LossParts {
        let cfg = self.model.config.clone();
        let lw = cfg.loss_weights(full);
        self.order.clear();
        self.order.extend_from_slice(&self.model.split.train);
        shuffle(&mut self.order, &mut self.rng);
        let mut sum = LossParts::default();
        let mut batches = 0usize;
        let order = std::mem::take(&mut self.order);
        for batch in order.chunks(cfg.batch_size) {
            let parts = self.step(batch, lw.beta != 0.0 || lw.gamma != 0.0, &cfg, lw);
            sum.recon += parts.recon;
            sum.same += parts.same;
            sum.other += parts.other;
            batches += 1;
        }
        self.order = order;
        self.epoch += 1;
        self.model.epochs_trained = self.epoch;
        let k = batches.max(1) as f64;
        LossParts { recon: sum.recon / k, same: sum.same / k, other: sum.other / k }
    }

    fn step(&mut self, batch: &[usize], want_partners: bool, cfg: &DynamicConfig, lw: super::LossWeights) -> LossParts {
        let b = batch.len();
        let pieces = cfg.batch_chunks.min(b);
        let base = b / pieces;
        let extra = b % pieces;
        // Inputs and noise, in batch order.
        let mut start = 0;
        for (wi, w) in self.works.iter_mut().enumerate().take(pieces) {
            let len = base + usize::from(wi < extra);
            w.resize(NUM_STEPS, len);
            for bi in 0..len {
                w.set_input(bi, &self.patterns[batch[start + bi]]);
            }
            start += len;
        }
        for w in self.works.iter_mut().take(pieces) {
            for e in w.eps.iter_mut() {
                *e = standard_normal(&mut self.rng) as f32;
            }
        }
        // Partners.
        self.partners.clear();
        for (gi, &g) in batch.iter().enumerate() {
            let mut p = Partners::default();
            if want_partners {
                let same: Vec<usize> = (0..b).filter(|&j| j != gi && self.types[batch[j]] == self.types[g]).collect();
                let other: Vec<usize> = (0..b).filter(|&j| self.types[batch[j]] != self.types[g]).collect();
                if !same.is_empty() {
                    p.same = Some(same[self.rng.random_range(0..same.len())]);
                }
                if !other.is_empty() {
                    p.other = Some(other[self.rng.random_range(0..other.len())]);
                }
            }
            self.partners.push(p);
        }
        let params = &self.model.params;
        let act = cfg.activation;
        let works = &mut self.works[..pieces];
        works.par_iter_mut().for_each(|w| w.forward(params, act, true));
        let parts = loss_and_output_grads(works, &self.partners, lw);
        works.par_iter_mut().for_each(|w| w.backward(params, act));
        // Sum in piece order.
        self.grad.copy_from_slice(&works[0].grad);
        for w in &works[1..] {
            for (g, v) in self.grad.iter_mut().zip(&w.grad) {
                *g += *v;
            }
        }
        adam_step(&mut self.model.params, &mut self.grad, &mut self.adam, cfg);
        parts
    }

    /// RMSE of the validation grasps (units of the max force), from the latent means.
    pub fn validation_rmse(&self) -> f64 {
        let v: Vec<Pattern> = self.model.split.val.iter().map(|&i| self.patterns[i]).collect();
        self.model.reconstruction_rmse(&v)
    }

    /// Runs the whole schedule (or until early stopping), calling `progress` after every epoch.
    pub fn run(&mut self, mut progress: impl FnMut(&EpochReport)) {
        let cfg = self.model.config.clone();
        let total = cfg.epochs_pretrain + cfg.epochs_full;
        while self.epoch < total {
            let full = self.epoch >= cfg.epochs_pretrain;
            let loss = self.epoch(full);
            let eval = cfg.val_every > 0 && (self.epoch.is_multiple_of(cfg.val_every) || self.epoch == total) && !self.model.split.val.is_empty();
            let val_rmse = eval.then(|| self.validation_rmse());
            progress(&EpochReport { epoch: self.epoch, full_loss: full, loss, val_rmse });
            if let (Some(patience), Some(r)) = (cfg.early_stopping_patience, val_rmse) {
                if self.best.as_ref().is_none_or(|b| r < b.0) {
                    self.best = Some((r, self.model.params.clone(), self.epoch));
                    self.since_best = 0;
                } else {
                    self.since_best += 1;
                    if self.since_best >= patience {
                        break;
                    }
                }
            }
        }
        if let Some((_, p, e)) = self.best.take() {
            self.model.params = p;
            self.model.epochs_trained = e;
        }
    }

    /// The trained model.
    pub fn into_model(self) -> DynamicModel {
        self.model
    }
}

/// Clips `grad` to the global norm and takes one Adam step.
pub(crate) fn adam_step(params: &mut [f32], grad: &mut [f32], adam: &mut Adam, cfg: &DynamicConfig) {
    let norm = grad.iter().map(|g| (*g as f64) * (*g as f64)).sum::<f64>().sqrt();
    if norm > cfg.clip_norm {
        let s = (cfg.clip_norm / (norm + 1e-6)) as f32;
        grad.iter_mut().for_each(|g| *g *= s);
    }
    adam.t += 1;
    let (b1, b2) = (cfg.adam_beta1 as f32, cfg.adam_beta2 as f32);
    let bc1 = 1.0 - cfg.adam_beta1.powi(adam.t);
    let bc2 = 1.0 - cfg.adam_beta2.powi(adam.t);
    let step = (cfg.learning_rate / bc1) as f32;
    let bc2_sqrt = bc2.sqrt() as f32;
    let eps = cfg.adam_eps as f32;
    for i in 0..params.len() {
        let g = grad[i];
        adam.m[i] = b1 * adam.m[i] + (1.0 - b1) * g;
        adam.v[i] = b2 * adam.v[i] + (1.0 - b2) * g * g;
        params[i] -= step * adam.m[i] / (adam.v[i].sqrt() / bc2_sqrt + eps);
    }
}

impl DynamicModel {
    /// Trains a model on a data set with the whole schedule of `cfg`.
    pub fn train(ds: &Dataset, cfg: &DynamicConfig, progress: impl FnMut(&EpochReport)) -> Result<DynamicModel> {
        let mut t = Trainer::new(ds, cfg)?;
        t.run(progress);
        Ok(t.into_model())
    }
}
