//! `synergrasp train-dynamic` end to end on a small synthetic data set.
use std::process::Command;

use synergrasp_synergies::Dataset;

#[test]
fn train_dynamic_writes_a_loadable_model_and_its_figures() {
    let dir = std::env::temp_dir().join(format!("synergrasp-train-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // two grasp types with different smooth force rises on different channels
    let mut ds = Dataset::new(10.0);
    for g in 0..30 {
        let (feix, ch) = if g % 2 == 0 { (9u8, [0usize, 2]) } else { (2u8, [4usize, 7]) };
        let mut p = [[0.0f32; 18]; 46];
        for (i, frame) in p.iter_mut().enumerate() {
            let t = i as f32 / 45.0;
            for &c in &ch {
                frame[c] = (0.3 + 0.02 * (g % 5) as f32) * (t * 3.0).min(1.0);
            }
        }
        ds.forces.push(p);
        ds.grasp_type.push(feix);
        ds.object_id.push(0);
    }
    let data = dir.join("d.npz");
    ds.save(&data).unwrap();
    let (model, json) = (dir.join("m.safetensors"), dir.join("r.json"));
    let out = Command::new(env!("CARGO_BIN_EXE_synergrasp"))
        .args(["train-dynamic", "--data", data.to_str().unwrap(), "--out", model.to_str().unwrap()])
        .args(["--epochs-pretrain", "3", "--epochs-full", "2", "--save-json", json.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(r["epochs"], 5);
    for key in ["rmse_pct_test", "rmse_n_all", "separation_accuracy_dynamic", "separation_accuracy_static"] {
        assert!(r[key].as_f64().is_some_and(f64::is_finite), "{key}: {r}");
    }
    let m = synergrasp_synergies::dynamic::DynamicModel::load(&model).unwrap();
    assert_eq!(m.epochs_trained, 5);
    // a missing data file is an error naming it, exit status 2
    let bad = Command::new(env!("CARGO_BIN_EXE_synergrasp"))
        .args(["train-dynamic", "--data", "/nonexistent.npz", "--out", model.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("/nonexistent.npz"));
    std::fs::remove_dir_all(&dir).ok();
}
