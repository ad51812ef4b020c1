//! The network: parameter layout, LSTM and dense layers, forward and backward through time.
//!
//! Activations are time-major: a `[T, B, n]` array holds step t of grasp b at `(t * B + b) * n`.

use super::real::{Real, gemm, rm, sigmoid, tr};
use super::{Activation, LATENT, NUM_INPUT, ENC_UNITS, DEC_UNITS};

/// One parameter tensor: name, shape, offset in the flat parameter vector.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamInfo {
    /// Name in model files, e.g. `enc1.w_ih`.
    pub name: &'static str,
    /// Shape, row-major.
    pub shape: Vec<usize>,
    /// Offset in the flat vector.
    pub offset: usize,
}

impl ParamInfo {
    /// Number of values.
    pub fn len(&self) -> usize {
        self.shape.iter().product()
    }
    /// Whether it holds no value.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// An LSTM layer's place in the flat parameter vector.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LstmSpec {
    pub input: usize,
    pub hidden: usize,
    /// `w_ih [4H, I]`, then `w_hh [4H, H]`, then `b [4H]`.
    pub offset: usize,
}

impl LstmSpec {
    pub fn w_ih(&self) -> std::ops::Range<usize> {
        self.offset..self.offset + 4 * self.hidden * self.input
    }
    pub fn w_hh(&self) -> std::ops::Range<usize> {
        let s = self.w_ih().end;
        s..s + 4 * self.hidden * self.hidden
    }
    pub fn b(&self) -> std::ops::Range<usize> {
        let s = self.w_hh().end;
        s..s + 4 * self.hidden
    }
}

/// A dense layer's place in the flat parameter vector.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DenseSpec {
    pub input: usize,
    pub output: usize,
    /// `w [O, I]`, then `b [O]`.
    pub offset: usize,
}

impl DenseSpec {
    pub fn w(&self) -> std::ops::Range<usize> {
        self.offset..self.offset + self.output * self.input
    }
    pub fn b(&self) -> std::ops::Range<usize> {
        let s = self.w().end;
        s..s + self.output
    }
}

/// The six layers of the autoencoder and their places in the flat parameter vector.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Arch {
    pub enc1: LstmSpec,
    pub enc2: LstmSpec,
    pub mu: DenseSpec,
    pub logvar: DenseSpec,
    pub dec1: LstmSpec,
    pub dec2: LstmSpec,
    pub out: DenseSpec,
    pub num_params: usize,
}

pub(crate) const ARCH: Arch = {
    let enc1 = LstmSpec { input: NUM_INPUT, hidden: ENC_UNITS[0], offset: 0 };
    let e1 = enc1.offset + 4 * enc1.hidden * (enc1.input + enc1.hidden + 1);
    let enc2 = LstmSpec { input: ENC_UNITS[0], hidden: ENC_UNITS[1], offset: e1 };
    let e2 = enc2.offset + 4 * enc2.hidden * (enc2.input + enc2.hidden + 1);
    let mu = DenseSpec { input: ENC_UNITS[1], output: LATENT, offset: e2 };
    let e3 = mu.offset + mu.output * (mu.input + 1);
    let logvar = DenseSpec { input: ENC_UNITS[1], output: LATENT, offset: e3 };
    let e4 = logvar.offset + logvar.output * (logvar.input + 1);
    let dec1 = LstmSpec { input: LATENT, hidden: DEC_UNITS[0], offset: e4 };
    let e5 = dec1.offset + 4 * dec1.hidden * (dec1.input + dec1.hidden + 1);
    let dec2 = LstmSpec { input: DEC_UNITS[0], hidden: DEC_UNITS[1], offset: e5 };
    let e6 = dec2.offset + 4 * dec2.hidden * (dec2.input + dec2.hidden + 1);
    let out = DenseSpec { input: DEC_UNITS[1], output: NUM_INPUT, offset: e6 };
    let e7 = out.offset + out.output * (out.input + 1);
    Arch { enc1, enc2, mu, logvar, dec1, dec2, out, num_params: e7 }
};

