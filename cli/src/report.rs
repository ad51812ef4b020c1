//! `REPORT.md` of `synergrasp reproduce`, written from the stages' JSON files (no figure is
//! copied by hand, so the report cannot drift from the results).
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::Value;

fn load(path: &Path) -> Result<Value, String> {
    let t = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    serde_json::from_str(&t).map_err(|e| format!("{}: {e}", path.display()))
}

fn f(v: &Value, key: &str) -> f64 {
    v.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| t.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split(':').nth(1)).map(|s| s.trim().to_string()))
        .unwrap_or_else(|| "unknown CPU".into());
    format!("{} x {cpu}", std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// The paper's Fig. 11 in section 3: epsilon of the demonstrated vs the synergy-decoded forces
/// on the same final contacts (`evaluate.json`'s `grasp_quality`), with a short discussion.
fn fig11(w: &mut String, q: &Value, out: &Path, quick: bool) {
    writeln!(w, "### The paper's Fig. 11: demonstrated vs synergy-decoded forces on the same contacts\n").unwrap();
    if q.is_null() {
        writeln!(w, "Not in `evaluate.json`: the data set has no final contacts with their touch-sensor channels (`final_contact_channel`; `synergrasp demos` records it).\n").unwrap();
        return;
    }
    let s = |mode: &str, v: &str| -> String {
        let x = &q["overall"][mode][v];
        if x.is_null() {
            return "-".into();
        }
        format!("{:.3} [{:.3}, {:.3}], {:.0} % f.c.", f(x, "mean"), f(x, "lo"), f(x, "hi"), 100.0 * f(x, "force_closure"))
    };
    let exact = |v: &str| -> String {
        let x = &q["overall"]["exact"][v];
        if x.is_null() { "-".into() } else { format!("{:.4} [{:.4}, {:.4}], {:.0} % f.c.", f(x, "mean"), f(x, "lo"), f(x, "hi"), 100.0 * f(x, "force_closure")) }
    };
    let (pd, ps) = (f(&q["paper_simox"], "demonstrated"), f(&q["paper_simox"], "synergy"));
    writeln!(
        w,
        "Every grasp's final contacts (object frame) carry, per force channel, the demonstration's final force (the last of the 46 recorded frames x F_max) or the static (k = 8) or dynamic model's reconstruction of it, shared among that channel's contacts in proportion to their measured forces; contacts outside every touch-sensor zone keep their measured force. {} grasps with final contacts ({} without left out); mean [95 % interval] and the fraction in force closure (f.c.):\n",
        q["num_grasps"], q["skipped"]
    )
    .unwrap();
    writeln!(w, "| forces | Simox mode: paper | Simox mode: here | exact mode (forces / F_max): here |\n|---|---|---|---|").unwrap();
    writeln!(w, "| demonstrated | {pd:.3} | {} | {} |", s("simox", "demonstrated"), exact("demonstrated")).unwrap();
    writeln!(w, "| static-decoded (k = 8) | {ps:.3} (synergy) | {} | {} |", s("simox", "static"), exact("static")).unwrap();
    writeln!(w, "| dynamic-decoded | {ps:.3} (synergy) | {} | {} |", s("simox", "dynamic"), exact("dynamic")).unwrap();
    writeln!(w, "| measured contact forces (the final instant) | - | {} | {} |", s("simox", "measured"), exact("measured")).unwrap();
    writeln!(w, "\nPer grasp type, mean epsilon (Simox; exact in brackets):\n\n| grasp type | grasps | demonstrated | static | dynamic |\n|---|---|---|---|---|").unwrap();
    if let Some(types) = q["per_type"].as_object() {
        for (g, v) in types {
            let cell = |var: &str| -> String {
                if v["simox"][var].is_null() { "-".into() } else { format!("{:.3} ({:.4})", f(&v["simox"][var], "mean"), f(&v["exact"][var], "mean")) }
            };
            writeln!(w, "| {g} | {} | {} | {} | {} |", v["n"], cell("demonstrated"), cell("static"), cell("dynamic")).unwrap();
        }
    }
    let n = q["num_grasps"].as_u64().unwrap_or(0);
    let changed = |v: &str| q["contact_set_changed"][v].as_u64().unwrap_or(0);
    let (sd, ss, sy) = (f(&q["overall"]["simox"]["demonstrated"], "mean"), f(&q["overall"]["simox"]["static"], "mean"), f(&q["overall"]["simox"]["dynamic"], "mean"));
    let (ed, es, ey) = (f(&q["overall"]["exact"]["demonstrated"], "mean"), f(&q["overall"]["exact"]["static"], "mean"), f(&q["overall"]["exact"]["dynamic"], "mean"));
    let pct = |a: f64, b: f64| 100.0 * (a - b) / b;
    let close = |a: f64| (a - sd).abs() <= 0.01 * sd;
    let verdict = match (close(ss), close(sy)) {
        (true, true) => "holds here (both within 1 %)",
        (true, false) => "holds here for the static model (within 1 %), not for the dynamic one",
        (false, true) => "holds here for the dynamic model (within 1 %), not for the static one",
        (false, false) => "does not hold here to within 1 %",
    };
    writeln!(
        w,
        "\nThe paper's finding, that synergy forces grasp as well as the demonstrated ones (Simox epsilon 0.337 vs 0.338), {verdict}: Simox mode {sd:.3} demonstrated vs {ss:.3} static and {sy:.3} dynamic. Simox's epsilon uses unit forces, so it sees only which contacts carry force; decoding changes that only where a channel's reconstructed final force is <= 0, which happens in {} (static) and {} (dynamic) of {n} grasps, so the values are (nearly) identical by construction; the paper's 0.001 difference, with Simox's unit forces too, can only have the same origin. The exact, force-weighted epsilon does see the reconstruction error: {es:.4} static ({:+.1} %) and {ey:.4} dynamic ({:+.1} %) against {ed:.4} demonstrated, mean |difference| per grasp {:.4} and {:.4}{}. The absolute Simox values are not the paper's hand, objects or contacts (simulated demonstrations on this hand, {} of 16 grasp types), and the object wrench space is built from {} surface samples per object part rather than Simox's random mesh triangles, so only the comparison between the rows carries over: that the level here is close to the paper's is a coincidence, not a reproduction. \"measured\" puts MuJoCo's contact forces of the final instant on the contacts instead of the recorded step mean: the small gap to \"demonstrated\" is the recording's averaging over the last control step.\n",
        changed("static"),
        changed("dynamic"),
        pct(es, ed),
        pct(ey, ed),
        f(&q["exact_mean_abs_diff"], "static"),
        f(&q["exact_mean_abs_diff"], "dynamic"),
        if quick { " (quick mode: the dynamic model is far from trained)" } else { "" },
        q["per_type"].as_object().map_or(0, |m| m.len()),
        q["simox_samples_per_part"]
    )
    .unwrap();
    for (file, caption) in [
        ("plots/fig11_grasp_quality_simox.png", "Fig. 11: Simox epsilon of demonstrated, static- and dynamic-decoded forces per grasp type (lines: all grasps)"),
        ("plots/fig11b_grasp_quality_exact.png", "Fig. 11b: the same in the exact, force-weighted mode"),
    ] {
        if out.join(file).exists() {
            writeln!(w, "![{caption}]({file})\n\n*{caption}.*\n").unwrap();
        }
    }
}

/// Writes `out/REPORT.md`; returns its path.
pub fn write(out: &Path, quick: bool, timings: &[(String, f64, bool)], wall_s: f64) -> Result<PathBuf, String> {
    let ev = load(&out.join("evaluate.json"))?;
    let world = load(&out.join("world_check.json"))?;
    let cells = load(&out.join("ablation/ablation.json"))?;
    let bench = load(&out.join("bench.json"))?;
    let demos = load(&out.join("demos_summary.json"))?;
    let (st, dy) = (&ev["static"], &ev["dynamic"]);
    let mut r = String::new();
    let w = &mut r;
    writeln!(w, "# synergrasp: reproduction report\n").unwrap();
    writeln!(
        w,
        "Written by `synergrasp reproduce{}` from the JSON files next to it; machine: {}. Wall time of this run: {wall_s:.0} s.\n",
        if quick { " --quick" } else { "" },
        machine()
    )
    .unwrap();
    if quick {
        writeln!(w, "**Quick mode**: 100 + 100 training epochs instead of the paper's 1500 + 1500, 5 episodes per ablation cell (20 by default); the figures below are not the reference ones.\n").unwrap();
    }
    writeln!(w, "| stage | seconds |\n|---|---|").unwrap();
    for (name, s, skipped) in timings {
        writeln!(w, "| {name} | {} |", if *skipped { "up to date".to_string() } else { format!("{s:.0}") }).unwrap();
    }

    // 1. the world
    let pairs = world.as_array().cloned().unwrap_or_default();
    let held: Vec<String> = pairs.iter().filter(|p| p["held"].as_bool() == Some(true)).map(|p| format!("{}/{}", p["object"].as_str().unwrap_or("?"), p["grasp"].as_str().unwrap_or("?"))).collect();
    writeln!(w, "\n## 1. The world\n").unwrap();
    writeln!(
        w,
        "`synergrasp check`: from each pre-shape the hand closes with 5 N on every channel the grasp type loads (2.5 N on the power disk's palm pads), lifts 10 cm and holds 2 s. **{} of {} (object, grasp type) pairs hold**: {}.\n",
        held.len(),
        pairs.len(),
        held.join(", ")
    )
    .unwrap();
    writeln!(
        w,
        "Demonstrations (`synergrasp demos`): {} grasps recorded, {} attempts dropped (the object fell; in {} of them MuJoCo then reported unstable physics), F_max = {:.2} N (the paper's glove data: 32.4 N).",
        demos["grasps"],
        demos["dropped"],
        demos["unstable"],
        f(&demos, "max_force_n")
    )
    .unwrap();

    // 2. the paper
    writeln!(w, "\n## 2. Reproduction of the paper\n").unwrap();
    writeln!(w, "| figure | paper | here |\n|---|---|---|").unwrap();
    writeln!(w, "| static reproduction RMSE, k = 8, all grasps | 0.32 N (0.98 %) | {:.3} N ({:.2} %) |", f(st, "rmse_n"), f(st, "rmse_pct")).unwrap();
    writeln!(w, "| dynamic reproduction RMSE, test split | 0.65 N (1.99 %) | {:.3} N ({:.2} %) |", f(dy, "rmse_n_test"), f(dy, "rmse_pct_test")).unwrap();
    writeln!(w, "| dynamic reproduction RMSE, all grasps | 0.61 N (1.88 %) | {:.3} N ({:.2} %) |", f(dy, "rmse_n_all"), f(dy, "rmse_pct_all")).unwrap();
    writeln!(w, "| PCA components for 95 % of the variance | 8 | {} |", st["components_95"]).unwrap();
    writeln!(w, "| grasp-type separation (leave-one-out nearest centroid), static / dynamic | dynamic separates better | {:.3} / {:.3} |", f(st, "separation_accuracy"), f(dy, "separation_accuracy")).unwrap();
    writeln!(w, "\nPer grasp type (the paper's Fig. 8), RMSE in % of F_max:\n\n| grasp type | grasps | static | dynamic |\n|---|---|---|---|").unwrap();
    if let Some(types) = st["per_type"].as_object() {
        for (g, v) in types {
            let d = dy["per_type"].get(g).map_or(f64::NAN, |x| f(x, "rmse_pct"));
            writeln!(w, "| {g} | {} | {:.2} | {d:.2} |", v["n"], f(v, "rmse_pct")).unwrap();
        }
    }
    let (sep_s, sep_d) = (f(st, "separation_accuracy"), f(dy, "separation_accuracy"));
    writeln!(
        w,
        "\nPercentages are of this data set's F_max. The demonstrations are simulated (a scripted, human-like strategy on this hand, recorded from its touch sensors), not the paper's glove recordings, and {} of the paper's 16 grasp types hold in this world; the errors are therefore not expected to match the paper's to the digit. {} components explain 95 % of the variance (the paper: 8), and the dynamic space separates the grasp types {} the static one ({sep_d:.3} vs {sep_s:.3}){}.\n",
        st["per_type"].as_object().map_or(0, |m| m.len()),
        st["components_95"],
        if sep_d > sep_s { "better than" } else { "less well than" },
        if quick { "; in quick mode the dynamic model is far from trained" } else { "" }
    )
    .unwrap();
    let rec = &ev["recording"];
    if rec.is_object() {
        writeln!(
            w,
            "How the recording relates to what the demonstrator commanded (the data set's `targets`): {:.1} % of the recorded force lands on channels without a target (phalanges pressed onto the object without being loaded), and a loaded channel in contact is within 10 % of its target {:.1} % of the time. With the untargeted channels set to zero, the static k = 8 error would be {:.2} % of F_max instead of {:.2} %; the commanded targets themselves reproduce to {:.2} % and need {} components for 95 % of their variance. Per grasp type, the share off target / within 10 %: {}.\n",
            100.0 * f(rec, "off_target_share"),
            100.0 * f(rec, "loaded_within_10pct"),
            f(rec, "rmse_pct_off_target_zeroed"),
            f(st, "rmse_pct"),
            f(rec, "rmse_pct_targets"),
            rec["components_95_targets"],
            rec["per_type"]
                .as_object()
                .map(|m| m.iter().map(|(g, v)| format!("{g} {:.0} % / {:.0} %", 100.0 * f(v, "off_target_share"), 100.0 * f(v, "loaded_within_10pct"))).collect::<Vec<_>>().join(", "))
                .unwrap_or_default()
        )
        .unwrap();
    }
    let pm = &ev["pair_means"];
    if pm.is_object() {
        writeln!(
            w,
            "Where the error lies, by (object, grasp type) pair: with every grasp replaced by the mean pattern of its pair ({} pairs), the static k = 8 error is {:.2} % of F_max ({:.0} % of the data set's {:.2} %) with {} components for 95 %, and {:.1} % of the data set's variance lies within the pairs (grasps of one pair differing): the pairs' mean patterns alone, which phalanges press in each pair, {} the paper's 0.98 %.\n",
            pm["pairs"],
            f(pm, "rmse_pct"),
            100.0 * f(pm, "rmse_pct") / f(st, "rmse_pct").max(1e-12),
            f(st, "rmse_pct"),
            pm["components_95"],
            100.0 * f(pm, "within_pair_variance_share"),
            if f(pm, "rmse_pct") > 0.98 { "already miss" } else { "are within" }
        )
        .unwrap();
    }
    if let Some(pairs) = st["per_pair"].as_object() {
        let mut v: Vec<(&String, f64, f64)> = pairs.iter().map(|(k, p)| (k, f(p, "squared_error_share"), f(p, "rmse_pct"))).collect();
        v.sort_by(|a, b| b.1.total_cmp(&a.1));
        let top: Vec<String> = v.iter().take(5).map(|(k, share, pct)| format!("{k} {:.1} % (its grasps {pct:.2} %)", 100.0 * share)).collect();
        writeln!(w, "The pairs with the largest shares of the squared static k = 8 error (`per_pair` in `evaluate.json`): {}.\n", top.join(", ")).unwrap();
    }
    for (file, caption) in [
        ("plots/fig2_synergy_trajectories.png", "Fig. 2: grasps as trajectories in the first static synergies"),
        ("plots/fig3_gmr_means.png", "Fig. 3: per-type GMR means E_g(t) with +-1 sd, static space"),
        ("plots/fig6_dynamic_trajectories.png", "Fig. 6: grasps in the dynamic (LSTM latent) space"),
        ("plots/fig7_dynamic_gmr_means.png", "Fig. 7: per-type GMR means in the dynamic space"),
        ("plots/fig8_reproduction_error.png", "Fig. 8: static reproduction error per grasp type"),
        ("plots/fig8b_reproduction_error_static_vs_dynamic.png", "Fig. 8b: static vs dynamic reproduction error per grasp type"),
        ("plots/fig9a_palmar_pinch.png", "Fig. 9a: generated vs demonstrated patterns, static model"),
        ("plots/fig9b_palmar_pinch_dynamic.png", "Fig. 9b: generated vs demonstrated patterns, dynamic model"),
    ] {
        if out.join(file).exists() {
            writeln!(w, "![{caption}]({file})\n\n*{caption}.*\n").unwrap();
        }
    }

    // 3. grasp quality and 4. ablation
    let cells = cells.as_array().cloned().unwrap_or_default();
    writeln!(w, "## 3. Grasp quality (epsilon)\n").unwrap();
    writeln!(
        w,
        "Ferrari-Canny epsilon of the measured contact forces (normalised by F_max, torques about the object's centre scaled by 1 / its radius, 8-edge cones) at the last step of each episode, per action space, for the human prior and for replayed demonstrations (absolute mode):\n"
    )
    .unwrap();
    writeln!(w, "| space | human prior | replayed demonstration | random |\n|---|---|---|---|").unwrap();
    let mut spaces: Vec<String> = Vec::new();
    for c in &cells {
        let s = c["space"].as_str().unwrap_or("?").to_string();
        if !spaces.contains(&s) {
            spaces.push(s);
        }
    }
    let pooled = |space: &str, mode: &str, policy: &str, key: &str| -> f64 {
        let sel: Vec<f64> = cells.iter().filter(|c| c["space"] == space && c["mode"] == mode && c["policy"] == policy).map(|c| f(&c[key], "mean")).collect();
        if sel.is_empty() { f64::NAN } else { sel.iter().sum::<f64>() / sel.len() as f64 }
    };
    for s in &spaces {
        writeln!(w, "| {s} | {:.4} | {:.4} | {:.4} |", pooled(s, "absolute", "human-prior", "epsilon"), pooled(s, "absolute", "replay", "epsilon"), pooled(s, "absolute", "random", "epsilon")).unwrap();
    }
    writeln!(w, "\nThe environment's epsilon (`synergrasp quality`, `GraspEnv` info) has both the exact and the `simox` mode.\n").unwrap();
    fig11(w, &ev["grasp_quality"], out, quick);
    writeln!(w, "## 4. Ablation over the action spaces\n").unwrap();
    let abl_md = std::fs::read_to_string(out.join("ablation/ablation.md")).unwrap_or_default();
    writeln!(w, "`synergrasp ablate` (configuration `ablation.toml`), pooled over grasp types; per-cell figures with 95 % intervals in `ablation/ablation.csv`.\n").unwrap();
    writeln!(w, "{}", abl_md.lines().skip_while(|l| !l.starts_with('|')).collect::<Vec<_>>().join("\n")).unwrap();
    writeln!(w, "\n![success by action space](ablation/ablation_success.png)\n\n*Success rate by action space and policy, absolute and residual mode (95 % intervals).*\n").unwrap();
    writeln!(w, "![success vs human-likeness](ablation/ablation_human_likeness.png)\n\n*Success against the RMSE of the produced force pattern to the nearest demonstration, one point per cell.*\n").unwrap();

    // 5. speed
    writeln!(w, "## 5. Speed\n").unwrap();
    writeln!(w, "| figure | value |\n|---|---|").unwrap();
    for (k, label) in [
        ("physics_steps_per_s", "raw mj_step per s (the same episodes)"),
        ("env_steps_per_s", "GraspEnv steps per s (epsilon at every step)"),
        ("frame_skip", "frame_skip"),
        ("efficiency", "efficiency = env x frame_skip / physics"),
        ("reset_us", "reset (µs)"),
        ("decoder_step_us", "dynamic decoder step (µs)"),
        ("epsilon_us", "epsilon of a held grasp (µs)"),
        ("vec_env_steps_per_s", "VecEnv steps per s"),
        ("num_envs", "VecEnv environments"),
        ("threads", "threads"),
    ] {
        writeln!(w, "| {label} | {} |", bench.get(k).map_or("-".into(), |v| v.as_f64().map_or(v.to_string(), |x| if x.fract() == 0.0 { format!("{x:.0}") } else { format!("{x:.3}") }))).unwrap();
    }

    // 6. RL
    writeln!(w, "\n## 6. Reinforcement learning (Python)\n").unwrap();
    let rl = out.join("rl/summary.md");
    match std::fs::read_to_string(&rl) {
        Ok(t) => writeln!(w, "{t}").unwrap(),
        Err(_) => writeln!(w, "Not run here: `python -m synergrasp.experiments.ablate --timesteps N --seeds K --out {}/rl` trains PPO in each action space and writes `rl/summary.md`, which this report then includes.", out.display()).unwrap(),
    }
    let path = out.join("REPORT.md");
    std::fs::write(&path, r).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

/// First line of the README's generated results section.
pub const README_BEGIN: &str = "<!-- results: written by `synergrasp reproduce --update-readme README.md` from results/REPORT.md; edits here are overwritten -->";
/// Last line of the README's generated results section.
pub const README_END: &str = "<!-- end of results -->";

/// The README's results section made from a report: every table and paragraph of it, its
/// headings one level down, without the figures (PNG files that stay next to the report).
pub fn readme_section(report: &str) -> String {
    let mut out = String::new();
    let mut after_figure = false;
    for line in report.lines() {
        if line.starts_with("# ") {
            continue; // the report's title; the README's section has its own
        }
        if line.starts_with("![") {
            after_figure = true;
            continue;
        }
        // a figure's caption: the italic line after it
        if after_figure && (line.is_empty() || (line.starts_with('*') && line.ends_with('*'))) {
            after_figure = !line.starts_with('*');
            continue;
        }
        after_figure = false;
        if line.starts_with("## ") || line.starts_with("### ") {
            out.push('#');
        }
        out.push_str(line);
        out.push('\n');
    }
    // no run of blank lines where figures were
    while out.contains("\n\n\n") {
        out = out.replace("\n\n\n", "\n\n");
    }
    out.trim().to_string()
}

/// `readme` with the text between [`README_BEGIN`] and [`README_END`] replaced by `section`.
pub fn splice_readme(readme: &str, section: &str) -> Result<String, String> {
    let missing = |m: &str| format!("the README has no line `{m}`: add the two marker lines where the results go");
    let begin = readme.find(README_BEGIN).ok_or_else(|| missing(README_BEGIN))?;
    let end = readme[begin..].find(README_END).map(|i| begin + i).ok_or_else(|| missing(README_END))?;
    Ok(format!("{}{README_BEGIN}\n\n{section}\n\n{}", &readme[..begin], &readme[end..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(mean: f64) -> Value {
        serde_json::json!({"mean": mean, "lo": mean - 0.01, "hi": mean + 0.01, "force_closure": 0.75})
    }

    /// Section 3's Fig. 11: the table beside the paper's numbers, per type, the discussion with
    /// its verdict from the figures, the figure links only for files that exist.
    #[test]
    fn fig11_table_discussion_and_figures() {
        let group = |d: f64, s: f64, y: f64| {
            serde_json::json!({"n": 4,
                "simox": {"demonstrated": summary(d), "measured": summary(d), "static": summary(s), "dynamic": summary(y)},
                "exact": {"demonstrated": summary(d / 10.0), "measured": summary(d / 10.0), "static": summary(s / 10.0), "dynamic": summary(y / 10.0)}})
        };
        let q = serde_json::json!({"num_grasps": 8, "skipped": 1, "paper_simox": {"demonstrated": 0.338, "synergy": 0.337},
            "simox_samples_per_part": 16, "contact_set_changed": {"measured": 0, "static": 1, "dynamic": 2},
            "exact_mean_abs_diff": {"measured": 0.0, "static": 0.001, "dynamic": 0.002},
            "overall": group(0.3, 0.302, 0.25), "per_type": {"tripod": group(0.2, 0.2, 0.2), "lateral": group(0.4, 0.401, 0.3)}});
        let dir = std::env::temp_dir().join(format!("synergrasp-report-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("plots")).unwrap();
        std::fs::write(dir.join("plots/fig11_grasp_quality_simox.png"), b"png").unwrap();
        let mut w = String::new();
        fig11(&mut w, &q, &dir, true);
        assert!(w.contains("| demonstrated | 0.338 | 0.300 [0.290, 0.310], 75 % f.c. |"), "{w}");
        assert!(w.contains("| static-decoded (k = 8) | 0.337 (synergy) | 0.302 [0.292, 0.312]"), "{w}");
        assert!(w.contains("| lateral | 4 | 0.400 (0.0400) | 0.401 (0.0401) | 0.300 (0.0300) |"), "{w}");
        assert!(w.contains("holds here for the static model (within 1 %), not for the dynamic one"), "{w}");
        assert!(w.contains("1 (static) and 2 (dynamic) of 8 grasps"), "{w}");
        assert!(w.contains("0.0302 static (+0.7 %) and 0.0250 dynamic (-16.7 %) against 0.0300 demonstrated") && w.contains("quick mode"), "{w}");
        assert!(w.contains("(plots/fig11_grasp_quality_simox.png)") && !w.contains("fig11b"), "{w}");
        assert!(!w.contains("not reproduced"));
        let mut w = String::new();
        fig11(&mut w, &Value::Null, &dir, false);
        assert!(w.contains("final_contact_channel"), "{w}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn the_readme_section_keeps_the_tables_and_drops_the_figures() {
        let report = "# synergrasp: reproduction report\n\nWritten by x.\n\n## 2. Reproduction\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n![Fig. 2: x](plots/f.png)\n\n*Fig. 2: x.*\n\n### Fig. 11\n\ntext *with* stars\n";
        let s = readme_section(report);
        assert_eq!(s, "Written by x.\n\n### 2. Reproduction\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n#### Fig. 11\n\ntext *with* stars");
    }

    #[test]
    fn splicing_replaces_only_the_results_section() {
        let readme = format!("intro\n{README_BEGIN}\nold\n{README_END}\nrest\n");
        let new = splice_readme(&readme, "new table").unwrap();
        assert_eq!(new, format!("intro\n{README_BEGIN}\n\nnew table\n\n{README_END}\nrest\n"));
        assert_eq!(splice_readme(&new, "new table").unwrap(), new, "splicing is idempotent");
        let e = splice_readme("no markers", "x").unwrap_err();
        assert!(e.contains(README_BEGIN), "{e}");
        // the repository's README has its section, written by the command
        let ours = include_str!("../../README.md");
        let body = &ours[ours.find(README_BEGIN).expect("README.md has the results markers")..];
        assert!(body.contains(README_END) && body.contains("| static reproduction RMSE, k = 8, all grasps |"));
    }
}
