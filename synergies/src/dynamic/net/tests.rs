//! Unit tests of the LSTM network: gradients against finite differences and the like.
use super::*;
use crate::dynamic::{DynamicConfig, train::init_params};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Central finite differences in f64 of every parameter against the backward pass.
fn grad_check(lw: LossWeights, act_fn: Activation, stride: usize) -> f64 {
    // Eight steps keep the test short; t_i = i / 7 then spans 0..1 as over 46 steps.
    let steps = 8;
    let b = 4;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let p: Vec<f64> = init_params(&DynamicConfig { seed: 3, ..DynamicConfig::default() }).iter().map(|&v| v as f64).collect();
    let mut w = Work::<f64>::new(steps, b);
    for v in w.x.iter_mut() {
        *v = rng.random::<f64>();
    }
    for v in w.eps.iter_mut() {
        *v = crate::gmm::standard_normal(&mut rng);
    }
    // types a, a, b, b
    let partners = [
        Partners { same: Some(1), other: Some(2) },
        Partners { same: Some(0), other: Some(3) },
        Partners { same: Some(3), other: Some(1) },
        Partners { same: Some(2), other: Some(0) },
    ];
    let loss = |p: &[f64], w: &mut Work<f64>| {
        w.forward(p, act_fn, true);
        loss_and_output_grads(std::slice::from_mut(w), &partners, lw).total()
    };
    let parts = loss_and_grad(&p, act_fn, &mut w, &partners, lw);
    assert!(lw.gamma == 0.0 || parts.other > 0.0, "the hinge is active at this point");
    let analytic = w.grad.clone();
    let h = 1e-5;
    let mut q = p.clone();
    let (mut max_err, mut max_g) = (0.0f64, 0.0f64);
    for i in (0..p.len()).step_by(stride) {
        q[i] = p[i] + h;
        let lp = loss(&q, &mut w);
        q[i] = p[i] - h;
        let lm = loss(&q, &mut w);
        q[i] = p[i];
        let fd = (lp - lm) / (2.0 * h);
        max_err = max_err.max((fd - analytic[i]).abs());
        max_g = max_g.max(fd.abs());
    }
    assert!(max_g > 0.0);
    max_err / max_g
}

#[test]
fn gradient_matches_finite_differences_f64() {
    let full = LossWeights { alpha: 1.0, beta: 0.05, gamma: 0.005, margin: 0.15 };
    let latent_only = LossWeights { alpha: 0.0, beta: 1.0, gamma: 1.0, margin: 0.15 };
    for (lw, a, stride) in [(full, Activation::Sigmoid, 1), (latent_only, Activation::Sigmoid, 3), (full, Activation::Tanh, 3)] {
        let e = grad_check(lw, a, stride);
        eprintln!("gradient check {lw:?} {a:?}: max |fd - analytic| / max |fd| = {e:.3e}");
        assert!(e < 1e-6, "relative gradient error {e:.3e}");
    }
}