/// The parameter tensors in file order (= their order in the flat vector).
pub fn param_infos() -> Vec<ParamInfo> {
    let a = ARCH;
    let mut v = Vec::new();
    let lstm = |v: &mut Vec<ParamInfo>, n: [&'static str; 3], s: LstmSpec| {
        v.push(ParamInfo { name: n[0], shape: vec![4 * s.hidden, s.input], offset: s.w_ih().start });
        v.push(ParamInfo { name: n[1], shape: vec![4 * s.hidden, s.hidden], offset: s.w_hh().start });
        v.push(ParamInfo { name: n[2], shape: vec![4 * s.hidden], offset: s.b().start });
    };
    let dense = |v: &mut Vec<ParamInfo>, n: [&'static str; 2], s: DenseSpec| {
        v.push(ParamInfo { name: n[0], shape: vec![s.output, s.input], offset: s.w().start });
        v.push(ParamInfo { name: n[1], shape: vec![s.output], offset: s.b().start });
    };
    lstm(&mut v, ["enc1.w_ih", "enc1.w_hh", "enc1.b"], a.enc1);
    lstm(&mut v, ["enc2.w_ih", "enc2.w_hh", "enc2.b"], a.enc2);
    dense(&mut v, ["mu.w", "mu.b"], a.mu);
    dense(&mut v, ["logvar.w", "logvar.b"], a.logvar);
    lstm(&mut v, ["dec1.w_ih", "dec1.w_hh", "dec1.b"], a.dec1);
    lstm(&mut v, ["dec2.w_ih", "dec2.w_hh", "dec2.b"], a.dec2);
    dense(&mut v, ["out.w", "out.b"], a.out);
    v
}

/// The activation and its derivative expressed by its output.
#[inline(always)]
pub(crate) fn act<T: Real>(a: Activation, x: T) -> T {
    match a {
        Activation::Sigmoid => sigmoid(x),
        Activation::Tanh => {
            let e = (x + x).exp();
            T::ONE - (T::ONE + T::ONE) / (e + T::ONE)
        }
    }
}

#[inline(always)]
pub(crate) fn act_grad_from_output<T: Real>(a: Activation, y: T) -> T {
    match a {
        Activation::Sigmoid => y * (T::ONE - y),
        Activation::Tanh => T::ONE - y * y,
    }
}

/// What an LSTM layer keeps of its forward pass for the backward pass.
#[derive(Clone, Debug, Default)]
pub(crate) struct LstmWork<T> {
    /// `[T, B, 4H]`: i, f, g, o after their activations.
    pub gates: Vec<T>,
    /// `[T, B, H]`: cell states.
    pub c: Vec<T>,
    /// `[T, B, H]`: act(c).
    pub ac: Vec<T>,
    /// `[T, B, H]`: outputs.
    pub h: Vec<T>,
    /// `[T, B, 4H]`: gradient on the gates' pre-activations.
    pub dz: Vec<T>,
    /// `[B, H]`: gradient on c carried back in time.
    pub dc: Vec<T>,
}

impl<T: Real> LstmWork<T> {
    pub fn resize(&mut self, steps: usize, b: usize, h: usize) {
        self.gates.resize(steps * b * 4 * h, T::ZERO);
        self.c.resize(steps * b * h, T::ZERO);
        self.ac.resize(steps * b * h, T::ZERO);
        self.h.resize(steps * b * h, T::ZERO);
        self.dz.resize(steps * b * 4 * h, T::ZERO);
        self.dc.resize(b * h, T::ZERO);
    }
}

