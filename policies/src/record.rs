//! Recording the demonstration data set with the scripted [`crate::demonstrator`]: what
//! `synergrasp demos` runs ([`record_dataset`]), here so that a test or another program records
//! the same data set bit for bit.
//!
//! The default data set has the study's shape, as far as the world allows: 466 grasps; the six
//! analysed types small diameter, tripod, parallel extension, palmar pinch, prismatic 3 finger
//! and power disk with more than 30 grasps each, lateral with 11, the rest spread over the other
//! nine types ([`QUOTAS`]).
//!
//! 1. **Pilot.** Every (object, grasp type) pair the object affords is tried
//!    [`RecordConfig::pilot`] times (seeds of their own, not recorded). A pair whose pilot grasps
//!    never hold contributes nothing; a grasp type with no such pair cannot be recorded, and its
//!    quota is spread over the recordable non-analysed types that held in at least half of their
//!    pilot grasps (the analysed ones keep the study's counts), so that the total stays
//!    [`RecordConfig::grasps`].
//! 2. **Recording.** Per type, attempt a goes to the type's a-th eligible pair (round robin)
//!    with the seed `mix(seed, feix id, a)`; attempts run in rounds, in parallel (one World per
//!    object and thread), and held grasps are accepted in attempt order until the quota is met or
//!    `max_attempts_factor x quota + 8` attempts are spent. Grasps in which the object was not held
//!    (or the physics became unstable: a MuJoCo warning) are dropped and counted. A type that
//!    spends its attempts short of its quota hands the rest to the other reliable types. The result depends on the seed only, not on the number of threads.
//! 3. **Normalisation.** `max_force_n` is the [`MAX_FORCE_PERCENTILE`]th percentile of the kept
//!    grasps' peaks (each grasp's largest touch reading), a property of the data set that one
//!    grasp cannot move far; the few readings above it saturate at 1, as a glove's sensors do
//!    at the top of their range ([`GripSummary::saturated_share`]). [`RecordConfig::max_force_n`]
//!    fixes it instead (e.g. the paper's 32.4 N; then a larger reading is an error).
//!
//! Each grasp is the 46 control steps of the episode protocol from the pre-shape (step 0 is the
//! first control step after the pre-shape, not a detected first contact: the pre-shapes place
//! the pads a few millimetres from the object, so contact comes within the first steps), with
//! the touch readings averaged over each step ([`DemoConfig::record_step_mean`]).
//! Besides the required arrays the data set carries `targets` (the force targets the
//! demonstrator commanded at each step, normalised by `max_force_n` like `forces`: the two
//! differ where a channel does not reach its target or a phalanx without one is pressed onto
//! the object), `seed`, `duration_s` (1.84 s), `object_scales` (the object's mass, size and
//! friction factors of each demonstration, the mass's including the size's cube), the final
//! contact set in the object frame (`final_contacts`, with the demonstration's friction) and the
//! channel of each final contact (`final_contact_channel`: the channel whose touch sensor counts
//! it, by MuJoCo's rule, [`synergrasp_env::contacts::touch_channels`]; -1 for none).

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use synergrasp_env::World;
use synergrasp_env::hand::HandSpec;
use synergrasp_env::objects::objects;
use synergrasp_synergies::dataset::Contact as DsContact;
use synergrasp_synergies::taxonomy::{GRASP_TYPES, grasp_by_name};
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS};

use crate::demonstrator::{DemoConfig, Demonstration, demonstrate};
use crate::error::{PolicyError, Result};

/// The percentile of the grasps' peak readings that is the data set's `max_force_n`.
pub const MAX_FORCE_PERCENTILE: f64 = 99.0;

/// The control steps before the lift whose mean is a grasp's plateau grip force in
/// [`GripSummary`] (the last 10 before the protocol's lift at step 31).
pub const PLATEAU_STEPS: std::ops::Range<usize> = 21..31;

/// A touch reading above this (N) counts as contact in [`GripSummary`].
pub const CONTACT_N: f64 = 0.3;

/// Grasps per type in the default data set of 466 (study shape), by taxonomy name.
pub const QUOTAS: [(&str, usize); 16] = [
    ("small_diameter", 38),
    ("tripod", 36),
    ("parallel_extension", 34),
    ("palmar_pinch", 40),
    ("prismatic_3_finger", 36),
    ("power_disk", 34),
    ("lateral", 11),
    ("large_diameter", 27),
    ("medium_wrap", 27),
    ("prismatic_4_finger", 27),
    ("prismatic_2_finger", 26),
    ("power_sphere", 26),
    ("precision_disk", 26),
    ("precision_sphere", 26),
    ("fixed_hook", 26),
    ("tip_pinch", 26),
];

