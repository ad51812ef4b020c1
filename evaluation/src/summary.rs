//! The evaluation as text: the summary that `synergrasp evaluate` prints (the headline figures,
//! the per-type tables and the Fig. 11 table).
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::contacts::ContactsReport;
use crate::figures::{EvaluationReport, PairError, TypeError};
use crate::grasp_quality::{Group, GraspQualityReport};

fn per_type_table(w: &mut String, per_type: &BTreeMap<String, TypeError>) {
    writeln!(w, "{:<20} {:>4} {:>9} {:>8}", "grasp type", "n", "rmse_n", "rmse_%").unwrap();
    for (name, t) in per_type {
        writeln!(w, "{:<20} {:>4} {:>9.4} {:>8.3}", name, t.n, t.rmse_n, t.rmse_pct).unwrap();
    }
}

/// The required-contacts table: per grasp type, the share of grasps carrying every contact its
/// taxonomy entry requires, the contacts missing (in how many grasps), and the touch figures.
fn contacts_table(w: &mut String, c: &ContactsReport) {
    let pct = |v: Option<f64>| v.map_or("-".into(), |v| format!("{:.0} %", 100.0 * v));
    writeln!(
        w,
        "required contacts (GRASP taxonomy): {} of {} types carry all in at least 90 % of their grasps; plateau channel-steps commanded above 1 N that touch: {}; final contact force outside every sensor zone: {}",
        c.types_at_90pct, c.types, pct(c.commanded_touching_share), pct(c.outside_zones_share)
    )
    .unwrap();
    writeln!(w, "{:<20} {:>4} {:>8} {:>8} {:>8}  missing (grasps without it)", "grasp type", "n", "all req.", "touch", "outside").unwrap();
    for (name, t) in &c.per_type {
        let missing: Vec<String> = t.missing.iter().filter(|(_, k)| **k > 0).map(|(m, k)| format!("{m} ({k})")).collect();
        writeln!(
            w,
            "{:<20} {:>4} {:>8} {:>8} {:>8}  {}",
            name,
            t.n,
            pct(Some(t.all_required_share)),
            pct(t.commanded_touching_share),
            pct(t.outside_zones_share),
            if missing.is_empty() { "-".into() } else { missing.join(", ") }
        )
        .unwrap();
    }
}

/// The summary of an evaluation of the data set `data`, one figure or table row per line.
pub fn evaluation_text(r: &EvaluationReport, data: &Path) -> String {
    let mut out = String::new();
    let w = &mut out;
    let st = &r.static_;
    writeln!(
        w,
        "static k = {}: reproduction RMSE {:.4} N = {:.3} % of max force {:.2} N; {} components for 95 % explained variance; separation accuracy {:.3}",
        st.k, st.rmse_n, st.rmse_pct, st.max_force_n, st.components_95, st.separation_accuracy
    )
    .unwrap();
    let cum: Vec<String> = st.cumulative_explained_variance.iter().map(|v| format!("{v:.4}")).collect();
    writeln!(w, "cumulative explained variance: {}", cum.join(" ")).unwrap();
    per_type_table(w, &st.per_type);
    let mut worst: Vec<(&String, &PairError)> = st.per_pair.iter().collect();
    worst.sort_by(|a, b| b.1.squared_error_share.total_cmp(&a.1.squared_error_share));
    let worst: Vec<String> = worst.iter().take(5).map(|(k, p)| format!("{k} {:.1} %", 100.0 * p.squared_error_share)).collect();
    writeln!(w, "pairs with the largest share of the squared error: {}", worst.join(", ")).unwrap();
    if let Some(rec) = &r.recording {
        writeln!(
            w,
            "recording: {:.1} % of the recorded force on channels without a target; loaded channels in contact within 10 % of their target {:.1} % of the time; static k = {} RMSE with the untargeted channels zeroed {:.3} %",
            100.0 * rec.off_target_share,
            100.0 * rec.loaded_within_10pct,
            st.k,
            rec.rmse_pct_off_target_zeroed
        )
        .unwrap();
        writeln!(w, "commanded targets: static k = {} RMSE {:.3} %, {} components for 95 %", st.k, rec.rmse_pct_targets, rec.components_95_targets).unwrap();
    }
    contacts_table(w, &r.contacts);
    let pm = &r.pair_means;
    writeln!(
        w,
        "pair means ({} (object, grasp type) pairs, each grasp replaced by its pair's mean pattern): static k = {} RMSE {:.3} %, {} components for 95 %; {:.1} % of the variance lies within the pairs",
        pm.pairs,
        st.k,
        pm.rmse_pct,
        pm.components_95,
        100.0 * pm.within_pair_variance_share
    )
    .unwrap();
    if let Some(d) = &r.dynamic {
        writeln!(
            w,
            "dynamic ({} epochs): reconstruction RMSE test {:.4} N = {:.3} % ({} grasps), all {:.4} N = {:.3} % (pooled over values: test {:.3} %, all {:.3} %); separation accuracy {:.3}",
            d.epochs_trained, d.rmse_n_test, d.rmse_pct_test, d.num_test, d.rmse_n_all, d.rmse_pct_all, d.rmse_pct_test_pooled, d.rmse_pct_all_pooled, d.separation_accuracy
        )
        .unwrap();
        per_type_table(w, &d.per_type);
    }
    match &r.grasp_quality {
        Some(q) => out += &grasp_quality_text(q),
        None => writeln!(
            w,
            "grasp quality (Fig. 11) left out: {} has no final contacts with their channels (`final_contacts` and `final_contact_channel`; `synergrasp demos` records both)",
            data.display()
        )
        .unwrap(),
    }
    out
}

/// The Fig. 11 table (Simox and exact mode, per type and overall) and the decoded variants'
/// changes.
pub fn grasp_quality_text(r: &GraspQualityReport) -> String {
    let mut out = String::new();
    let w = &mut out;
    for (mode, pick) in [("simox", true), ("exact", false)] {
        writeln!(w, "grasp quality (Fig. 11), epsilon in {mode} mode, mean [95 % interval] (force closure):").unwrap();
        write!(w, "{:<20} {:>4}", "grasp type", "n").unwrap();
        for v in &r.variants {
            write!(w, " {v:>30}").unwrap();
        }
        writeln!(w).unwrap();
        let mut row = |name: &str, g: &Group| {
            write!(w, "{name:<20} {:>4}", g.n).unwrap();
            let m = if pick { &g.simox } else { &g.exact };
            for v in &r.variants {
                let s = &m[v];
                write!(w, " {:>30}", format!("{:.4} [{:.4}, {:.4}] ({:.0} %)", s.mean, s.lo, s.hi, 100.0 * s.force_closure)).unwrap();
            }
            writeln!(w).unwrap();
        };
        for (name, g) in &r.per_type {
            row(name, g);
        }
        row("all", &r.overall);
    }
    for (v, k) in &r.contact_set_changed {
        writeln!(w, "{v}: changes which contacts carry force in {k} of {} grasps; mean |exact epsilon - demonstrated| {:.5}", r.num_grasps, r.exact_mean_abs_diff[v]).unwrap();
    }
    out
}