/// Forward pass of one LSTM layer over `x [T, B, I]`, from zero state.
pub(crate) fn lstm_forward<T: Real>(s: LstmSpec, p: &[T], act_fn: Activation, x: &[T], steps: usize, b: usize, w: &mut LstmWork<T>) {
    let (i_n, h_n) = (s.input, s.hidden);
    let g4 = 4 * h_n;
    let (wih, whh, bias) = (&p[s.w_ih()], &p[s.w_hh()], &p[s.b()]);
    // Input projections for all steps at once: [T*B, I] x [I, 4H].
    gemm(steps * b, i_n, g4, rm(x, i_n), tr(wih, i_n), T::ZERO, &mut w.gates, g4);
    for t in 0..steps {
        if t > 0 {
            let hp = &w.h[(t - 1) * b * h_n..t * b * h_n];
            gemm(b, h_n, g4, rm(hp, h_n), tr(whh, h_n), T::ONE, &mut w.gates[t * b * g4..(t + 1) * b * g4], g4);
        }
        for bi in 0..b {
            let r = t * b + bi;
            let gz = &mut w.gates[r * g4..(r + 1) * g4];
            for j in 0..h_n {
                let zi = gz[j] + bias[j];
                let zf = gz[h_n + j] + bias[h_n + j];
                let zg = gz[2 * h_n + j] + bias[2 * h_n + j];
                let zo = gz[3 * h_n + j] + bias[3 * h_n + j];
                let (ig, fg, gg, og) = (sigmoid(zi), sigmoid(zf), act(act_fn, zg), sigmoid(zo));
                gz[j] = ig;
                gz[h_n + j] = fg;
                gz[2 * h_n + j] = gg;
                gz[3 * h_n + j] = og;
                let cp = if t > 0 { w.c[((t - 1) * b + bi) * h_n + j] } else { T::ZERO };
                let c = fg * cp + ig * gg;
                let ac = act(act_fn, c);
                w.c[r * h_n + j] = c;
                w.ac[r * h_n + j] = ac;
                w.h[r * h_n + j] = og * ac;
            }
        }
    }
}

/// Backward pass of one LSTM layer. `dh [T, B, H]` holds the gradient on the outputs from above and is
/// used as scratch (the recurrent gradient is added into it). Adds the parameter gradients into `g`;
/// writes the gradient on the input into `dx [T, B, I]` when given.
#[allow(clippy::too_many_arguments, reason = "one layer's full state")]
pub(crate) fn lstm_backward<T: Real>(
    s: LstmSpec, p: &[T], act_fn: Activation, x: &[T], steps: usize, b: usize, w: &mut LstmWork<T>, dh: &mut [T], g: &mut [T],
    dx: Option<&mut [T]>,
) {
    let (i_n, h_n) = (s.input, s.hidden);
    let g4 = 4 * h_n;
    let whh = &p[s.w_hh()];
    w.dc.iter_mut().for_each(|v| *v = T::ZERO);
    for t in (0..steps).rev() {
        for bi in 0..b {
            let r = t * b + bi;
            let gz = &w.gates[r * g4..(r + 1) * g4];
            let dz = &mut w.dz[r * g4..(r + 1) * g4];
            for j in 0..h_n {
                let (ig, fg, gg, og) = (gz[j], gz[h_n + j], gz[2 * h_n + j], gz[3 * h_n + j]);
                let ac = w.ac[r * h_n + j];
                let d_h = dh[r * h_n + j];
                let dc = d_h * og * act_grad_from_output(act_fn, ac) + w.dc[bi * h_n + j];
                let cp = if t > 0 { w.c[((t - 1) * b + bi) * h_n + j] } else { T::ZERO };
                dz[j] = dc * gg * ig * (T::ONE - ig);
                dz[h_n + j] = dc * cp * fg * (T::ONE - fg);
                dz[2 * h_n + j] = dc * ig * act_grad_from_output(act_fn, gg);
                dz[3 * h_n + j] = d_h * ac * og * (T::ONE - og);
                w.dc[bi * h_n + j] = dc * fg;
            }
        }
        if t > 0 {
            // dh[t-1] += dz[t] W_hh
            let dzt = &w.dz[t * b * g4..(t + 1) * b * g4];
            gemm(b, g4, h_n, rm(dzt, g4), rm(whh, h_n), T::ONE, &mut dh[(t - 1) * b * h_n..t * b * h_n], h_n);
        }
    }
    let rows = steps * b;
    // dW_ih += dz^T x
    gemm(g4, rows, i_n, tr(&w.dz, g4), rm(x, i_n), T::ONE, &mut g[s.w_ih()], i_n);
    // dW_hh += dz[1..]^T h[..T-1]
    if steps > 1 {
        gemm(g4, (steps - 1) * b, h_n, tr(&w.dz[b * g4..], g4), rm(&w.h, h_n), T::ONE, &mut g[s.w_hh()], h_n);
    }
    let gb = &mut g[s.b()];
    for r in 0..rows {
        for (gbj, dzj) in gb.iter_mut().zip(&w.dz[r * g4..(r + 1) * g4]) {
            *gbj += *dzj;
        }
    }
    if let Some(dx) = dx {
        gemm(rows, g4, i_n, rm(&w.dz, g4), rm(&p[s.w_ih()], i_n), T::ZERO, dx, i_n);
    }
}

