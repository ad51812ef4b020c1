//! Trains the dynamic model on a data set with the default schedule (or a shorter one) and saves it.
//!
//! `cargo run --release -p synergrasp-synergies --example dynamic_train -- DATA.npz OUT.safetensors [EPOCHS_PRETRAIN EPOCHS_FULL]`
//!
//! Prints the losses and validation RMSE every 100 epochs, then the wall time and the RMSE of the
//! train, validation and test splits and of all grasps (from the latent means), in % of the max
//! force and in newtons. A stand-in for `synergrasp train-dynamic` until the CLI has it.

use std::time::Instant;

use synergrasp_synergies::Dataset;
use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (data, out) = (args.first().expect("DATA.npz OUT.safetensors"), args.get(1).expect("DATA.npz OUT.safetensors"));
    let mut cfg = DynamicConfig::default();
    if let (Some(a), Some(b)) = (args.get(2), args.get(3)) {
        cfg.epochs_pretrain = a.parse().unwrap();
        cfg.epochs_full = b.parse().unwrap();
    }
    let ds = Dataset::load(data).unwrap();
    let start = Instant::now();
    let m = DynamicModel::train(&ds, &cfg, |r| {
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
    .unwrap();
    let wall = start.elapsed().as_secs_f64();
    m.save(out).unwrap();
    let pick = |idx: &[usize]| idx.iter().map(|&i| ds.forces[i]).collect::<Vec<_>>();
    let mut report = serde_json::json!({"wall_s": wall, "epochs": m.epochs_trained, "grasps": ds.len()});
    for (name, set) in [("train", pick(&m.split.train)), ("val", pick(&m.split.val)), ("test", pick(&m.split.test)), ("all", ds.forces.clone())] {
        let r = m.reconstruction_rmse(&set);
        report[format!("rmse_pct_{name}")] = (100.0 * r).into();
        report[format!("rmse_n_{name}")] = (r * ds.max_force_n).into();
    }
    println!("{report}");
}
