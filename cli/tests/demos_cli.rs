//! `synergrasp demos` and `synergrasp evaluate` end to end on a short data set.
use std::path::{Path, PathBuf};
use std::process::Command;

use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, StaticModel};

mod common;
use common::{s, synergrasp, temp_dir};

fn python() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python");
    assert!(p.exists(), "{} is missing: run scripts/setup, which creates the project's Python environment with numpy", p.display());
    p
}

#[test]
fn short_demos_run_is_a_valid_data_set_deterministic_across_threads_and_evaluates() {
    let dir = temp_dir("demos");
    let (a, b) = (dir.join("a.npz"), dir.join("b.npz"));
    let summary = dir.join("summary.json");
    let o = synergrasp(&["demos", "--out", s(&a), "--grasps", "24", "--pilot", "1", "--seed", "5", "--threads", "2", "--save-summary", s(&summary)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("grasps recorded") && stdout.contains("dropped"), "{stdout}");
    let o = synergrasp(&["demos", "--out", s(&b), "--grasps", "24", "--pilot", "1", "--seed", "5", "--threads", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap(), "the data set depends on the thread count");

    let ds = Dataset::load(&a).unwrap();
    assert_eq!(ds.len(), 24);
    ds.validate().unwrap();
    let largest = ds.frames().flatten().fold(0.0f32, |m, &v| m.max(v));
    assert_eq!(largest, 1.0, "normalised by the 99th percentile of the grasps' peaks: the largest peak saturates at 1");
    assert!(ds.max_force_n > 1.0 && ds.max_force_n < 100.0);
    assert!(ds.seed.as_ref().unwrap().len() == 24 && ds.final_contacts.as_ref().unwrap().len() == 24);
    let sum: serde_json::Value = serde_json::from_slice(&std::fs::read(&summary).unwrap()).unwrap();
    assert_eq!(sum["grasps"], 24);
    assert_eq!(sum["types"].as_array().unwrap().iter().map(|t| t["recorded"].as_u64().unwrap()).sum::<u64>(), 24);

    let code = "import numpy, sys\nd = numpy.load(sys.argv[1])\nf = d['forces']\nassert f.dtype == numpy.float32 and f.shape == (24, 46, 18), f.shape\nassert d['grasp_type'].dtype == numpy.int64 and d['object_id'].shape == (24,)\nassert 0 <= f.min() and f.max() == 1.0\nprint(float(d['max_force_n']))";
    let out = Command::new(python()).arg("-c").arg(code).arg(&a).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let py_max: f64 = String::from_utf8_lossy(&out.stdout).trim().parse().unwrap();
    assert_eq!(py_max, ds.max_force_n);

    // the commanded targets: zero on the channels the grasp type does not load, positive on
    // the ones it loads by the last step
    let targets = ds.targets.as_ref().expect("demos record the commanded targets");
    assert_eq!(targets.len(), 24);
    for (i, t) in targets.iter().enumerate() {
        let g = synergrasp_synergies::taxonomy::grasp_by_feix_id(ds.grasp_type[i]).unwrap();
        for c in 0..NUM_CHANNELS {
            let loaded = g.channels.contains(c);
            assert!(t.iter().all(|f| f[c] >= 0.0), "grasp {i} channel {c}: a negative target");
            assert_eq!(t[45][c] > 0.0, loaded, "grasp {i} ({}) channel {c}: target {} at the last step", g.name, t[45][c]);
            if !loaded {
                assert!(t.iter().all(|f| f[c] == 0.0), "grasp {i} ({}) channel {c}: a target on a channel it does not load", g.name);
            }
        }
    }

    // evaluate: the JSON keys, the model file and the four PNGs
    let (json, plots, model) = (dir.join("eval.json"), dir.join("plots"), dir.join("static.safetensors"));
    let o = synergrasp(&["evaluate", "--data", s(&a), "--out", s(&json), "--save-plots", s(&plots), "--save-static-model", s(&model)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let st = &v["static"];
    assert_eq!(st["k"], 8);
    assert_eq!(st["explained_variance"].as_array().unwrap().len(), NUM_CHANNELS);
    let c95 = st["components_95"].as_u64().unwrap();
    assert!((1..=18).contains(&c95));
    let (rmse_n, pct) = (st["rmse_n"].as_f64().unwrap(), st["rmse_pct"].as_f64().unwrap());
    assert!(rmse_n > 0.0 && (pct - 100.0 * rmse_n / ds.max_force_n).abs() < 1e-9);
    let per_type = st["per_type"].as_object().unwrap();
    assert_eq!(per_type.values().map(|t| t["n"].as_u64().unwrap()).sum::<u64>(), 24);
    for t in per_type.values() {
        assert!(t["rmse_n"].as_f64().unwrap() >= 0.0 && t["rmse_pct"].is_number());
    }
    // the mean over grasps of the per-type means, weighted by n, is the overall mean
    let weighted: f64 = per_type.values().map(|t| t["n"].as_f64().unwrap() * t["rmse_n"].as_f64().unwrap()).sum::<f64>() / 24.0;
    assert!((weighted - rmse_n).abs() < 1e-9);
    let m = StaticModel::load(&model).unwrap();
    assert_eq!(m.k(), 8);
    let recomputed: f64 = ds.forces.iter().map(|p| m.reproduction_rmse_n(p)).sum::<f64>() / 24.0;
    assert!((recomputed - rmse_n).abs() < 1e-9);
    // the recording block: the share off target recomputed here, the zeroed data set's k = 8
    // error by numpy's SVD (an independent PCA)
    let rec = &v["recording"];
    let (mut off, mut all) = (0.0f64, 0.0f64);
    for (p, t) in ds.forces.iter().zip(targets) {
        for (f, tf) in p.iter().zip(t) {
            for c in 0..NUM_CHANNELS {
                all += f[c] as f64;
                if tf[c] == 0.0 {
                    off += f[c] as f64;
                }
            }
        }
    }
    assert!((rec["off_target_share"].as_f64().unwrap() - off / all).abs() < 1e-12, "{rec}");
    assert!((0.0..=1.0).contains(&rec["loaded_within_10pct"].as_f64().unwrap()));
    let per_type_n: u64 = rec["per_type"].as_object().unwrap().values().map(|t| t["n"].as_u64().unwrap()).sum();
    assert_eq!(per_type_n, 24);
    let code = "import numpy, sys\nd = numpy.load(sys.argv[1])\nF = numpy.where(d['targets'] > 0, d['forces'], 0).astype(numpy.float64)\nX = F.reshape(-1, 18)\nmu = X.mean(0)\nV = numpy.linalg.svd(X - mu, full_matrices=False)[2][:8]\nR = (X - mu) @ V.T @ V + mu\ne = numpy.sqrt(((R - X) ** 2).reshape(len(F), -1).mean(1)).mean()\nprint(100 * e)";
    let out = Command::new(python()).arg("-c").arg(code).arg(&a).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let np_zeroed: f64 = String::from_utf8_lossy(&out.stdout).trim().parse().unwrap();
    let zeroed = rec["rmse_pct_off_target_zeroed"].as_f64().unwrap();
    assert!((zeroed - np_zeroed).abs() < 1e-4 * np_zeroed.max(1e-3), "zeroed k = 8 error {zeroed} % vs numpy {np_zeroed} %");
    // the targets' own k = 8 error and the pair means' (every grasp replaced by the mean
    // pattern of its object and grasp type) with the share of the variance within the pairs,
    // all by numpy
    let code = "import numpy, sys\nd = numpy.load(sys.argv[1])\ndef err(F):\n    X = F.reshape(-1, 18)\n    mu = X.mean(0)\n    s, V = numpy.linalg.svd(X - mu, full_matrices=False)[1:]\n    R = (X - mu) @ V[:8].T @ V[:8] + mu\n    c = numpy.cumsum(s ** 2) / numpy.sum(s ** 2)\n    return 100 * numpy.sqrt(((R - X) ** 2).reshape(len(F), -1).mean(1)).mean(), int(numpy.searchsorted(c, 0.95) + 1)\nF = d['forces'].astype(numpy.float64)\nkey = d['grasp_type'] * 1000 + d['object_id']\nM = F.copy()\nfor k in numpy.unique(key):\n    M[key == k] = F[key == k].mean(0)\nX = F.reshape(-1, 18)\nw = ((F - M) ** 2).sum() / ((X - X.mean(0)) ** 2).sum()\nt, tc = err(d['targets'].astype(numpy.float64))\npm, pc = err(M)\nprint(t, tc, pm, pc, w, len(numpy.unique(key)))";
    let out = Command::new(python()).arg("-c").arg(code).arg(&a).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let np: Vec<f64> = String::from_utf8_lossy(&out.stdout).split_whitespace().map(|v| v.parse().unwrap()).collect();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-4 * b.abs().max(1e-3);
    assert!(close(rec["rmse_pct_targets"].as_f64().unwrap(), np[0]), "targets' k = 8 error {} vs numpy {}", rec["rmse_pct_targets"], np[0]);
    assert_eq!(rec["components_95_targets"].as_f64().unwrap(), np[1]);
    let pm = &v["pair_means"];
    assert!(close(pm["rmse_pct"].as_f64().unwrap(), np[2]), "pair means' k = 8 error {} vs numpy {}", pm["rmse_pct"], np[2]);
    assert_eq!(pm["components_95"].as_f64().unwrap(), np[3]);
    assert!(close(pm["within_pair_variance_share"].as_f64().unwrap(), np[4]), "within-pair share {} vs numpy {}", pm["within_pair_variance_share"], np[4]);
    assert_eq!(pm["pairs"].as_f64().unwrap(), np[5]);
    // per (object, grasp type) pair: the mean grasp RMSE and the share of the squared error,
    // by numpy's SVD (in units of max force; `object_id grasp_type rmse share` per line)
    let code = "import numpy, sys\nd = numpy.load(sys.argv[1])\nF = d['forces'].astype(numpy.float64)\nX = F.reshape(-1, 18)\nmu = X.mean(0)\nV = numpy.linalg.svd(X - mu, full_matrices=False)[2][:8]\nR = ((X - mu) @ V.T @ V + mu - X).reshape(len(F), -1)\nsq = (R ** 2).sum(1)\nr = numpy.sqrt((R ** 2).mean(1))\nfor o, g in sorted(set(zip(d['object_id'].tolist(), d['grasp_type'].tolist()))):\n    m = (d['object_id'] == o) & (d['grasp_type'] == g)\n    print(o, g, r[m].mean(), sq[m].sum() / sq.sum())";
    let out = Command::new(python()).arg("-c").arg(code).arg(&a).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let per_pair = st["per_pair"].as_object().unwrap();
    let objects = synergrasp_env::objects::objects();
    let mut seen = 0;
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let v: Vec<&str> = line.split_whitespace().collect();
        let g = synergrasp_synergies::taxonomy::grasp_by_feix_id(v[1].parse().unwrap()).unwrap();
        let key = format!("{}/{}", objects[v[0].parse::<usize>().unwrap()].name, g.name);
        let p = per_pair.get(&key).unwrap_or_else(|| panic!("{key} missing from per_pair: {per_pair:?}"));
        let (np_rmse, np_share): (f64, f64) = (v[2].parse().unwrap(), v[3].parse().unwrap());
        assert!(close(p["rmse_n"].as_f64().unwrap(), np_rmse * ds.max_force_n), "{key}: rmse {} N vs numpy {} N", p["rmse_n"], np_rmse * ds.max_force_n);
        assert!((p["squared_error_share"].as_f64().unwrap() - np_share).abs() < 1e-6, "{key}: share {} vs numpy {np_share}", p["squared_error_share"]);
        seen += 1;
    }
    assert_eq!(seen, per_pair.len(), "numpy's pairs and evaluate's");
    assert_eq!(per_pair.values().map(|p| p["n"].as_u64().unwrap()).sum::<u64>(), 24);
    // Fig. 11: grasp quality of demonstrated vs decoded forces on the recorded final contacts
    let chans = ds.final_contact_channel.as_ref().expect("demos record the contacts' channels");
    assert!(chans.iter().flatten().any(Option::is_some), "some final contact is on a touch sensor");
    let q = &v["grasp_quality"];
    let with_contacts = ds.final_contacts.as_ref().unwrap().iter().filter(|c| !c.is_empty()).count() as u64;
    assert_eq!(q["num_grasps"].as_u64().unwrap(), with_contacts);
    assert_eq!(q["skipped"].as_u64().unwrap(), 24 - with_contacts);
    assert_eq!(q["paper_simox"]["demonstrated"], 0.338);
    assert_eq!(q["paper_simox"]["synergy"], 0.337);
    assert_eq!(q["variants"], serde_json::json!(["demonstrated", "measured", "static"]), "no dynamic model given");
    let gq_types = q["per_type"].as_object().unwrap();
    assert_eq!(gq_types.values().map(|g| g["n"].as_u64().unwrap()).sum::<u64>(), with_contacts);
    for mode in ["exact", "simox"] {
        for variant in ["demonstrated", "measured", "static"] {
            let o = &q["overall"][mode][variant];
            let (mean, lo, hi, fc) = (o["mean"].as_f64().unwrap(), o["lo"].as_f64().unwrap(), o["hi"].as_f64().unwrap(), o["force_closure"].as_f64().unwrap());
            assert!(lo <= mean && mean <= hi && mean >= 0.0 && (0.0..=1.0).contains(&fc), "{mode} {variant}: {o}");
            // the overall mean is the n-weighted mean of the per-type means
            let weighted: f64 = gq_types.values().map(|g| g["n"].as_f64().unwrap() * g[mode][variant]["mean"].as_f64().unwrap()).sum::<f64>() / with_contacts as f64;
            assert!((weighted - mean).abs() < 1e-12, "{mode} {variant}: {weighted} vs {mean}");
        }
    }
    assert!(q["overall"]["exact"]["demonstrated"]["mean"].as_f64().unwrap() > 0.0, "some demonstrated grasp is in force closure");
    // the final contacts are in the object frame the quality's centre is taken in: on the surface
    let specs = synergrasp_env::objects::objects();
    for (i, cs) in ds.final_contacts.as_ref().unwrap().iter().enumerate() {
        let spec = specs.iter().find(|o| o.index == ds.object_id[i]).unwrap();
        for c in cs {
            let p = c.position.map(f64::from);
            let (q, _) = spec.nearest_surface_point(p);
            let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
            assert!(d < 0.003, "grasp {i} on {}: a contact {d} m from the surface", spec.name);
        }
    }
    for f in ["fig2_synergy_trajectories.png", "fig3_gmr_means.png", "fig8_reproduction_error.png", "fig9a_palmar_pinch.png", "fig11_grasp_quality_simox.png", "fig11b_grasp_quality_exact.png"] {
        let b = std::fs::read(plots.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(b.len() > 1000 && b.starts_with(b"\x89PNG\r\n\x1a\n"), "{f} is not a PNG");
    }
    let _ = NUM_STEPS;
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn demos_and_evaluate_errors_name_the_problem() {
    let dir = temp_dir("errors");
    let o = synergrasp(&["evaluate", "--data", s(&dir.join("missing.npz")), "--out", s(&dir.join("e.json"))]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing.npz"));
    let o = synergrasp(&["demos", "--out", s(&dir.join("x.npz")), "--grasps", "0"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--grasps"));
    std::fs::remove_dir_all(&dir).ok();
}