/// Settings of a recording. The defaults record the default data set (`synergrasp demos` with
/// no options).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordConfig {
    /// Seed of the whole data set (default 0).
    pub seed: u64,
    /// Total number of grasps (default 466, the study's); the per-type quotas are scaled.
    pub grasps: usize,
    /// Pilot grasps per (object, grasp type) pair (default 8). Why 8: with 3 the tennis ball's
    /// precision sphere (a hold in 1 of 8 pilot grasps) and the box's prismatic 3 finger (3 of
    /// 8) held in none, so the precision sphere went unrecorded; 8 costs 5 s more.
    pub pilot: usize,
    /// Attempts per type at most this times its quota, plus 8 (default 4).
    pub max_attempts_factor: usize,
    /// Fix max_force_n (N) instead of the [`MAX_FORCE_PERCENTILE`]th percentile of the grasps'
    /// peaks (default `None`); it must be at least the largest reading.
    pub max_force_n: Option<f64>,
    /// The demonstrator's settings (default [`DemoConfig::default`]).
    pub demo: DemoConfig,
    /// Threads (default `None`: the machine's available parallelism). The result does not depend
    /// on it.
    pub threads: Option<usize>,
}

impl Default for RecordConfig {
    fn default() -> Self {
        RecordConfig { seed: 0, grasps: 466, pilot: 8, max_attempts_factor: 4, max_force_n: None, demo: DemoConfig::default(), threads: None }
    }
}

/// SplitMix64 of a few words: the seed of one demonstration.
pub fn mix(words: &[u64]) -> u64 {
    let mut z: u64 = 0x9E37_79B9_7F4A_7C15;
    for &w in words {
        z ^= w;
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut x = z;
        x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z = x ^ (x >> 31);
    }
    z
}

/// Per-type counts of the recording.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct TypeSummary {
    /// Grasp type name.
    pub grasp: String,
    /// The quota after redistribution.
    pub quota: usize,
    /// Grasps kept.
    pub recorded: usize,
    /// Attempts made.
    pub attempts: usize,
    /// Attempts dropped (object not held).
    pub dropped: usize,
    /// Of the dropped attempts, those whose physics went unstable as well (MuJoCo warned and
    /// reset the state, [`Demonstration::stable`]). In the default recording that happened, in
    /// 19 of 20 such grasps, after the object had left the hand.
    pub unstable: usize,
    /// Objects that contributed.
    pub objects: Vec<String>,
    /// Afforded objects whose pilot grasps never held.
    pub not_holding: Vec<String>,
}

/// How the recorded grips behave (the demonstrator's human grip rules, measured).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct GripSummary {
    /// Spearman's rank correlation across (object, grasp type) pairs between the mean plateau
    /// grip force (the touch readings' sum over [`PLATEAU_STEPS`]) and the object's weight.
    pub weight_spearman: f64,
    /// Pairs in `weight_spearman`.
    pub pairs: usize,
    /// Per grasp type: the safety margin's 10th, 50th and 90th percentiles (the final contacts'
    /// normal forces over the smallest sum at the same contacts that holds the weight:
    /// [`Demonstration::final_min_normal_n`]), and the grasps it is defined for.
    pub safety_margin_by_type: Vec<(String, [f64; 3], usize)>,
    /// Share of grasps whose grip was planned from the grasp-force optimum (the others kept their
    /// closing commands).
    pub planned_share: f64,
    /// Share of grasps with at least one slip response during the lift.
    pub slip_share: f64,
    /// Share of grasps with a touch reading above [`CONTACT_N`] at step 0.
    pub contact_at_step0_share: f64,
    /// The median step at which the readings' sum first reaches 90 % of its value at the last
    /// step.
    pub rise90_step_median: f64,
    /// The 99.9th percentile of all touch readings, N.
    pub reading_p999_n: f64,
    /// The largest touch reading, N.
    pub reading_max_n: f64,
    /// Share of the readings above `max_force_n` (saturated at 1 in the data set).
    pub saturated_share: f64,
}

