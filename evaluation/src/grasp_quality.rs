//! The paper's Fig. 11 of the evaluation: grasp quality (epsilon) of the demonstrated
//! forces against the synergy-decoded ones, on the same final contacts of every grasp.
//!
//! # The forces on the contacts
//!
//! A grasp of the data set has its final contacts (`final_contacts`, object frame) and the
//! channel whose touch sensor counts each (`final_contact_channel`). A set of 18 channel forces
//! D_c (N) is put on the contacts like this: the contacts of channel c share D_c in proportion
//! to their measured normal forces f_j (f_j' = f_j D_c / M_c, M_c = the sum of the f_j of c; when
//! M_c = 0 the contacts of c share D_c equally); a contact outside every channel keeps its
//! measured force; a channel without contacts has nowhere to put its force (it is lost, as it
//! would be on the hand). Negative decoded forces (a reconstruction is not clipped) count as 0.
//!
//! Variants, all at the last of the 46 steps (the stable grasp):
//! * `demonstrated`: D = the data set's own last frame x F_max (what the synergy models
//!   reconstruct; the recorder writes each step's mean touch reading),
//! * `static`: D = the static model's reproduction of the grasp through its k synergies,
//! * `dynamic`: D = the dynamic model's reconstruction from the latent means,
//! * `measured`: the contact forces as recorded (MuJoCo's normal forces at the final instant;
//!   a reference for the effect of the step mean: with the channels' measured sums as D the
//!   distribution gives these forces exactly).
//!
//! # The two epsilons
//!
//! * `exact`: the force-weighted Ferrari-Canny epsilon of `synergrasp_quality` with the
//!   environment's conventions (`World::quality_params`, `GraspEnv`): forces divided by F_max,
//!   torques about the object's centre of mass scaled by 1 / its characteristic radius, the
//!   contacts' friction (the recorder writes the demonstration's one friction on every row; a
//!   set whose rows differ uses their mean), 8 cone edges. Force closure: epsilon > 0.
//! * `simox`: Simox's epsilon (`synergrasp_quality::simox`, the paper's simulator; 45 degree cones, unit
//!   forces, normalised by the object wrench space built from [`SIMOX_SAMPLES_PER_PART`]
//!   surface samples per part). It sees only which contacts carry force. Force closure: the
//!   origin strictly inside the grasp wrench space.
//!
//! Per grasp type and over all grasps: the mean with its 95 % interval (mean +- 1.96 standard
//! errors) and the fraction in force closure. Besides, per variant: in how many grasps it changes
//! which contacts carry force (`contact_set_changed`, the only change the Simox mode sees) and
//! the mean over grasps of |exact epsilon - the demonstrated one| (`exact_mean_abs_diff`).
use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use synergrasp_env::objects::{ObjectSpec, objects};
use synergrasp_policies::ablation::{Estimate, nan_if_null};
use synergrasp_quality::simox::{SimoxObject, SimoxParams};
use synergrasp_quality::{Contact, QualityParams, QualitySolver};
use synergrasp_synergies::dataset::Contact as DsContact;
use synergrasp_synergies::taxonomy::grasp_by_feix_id;
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, Pattern};

/// Surface samples per object part for Simox's object wrench space.
pub const SIMOX_SAMPLES_PER_PART: usize = 16;

/// The paper's Fig. 11 (Simox): epsilon of the demonstrated and of the synergy forces.
pub const PAPER_DEMONSTRATED: f64 = 0.338;
/// See [`PAPER_DEMONSTRATED`].
pub const PAPER_SYNERGY: f64 = 0.337;

/// A mean with its 95 % interval and the fraction in force closure.
/// (NaN for no grasps: written as `null` in JSON, read back as NaN.)
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Mean epsilon.
    #[serde(deserialize_with = "nan_if_null")]
    pub mean: f64,
    /// Lower end of the 95 % interval of the mean.
    #[serde(deserialize_with = "nan_if_null")]
    pub lo: f64,
    /// Upper end.
    #[serde(deserialize_with = "nan_if_null")]
    pub hi: f64,
    /// Fraction of the grasps in force closure.
    #[serde(deserialize_with = "nan_if_null")]
    pub force_closure: f64,
}

