//! `REPORT.md` of `synergrasp reproduce`, written from the stages' results (no figure is copied
//! by hand, so the report cannot drift from the results): [`ReportInputs`] reads them, typed, from
//! the folder's JSON files; [`render`] writes the report's text; [`write()`] does both. The README's
//! results section is made from the report ([`readme_section`], [`splice_readme`]).
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use synergrasp_policies::ablation::Cell;

use crate::figures::DynamicReport;

mod fig11;
mod inputs;
mod readme;

pub use inputs::{ReportInputs, WorldCheckPair, load_json};
pub use readme::{README_BEGIN, README_END, readme_section, splice_readme, update_readme};

/// One stage's line of the report's timing table.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageTiming {
    /// The stage's name.
    pub name: String,
    /// Its wall time, s.
    pub seconds: f64,
    /// Skipped: its inputs had not changed ("up to date").
    pub skipped: bool,
}

/// The CPUs this runs on ("N x model name").
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| t.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split(':').nth(1)).map(|s| s.trim().to_string()))
        .unwrap_or_else(|| "unknown CPU".into());
    format!("{} x {cpu}", std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Writes `out/REPORT.md` from the results in the folder `out` ([`ReportInputs::load`]);
/// `timings` are the stages' (name, seconds, skipped as up to date), `wall_s` the run's wall
/// time. Returns the report's path.
pub fn write(out: &Path, quick: bool, timings: &[StageTiming], wall_s: f64) -> Result<PathBuf, String> {
    let inputs = ReportInputs::load(out)?;
    let path = out.join("REPORT.md");
    std::fs::write(&path, render(&inputs, out, quick, timings, wall_s, &machine())).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}

/// The text of `REPORT.md` for the results `inputs` of the folder `out` (whose PNG files are
/// linked where they exist), run on `machine`.
pub fn render(inputs: &ReportInputs, out: &Path, quick: bool, timings: &[StageTiming], wall_s: f64, machine: &str) -> String {
    let ev = &inputs.evaluation;
    let (st, dy) = (&ev.static_, ev.dynamic.as_ref());
    let dyf = |f: fn(&DynamicReport) -> f64| dy.map_or(f64::NAN, f);
    let mut r = String::new();
    let w = &mut r;
    writeln!(w, "# synergrasp: reproduction report\n").unwrap();
    writeln!(
        w,
        "Written by `synergrasp reproduce{}` from the JSON files next to it; machine: {}. Wall time of this run: {wall_s:.0} s.\n",
        if quick { " --quick" } else { "" },
        machine
    )
    .unwrap();
    if quick {
        writeln!(w, "**Quick mode**: 100 + 100 training epochs instead of the paper's 1500 + 1500, 5 episodes per ablation cell (20 by default); the figures below are not the reference ones.\n").unwrap();
    }
    writeln!(w, "| stage | seconds |\n|---|---|").unwrap();
    for t in timings {
        writeln!(w, "| {} | {} |", t.name, if t.skipped { "up to date".to_string() } else { format!("{:.0}", t.seconds) }).unwrap();
    }

    // 1. the world
    let pairs = &inputs.world;
    let held: Vec<String> = pairs.iter().filter(|p| p.held).map(|p| format!("{}/{}", p.object, p.grasp)).collect();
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
        inputs.demos.grasps,
        inputs.demos.dropped,
        inputs.demos.unstable,
        inputs.demos.max_force_n
    )
    .unwrap();
    let c = &ev.contacts;
    let pct = |v: Option<f64>| v.map_or("-".into(), |v| format!("{:.0} %", 100.0 * v));
    writeln!(
        w,
        "\nDo the grasps make the contacts their names say? A type's required contacts follow its GRASP-taxonomy entry (pad opposition: the thumb tip against the distal phalanx of every finger of virtual finger 2; side opposition: the thumb tip against the side of the index; palm opposition: the palm, every finger of virtual finger 2 and the abducted thumb), each carried when it holds at least 0.5 N over the last 10 recorded steps. **{} of {} grasp types carry every required contact in at least 90 % of their grasps**; of the plateau channel-steps commanded above 1 N, {} touch (above 0.2 N); {} of the final contact force lands outside every sensor zone.\n\n| grasp type | grasps | all required | commanded that touch | outside the zones | missing (grasps without it) |\n|---|---|---|---|---|---|",
        c.types_at_90pct,
        c.types,
        pct(c.commanded_touching_share),
        pct(c.outside_zones_share)
    )
    .unwrap();
    for (g, t) in &c.per_type {
        let missing: Vec<String> = t.missing.iter().filter(|(_, k)| **k > 0).map(|(m, k)| format!("{m} ({k})")).collect();
        let missing = if missing.is_empty() { "-".to_string() } else { missing.join(", ") };
        writeln!(w, "| {g} | {} | {} | {} | {} | {missing} |", t.n, pct(Some(t.all_required_share)), pct(t.commanded_touching_share), pct(t.outside_zones_share)).unwrap();
    }

    // 2. the paper
    writeln!(w, "\n## 2. Reproduction of the paper\n").unwrap();
    writeln!(w, "| figure | paper | here |\n|---|---|---|").unwrap();
    writeln!(w, "| static reproduction RMSE, k = 8, all grasps | 0.32 N (0.98 %) | {:.3} N ({:.2} %) |", st.rmse_n, st.rmse_pct).unwrap();
    writeln!(w, "| dynamic reproduction RMSE, test split | 0.65 N (1.99 %) | {:.3} N ({:.2} %) |", dyf(|d| d.rmse_n_test), dyf(|d| d.rmse_pct_test)).unwrap();
    writeln!(w, "| dynamic reproduction RMSE, all grasps | 0.61 N (1.88 %) | {:.3} N ({:.2} %) |", dyf(|d| d.rmse_n_all), dyf(|d| d.rmse_pct_all)).unwrap();
    writeln!(w, "| PCA components for 95 % of the variance | 8 | {} |", st.components_95).unwrap();
    writeln!(w, "| grasp-type separation (leave-one-out nearest centroid), static / dynamic | dynamic separates better | {:.3} / {:.3} |", st.separation_accuracy, dyf(|d| d.separation_accuracy)).unwrap();
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.3}"));
    writeln!(
        w,
        "| separation on {} held-out test grasps: static nearest centroid / static LDA (supervised, same labels) / dynamic | - | {} / {} / {} |",
        st.separation_num_test,
        opt(st.separation_accuracy_test),
        opt(st.separation_accuracy_lda_test),
        opt(dy.and_then(|d| d.separation_accuracy_test))
    )
    .unwrap();
    if let (Some(n), Some(p)) = (st.rmse_n_leave_object_out, st.rmse_pct_leave_object_out) {
        writeln!(w, "| static RMSE, k = {}, each object left out of the PCA fit | - | {n:.3} N ({p:.2} %) |", st.k).unwrap();
    }
    if !st.rmse_n_by_k.is_empty() {
        let cells = |v: &[f64], d: usize| v.iter().map(|x| format!("{x:.d$}")).collect::<Vec<_>>().join(" | ");
        let ks = (1..=st.rmse_n_by_k.len()).map(|k| k.to_string()).collect::<Vec<_>>().join(" | ");
        let rule = vec!["---"; st.rmse_n_by_k.len() + 1].join("|");
        writeln!(w, "\nStatic reproduction RMSE by the number of synergies k (all grasps):\n\n| k | {ks} |\n|{rule}|\n| N | {} |\n| % of F_max | {} |", cells(&st.rmse_n_by_k, 3), cells(&st.rmse_pct_by_k, 2)).unwrap();
    }
    writeln!(w, "\nPer grasp type (the paper's Fig. 8), RMSE in % of F_max:\n\n| grasp type | grasps | static | dynamic |\n|---|---|---|---|").unwrap();
    for (g, v) in &st.per_type {
        let d = dy.and_then(|d| d.per_type.get(g)).map_or(f64::NAN, |x| x.rmse_pct);
        writeln!(w, "| {g} | {} | {:.2} | {d:.2} |", v.n, v.rmse_pct).unwrap();
    }
    // two accuracies on n test grasps differ beyond chance when their gap exceeds the root sum of
    // their binomial 95 % half-widths
    let n_test = st.separation_num_test.max(1) as f64;
    let half = |p: f64| 1.96 * (p * (1.0 - p) / n_test).sqrt();
    let versus = |a: f64, b: f64| {
        let spread = (half(a).powi(2) + half(b).powi(2)).sqrt();
        if a - b > spread { "better than" } else if b - a > spread { "less well than" } else { "within chance of" }
    };
    let separation = match (dy.and_then(|d| d.separation_accuracy_test), st.separation_accuracy_lda_test, st.separation_accuracy_test) {
        (Some(d), Some(lda), Some(nc)) => format!(
            "On the {} held-out test grasps the dynamic space, trained with the type labels, separates the grasp types {} the supervised static baseline (LDA, {d:.3} vs {lda:.3}) and {} the unsupervised static synergies ({nc:.3}); \"within chance\": a gap below the root sum of the two binomial 95 % half-widths (about {:.2} here). The leave-one-out figures score mostly grasps the dynamic model was trained on",
            st.separation_num_test,
            versus(d, lda),
            versus(d, nc),
            (half(d).powi(2) + half(nc).powi(2)).sqrt()
        ),
        _ => "The held-out separation figures need a test split".to_string(),
    };
    writeln!(
        w,
        "\nPercentages are of this data set's F_max. The demonstrations are simulated (a scripted, human-like strategy on this hand, recorded from its touch sensors), not the paper's glove recordings, and {} of the paper's 16 grasp types hold in this world; the errors are therefore not expected to match the paper's to the digit. {} components explain 95 % of the variance (the paper: 8). {separation}{}.\n",
        st.per_type.len(),
        st.components_95,
        if quick { "; in quick mode the dynamic model is far from trained" } else { "" }
    )
    .unwrap();
    if let Some(rec) = &ev.recording {
        writeln!(
            w,
            "How the recording relates to what the demonstrator commanded (the data set's `targets`): {:.1} % of the recorded force lands on channels without a target (phalanges pressed onto the object without being loaded), and a loaded channel in contact is within 10 % of its target {:.1} % of the time. With the untargeted channels set to zero, the static k = 8 error would be {:.2} % of F_max instead of {:.2} %; the commanded targets themselves reproduce to {:.2} % and need {} components for 95 % of their variance. Per grasp type, the share off target / within 10 %: {}.\n",
            100.0 * rec.off_target_share,
            100.0 * rec.loaded_within_10pct,
            rec.rmse_pct_off_target_zeroed,
            st.rmse_pct,
            rec.rmse_pct_targets,
            rec.components_95_targets,
            rec.per_type.iter().map(|(g, v)| format!("{g} {:.0} % / {:.0} %", 100.0 * v.off_target_share, 100.0 * v.loaded_within_10pct)).collect::<Vec<_>>().join(", ")
        )
        .unwrap();
    }
    let pm = &ev.pair_means;
    {
        writeln!(
            w,
            "Where the error lies, by (object, grasp type) pair: with every grasp replaced by the mean pattern of its pair ({} pairs), the static k = 8 error is {:.2} % of F_max ({:.0} % of the data set's {:.2} %) with {} components for 95 %, and {:.1} % of the data set's variance lies within the pairs (grasps of one pair differing): the pairs' mean patterns alone, which phalanges press in each pair, {} the paper's 0.98 %.\n",
            pm.pairs,
            pm.rmse_pct,
            100.0 * pm.rmse_pct / st.rmse_pct.max(1e-12),
            st.rmse_pct,
            pm.components_95,
            100.0 * pm.within_pair_variance_share,
            if pm.rmse_pct > 0.98 { "already miss" } else { "are within" }
        )
        .unwrap();
    }
    {
        let mut v: Vec<(&String, f64, f64)> = st.per_pair.iter().map(|(k, p)| (k, p.squared_error_share, p.rmse_pct)).collect();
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
    let cells = &inputs.cells;
    writeln!(w, "## 3. Grasp quality (epsilon)\n").unwrap();
    writeln!(
        w,
        "Ferrari-Canny epsilon of the measured contact forces (normalised by F_max, torques about the object's centre scaled by 1 / its radius, 8-edge cones) at the last step of each episode, per action space, for the human prior and for replayed demonstrations (absolute mode):\n"
    )
    .unwrap();
    writeln!(w, "| space | human prior | replayed demonstration | random |\n|---|---|---|---|").unwrap();
    let mut spaces: Vec<String> = Vec::new();
    for c in cells {
        let s = c.space.clone();
        if !spaces.contains(&s) {
            spaces.push(s);
        }
    }
    let pooled = |space: &str, mode: &str, policy: &str, key: fn(&Cell) -> f64| -> f64 {
        let sel: Vec<f64> = cells.iter().filter(|c| c.space == space && c.mode == mode && c.policy == policy).map(key).collect();
        if sel.is_empty() { f64::NAN } else { sel.iter().sum::<f64>() / sel.len() as f64 }
    };
    for s in &spaces {
        writeln!(w, "| {s} | {:.4} | {:.4} | {:.4} |", pooled(s, "absolute", "human-prior", |c| c.epsilon.mean), pooled(s, "absolute", "replay", |c| c.epsilon.mean), pooled(s, "absolute", "random", |c| c.epsilon.mean)).unwrap();
    }
    writeln!(w, "\nThe environment's epsilon (`synergrasp quality`, `GraspEnv` info) has both the exact and the `simox` mode.\n").unwrap();
    fig11::fig11(w, ev.grasp_quality.as_ref(), out, quick);
    writeln!(w, "## 4. Ablation over the action spaces\n").unwrap();
    writeln!(w, "`synergrasp ablate` (configuration `ablation.toml`), pooled over grasp types; per-cell figures with 95 % intervals in `ablation/ablation.csv`.\n").unwrap();
    writeln!(w, "{}", inputs.ablation_md.lines().skip_while(|l| !l.starts_with('|')).collect::<Vec<_>>().join("\n")).unwrap();
    writeln!(w, "\n![success by action space](ablation/ablation_success.png)\n\n*Success rate by action space and policy, absolute and residual mode (95 % intervals).*\n").unwrap();
    writeln!(w, "![success vs human-likeness](ablation/ablation_human_likeness.png)\n\n*Success against the RMSE of the produced force pattern to the nearest demonstration, one point per cell.*\n").unwrap();

    // 5. speed
    writeln!(w, "## 5. Speed\n").unwrap();
    let b = &inputs.bench;
    // as the JSON reads: a float with 3 decimals, or none when whole; a non-finite one is JSON's null
    let x = |v: f64| if !v.is_finite() { "null".to_string() } else if v.fract() == 0.0 { format!("{v:.0}") } else { format!("{v:.3}") };
    let (prior, random) = (&b.workloads.human_prior, &b.workloads.random);
    writeln!(w, "`synergrasp bench --json` ({} actions, frame_skip {}), the single environment's episodes of both workloads interleaved; raw `mj_step` timed on the same states.\n", b.action_type, b.frame_skip).unwrap();
    writeln!(w, "| figure | human prior | random actions |\n|---|---|---|").unwrap();
    let rows: [(&str, fn(&crate::bench::Workload) -> f64); 12] = [
        ("raw mj_step per s (the same episodes)", |l| l.physics_steps_per_s),
        ("GraspEnv steps per s (epsilon at every step)", |l| l.env_steps_per_s),
        ("efficiency = env x frame_skip / physics", |l| l.efficiency),
        ("simulated s per wall-clock s", |l| l.sim_seconds_per_s),
        ("hand-object contacts per step", |l| l.contacts_per_step),
        ("µs per step: decoder", |l| l.stages_us.decode),
        ("µs per step: force control", |l| l.stages_us.control),
        ("µs per step: physics", |l| l.stages_us.physics),
        ("µs per step: contacts", |l| l.stages_us.contacts),
        ("µs per step: epsilon", |l| l.stages_us.epsilon),
        ("µs per step: observation", |l| l.stages_us.observation),
        ("µs per step: the rest", |l| l.stages_us.other),
    ];
    for (label, value) in rows {
        writeln!(w, "| {label} | {} | {} |", x(value(prior)), x(value(random))).unwrap();
    }
    writeln!(w, "\n| figure | value |\n|---|---|").unwrap();
    for (label, value) in [
        ("reset (µs)", x(b.reset_us)),
        ("dynamic decoder step (µs)", x(b.decoder_step_us)),
        ("epsilon of a held grasp (µs)", x(b.epsilon_us)),
        ("VecEnv steps per s", x(b.vec_env_steps_per_s)),
        ("VecEnv environments", b.num_envs.to_string()),
        ("threads", b.threads.to_string()),
    ] {
        writeln!(w, "| {label} | {value} |").unwrap();
    }

    // 6. RL
    writeln!(w, "\n## 6. Reinforcement learning (Python)\n").unwrap();
    match &inputs.rl_summary {
        Some(t) => writeln!(w, "{t}").unwrap(),
        None => writeln!(w, "Not run (`synergrasp reproduce --rl-budget none`): without it, the reproduction trains PPO in each action space (`python -m synergrasp.experiments.ablate ... --out {}/rl`) and this section includes its `rl/summary.md`.", out.display()).unwrap(),
    }
    r
}