/// Spearman's rank correlation of two equally long series (ties get their mean rank); 0 for
/// fewer than two values or a constant series.
pub fn spearman(a: &[f64], b: &[f64]) -> f64 {
    fn ranks(v: &[f64]) -> Vec<f64> {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        let mut i = 0;
        while i < idx.len() {
            let mut j = i;
            while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
                j += 1;
            }
            for &k in &idx[i..=j] {
                r[k] = (i + j) as f64 / 2.0;
            }
            i = j + 1;
        }
        r
    }
    let n = a.len().min(b.len());
    if n < 2 {
        return 0.0;
    }
    let (ra, rb) = (ranks(&a[..n]), ranks(&b[..n]));
    let mean = (n - 1) as f64 / 2.0;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in ra.iter().zip(&rb) {
        sab += (x - mean) * (y - mean);
        saa += (x - mean).powi(2);
        sbb += (y - mean).powi(2);
    }
    if saa > 0.0 && sbb > 0.0 { sab / (saa * sbb).sqrt() } else { 0.0 }
}

/// The `q`th percentile (0..100) of `v` by linear interpolation between order statistics; 0 for
/// none.
pub fn percentile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let x = (q / 100.0).clamp(0.0, 1.0) * (s.len() - 1) as f64;
    let (lo, hi) = (x.floor() as usize, x.ceil() as usize);
    s[lo] + (x - lo as f64) * (s[hi] - s[lo])
}

/// The grip figures of the kept demonstrations, with `max_force_n` the data set's.
pub fn grip_summary(demos: &[&Demonstration], max_force_n: f64) -> GripSummary {
    let total = |row: &[f64; NUM_CHANNELS]| row.iter().sum::<f64>();
    let mut pairs: std::collections::BTreeMap<(&str, &str), (f64, f64, usize)> = Default::default();
    let mut margins: std::collections::BTreeMap<&str, Vec<f64>> = Default::default();
    let (mut at_zero, mut rise90) = (0usize, Vec::new());
    for d in demos {
        let plateau = PLATEAU_STEPS.filter_map(|i| d.forces_n.get(i)).map(total).sum::<f64>() / PLATEAU_STEPS.len() as f64;
        let e = pairs.entry((d.object.as_str(), d.grasp.as_str())).or_default();
        // the mass ranks as the weight does
        *e = (e.0 + plateau, e.1 + d.mass_kg, e.2 + 1);
        if let Some(min) = d.final_min_normal_n.filter(|m| *m > 0.0) {
            margins.entry(d.grasp.as_str()).or_default().push(d.final_normal_n / min);
        }
        at_zero += d.forces_n.first().is_some_and(|r| r.iter().any(|&v| v > CONTACT_N)) as usize;
        if let Some(last) = d.forces_n.last().map(total) {
            rise90.push(d.forces_n.iter().position(|r| total(r) >= 0.9 * last).unwrap_or(0) as f64);
        }
    }
    let (grip, weight): (Vec<f64>, Vec<f64>) = pairs.values().map(|(g, w, n)| (g / *n as f64, w / *n as f64)).unzip();
    let readings: Vec<f64> = demos.iter().flat_map(|d| d.forces_n.iter().flatten().copied()).collect();
    let n = demos.len().max(1) as f64;
    GripSummary {
        weight_spearman: spearman(&grip, &weight),
        pairs: grip.len(),
        safety_margin_by_type: margins.into_iter().map(|(g, m)| (g.to_string(), [percentile(&m, 10.0), percentile(&m, 50.0), percentile(&m, 90.0)], m.len())).collect(),
        planned_share: demos.iter().filter(|d| d.gfo_total_n.is_some()).count() as f64 / n,
        slip_share: demos.iter().filter(|d| d.slips > 0).count() as f64 / n,
        contact_at_step0_share: at_zero as f64 / n,
        rise90_step_median: percentile(&rise90, 50.0),
        reading_p999_n: percentile(&readings, 99.9),
        reading_max_n: readings.iter().copied().fold(0.0, f64::max),
        saturated_share: readings.iter().filter(|&&v| v > max_force_n).count() as f64 / readings.len().max(1) as f64,
    }
}

