//! Section 3's Fig. 11 of `REPORT.md`: epsilon of the demonstrated vs the synergy-decoded forces
//! on the same final contacts (`evaluate.json`'s `grasp_quality`), with a short discussion.
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::grasp_quality::{GraspQualityReport, Summary};

/// A variant's mean (NaN where the variant is missing).
fn mean_of(m: &BTreeMap<String, Summary>, v: &str) -> f64 {
    m.get(v).map_or(f64::NAN, |s| s.mean)
}

/// Writes the Fig. 11 subsection; `q` is `None` for a data set without final contacts. The
/// figures' links are written for the PNG files that exist in `out`.
pub(super) fn fig11(w: &mut String, q: Option<&GraspQualityReport>, out: &Path, quick: bool) {
    writeln!(w, "### The paper's Fig. 11: demonstrated vs synergy-decoded forces on the same contacts\n").unwrap();
    let Some(q) = q else {
        writeln!(w, "Not in `evaluate.json`: the data set has no final contacts with their touch-sensor channels (`final_contact_channel`; `synergrasp demos` records it).\n").unwrap();
        return;
    };
    let s = |v: &str| -> String {
        match q.overall.simox.get(v) {
            None => "-".into(),
            Some(x) => format!("{:.3} [{:.3}, {:.3}], {:.0} % f.c.", x.mean, x.lo, x.hi, 100.0 * x.force_closure),
        }
    };
    let exact = |v: &str| -> String {
        match q.overall.exact.get(v) {
            None => "-".into(),
            Some(x) => format!("{:.4} [{:.4}, {:.4}], {:.0} % f.c.", x.mean, x.lo, x.hi, 100.0 * x.force_closure),
        }
    };
    let paper = |v: &str| q.paper_simox.get(v).copied().unwrap_or(f64::NAN);
    let (pd, ps) = (paper("demonstrated"), paper("synergy"));
    writeln!(
        w,
        "Every grasp's final contacts (object frame) carry, per force channel, the demonstration's final force (the last of the 46 recorded frames x F_max) or the static (k = 8) or dynamic model's reconstruction of it, shared among that channel's contacts in proportion to their measured forces; contacts outside every touch-sensor zone keep their measured force. {} grasps with final contacts ({} without left out); mean [95 % interval] and the fraction in force closure (f.c.):\n",
        q.num_grasps, q.skipped
    )
    .unwrap();
    writeln!(w, "| forces | Simox mode: paper | Simox mode: here | exact mode (forces / F_max): here |\n|---|---|---|---|").unwrap();
    writeln!(w, "| demonstrated | {pd:.3} | {} | {} |", s("demonstrated"), exact("demonstrated")).unwrap();
    writeln!(w, "| static-decoded (k = 8) | {ps:.3} (synergy) | {} | {} |", s("static"), exact("static")).unwrap();
    writeln!(w, "| dynamic-decoded | {ps:.3} (synergy) | {} | {} |", s("dynamic"), exact("dynamic")).unwrap();
    writeln!(w, "| measured contact forces (the final instant) | - | {} | {} |", s("measured"), exact("measured")).unwrap();
    writeln!(w, "\nPer grasp type, mean epsilon (Simox; exact in brackets):\n\n| grasp type | grasps | demonstrated | static | dynamic |\n|---|---|---|---|---|").unwrap();
    for (g, v) in &q.per_type {
        let cell = |var: &str| -> String {
            match v.simox.get(var) {
                None => "-".into(),
                Some(x) => format!("{:.3} ({:.4})", x.mean, mean_of(&v.exact, var)),
            }
        };
        writeln!(w, "| {g} | {} | {} | {} | {} |", v.n, cell("demonstrated"), cell("static"), cell("dynamic")).unwrap();
    }
    let n = q.num_grasps;
    let changed = |v: &str| q.contact_set_changed.get(v).copied().unwrap_or(0);
    let (sd, ss, sy) = (mean_of(&q.overall.simox, "demonstrated"), mean_of(&q.overall.simox, "static"), mean_of(&q.overall.simox, "dynamic"));
    let (ed, es, ey) = (mean_of(&q.overall.exact, "demonstrated"), mean_of(&q.overall.exact, "static"), mean_of(&q.overall.exact, "dynamic"));
    let pct = |a: f64, b: f64| 100.0 * (a - b) / b;
    let close = |a: f64| (a - sd).abs() <= 0.01 * sd;
    let verdict = match (close(ss), close(sy)) {
        (true, true) => "holds here (both within 1 %)",
        (true, false) => "holds here for the static model (within 1 %), not for the dynamic one",
        (false, true) => "holds here for the dynamic model (within 1 %), not for the static one",
        (false, false) => "does not hold here to within 1 %",
    };
    let diff = |v: &str| q.exact_mean_abs_diff.get(v).copied().unwrap_or(f64::NAN);
    writeln!(
        w,
        "\nThe paper's finding, that synergy forces grasp as well as the demonstrated ones (Simox epsilon 0.337 vs 0.338), {verdict}: Simox mode {sd:.3} demonstrated vs {ss:.3} static and {sy:.3} dynamic. Simox's epsilon uses unit forces, so it sees only which contacts carry force; decoding changes that only where a channel's reconstructed final force is <= 0, which happens in {} (static) and {} (dynamic) of {n} grasps, so the values are (nearly) identical by construction; the paper's 0.001 difference, with Simox's unit forces too, can only have the same origin. The exact, force-weighted epsilon does see the reconstruction error: {es:.4} static ({:+.1} %) and {ey:.4} dynamic ({:+.1} %) against {ed:.4} demonstrated, mean |difference| per grasp {:.4} and {:.4}{}. The absolute Simox values are not the paper's hand, objects or contacts (simulated demonstrations on this hand, {} of 16 grasp types), and the object wrench space is built from {} surface samples per object part rather than Simox's random mesh triangles, so only the comparison between the rows carries over: that the level here is close to the paper's is a coincidence, not a reproduction. \"measured\" puts MuJoCo's contact forces of the final instant on the contacts instead of the recorded step mean: the small gap to \"demonstrated\" is the recording's averaging over the last control step.\n",
        changed("static"),
        changed("dynamic"),
        pct(es, ed),
        pct(ey, ed),
        diff("static"),
        diff("dynamic"),
        if quick { " (quick mode: the dynamic model is far from trained)" } else { "" },
        q.per_type.len(),
        q.simox_samples_per_part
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasp_quality::Group;

    fn summary(mean: f64) -> Summary {
        Summary { mean, lo: mean - 0.01, hi: mean + 0.01, force_closure: 0.75 }
    }

    fn map(pairs: &[(&str, Summary)]) -> BTreeMap<String, Summary> {
        pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
    }

    /// Section 3's Fig. 11: the table beside the paper's numbers, per type, the discussion with
    /// its verdict from the figures, the figure links only for files that exist.
    #[test]
    fn fig11_table_discussion_and_figures() {
        let group = |d: f64, s: f64, y: f64| Group {
            n: 4,
            simox: map(&[("demonstrated", summary(d)), ("measured", summary(d)), ("static", summary(s)), ("dynamic", summary(y))]),
            exact: map(&[("demonstrated", summary(d / 10.0)), ("measured", summary(d / 10.0)), ("static", summary(s / 10.0)), ("dynamic", summary(y / 10.0))]),
        };
        let counts = |m: usize, s: usize, d: usize| BTreeMap::from([("measured".to_string(), m), ("static".to_string(), s), ("dynamic".to_string(), d)]);
        let q = GraspQualityReport {
            num_grasps: 8,
            skipped: 1,
            variants: ["demonstrated", "measured", "static", "dynamic"].map(String::from).to_vec(),
            paper_simox: BTreeMap::from([("demonstrated".to_string(), 0.338), ("synergy".to_string(), 0.337)]),
            simox_params: Default::default(),
            simox_samples_per_part: 16,
            contact_set_changed: counts(0, 1, 2),
            exact_mean_abs_diff: BTreeMap::from([("measured".to_string(), 0.0), ("static".to_string(), 0.001), ("dynamic".to_string(), 0.002)]),
            overall: group(0.3, 0.302, 0.25),
            per_type: BTreeMap::from([("tripod".to_string(), group(0.2, 0.2, 0.2)), ("lateral".to_string(), group(0.4, 0.401, 0.3))]),
        };
        let dir = std::env::temp_dir().join(format!("synergrasp-report-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("plots")).unwrap();
        std::fs::write(dir.join("plots/fig11_grasp_quality_simox.png"), b"png").unwrap();
        let mut w = String::new();
        fig11(&mut w, Some(&q), &dir, true);
        assert!(w.contains("| demonstrated | 0.338 | 0.300 [0.290, 0.310], 75 % f.c. |"), "{w}");
        assert!(w.contains("| static-decoded (k = 8) | 0.337 (synergy) | 0.302 [0.292, 0.312]"), "{w}");
        assert!(w.contains("| lateral | 4 | 0.400 (0.0400) | 0.401 (0.0401) | 0.300 (0.0300) |"), "{w}");
        assert!(w.contains("holds here for the static model (within 1 %), not for the dynamic one"), "{w}");
        assert!(w.contains("1 (static) and 2 (dynamic) of 8 grasps"), "{w}");
        assert!(w.contains("0.0302 static (+0.7 %) and 0.0250 dynamic (-16.7 %) against 0.0300 demonstrated") && w.contains("quick mode"), "{w}");
        assert!(w.contains("(plots/fig11_grasp_quality_simox.png)") && !w.contains("fig11b"), "{w}");
        assert!(!w.contains("not reproduced"));
        let mut w = String::new();
        fig11(&mut w, None, &dir, false);
        assert!(w.contains("final_contact_channel"), "{w}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