/// `y [R, O] = x [R, I] W^T + b`.
pub(crate) fn dense_forward<T: Real>(s: DenseSpec, p: &[T], x: &[T], rows: usize, y: &mut [T]) {
    gemm(rows, s.input, s.output, rm(x, s.input), tr(&p[s.w()], s.input), T::ZERO, y, s.output);
    let bias = &p[s.b()];
    for r in 0..rows {
        for (v, bj) in y[r * s.output..(r + 1) * s.output].iter_mut().zip(bias) {
            *v += *bj;
        }
    }
}

#[allow(clippy::too_many_arguments, reason = "one layer's full state")]
/// Adds the gradients of a dense layer into `g`; `dx = dy W` when `accumulate_dx` is false, `dx += dy W` else.
pub(crate) fn dense_backward<T: Real>(s: DenseSpec, p: &[T], x: &[T], dy: &[T], rows: usize, g: &mut [T], dx: &mut [T], accumulate_dx: bool) {
    gemm(s.output, rows, s.input, tr(dy, s.output), rm(x, s.input), T::ONE, &mut g[s.w()], s.input);
    let gb = &mut g[s.b()];
    for r in 0..rows {
        for (gbj, d) in gb.iter_mut().zip(&dy[r * s.output..(r + 1) * s.output]) {
            *gbj += *d;
        }
    }
    let beta = if accumulate_dx { T::ONE } else { T::ZERO };
    gemm(rows, s.output, s.input, rm(dy, s.output), rm(&p[s.w()], s.input), beta, dx, s.input);
}

/// All buffers of a forward and backward pass over `B` sequences of `T` steps.
#[derive(Clone, Debug, Default)]
pub struct Work<T> {
    pub(crate) steps: usize,
    pub(crate) b: usize,
    /// `[T, B, 18]` input forces.
    pub(crate) x: Vec<T>,
    /// `[T, B, 8]` the noise of the sample.
    pub(crate) eps: Vec<T>,
    pub(crate) e1: LstmWork<T>,
    pub(crate) e2: LstmWork<T>,
    /// `[T, B, 8]` latent mean, log-variance, sample.
    pub(crate) mu: Vec<T>,
    pub(crate) lv: Vec<T>,
    pub(crate) s: Vec<T>,
    pub(crate) d1: LstmWork<T>,
    pub(crate) d2: LstmWork<T>,
    /// `[T, B, 18]` reconstruction.
    pub(crate) y: Vec<T>,
    /// Gradients on y, on s (from the loss's latent terms, then total), and scratch.
    pub(crate) dy: Vec<T>,
    pub(crate) ds: Vec<T>,
    pub(crate) dmu: Vec<T>,
    pub(crate) dlv: Vec<T>,
    pub(crate) dh_d2: Vec<T>,
    pub(crate) dh_d1: Vec<T>,
    pub(crate) dh_e2: Vec<T>,
    pub(crate) dh_e1: Vec<T>,
    /// Parameter gradient of this work's sequences.
    pub(crate) grad: Vec<T>,
}