/// What a recording did (`synergrasp demos --save-summary` writes it as JSON).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Summary {
    /// The seed.
    pub seed: u64,
    /// Grasps kept.
    pub grasps: usize,
    /// Grasps dropped (pilot not counted).
    pub dropped: usize,
    /// Of the dropped grasps, those whose physics went unstable as well ([`TypeSummary::unstable`]).
    pub unstable: usize,
    /// max_force_n of the data set.
    pub max_force_n: f64,
    /// Wall time of the recording, s.
    pub wall_s: f64,
    /// Pilot: (object, grasp, held, tried).
    pub pilot: Vec<(String, String, usize, usize)>,
    /// Per grasp type, in taxonomy order.
    pub types: Vec<TypeSummary>,
    /// How the kept grips behave.
    pub grip: GripSummary,
}

/// A recorded data set and what the recording did.
#[derive(Clone, Debug)]
pub struct Recording {
    /// The data set (normalised forces, grasp types, objects, seeds, durations, final contacts).
    pub dataset: Dataset,
    /// The counts.
    pub summary: Summary,
    /// Grasp types that no afforded object holds in the pilot (their quota went to others).
    pub not_recordable: Vec<String>,
}

/// Progress of a recording (a progress bar, or nothing: `()`). Called from the recording
/// threads, hence `Sync`.
pub trait RecordProgress: Sync {
    /// A phase (`"pilot"`, `"recording"`) begins with `len` demonstrations planned.
    fn begin(&self, _phase: &str, _len: usize) {}
    /// The phase now has `len` demonstrations in all (the recording grows by rounds).
    fn set_len(&self, _len: usize) {}
    /// One demonstration finished.
    fn inc(&self) {}
    /// Grasps kept so far.
    fn kept(&self, _n: usize) {}
    /// The phase ended.
    fn end(&self) {}
}

impl RecordProgress for () {}

/// The quotas for `total` grasps: the 466 quotas scaled by largest remainder, then the quotas
/// of types in `dead` moved evenly onto the live non-analysed types that are not `unreliable`
/// (held in less than half of their pilot grasps), or onto all live non-analysed ones, or onto
/// the live analysed ones (but lateral) if there are none.
pub fn quotas(total: usize, dead: &[&str], unreliable: &[&str]) -> Vec<(&'static str, usize)> {
    let base: usize = QUOTAS.iter().map(|q| q.1).sum();
    let mut q: Vec<(&'static str, usize)> = QUOTAS.iter().map(|&(n, c)| (n, c * total / base)).collect();
    let mut rem: Vec<(usize, usize)> = QUOTAS.iter().enumerate().map(|(i, &(_, c))| (i, (c * total) % base)).collect();
    rem.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let missing = total - q.iter().map(|x| x.1).sum::<usize>();
    for &(i, _) in rem.iter().take(missing) {
        q[i].1 += 1;
    }
    let moved: usize = q.iter().filter(|x| dead.contains(&x.0)).map(|x| x.1).sum();
    for x in q.iter_mut().filter(|x| dead.contains(&x.0)) {
        x.1 = 0;
    }
    let analysed = |n: &str| grasp_by_name(n).is_some_and(|g| g.analysed);
    let mut takers: Vec<usize> = (0..q.len()).filter(|&i| !dead.contains(&q[i].0) && !analysed(q[i].0) && !unreliable.contains(&q[i].0)).collect();
    if takers.is_empty() {
        takers = (0..q.len()).filter(|&i| !dead.contains(&q[i].0) && !analysed(q[i].0)).collect();
    }
    if takers.is_empty() {
        takers = (0..q.len()).filter(|&i| !dead.contains(&q[i].0) && q[i].0 != "lateral").collect();
    }
    if !takers.is_empty() {
        for j in 0..moved {
            let i = takers[j % takers.len()];
            q[i].1 += 1;
        }
    }
    q
}

struct Job {
    object: &'static str,
    grasp: &'static str,
    seed: u64,
}

/// Runs the jobs on `threads` threads, each with one World per object; results in job order.
fn run_jobs(jobs: &[Job], cfg: &DemoConfig, threads: usize, progress: &dyn RecordProgress) -> Vec<Result<Demonstration>> {
    let next = AtomicUsize::new(0);
    let mut out: Vec<Option<Result<Demonstration>>> = (0..jobs.len()).map(|_| None).collect();
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads.clamp(1, jobs.len().max(1)))
            .map(|_| {
                s.spawn(|| {
                    let mut worlds: HashMap<&'static str, World> = HashMap::new();
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(j) = jobs.get(i) else { break };
                        let world = match worlds.entry(j.object) {
                            std::collections::hash_map::Entry::Occupied(e) => Ok(e.into_mut()),
                            std::collections::hash_map::Entry::Vacant(e) => World::new(&HandSpec::default(), j.object).map(|w| e.insert(w)).map_err(PolicyError::from),
                        };
                        let d = world.and_then(|w| demonstrate(w, j.grasp, j.seed, cfg));
                        progress.inc();
                        done.push((i, d));
                    }
                    done
                })
            })
            .collect();
        for h in handles {
            match h.join() {
                Ok(done) => {
                    for (i, d) in done {
                        out[i] = Some(d);
                    }
                }
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
    });
    out.into_iter().map(|d| d.expect("every job ran")).collect()
}

