//! Trains the dynamic model on a data set with the default schedule (or a shorter one) and saves it.
//!
//! `cargo run --release -p synergrasp-synergies --example dynamic_train -- DATA.npz OUT.safetensors [EPOCHS_PRETRAIN EPOCHS_FULL]`
//! (`--eval-only` instead of the epochs: load OUT and evaluate it.)
//!
//! Prints the losses and validation RMSE every 100 epochs, then the wall time and the RMSE of the
//! train, validation and test splits and of all grasps (from the latent means), in % of the max
//! force and in newtons, and the grasp-type separation (leave-one-out nearest centroid) of the final
//! latent mean against that of the final frame's 8 static synergies. A stand-in for `synergrasp train-dynamic` until the CLI has it.

use std::time::Instant;

use synergrasp_synergies::dynamic::temporal::final_latents;
use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel, LATENT};
use synergrasp_synergies::metrics::separation_accuracy;
use synergrasp_synergies::{DEFAULT_K, Dataset, NUM_STEPS, Pca};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (data, out) = (args.first().expect("DATA.npz OUT.safetensors"), args.get(1).expect("DATA.npz OUT.safetensors"));
    let mut cfg = DynamicConfig::default();
    let eval_only = args.get(2).is_some_and(|a| a == "--eval-only");
    if let (false, Some(a), Some(b)) = (eval_only, args.get(2), args.get(3)) {
        cfg.epochs_pretrain = a.parse().unwrap();
        cfg.epochs_full = b.parse().unwrap();
    }
    let ds = Dataset::load(data).unwrap();
    let start = Instant::now();
    let m = if eval_only { DynamicModel::load(out).unwrap() } else { DynamicModel::train(&ds, &cfg, |r| {
        if r.epoch % 100 == 0 || r.epoch == 1 {
            eprintln!(
                "epoch {:5} {} recon {:.6} same {:.6} other {:.6} val_rmse {} ({:.0} s)",
                r.epoch,
                if r.full_loss { "full " } else { "recon" },
                r.loss.recon,
                r.loss.same,
                r.loss.other,
                r.val_rmse.map_or("-".into(), |v| format!("{:.4}", v)),
                start.elapsed().as_secs_f64()
            );
        }
    })
    .unwrap() };
    let wall = start.elapsed().as_secs_f64();
    if !eval_only {
        m.save(out).unwrap();
    }
    let pick = |idx: &[usize]| idx.iter().map(|&i| ds.forces[i]).collect::<Vec<_>>();
    let mut report = serde_json::json!({"wall_s": wall, "epochs": m.epochs_trained, "grasps": ds.len()});
    for (name, set) in [("train", pick(&m.split.train)), ("val", pick(&m.split.val)), ("test", pick(&m.split.test)), ("all", ds.forces.clone())] {
        let r = m.reconstruction_rmse(&set);
        report[format!("rmse_pct_{name}")] = (100.0 * r).into();
        report[format!("rmse_n_{name}")] = (r * ds.max_force_n).into();
    }
    let dynamic_sep = separation_accuracy(&final_latents(&m, &ds.forces), LATENT, &ds.grasp_type).unwrap();
    let pca = Pca::fit_dataset(&ds, DEFAULT_K).unwrap();
    let mut stat = vec![0.0f32; DEFAULT_K];
    let static_feat: Vec<f64> = ds
        .forces
        .iter()
        .flat_map(|p| {
            pca.encode_into(&p[NUM_STEPS - 1], &mut stat);
            stat.iter().map(|&v| v as f64).collect::<Vec<_>>()
        })
        .collect();
    report["separation_accuracy_dynamic"] = dynamic_sep.into();
    report["separation_accuracy_static"] = separation_accuracy(&static_feat, DEFAULT_K, &ds.grasp_type).unwrap().into();
    println!("{report}");
}
