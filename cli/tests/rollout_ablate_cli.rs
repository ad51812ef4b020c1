//! `synergrasp rollout`, `ablate` and `bench` end to end, with the shipped models.

mod common;
use common::{s, synergrasp, temp_dir};

fn json(o: &std::process::Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)))
}

#[test]
fn rollout_json_is_deterministic_and_the_trajectory_matches_it() {
    let dir = temp_dir("rollout");
    let traj = dir.join("t.json");
    let args = ["rollout", "--policy", "random", "--action-type", "static", "--grasp-type", "lateral", "--episodes", "3", "--seed", "4", "--json"];
    let (a, b) = (json(&synergrasp(&args)), json(&synergrasp(&args)));
    for k in ["success_rate", "mean_return", "mean_final_epsilon", "mean_force_n", "mean_length"] {
        assert_eq!(a[k], b[k], "{k}");
        assert!(a[k].as_f64().unwrap().is_finite(), "{k}");
    }
    assert!(a["steps_per_s"].as_f64().unwrap() > 0.0);
    let mut with_traj: Vec<&str> = args.to_vec();
    with_traj.extend(["--save-trajectory", s(&traj)]);
    let c = json(&synergrasp(&with_traj));
    assert_eq!(a["mean_return"], c["mean_return"]);
    let t: serde_json::Value = serde_json::from_slice(&std::fs::read(&traj).unwrap()).unwrap();
    let eps = t.as_array().unwrap();
    assert_eq!(eps.len(), 3);
    let ret: f64 = eps.iter().map(|e| e["steps"].as_array().unwrap().iter().map(|s| s["reward"].as_f64().unwrap()).sum::<f64>()).sum::<f64>() / 3.0;
    assert!((ret - a["mean_return"].as_f64().unwrap()).abs() < 1e-9);
    let o = synergrasp(&["rollout", "--policy", "telepathy", "--episodes", "1"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("human-prior"));
    let o = synergrasp(&["rollout", "--policy", "demonstrator", "--episodes", "1"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("raw"), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn ablation_writes_its_tables_and_plots() {
    let dir = temp_dir("ablate");
    let data = dir.join("demos.npz");
    let o = synergrasp(&["demos", "--out", s(&data), "--grasps", "12", "--pilot", "1", "--seed", "2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cfg = dir.join("a.toml");
    std::fs::write(
        &cfg,
        format!(
            "episodes = 2\nmodes = [\"absolute\", \"residual\"]\npolicies = [\"random\", \"human-prior\", \"replay\"]\ngrasp_types = [\"palmar_pinch\"]\ndata = {:?}\n[[spaces]]\naction_type = \"raw\"\n[[spaces]]\naction_type = \"static\"\nsynergies = 2\n",
            s(&data)
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let o = synergrasp(&["ablate", "--config", s(&cfg), "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("ablation.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 2 * 3, "{csv}");
    let cells: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("ablation.json")).unwrap()).unwrap();
    for c in cells.as_array().unwrap() {
        let (m, lo, hi) = (c["success"]["mean"].as_f64().unwrap(), c["success"]["lo"].as_f64().unwrap(), c["success"]["hi"].as_f64().unwrap());
        assert!(0.0 <= lo && lo <= m && m <= hi && hi <= 1.0, "{c}");
        assert!(c["human_rmse_n"]["mean"].as_f64().unwrap() >= 0.0);
    }
    for png in ["ablation_success.png", "ablation_human_likeness.png"] {
        let b = std::fs::read(out.join(png)).unwrap();
        assert_eq!(&b[1..4], b"PNG", "{png}");
    }
    assert!(std::fs::read_to_string(out.join("ablation.md")).unwrap().contains("| raw-18 | residual | human-prior |"));
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "episodez = 2\n").unwrap();
    let o = synergrasp(&["ablate", "--config", s(&bad), "--out", s(&out)]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("episodez"));
}

#[test]
fn bench_reports_every_figure() {
    let b = json(&synergrasp(&["bench", "--json", "--episodes", "2", "--num-envs", "2", "--vec-steps", "20"]));
    for k in ["reset_us", "decoder_step_us", "vec_env_steps_per_s", "timestep_s"] {
        let v = b[k].as_f64().unwrap_or_else(|| panic!("{k} missing: {b}"));
        assert!(v.is_finite() && v > 0.0, "{k} = {v}");
    }
    assert_eq!(b["frame_skip"], 20);
    for name in ["human_prior", "random"] {
        let l = &b["workloads"][name];
        for k in ["physics_steps_per_s", "env_steps_per_s", "efficiency", "sim_seconds_per_s"] {
            let v = l[k].as_f64().unwrap_or_else(|| panic!("{name}.{k} missing: {b}"));
            assert!(v.is_finite() && v > 0.0, "{name}.{k} = {v}");
        }
        // physics is part of the env step: the env cannot step faster than its physics
        assert!(l["efficiency"].as_f64().unwrap() <= 1.0, "{b}");
        // simulated time per wall time is the env rate times the control step's length
        let sim = l["env_steps_per_s"].as_f64().unwrap() * 20.0 * b["timestep_s"].as_f64().unwrap();
        assert!((l["sim_seconds_per_s"].as_f64().unwrap() - sim).abs() <= 1e-9 * sim, "{b}");
        // the stages are parts of the step: together no longer than it (1 % for clock reads)
        let stages: f64 = ["decode", "control", "physics", "contacts", "epsilon", "observation"].iter().map(|k| l["stages_us"][k].as_f64().unwrap()).sum();
        let step_us = 1e6 / l["env_steps_per_s"].as_f64().unwrap();
        assert!(stages > 0.0 && stages <= 1.01 * step_us, "{name}: stages {stages} µs, step {step_us} µs");
        assert!(l["stages_us"]["physics"].as_f64().unwrap() > 0.0, "{b}");
    }
}