impl<T: Real> Work<T> {
    /// Buffers for `b` sequences of `steps` steps.
    pub fn new(steps: usize, b: usize) -> Work<T> {
        let mut w = Work::default();
        w.resize(steps, b);
        w
    }

    /// Steps per sequence.
    pub fn steps(&self) -> usize {
        self.steps
    }
    /// Sequences.
    pub fn batch(&self) -> usize {
        self.b
    }
    /// `[T, B, 18]` input forces, to fill before a pass.
    pub fn x_mut(&mut self) -> &mut [T] {
        &mut self.x
    }
    /// `[T, B, 8]` the sample's noise, to fill before a pass.
    pub fn eps_mut(&mut self) -> &mut [T] {
        &mut self.eps
    }
    /// `[T, B, 8]` latent means of the last pass.
    pub fn mu(&self) -> &[T] {
        &self.mu
    }
    /// `[T, B, 8]` latent log-variances of the last pass.
    pub fn logvar(&self) -> &[T] {
        &self.lv
    }
    /// `[T, B, 8]` latent samples of the last pass.
    pub fn s(&self) -> &[T] {
        &self.s
    }
    /// `[T, B, 18]` reconstruction of the last pass.
    pub fn y(&self) -> &[T] {
        &self.y
    }
    /// The parameter gradient of the last backward pass (layout of [`param_infos`]).
    pub fn grad(&self) -> &[T] {
        &self.grad
    }

    pub(crate) fn resize(&mut self, steps: usize, b: usize) {
        let a = ARCH;
        let n = steps * b;
        self.steps = steps;
        self.b = b;
        self.x.resize(n * NUM_INPUT, T::ZERO);
        self.eps.resize(n * LATENT, T::ZERO);
        self.e1.resize(steps, b, a.enc1.hidden);
        self.e2.resize(steps, b, a.enc2.hidden);
        for v in [&mut self.mu, &mut self.lv, &mut self.s, &mut self.ds, &mut self.dmu, &mut self.dlv] {
            v.resize(n * LATENT, T::ZERO);
        }
        self.d1.resize(steps, b, a.dec1.hidden);
        self.d2.resize(steps, b, a.dec2.hidden);
        self.y.resize(n * NUM_INPUT, T::ZERO);
        self.dy.resize(n * NUM_INPUT, T::ZERO);
        self.dh_d2.resize(n * a.dec2.hidden, T::ZERO);
        self.dh_d1.resize(n * a.dec1.hidden, T::ZERO);
        self.dh_e2.resize(n * a.enc2.hidden, T::ZERO);
        self.dh_e1.resize(n * a.enc1.hidden, T::ZERO);
        self.grad.resize(a.num_params, T::ZERO);
    }

    /// Sets the input of sequence `bi` from step-major frames.
    pub(crate) fn set_input(&mut self, bi: usize, frames: &[[f32; NUM_INPUT]]) {
        for (t, f) in frames.iter().enumerate().take(self.steps) {
            let r = t * self.b + bi;
            for c in 0..NUM_INPUT {
                self.x[r * NUM_INPUT + c] = T::from_f64(f[c] as f64);
            }
        }
    }

    /// Forward pass: encoder, sample `s = mu + eps exp(lv / 2)` (with `sample` false, `s = mu`),
    /// decoder. `eps` must be set when sampling.
    pub(crate) fn forward(&mut self, p: &[T], act_fn: Activation, sample: bool) {
        let a = ARCH;
        let (steps, b) = (self.steps, self.b);
        let n = steps * b;
        lstm_forward(a.enc1, p, act_fn, &self.x, steps, b, &mut self.e1);
        lstm_forward(a.enc2, p, act_fn, &self.e1.h, steps, b, &mut self.e2);
        dense_forward(a.mu, p, &self.e2.h, n, &mut self.mu);
        dense_forward(a.logvar, p, &self.e2.h, n, &mut self.lv);
        let half = T::from_f64(0.5);
        for k in 0..n * LATENT {
            self.s[k] = if sample { self.mu[k] + self.eps[k] * (half * self.lv[k]).exp() } else { self.mu[k] };
        }
        self.forward_decoder(p, act_fn);
    }