impl Summary {
    fn of(values: &[(f64, bool)]) -> Summary {
        let e = Estimate::of(&values.iter().map(|v| v.0).collect::<Vec<_>>());
        let force_closure = if values.is_empty() { f64::NAN } else { values.iter().filter(|v| v.1).count() as f64 / values.len() as f64 };
        Summary { mean: e.mean, lo: e.lo, hi: e.hi, force_closure }
    }
}

/// One grasp type's (or all grasps') figures: per variant, per mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Group {
    /// Grasps.
    pub n: usize,
    /// Mode `exact`, keyed by variant (`demonstrated`, `measured`, `static`, `dynamic`).
    pub exact: BTreeMap<String, Summary>,
    /// Mode `simox`, keyed by variant.
    pub simox: BTreeMap<String, Summary>,
}

/// The `grasp_quality` section of `synergrasp evaluate`'s JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspQualityReport {
    /// Grasps evaluated (with at least one final contact).
    pub num_grasps: usize,
    /// Grasps without final contacts (left out).
    pub skipped: usize,
    /// The variants, in order.
    pub variants: Vec<String>,
    /// The paper's Fig. 11 (Simox): `demonstrated` 0.338, `synergy` 0.337.
    pub paper_simox: BTreeMap<String, f64>,
    /// Simox's parameters (friction, cone edges, 45 degree quirk).
    pub simox_params: SimoxParams,
    /// Surface samples per part of Simox's object wrench space.
    pub simox_samples_per_part: usize,
    /// Per decoded variant: grasps in which it changes which contacts carry force (against
    /// `demonstrated`; the only change Simox's epsilon sees).
    pub contact_set_changed: BTreeMap<String, usize>,
    /// Per variant: the mean over grasps of |exact epsilon - the demonstrated one|.
    pub exact_mean_abs_diff: BTreeMap<String, f64>,
    /// Over all grasps.
    pub overall: Group,
    /// Per grasp type, keyed by taxonomy name.
    pub per_type: BTreeMap<String, Group>,
}

/// The forces (N) on `contacts` for the channel forces `channel_n` (N; see the module docs).
pub fn distribute(contacts: &[DsContact], channels: &[Option<u8>], channel_n: &[f64; NUM_CHANNELS]) -> Vec<f64> {
    let mut measured = [0.0f64; NUM_CHANNELS];
    let mut count = [0usize; NUM_CHANNELS];
    for (c, ch) in contacts.iter().zip(channels) {
        if let Some(ch) = ch {
            measured[*ch as usize] += c.force_n as f64;
            count[*ch as usize] += 1;
        }
    }
    contacts
        .iter()
        .zip(channels)
        .map(|(c, ch)| match ch {
            None => c.force_n as f64,
            Some(ch) => {
                let ch = *ch as usize;
                let d = channel_n[ch].max(0.0);
                if measured[ch] > 0.0 { c.force_n as f64 * (d / measured[ch]) } else { d / count[ch] as f64 }
            }
        })
        .collect()
}

/// The object's data for both modes.
pub struct ObjectQuality {
    /// Exact mode's parameters in the object frame, friction to be set per grasp.
    pub params: QualityParams,
    /// Simox's view of the object.
    pub simox: SimoxObject,
}

impl ObjectQuality {
    /// Builds it for an object (the Simox object wrench space costs one small LP per sample point).
    pub fn new(spec: &ObjectSpec, solver: &mut QualitySolver) -> Result<ObjectQuality, String> {
        let simox = spec.simox_object(solver, SIMOX_SAMPLES_PER_PART, SimoxParams::default()).map_err(|e| format!("Simox object of {}: {e}", spec.name))?;
        let params = QualityParams { friction: 0.5, cone_edges: 8, center: spec.center_of_mass(), torque_scale: 1.0 / spec.characteristic_radius() };
        Ok(ObjectQuality { params, simox })
    }
}

/// An epsilon and whether the grasp is in force closure.
pub type Score = (f64, bool);

fn quality_contacts(contacts: &[DsContact], forces_n: &[f64], max_force_n: f64) -> Vec<Contact> {
    contacts
        .iter()
        .zip(forces_n)
        .map(|(c, &f)| Contact { position: c.position.map(f64::from), normal: c.normal.map(f64::from), force: f / max_force_n })
        .collect()
}

