//! Dumps one forward and backward pass of the dynamic model for an independent check
//! (bindings/tests/test_dynamic_reference.py runs it and recomputes everything in PyTorch).
//!
//! `cargo run --release -p synergrasp-synergies --example dynamic_reference -- OUT.safetensors [sigmoid|tanh]`
//!
//! The file holds the parameters under their model-file names, the batch (`x [T, B, 18]`,
//! `eps [T, B, 8]`, `same [B]`, `other [B]` with -1 for none), the outputs (`out.mu`, `out.logvar`,
//! `out.s`, `out.y`, `out.loss` = recon, same, other) and the gradients (`grad.<name>`), all f32 but
//! the partner indices (i64); the metadata holds the loss weights and the activation.

use std::collections::HashMap;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use safetensors::Dtype;
use safetensors::tensor::TensorView;
use synergrasp_synergies::dynamic::{Activation, DynamicConfig, DynamicModel, LATENT, Partners, Work, loss_and_grad, param_infos};
use synergrasp_synergies::gmm::standard_normal;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = args.get(1).expect("usage: dynamic_reference OUT.safetensors [sigmoid|tanh]");
    let activation = match args.get(2).map(String::as_str) {
        None | Some("sigmoid") => Activation::Sigmoid,
        Some("tanh") => Activation::Tanh,
        Some(a) => panic!("activation {a}: sigmoid or tanh"),
    };
    let cfg = DynamicConfig { activation, seed: 11, ..DynamicConfig::default() };
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    // Initial weights, perturbed so that no bias is zero.
    let mut params = DynamicModel::init(&cfg, 32.4).params;
    for p in params.iter_mut() {
        *p += (0.1 * (2.0 * rng.random::<f64>() - 1.0)) as f32;
    }
    let (steps, b) = (46usize, 6usize);
    let mut w = Work::<f32>::new(steps, b);
    // Smooth rising patterns with a per-grasp level and onset, plus noise.
    for bi in 0..b {
        let level = 0.2 + 0.6 * rng.random::<f64>();
        let onset = 0.3 * rng.random::<f64>();
        for t in 0..steps {
            let tt = t as f64 / 45.0;
            for c in 0..18 {
                let v = level * (1.0 - (-(6.0 * (tt - onset - 0.01 * c as f64)).max(0.0)).exp()) + 0.02 * rng.random::<f64>();
                w.x_mut()[(t * b + bi) * 18 + c] = v as f32;
            }
        }
    }
    for e in w.eps_mut() {
        *e = standard_normal(&mut rng) as f32;
    }
    // Types a a b b c c; grasp 5 has no same-type partner.
    let partners = [
        Partners { same: Some(1), other: Some(2) },
        Partners { same: Some(0), other: Some(5) },
        Partners { same: Some(3), other: Some(0) },
        Partners { same: Some(2), other: Some(4) },
        Partners { same: Some(5), other: Some(1) },
        Partners { same: None, other: Some(3) },
    ];
    let lw = cfg.loss_weights(true);
    let loss = loss_and_grad(&params, activation, &mut w, &partners, lw);
    eprintln!("loss {loss:?}");

    let f32b = |v: &[f32]| -> Vec<u8> { v.iter().flat_map(|x| x.to_le_bytes()).collect() };
    let i64b = |v: &[i64]| -> Vec<u8> { v.iter().flat_map(|x| x.to_le_bytes()).collect() };
    let mut owned: Vec<(String, Dtype, Vec<usize>, Vec<u8>)> = Vec::new();
    for pi in param_infos() {
        owned.push((pi.name.to_string(), Dtype::F32, pi.shape.clone(), f32b(&params[pi.offset..pi.offset + pi.len()])));
        owned.push((format!("grad.{}", pi.name), Dtype::F32, pi.shape.clone(), f32b(&w.grad()[pi.offset..pi.offset + pi.len()])));
    }
    owned.push(("x".into(), Dtype::F32, vec![steps, b, 18], f32b(w.x_mut())));
    owned.push(("eps".into(), Dtype::F32, vec![steps, b, LATENT], f32b(w.eps_mut())));
    owned.push(("out.mu".into(), Dtype::F32, vec![steps, b, LATENT], f32b(w.mu())));
    owned.push(("out.logvar".into(), Dtype::F32, vec![steps, b, LATENT], f32b(w.logvar())));
    owned.push(("out.s".into(), Dtype::F32, vec![steps, b, LATENT], f32b(w.s())));
    owned.push(("out.y".into(), Dtype::F32, vec![steps, b, 18], f32b(w.y())));
    owned.push(("out.loss".into(), Dtype::F32, vec![3], f32b(&[loss.recon as f32, loss.same as f32, loss.other as f32])));
    let idx = |o: Option<usize>| o.map_or(-1, |v| v as i64);
    owned.push(("same".into(), Dtype::I64, vec![b], i64b(&partners.iter().map(|p| idx(p.same)).collect::<Vec<_>>())));
    owned.push(("other".into(), Dtype::I64, vec![b], i64b(&partners.iter().map(|p| idx(p.other)).collect::<Vec<_>>())));
    let views: Vec<(String, TensorView<'_>)> =
        owned.iter().map(|(n, d, s, bytes)| (n.clone(), TensorView::new(*d, s.clone(), bytes).unwrap())).collect();
    let meta = serde_json::json!({
        "activation": match activation { Activation::Sigmoid => "sigmoid", Activation::Tanh => "tanh" },
        "alpha": lw.alpha, "beta": lw.beta, "gamma": lw.gamma, "margin": lw.margin,
    });
    let meta = HashMap::from([("synergrasp".to_string(), meta.to_string())]);
    std::fs::write(out, safetensors::serialize(views, Some(meta)).unwrap()).unwrap();
}