    /// The decoder's forward pass from `s`.
    pub(crate) fn forward_decoder(&mut self, p: &[T], act_fn: Activation) {
        let a = ARCH;
        let (steps, b) = (self.steps, self.b);
        lstm_forward(a.dec1, p, act_fn, &self.s, steps, b, &mut self.d1);
        lstm_forward(a.dec2, p, act_fn, &self.d1.h, steps, b, &mut self.d2);
        dense_forward(a.out, p, &self.d2.h, steps * b, &mut self.y);
    }

    /// Backward pass from `dy` (gradient on y) and `ds` (gradient on s from the latent terms of the
    /// loss); sets `grad` to this work's parameter gradient.
    pub(crate) fn backward(&mut self, p: &[T], act_fn: Activation) {
        let a = ARCH;
        let (steps, b) = (self.steps, self.b);
        let n = steps * b;
        self.grad.iter_mut().for_each(|v| *v = T::ZERO);
        dense_backward(a.out, p, &self.d2.h, &self.dy, n, &mut self.grad, &mut self.dh_d2, false);
        lstm_backward(a.dec2, p, act_fn, &self.d1.h, steps, b, &mut self.d2, &mut self.dh_d2, &mut self.grad, Some(&mut self.dh_d1));
        // ds += gradient through the decoder (dx of dec1 written to dmu as scratch, then added).
        lstm_backward(a.dec1, p, act_fn, &self.s, steps, b, &mut self.d1, &mut self.dh_d1, &mut self.grad, Some(&mut self.dmu));
        let half = T::from_f64(0.5);
        for k in 0..n * LATENT {
            let d = self.ds[k] + self.dmu[k];
            self.dmu[k] = d;
            // s = mu + eps exp(lv/2): ds/dlv = eps exp(lv/2) / 2 = (s - mu) / 2
            self.dlv[k] = d * half * (self.s[k] - self.mu[k]);
        }
        dense_backward(a.mu, p, &self.e2.h, &self.dmu, n, &mut self.grad, &mut self.dh_e2, false);
        dense_backward(a.logvar, p, &self.e2.h, &self.dlv, n, &mut self.grad, &mut self.dh_e2, true);
        lstm_backward(a.enc2, p, act_fn, &self.e1.h, steps, b, &mut self.e2, &mut self.dh_e2, &mut self.grad, Some(&mut self.dh_e1));
        lstm_backward(a.enc1, p, act_fn, &self.x, steps, b, &mut self.e1, &mut self.dh_e1, &mut self.grad, None);
    }
}

/// A sequence's partners for the latent terms of the loss, as global indices into the batch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Partners {
    /// A grasp of the same type (not itself), if the batch has one.
    pub same: Option<usize>,
    /// A grasp of another type, if the batch has one.
    pub other: Option<usize>,
}

/// The loss's terms, each averaged over the batch's sequences and steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LossParts {
    /// `alpha * MSE(f, f_hat)`.
    pub recon: f64,
    /// `beta * t * MSE(s_g, s_same)`.
    pub same: f64,
    /// `gamma * max(0, d - t * MSE(s_g, s_other))`.
    pub other: f64,
}

impl LossParts {
    /// The total loss.
    pub fn total(&self) -> f64 {
        self.recon + self.same + self.other
    }
}