fn invalid(field: &str, message: String) -> PolicyError {
    PolicyError::InvalidValue { field: field.into(), message }
}

/// Records a data set: pilot, recording by quotas, normalisation (the module docs). With
/// `RecordConfig::default()` this is the default data set of `synergrasp demos`, bit for bit.
pub fn record_dataset(cfg: &RecordConfig, progress: &dyn RecordProgress) -> Result<Recording> {
    let t0 = Instant::now();
    if cfg.grasps == 0 {
        return Err(invalid("grasps", "must be at least 1".into()));
    }
    let threads = match cfg.threads {
        Some(0) => return Err(invalid("threads", "must be at least 1 (or unset: all cores)".into())),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let objs = objects();
    // 1. pilot
    let mut pairs: Vec<(&'static str, &'static str)> = Vec::new();
    for o in &objs {
        for (g, _) in &o.affordances {
            pairs.push((o.name, g));
        }
    }
    let pilot_jobs: Vec<Job> = pairs
        .iter()
        .enumerate()
        .flat_map(|(i, &(object, grasp))| (0..cfg.pilot).map(move |k| Job { object, grasp, seed: mix(&[cfg.seed, 0xF1107, i as u64, k as u64]) }))
        .collect();
    progress.begin("pilot", pilot_jobs.len());
    let pilot = run_jobs(&pilot_jobs, &cfg.demo, threads, progress);
    progress.end();
    let mut pilot_table = Vec::new();
    let mut type_pilot: HashMap<&str, (usize, usize)> = HashMap::new();
    let mut eligible: HashMap<&str, Vec<&'static str>> = HashMap::new();
    let mut not_holding: HashMap<&str, Vec<String>> = HashMap::new();
    let mut pilot = pilot.into_iter();
    for &(object, grasp) in &pairs {
        let mut held = 0;
        for r in pilot.by_ref().take(cfg.pilot) {
            held += r?.held as usize;
        }
        pilot_table.push((object.to_string(), grasp.to_string(), held, cfg.pilot));
        let tp = type_pilot.entry(grasp).or_default();
        *tp = (tp.0 + held, tp.1 + cfg.pilot);
        if held > 0 || cfg.pilot == 0 {
            eligible.entry(grasp).or_default().push(object);
        } else {
            not_holding.entry(grasp).or_default().push(object.to_string());
        }
    }
    let dead: Vec<&str> = GRASP_TYPES.iter().map(|g| g.name).filter(|n| !eligible.contains_key(n)).collect();
    let unreliable: Vec<&str> = type_pilot.iter().filter(|(_, (h, n))| 2 * h < *n).map(|(g, _)| *g).collect();
    let mut quota = quotas(cfg.grasps, &dead, &unreliable);

    // 2. recording
    let total: usize = quota.iter().map(|q| q.1).sum();
    progress.begin("recording", total);
    let mut ran = 0usize;
    let mut kept: Vec<Vec<Demonstration>> = quota.iter().map(|_| Vec::new()).collect();
    let mut attempts = vec![0usize; quota.len()];
    let mut exhausted: Vec<&str> = Vec::new();
    let mut dropped = vec![0usize; quota.len()];
    let mut unstable = vec![0usize; quota.len()];
    loop {
        let mut jobs = Vec::new();
        let mut owner = Vec::new();
        for (t, &(grasp, q)) in quota.iter().enumerate() {
            let need = q.saturating_sub(kept[t].len());
            let limit = cfg.max_attempts_factor * q + 8;
            let Some(objects) = eligible.get(grasp) else { continue };
            let feix = grasp_by_name(grasp).expect("a taxonomy name").feix_id as u64;
            for _ in 0..need.min(limit.saturating_sub(attempts[t])) {
                let a = attempts[t];
                jobs.push(Job { object: objects[a % objects.len()], grasp, seed: mix(&[cfg.seed, feix, a as u64]) });
                owner.push(t);
                attempts[t] += 1;
            }
        }
        if jobs.is_empty() {
            // a type that spent its attempts short of its quota hands the rest to the reliable
            // takers that are not exhausted themselves (each type is exhausted at most once)
            let mut short = 0;
            for (t, q) in quota.iter_mut().enumerate() {
                if kept[t].len() < q.1 {
                    short += q.1 - kept[t].len();
                    q.1 = kept[t].len();
                    exhausted.push(q.0);
                }
            }
            let takers: Vec<usize> = (0..quota.len())
                .filter(|&t| quota[t].1 > 0 && !exhausted.contains(&quota[t].0) && !unreliable.contains(&quota[t].0) && quota[t].0 != "lateral")
                .collect();
            if short == 0 || takers.is_empty() {
                break;
            }
            for j in 0..short {
                quota[takers[j % takers.len()]].1 += 1;
            }
            continue;
        }
        progress.set_len(ran + jobs.len());
        ran += jobs.len();
        let results = run_jobs(&jobs, &cfg.demo, threads, progress);
        for (r, &t) in results.into_iter().zip(&owner) {
            let d = r?;
            if d.held && kept[t].len() < quota[t].1 {
                kept[t].push(d);
            } else if !d.held {
                dropped[t] += 1;
                unstable[t] += !d.stable as usize;
            }
        }
        progress.kept(kept.iter().map(Vec::len).sum());
    }
    progress.end();

    // 3. the data set
    let all: Vec<&Demonstration> = kept.iter().flatten().collect();
    if all.is_empty() {
        return Err(invalid("recording", "no grasp held: nothing to record".into()));
    }
    let ds = dataset_of(&all, cfg.max_force_n)?;

    // 4. the summary
    let types = quota
        .iter()
        .enumerate()
        .map(|(t, &(grasp, q))| {
            let mut objects: Vec<String> = kept[t].iter().map(|d| d.object.clone()).collect();
            objects.sort();
            objects.dedup();
            TypeSummary {
                grasp: grasp.into(),
                quota: q,
                recorded: kept[t].len(),
                attempts: attempts[t],
                dropped: dropped[t],
                unstable: unstable[t],
                objects,
                not_holding: not_holding.get(grasp).cloned().unwrap_or_default(),
            }
        })
        .collect();
    let summary = Summary {
        seed: cfg.seed,
        grasps: ds.len(),
        dropped: dropped.iter().sum(),
        unstable: unstable.iter().sum(),
        max_force_n: ds.max_force_n,
        wall_s: t0.elapsed().as_secs_f64(),
        pilot: pilot_table,
        types,
        grip: grip_summary(&all, ds.max_force_n),
    };
    Ok(Recording { dataset: ds, summary, not_recordable: dead.iter().map(|s| s.to_string()).collect() })
}

/// The data set of `demos`, in their order: forces and targets normalised by `max_force_n`
/// (default: the [`MAX_FORCE_PERCENTILE`]th percentile of their peaks, the readings above it
/// saturating at 1; a given one below the largest reading is an error), with seeds, durations,
/// object scales, final contacts and their channels.
pub fn dataset_of(demos: &[&Demonstration], max_force_n: Option<f64>) -> Result<Dataset> {
    let objs = objects();
    let peaks: Vec<f64> = demos.iter().map(|d| d.forces_n.iter().flatten().fold(0.0f64, |a, &b| a.max(b))).collect();
    let measured_max = peaks.iter().copied().fold(0.0f64, f64::max);
    let max_force_n = match max_force_n {
        Some(m) if m < measured_max => return Err(invalid("max_force_n", format!("{m} N is below the largest measured force {measured_max:.3} N"))),
        Some(m) => m,
        None => percentile(&peaks, MAX_FORCE_PERCENTILE),
    };
    if !(max_force_n.is_finite() && max_force_n > 0.0) {
        return Err(invalid("max_force_n", format!("the grasps' peak readings give {max_force_n} N: no grasp touched")));
    }
    let mut ds = Dataset::new(max_force_n);
    let mut seeds = Vec::new();
    let mut durations = Vec::new();
    let mut scales = Vec::new();
    let mut contacts = Vec::new();
    let mut channels = Vec::new();
    let mut targets = Vec::new();
    for d in demos {
        let mut t = [[0.0f32; NUM_CHANNELS]; NUM_STEPS];
        for (i, row) in d.targets_n.iter().enumerate() {
            for c in 0..NUM_CHANNELS {
                t[i][c] = (row[c] / max_force_n) as f32;
            }
        }
        targets.push(t);
        let mut p = [[0.0f32; NUM_CHANNELS]; NUM_STEPS];
        for (i, row) in d.forces_n.iter().enumerate() {
            for c in 0..NUM_CHANNELS {
                p[i][c] = ((row[c] / max_force_n) as f32).clamp(0.0, 1.0);
            }
        }
        ds.forces.push(p);
        ds.grasp_type.push(grasp_by_name(&d.grasp).expect("a taxonomy name").feix_id);
        ds.object_id.push(objs.iter().find(|o| o.name == d.object).expect("a known object").index);
        seeds.push(d.seed as i64);
        durations.push(d.duration_s);
        let q = &d.params;
        scales.push([q.mass_scale * q.size_scale.powi(3), q.size_scale, q.friction_scale]);
        contacts.push(
            d.final_contacts
                .iter()
                .map(|c| DsContact {
                    position: c.position.map(|v| v as f32),
                    normal: c.normal.map(|v| v as f32),
                    force_n: c.force as f32,
                    friction: d.friction as f32,
                })
                .collect(),
        );
        channels.push(d.final_contact_channels.clone());
    }
    ds.targets = Some(targets);
    ds.seed = Some(seeds);
    ds.duration_s = Some(durations);
    ds.object_scales = Some(scales);
    ds.final_contacts = Some(contacts);
    ds.final_contact_channel = Some(channels);
    Ok(ds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotas_have_the_study_shape_and_move_dead_types_onto_reliable_ones() {
        let q = quotas(466, &[], &[]);
        assert_eq!(q.iter().map(|x| x.1).sum::<usize>(), 466);
        for (name, n) in &q {
            let g = grasp_by_name(name).unwrap();
            if *name == "lateral" {
                assert_eq!(*n, 11);
            } else if g.analysed {
                assert!(*n > 30, "{name}: {n}");
            }
        }
        let dead = ["power_disk", "medium_wrap"];
        let q2 = quotas(466, &dead, &["power_sphere"]);
        assert_eq!(q2.iter().map(|x| x.1).sum::<usize>(), 466);
        for ((name, a), (_, b)) in q.iter().zip(&q2) {
            if dead.contains(name) {
                assert_eq!(*b, 0);
            } else if grasp_by_name(name).unwrap().analysed || *name == "power_sphere" {
                assert_eq!(a, b, "{name} keeps its quota");
            } else {
                assert!(b > a, "{name} takes a share");
            }
        }
        let small = quotas(24, &[], &[]);
        assert_eq!(small.iter().map(|x| x.1).sum::<usize>(), 24);
        assert_ne!(mix(&[1, 2, 3]), mix(&[1, 2, 4]));
        assert_eq!(mix(&[1, 2, 3]), mix(&[1, 2, 3]));
    }

    #[test]
    fn spearman_and_percentile_on_closed_form_cases() {
        let a = [1.0, 2.0, 3.0, 4.0];
        assert!((spearman(&a, &[10.0, 20.0, 35.0, 90.0]) - 1.0).abs() < 1e-12);
        assert!((spearman(&a, &[4.0, 3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
        // ties take their mean rank: ranks 0, 1.5, 1.5, 3 against 0..3 give 4.5 / sqrt(5 * 4.5)
        assert!((spearman(&a, &[1.0, 2.0, 2.0, 3.0]) - 4.5 / (5.0f64 * 4.5).sqrt()).abs() < 1e-12);
        assert_eq!(spearman(&a, &[1.0; 4]), 0.0);
        assert_eq!(percentile(&[3.0, 1.0, 2.0], 50.0), 2.0);
        assert_eq!(percentile(&[0.0, 10.0], 99.0), 9.9);
        assert_eq!(percentile(&[], 50.0), 0.0);
    }

    #[test]
    fn bad_settings_are_refused_before_any_physics() {
        let e = record_dataset(&RecordConfig { grasps: 0, ..RecordConfig::default() }, &()).unwrap_err().to_string();
        assert!(e.contains("grasps"), "{e}");
        let e = record_dataset(&RecordConfig { threads: Some(0), ..RecordConfig::default() }, &()).unwrap_err().to_string();
        assert!(e.contains("threads"), "{e}");
    }
}