/// The exact (force-weighted) epsilon and force closure of one contact set with forces `forces_n`
/// (N), in units of `max_force_n`.
pub fn score_exact(obj: &ObjectQuality, solver: &mut QualitySolver, contacts: &[DsContact], forces_n: &[f64], max_force_n: f64) -> Result<Score, String> {
    let cs = quality_contacts(contacts, forces_n, max_force_n);
    let friction = contacts.iter().map(|c| c.friction as f64).sum::<f64>() / contacts.len().max(1) as f64;
    let e = solver.epsilon(&cs, &QualityParams { friction, ..obj.params }).map_err(|e| e.to_string())?;
    Ok((e, e > 0.0))
}

/// Simox's epsilon and force closure of one contact set with forces `forces_n`.
pub fn score_simox(obj: &ObjectQuality, solver: &mut QualitySolver, contacts: &[DsContact], forces_n: &[f64]) -> Result<Score, String> {
    let s = obj.simox.quality(solver, &quality_contacts(contacts, forces_n, 1.0)).map_err(|e| e.to_string())?;
    Ok((s.epsilon, s.force_closure))
}

/// Both: `((exact, closure), (simox, closure))` (for the tests).
#[cfg(test)]
pub fn score(obj: &ObjectQuality, solver: &mut QualitySolver, contacts: &[DsContact], forces_n: &[f64], max_force_n: f64) -> Result<(Score, Score), String> {
    Ok((score_exact(obj, solver, contacts, forces_n, max_force_n)?, score_simox(obj, solver, contacts, forces_n)?))
}