/// The weights of the loss (see [`super::DynamicConfig`]).
#[derive(Clone, Copy, Debug)]
pub struct LossWeights {
    /// alpha.
    pub alpha: f64,
    /// beta (0 in the reconstruction-only phase).
    pub beta: f64,
    /// gamma (0 in the reconstruction-only phase).
    pub gamma: f64,
    /// d.
    pub margin: f64,
}

/// The loss over works that together form one batch (sequence `g` is sequence `g - start` of the work
/// whose range holds it, works in order). Sets each work's `dy` and `ds`.
pub(crate) fn loss_and_output_grads<T: Real>(works: &mut [Work<T>], partners: &[Partners], lw: LossWeights) -> LossParts {
    let steps = works[0].steps;
    let total_b: usize = works.iter().map(|w| w.b).sum();
    assert_eq!(partners.len(), total_b);
    let n = (total_b * steps) as f64;
    // Where sequence g lives.
    let locate = |g: usize, works: &[Work<T>]| -> (usize, usize) {
        let mut g = g;
        for (wi, w) in works.iter().enumerate() {
            if g < w.b {
                return (wi, g);
            }
            g -= w.b;
        }
        unreachable!("sequence index out of the batch")
    };
    let mut parts = LossParts::default();
    // Reconstruction.
    let crec = T::from_f64(lw.alpha * 2.0 / (NUM_INPUT as f64 * n));
    for w in works.iter_mut() {
        let mut acc = 0.0f64;
        for k in 0..w.y.len() {
            let e = w.y[k] - w.x[k];
            acc += (e * e).to_f64();
            w.dy[k] = crec * e;
        }
        parts.recon += lw.alpha * acc / (NUM_INPUT as f64 * n);
        w.ds.iter_mut().for_each(|v| *v = T::ZERO);
    }
    if lw.beta == 0.0 && lw.gamma == 0.0 {
        return parts;
    }
    let dt = if steps > 1 { 1.0 / (steps - 1) as f64 } else { 0.0 };
    for g in 0..total_b {
        let (wg, bg) = locate(g, works);
        for (which, partner) in [(0, partners[g].same), (1, partners[g].other)] {
            let Some(q) = partner else { continue };
            let (wq, bq) = locate(q, works);
            for t in 0..steps {
                let tt = t as f64 * dt;
                let rg = (t * works[wg].b + bg) * LATENT;
                let rq = (t * works[wq].b + bq) * LATENT;
                let mut diff = [T::ZERO; LATENT];
                let mut m = 0.0f64;
                for k in 0..LATENT {
                    diff[k] = works[wg].s[rg + k] - works[wq].s[rq + k];
                    m += (diff[k] * diff[k]).to_f64();
                }
                m /= LATENT as f64;
                // coefficient of diff in d(term)/d(s_g)
                let coef = if which == 0 {
                    parts.same += lw.beta * tt * m / n;
                    lw.beta * tt * 2.0 / (LATENT as f64 * n)
                } else {
                    let h = lw.margin - tt * m;
                    if h > 0.0 {
                        parts.other += lw.gamma * h / n;
                        -lw.gamma * tt * 2.0 / (LATENT as f64 * n)
                    } else {
                        0.0
                    }
                };
                if coef != 0.0 {
                    let c = T::from_f64(coef);
                    for k in 0..LATENT {
                        works[wg].ds[rg + k] += c * diff[k];
                        works[wq].ds[rq + k] -= c * diff[k];
                    }
                }
            }
        }
    }
    parts
}

/// Loss and gradient of one batch in one work (the reference path of the tests and the PyTorch
/// comparison): forward with the given noise, loss, backward. Returns the loss; the gradient is in
/// `work.grad`.
pub fn loss_and_grad<T: Real>(params: &[T], act_fn: Activation, work: &mut Work<T>, partners: &[Partners], lw: LossWeights) -> LossParts {
    work.forward(params, act_fn, true);
    let parts = loss_and_output_grads(std::slice::from_mut(work), partners, lw);
    work.backward(params, act_fn);
    parts
}

#[cfg(test)]
mod tests;
