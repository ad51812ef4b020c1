//! `synergrasp import` and `export-csv` end to end: recorded grasps written as glove recordings,
//! imported again, and the rest of the pipeline (train-dynamic, evaluate, the environment's model
//! options) run on the imported data set; bad folders are errors that name the file.
use synergrasp_synergies::Dataset;

mod common;
use common::{s, synergrasp, temp_dir};

fn ok(o: &std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn an_imported_data_set_trains_evaluates_and_drives_the_environment() {
    let dir = temp_dir("import");
    let (demos, folder, imported) = (dir.join("demos.npz"), dir.join("glove"), dir.join("imported.npz"));
    ok(&synergrasp(&["demos", "--out", s(&demos), "--grasps", "32", "--pilot", "1", "--seed", "3"]));
    let recorded = Dataset::load(&demos).unwrap();
    let stdout = ok(&synergrasp(&["export-csv", "--data", s(&demos), "--out", s(&folder)]));
    assert!(stdout.contains("wrote 32 grasps"), "{stdout}");
    let manifest = std::fs::read_to_string(folder.join("manifest.csv")).unwrap();
    assert_eq!(manifest.lines().count(), 33, "{manifest}");
    assert!(manifest.starts_with("file,grasp_type,object\ngrasp_0.csv,"), "{manifest}");

    let stdout = ok(&synergrasp(&["import", "--csv", s(&folder), "--out", s(&imported)]));
    assert!(stdout.contains("imported 32 grasps"), "{stdout}");
    let ds = Dataset::load(&imported).unwrap();
    ds.validate().unwrap();
    assert_eq!((ds.grasp_type.clone(), ds.object_id.clone()), (recorded.grasp_type.clone(), recorded.object_id.clone()));
    // cut from first contact: the window starts where the total force first exceeds 0.2 N
    for (i, p) in ds.forces.iter().enumerate() {
        let first_total: f64 = p[0].iter().map(|&v| v as f64 * ds.max_force_n).sum();
        assert!(first_total > 0.2 * (1.0 - 1e-4), "grasp {i}: {first_total} N at the window's start");
    }
    assert!(ds.duration_s.as_ref().unwrap().iter().all(|&d| d > 0.0 && d <= recorded.duration_s.as_ref().unwrap().iter().copied().fold(0.0, f64::max) + 1e-9));
    // an existing output is not overwritten
    let o = synergrasp(&["import", "--csv", s(&folder), "--out", s(&imported)]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--force"));

    let (model, temporal, stat) = (dir.join("dyn.safetensors"), dir.join("dyn_t.safetensors"), dir.join("static.safetensors"));
    ok(&synergrasp(&["train-dynamic", "--data", s(&imported), "--out", s(&model), "--save-temporal", s(&temporal), "--epochs-pretrain", "3", "--epochs-full", "3"]));
    let ev = dir.join("evaluate.json");
    ok(&synergrasp(&["evaluate", "--data", s(&imported), "--out", s(&ev), "--save-static-model", s(&stat), "--dynamic", s(&model), "--dynamic-temporal", s(&temporal)]));
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(&ev).unwrap()).unwrap();
    assert_eq!(report["static"]["num_grasps"], 32);
    assert!(report["dynamic"].is_object(), "{}", report["dynamic"]);

    // the environment on the imported data set's models, in each action space
    let grasp = synergrasp_synergies::taxonomy::grasp_by_feix_id(ds.grasp_type[0]).unwrap().name;
    let config = dir.join("env.json");
    std::fs::write(&config, serde_json::json!({ "static_model": stat, "dynamic_model": model, "dynamic_temporal": temporal }).to_string()).unwrap();
    for space in ["static", "dynamic"] {
        let out = ok(&synergrasp(&["rollout", "--policy", "human-prior", "--config", s(&config), "--action-type", space, "--grasp-type", grasp, "--episodes", "2", "--json"]));
        let r: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert!(r["success_rate"].as_f64().unwrap() >= 0.0 && r["mean_length"].as_f64().unwrap() > 0.0, "{out}");
    }
}

#[test]
fn bad_recording_folders_are_errors_naming_the_file() {
    let dir = temp_dir("import-bad");
    let folder = dir.join("glove");
    std::fs::create_dir_all(&folder).unwrap();
    let out = dir.join("x.npz");
    let o = synergrasp(&["import", "--csv", s(&folder), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("manifest.csv"), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(folder.join("manifest.csv"), "file,grasp_type,object\na.csv,tripod,toaster\n").unwrap();
    let o = synergrasp(&["import", "--csv", s(&folder), "--out", s(&out)]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("unknown object `toaster`") && e.contains("line 2"), "{e}");
    std::fs::write(folder.join("manifest.csv"), "file,grasp_type,object\na.csv,tripod,can\n").unwrap();
    std::fs::write(folder.join("a.csv"), "0,1\n").unwrap();
    let e = String::from_utf8_lossy(&synergrasp(&["import", "--csv", s(&folder), "--out", s(&out)]).stderr).into_owned();
    assert!(e.contains("a.csv") && e.contains("line 1"), "{e}");
    assert!(!out.exists(), "nothing written on an error");
    let h = ok(&synergrasp(&["import", "--help"]));
    assert!(h.contains("manifest.csv") && h.contains("--max-force-n") && h.contains("--stable-window-s"), "{h}");
}