/// Fig. 11 over the data set: `decoded` holds, per variant name (e.g. `static`, `dynamic`), the
/// decoded pattern of every grasp (normalised, as the data set's). `None` when the data set has no
/// final contacts with channels.
pub fn evaluate(ds: &Dataset, decoded: &[(&str, &[Pattern])]) -> Result<Option<GraspQualityReport>, String> {
    let (Some(contacts), Some(channels)) = (&ds.final_contacts, &ds.final_contact_channel) else { return Ok(None) };
    for (name, p) in decoded {
        if p.len() != ds.len() {
            return Err(format!("{name}: {} decoded patterns for {} grasps", p.len(), ds.len()));
        }
    }
    let specs = objects();
    let used: Vec<usize> = {
        let mut u: Vec<usize> = (0..ds.len()).filter(|&i| !contacts[i].is_empty()).map(|i| ds.object_id[i]).collect();
        u.sort_unstable();
        u.dedup();
        u
    };
    let built: Vec<(usize, ObjectQuality)> = used
        .par_iter()
        .map_init(QualitySolver::new, |solver, &o| {
            let spec = specs.iter().find(|s| s.index == o).ok_or_else(|| format!("object_id {o} is not in the object list"))?;
            ObjectQuality::new(spec, solver).map(|q| (o, q))
        })
        .collect::<Result<_, String>>()?;
    let obj = |o: usize| &built.iter().find(|b| b.0 == o).expect("built for every object used").1;
    let mut variants = vec!["demonstrated".to_string(), "measured".to_string()];
    variants.extend(decoded.iter().map(|d| d.0.to_string()));
    let f_max = ds.max_force_n;
    let last = NUM_STEPS - 1;
    let frame_n = |p: &Pattern| -> [f64; NUM_CHANNELS] { std::array::from_fn(|c| p[last][c] as f64 * f_max) };
    let idx: Vec<usize> = (0..ds.len()).filter(|&i| !contacts[i].is_empty()).collect();
    // per grasp: per variant ((exact, fc), (simox, fc)), and whether its contact set differs
    // from the demonstrated one
    type Scores = (Vec<(Score, Score)>, Vec<bool>);
    let scores: Vec<Scores> = idx
        .par_iter()
        .map_init(QualitySolver::new, |solver, &i| -> Result<Scores, String> {
            let (cs, ch) = (&contacts[i], &channels[i]);
            let o = obj(ds.object_id[i]);
            let mut forces: Vec<Vec<f64>> = vec![distribute(cs, ch, &frame_n(&ds.forces[i])), cs.iter().map(|c| c.force_n as f64).collect()];
            forces.extend(decoded.iter().map(|(_, p)| distribute(cs, ch, &frame_n(&p[i]))));
            // Simox sees only which contacts carry force: variants with the same mask share its
            // value (one LP per wrench point), the exact epsilon is computed for each
            let mask = |f: &[f64]| f.iter().map(|&x| x > 0.0).collect::<Vec<_>>();
            let changed: Vec<bool> = forces.iter().map(|f| mask(f) != mask(&forces[0])).collect();
            let mut out: Vec<(Score, Score)> = Vec::with_capacity(forces.len());
            for (v, f) in forces.iter().enumerate() {
                let exact = score_exact(o, solver, cs, f, f_max).map_err(|e| format!("grasp {i}: {e}"))?;
                let simox = match (0..v).find(|&u| mask(&forces[u]) == mask(f)) {
                    Some(u) => out[u].1,
                    None => score_simox(o, solver, cs, f).map_err(|e| format!("grasp {i}: {e}"))?,
                };
                out.push((exact, simox));
            }
            Ok((out, changed))
        })
        .collect::<Result<_, String>>()?;
    let group = |members: &[usize]| -> Group {
        let mut exact = BTreeMap::new();
        let mut simox = BTreeMap::new();
        for (v, name) in variants.iter().enumerate() {
            let e: Vec<Score> = members.iter().map(|&k| scores[k].0[v].0).collect();
            let s: Vec<Score> = members.iter().map(|&k| scores[k].0[v].1).collect();
            exact.insert(name.clone(), Summary::of(&e));
            simox.insert(name.clone(), Summary::of(&s));
        }
        Group { n: members.len(), exact, simox }
    };
    let all: Vec<usize> = (0..idx.len()).collect();
    let mut per_type = BTreeMap::new();
    for feix in ds.grasp_types_present() {
        let members: Vec<usize> = (0..idx.len()).filter(|&k| ds.grasp_type[idx[k]] == feix).collect();
        if !members.is_empty() {
            let name = grasp_by_feix_id(feix).map_or_else(|| format!("feix_{feix}"), |g| g.name.to_string());
            per_type.insert(name, group(&members));
        }
    }
    let overall = group(&all);
    let n = idx.len().max(1) as f64;
    let contact_set_changed = variants.iter().enumerate().skip(1).map(|(v, name)| (name.clone(), scores.iter().filter(|s| s.1[v]).count())).collect();
    let exact_mean_abs_diff =
        variants.iter().enumerate().skip(1).map(|(v, name)| (name.clone(), scores.iter().map(|s| (s.0[v].0.0 - s.0[0].0.0).abs()).sum::<f64>() / n)).collect();
    Ok(Some(GraspQualityReport {
        num_grasps: idx.len(),
        skipped: ds.len() - idx.len(),
        variants,
        paper_simox: BTreeMap::from([("demonstrated".to_string(), PAPER_DEMONSTRATED), ("synergy".to_string(), PAPER_SYNERGY)]),
        simox_params: SimoxParams::default(),
        simox_samples_per_part: SIMOX_SAMPLES_PER_PART,
        contact_set_changed,
        exact_mean_abs_diff,
        overall,
        per_type,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use synergrasp_env::objects::object_by_name;

    fn c(p: [f32; 3], n: [f32; 3], f: f32) -> DsContact {
        DsContact { position: p, normal: n, force_n: f, friction: 0.8 }
    }

    /// Four contacts around a can-sized cylinder and one on its top, two on channel 2, one each
    /// on 0 and 5, one outside every channel.
    fn grasp() -> (Vec<DsContact>, Vec<Option<u8>>) {
        let r = 0.033;
        let cs = vec![
            c([r, 0.0, 0.05], [-1.0, 0.0, 0.0], 3.0),
            c([r * 0.7, r * 0.7, 0.06], [-0.7, -0.7, 0.0], 1.0),
            c([-r, 0.0, 0.05], [1.0, 0.0, 0.0], 4.0),
            c([0.0, -r, 0.04], [0.0, 1.0, 0.0], 2.5),
            c([0.0, 0.01, 0.1], [0.0, 0.0, -1.0], 0.7),
        ];
        (cs, vec![Some(2), Some(2), Some(0), Some(5), None])
    }

    #[test]
    fn distribution_keeps_shares_and_unchanneled_contacts_and_the_identity_is_exact() {
        let (cs, ch) = grasp();
        // the channels' measured sums give back the measured forces, bit for bit
        let mut sums = [0.0; NUM_CHANNELS];
        for (c, k) in cs.iter().zip(&ch) {
            if let Some(k) = k {
                sums[*k as usize] += c.force_n as f64;
            }
        }
        let back = distribute(&cs, &ch, &sums);
        assert_eq!(back, cs.iter().map(|c| c.force_n as f64).collect::<Vec<_>>());
        // other channel forces: channel 2's 8 N split 3:1, a negative force is 0, the contact
        // outside every channel keeps its 0.7 N, channel 9 (no contact) is lost
        let mut d = [0.0; NUM_CHANNELS];
        d[2] = 8.0;
        d[0] = -1.0;
        d[5] = 5.0;
        d[9] = 3.0;
        let f = distribute(&cs, &ch, &d);
        assert!((f[0] - 6.0).abs() < 1e-12 && (f[1] - 2.0).abs() < 1e-12, "{f:?}");
        assert_eq!(f[2], 0.0);
        assert!((f[3] - 5.0).abs() < 1e-12);
        assert_eq!(f[4], 0.7f32 as f64);
        // a channel whose contacts measured 0 N shares its force equally
        let mut zero = cs.clone();
        zero[0].force_n = 0.0;
        zero[1].force_n = 0.0;
        let f = distribute(&zero, &ch, &d);
        assert_eq!((f[0], f[1]), (4.0, 4.0));
    }

    #[test]
    fn simox_sees_only_which_contacts_carry_force_and_exact_sees_the_forces() {
        let spec = object_by_name("can").unwrap();
        let mut solver = QualitySolver::new();
        let obj = ObjectQuality::new(&spec, &mut solver).unwrap();
        let (cs, _) = grasp();
        let base: Vec<f64> = cs.iter().map(|c| c.force_n as f64).collect();
        let ((e0, fc0), (s0, sfc0)) = score(&obj, &mut solver, &cs, &base, 10.0).unwrap();
        assert!(e0 > 0.0 && fc0 && s0 > 0.0 && sfc0, "the grasp is in force closure: {e0} {s0}");
        // any positive forces: the same Simox value, bit for bit; the exact epsilon changes
        let scaled: Vec<f64> = base.iter().enumerate().map(|(j, f)| f * (0.3 + j as f64)).collect();
        let ((e1, _), (s1, _)) = score(&obj, &mut solver, &cs, &scaled, 10.0).unwrap();
        assert_eq!(s1, s0);
        assert!((e1 - e0).abs() > 1e-6 * e0, "{e1} vs {e0}");
        // the exact epsilon is linear in the forces (scaling all by 2 doubles it), in units of F_max
        let doubled: Vec<f64> = base.iter().map(|f| 2.0 * f).collect();
        let ((e2, _), _) = score(&obj, &mut solver, &cs, &doubled, 10.0).unwrap();
        assert!((e2 - 2.0 * e0).abs() < 1e-9 * e0, "{e2} vs 2 x {e0}");
        let ((e3, _), _) = score(&obj, &mut solver, &cs, &base, 20.0).unwrap();
        assert!((e3 - 0.5 * e0).abs() < 1e-9 * e0);
        // switching a contact off changes Simox's value
        let mut off = base.clone();
        off[3] = 0.0;
        let (_, (s4, _)) = score(&obj, &mut solver, &cs, &off, 10.0).unwrap();
        assert_ne!(s4, s0);
    }

    /// A data set of grasps on the can with the contacts of [`grasp`] (forces scaled per grasp),
    /// the final frame's channel forces their measured sums (the recorder's step mean differs).
    fn dataset() -> Dataset {
        let can = object_by_name("can").unwrap().index;
        let mut ds = Dataset::new(10.0);
        let (mut contacts, mut channels) = (Vec::new(), Vec::new());
        for (g, feix) in [(0, 2u8), (1, 2), (2, 14), (3, 14), (4, 14)] {
            let (mut cs, ch) = grasp();
            for (j, c) in cs.iter_mut().enumerate() {
                c.force_n *= 1.0 + 0.1 * ((g + j) % 3) as f32;
            }
            let mut p = [[0.0f32; NUM_CHANNELS]; NUM_STEPS];
            for (c, k) in cs.iter().zip(&ch) {
                if let Some(k) = k {
                    p[NUM_STEPS - 1][*k as usize] += c.force_n / 10.0;
                }
            }
            p[NUM_STEPS - 1][1] = 0.3; // a channel without contacts: its force has nowhere to go
            ds.forces.push(p);
            ds.grasp_type.push(feix);
            ds.object_id.push(can);
            contacts.push(cs);
            channels.push(ch);
        }
        contacts[4].clear();
        channels[4].clear();
        ds.final_contacts = Some(contacts);
        ds.final_contact_channel = Some(channels);
        ds.validate().unwrap();
        ds
    }

    #[test]
    fn identity_decoding_gives_the_demonstrated_epsilon_and_a_halved_one_half() {
        let ds = dataset();
        let identity = ds.forces.clone();
        // halved forces on every channel but the unchanneled contact's: the exact epsilon
        // scales with the forces where all carry half (linearity); here the contact outside every
        // channel keeps its force, so it is compared with a direct computation instead
        let half: Vec<Pattern> = ds.forces.iter().map(|p| p.map(|f| f.map(|v| 0.5 * v))).collect();
        // channel 5 decoded as 0: its contact carries no force, which Simox sees
        let off: Vec<Pattern> = ds.forces.iter().map(|p| { let mut p = *p; p[NUM_STEPS - 1][5] = 0.0; p }).collect();
        let r = evaluate(&ds, &[("identity", &identity), ("half", &half), ("off", &off)]).unwrap().unwrap();
        assert_eq!((r.num_grasps, r.skipped), (4, 1));
        assert_eq!(r.variants, ["demonstrated", "measured", "identity", "half", "off"]);
        for g in r.per_type.values().chain([&r.overall]) {
            assert_eq!(g.exact["identity"], g.exact["demonstrated"]);
            assert_eq!(g.simox["identity"], g.simox["demonstrated"]);
            assert_eq!(g.simox["half"], g.simox["demonstrated"], "Simox sees only which contacts carry force");
            assert!(g.exact["half"].mean < g.exact["demonstrated"].mean);
            assert_ne!(g.simox["off"].mean, g.simox["demonstrated"].mean);
        }
        let mut names: Vec<String> = [2u8, 14].iter().map(|&f| grasp_by_feix_id(f).unwrap().name.to_string()).collect();
        names.sort();
        assert_eq!(r.per_type.keys().cloned().collect::<Vec<_>>(), names);
        assert!(r.per_type.values().all(|g| g.n == 2), "the grasp without contacts is left out");
        assert_eq!(r.contact_set_changed, BTreeMap::from([("measured".into(), 0), ("identity".into(), 0), ("half".into(), 0), ("off".into(), 4)]));
        assert_eq!(r.exact_mean_abs_diff["identity"], 0.0);
        // the halved forces, computed directly
        let spec = object_by_name("can").unwrap();
        let mut solver = QualitySolver::new();
        let obj = ObjectQuality::new(&spec, &mut solver).unwrap();
        let cs = &ds.final_contacts.as_ref().unwrap();
        let mut direct = Vec::new();
        for i in 0..4 {
            let mut f: Vec<f64> = cs[i].iter().map(|c| 0.5 * c.force_n as f64).collect();
            f[4] = cs[i][4].force_n as f64; // outside every channel: kept
            direct.push(score_exact(&obj, &mut solver, &cs[i], &f, 10.0).unwrap().0);
        }
        let want = direct.iter().sum::<f64>() / 4.0;
        assert!((r.overall.exact["half"].mean - want).abs() < 1e-6 * want, "{} vs {want}", r.overall.exact["half"].mean);
    }

    #[test]
    fn the_object_frame_centre_is_the_worlds_centre_of_mass() {
        // the exact mode's centre (the spec's centre of mass, object frame) is MuJoCo's xipos in
        // the object body's frame, and its torque scale the world's
        let w = synergrasp_env::World::new(&synergrasp_env::hand::HandSpec::default(), "mug").unwrap();
        let mut solver = QualitySolver::new();
        let q = ObjectQuality::new(&w.object, &mut solver).unwrap();
        let b = w.ids.object_body;
        let (o, r, ci) = (w.data.xpos()[b], w.data.xmat()[b], w.data.xipos()[b]);
        let d = [ci[0] - o[0], ci[1] - o[1], ci[2] - o[2]];
        let local = [r[0] * d[0] + r[3] * d[1] + r[6] * d[2], r[1] * d[0] + r[4] * d[1] + r[7] * d[2], r[2] * d[0] + r[5] * d[1] + r[8] * d[2]];
        for a in 0..3 {
            assert!((local[a] - q.params.center[a]).abs() < 1e-6, "{local:?} vs {:?}", q.params.center);
        }
        assert_eq!(q.params.torque_scale, w.quality_params().torque_scale);
    }
}
