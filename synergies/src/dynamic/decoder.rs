//! Step-wise decoding: one LSTM decoder step per environment step, the state carried.

use super::net::{ARCH, DenseSpec, LstmSpec, act};
use super::real::sigmoid;
use super::{Activation, DEC_UNITS, LATENT, Latent, NUM_INPUT};
use crate::dataset::Frame;

const H1: usize = DEC_UNITS[0];
const H2: usize = DEC_UNITS[1];
const X1: usize = LATENT + H1;
const X2: usize = H1 + H2;

/// The decoder half of a [`super::DynamicModel`] for one sequence at a time:
/// [`DynamicDecoder::reset`], then one [`DynamicDecoder::step`] per time step. The weights are
/// stored transposed (`[input, 4H]`), so each step is a few contiguous multiply-adds; nothing is
/// allocated after construction.
#[derive(Clone, Debug)]
pub struct DynamicDecoder {
    act: Activation,
    /// `[LATENT + H1, 4 H1]`: W_ih^T stacked over W_hh^T.
    w1: Box<[[f32; 4 * H1]; X1]>,
    b1: [f32; 4 * H1],
    w2: Box<[[f32; 4 * H2]; X2]>,
    b2: [f32; 4 * H2],
    /// `[H2, 18]`: the output layer's W^T.
    wo: Box<[[f32; NUM_INPUT]; H2]>,
    bo: [f32; NUM_INPUT],
    /// The input of layer 1: the latent, then h1.
    x1: [f32; X1],
    /// The input of layer 2: h1, then h2.
    x2: [f32; X2],
    c1: [f32; H1],
    c2: [f32; H2],
    z1: [f32; 4 * H1],
    z2: [f32; 4 * H2],
    steps: usize,
}

fn transpose_lstm<const X: usize, const G: usize>(s: LstmSpec, p: &[f32], w: &mut [[f32; G]; X], b: &mut [f32; G]) {
    let (i_n, h_n) = (s.input, s.hidden);
    let (wih, whh) = (&p[s.w_ih()], &p[s.w_hh()]);
    for j in 0..4 * h_n {
        for q in 0..i_n {
            w[q][j] = wih[j * i_n + q];
        }
        for q in 0..h_n {
            w[i_n + q][j] = whh[j * h_n + q];
        }
    }
    b.copy_from_slice(&p[s.b()]);
}

fn transpose_dense<const X: usize, const O: usize>(s: DenseSpec, p: &[f32], w: &mut [[f32; O]; X], b: &mut [f32; O]) {
    let wd = &p[s.w()];
    for j in 0..s.output {
        for q in 0..s.input {
            w[q][j] = wd[j * s.input + q];
        }
    }
    b.copy_from_slice(&p[s.b()]);
}

/// z = b + sum_q x_q w_q, then the LSTM cell; writes h into `h_out` and keeps c.
#[inline(always)]
fn cell<const X: usize, const G: usize, const H: usize>(
    a: Activation, w: &[[f32; G]; X], b: &[f32; G], x: &[f32; X], z: &mut [f32; G], c: &mut [f32; H], h_out: &mut [f32; H],
) {
    *z = *b;
    for q in 0..X {
        let xq = x[q];
        let wq = &w[q];
        for j in 0..G {
            z[j] += xq * wq[j];
        }
    }
    for j in 0..H {
        let ig = sigmoid(z[j]);
        let fg = sigmoid(z[H + j]);
        let gg = act(a, z[2 * H + j]);
        let og = sigmoid(z[3 * H + j]);
        c[j] = fg * c[j] + ig * gg;
        h_out[j] = og * act(a, c[j]);
    }
}

impl DynamicDecoder {
    /// A decoder with the decoder weights of a flat parameter vector (see [`super::param_infos`]).
    pub fn new(params: &[f32], activation: Activation) -> DynamicDecoder {
        assert_eq!(params.len(), ARCH.num_params, "parameter vector of the dynamic model");
        let mut d = DynamicDecoder {
            act: activation,
            w1: Box::new([[0.0; 4 * H1]; X1]),
            b1: [0.0; 4 * H1],
            w2: Box::new([[0.0; 4 * H2]; X2]),
            b2: [0.0; 4 * H2],
            wo: Box::new([[0.0; NUM_INPUT]; H2]),
            bo: [0.0; NUM_INPUT],
            x1: [0.0; X1],
            x2: [0.0; X2],
            c1: [0.0; H1],
            c2: [0.0; H2],
            z1: [0.0; 4 * H1],
            z2: [0.0; 4 * H2],
            steps: 0,
        };
        transpose_lstm(ARCH.dec1, params, &mut d.w1, &mut d.b1);
        transpose_lstm(ARCH.dec2, params, &mut d.w2, &mut d.b2);
        transpose_dense(ARCH.out, params, &mut d.wo, &mut d.bo);
        d
    }

    /// Zeroes the LSTM state (the start of a sequence).
    pub fn reset(&mut self) {
        self.x1 = [0.0; X1];
        self.x2 = [0.0; X2];
        self.c1 = [0.0; H1];
        self.c2 = [0.0; H2];
        self.steps = 0;
    }

    /// Steps decoded since the last reset.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Decodes one latent into the next frame (normalised forces, not clipped), advancing the state.
    pub fn step(&mut self, s: &Latent) -> Frame {
        let mut out = [0.0; NUM_INPUT];
        self.step_into(s, &mut out);
        out
    }

    /// [`Self::step`] into a caller's buffer.
    pub fn step_into(&mut self, s: &Latent, out: &mut Frame) {
        self.x1[..LATENT].copy_from_slice(s);
        let mut h1 = [0.0f32; H1];
        cell::<X1, { 4 * H1 }, H1>(self.act, &self.w1, &self.b1, &self.x1, &mut self.z1, &mut self.c1, &mut h1);
        self.x1[LATENT..].copy_from_slice(&h1);
        self.x2[..H1].copy_from_slice(&h1);
        let mut h2 = [0.0f32; H2];
        cell::<X2, { 4 * H2 }, H2>(self.act, &self.w2, &self.b2, &self.x2, &mut self.z2, &mut self.c2, &mut h2);
        self.x2[H1..].copy_from_slice(&h2);
        *out = self.bo;
        for q in 0..H2 {
            let hq = h2[q];
            let wq = &self.wo[q];
            for j in 0..NUM_INPUT {
                out[j] += hq * wq[j];
            }
        }
        self.steps += 1;
    }
}
