//! The checks behind the fuzz targets: each takes arbitrary input, calls one entry point of
//! synergrasp and panics only when an invariant breaks. An `Err` is a fine answer to bad input;
//! a panic, an abort, a hang, a NaN that comes out, or a bad file that loads silently is a finding.
//!
//! Shared by `fuzz/fuzz_targets/*` (libFuzzer, through `synergrasp_fuzz::check`) and by the
//! regression test `tests/tests/fuzz_regressions.rs` (which replays `fuzz/regressions/<target>/*`).
#![allow(dead_code, missing_docs, clippy::all)]

use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

use synergrasp_env::actions::ActionMap;
use synergrasp_env::{ActionMode, ActionType, EnvConfig, EnvError, GraspEnv, SynergyModels};
use synergrasp_policies::mlp::Mlp;
use synergrasp_quality::problem::parse_problems;
use synergrasp_quality::{Contact, QualityError, QualityParams, QualitySolver};
use synergrasp_synergies::dataset::step_time;
use synergrasp_synergies::dynamic::temporal::DynamicTemporal;
use synergrasp_synergies::dynamic::{DynamicModel, LATENT};
use synergrasp_synergies::{Dataset, GRASP_TYPES, NUM_CHANNELS, NUM_STEPS, StaticModel};

/// Reads typed values from the fuzzer's bytes; past the end it reads zeros.
pub struct Bytes<'a> {
    d: &'a [u8],
    i: usize,
}

const SPECIAL_F64: [f64; 20] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e300,
    -1e300,
    1e-300,
    1e-12,
    1e12,
    1e-8,
    3.0,
];
const SPECIAL_F32: [f32; 16] =
    [0.0, -0.0, 1.0, -1.0, f32::NAN, f32::INFINITY, f32::NEG_INFINITY, f32::MAX, f32::MIN, f32::MIN_POSITIVE, 1e-45, -1e-45, 1e30, -1e30, 0.999_999_9, 1.000_000_1];

impl<'a> Bytes<'a> {
    pub fn new(d: &'a [u8]) -> Self {
        Bytes { d, i: 0 }
    }
    pub fn is_empty(&self) -> bool {
        self.i >= self.d.len()
    }
    pub fn u8(&mut self) -> u8 {
        let v = self.d.get(self.i).copied().unwrap_or(0);
        self.i += 1;
        v
    }
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    pub fn u64(&mut self) -> u64 {
        u64::from_le_bytes(std::array::from_fn(|_| self.u8()))
    }
    /// Mostly ordinary values in [-scale, scale], sometimes a special value or raw bits.
    pub fn f64(&mut self, scale: f64) -> f64 {
        match self.u8() % 8 {
            0..=4 => scale * (self.u16() as f64 / 32767.5 - 1.0),
            5 | 6 => SPECIAL_F64[self.u8() as usize % SPECIAL_F64.len()],
            _ => f64::from_bits(self.u64()),
        }
    }
    /// The same for f32.
    pub fn f32(&mut self, scale: f32) -> f32 {
        match self.u8() % 8 {
            0..=4 => scale * (self.u16() as f32 / 32767.5 - 1.0),
            5 | 6 => SPECIAL_F32[self.u8() as usize % SPECIAL_F32.len()],
            _ => f32::from_bits(u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])),
        }
    }
}

fn valid_quality_input(contacts: &[Contact], p: &QualityParams) -> bool {
    let f3 = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
    p.friction.is_finite()
        && p.friction >= 0.0
        && p.friction <= 100.0
        && p.cone_edges >= 3
        && f3(&p.center)
        && p.torque_scale.is_finite()
        && p.torque_scale > 0.0
        && contacts.iter().all(|c| {
            f3(&c.position)
                && (0..3).all(|k| (c.position[k] - p.center[k]).abs() <= 1e150)
                && f3(&c.normal) && (c.normal.iter().map(|x| x * x).sum::<f64>()).sqrt() > 1e-12 && c.force.is_finite() && c.force >= 0.0
        })
}

/// Whether to print each input as the checks see it (`SYNERGRASP_FUZZ_PRINT=1`, for turning an
/// artifact into a readable case).
fn print_inputs() -> bool {
    std::env::var_os("SYNERGRASP_FUZZ_PRINT").is_some()
}

fn check_quality(solver: &mut QualitySolver, contacts: &[Contact], p: &QualityParams, what: &str) {
    let valid = valid_quality_input(contacts, p);
    if print_inputs() {
        eprintln!("{what}: {p:?}\n{}", contacts.iter().map(|c| format!("  {c:?}")).collect::<Vec<_>>().join("\n"));
    }
    let t0 = std::time::Instant::now();
    // The epsilon_cone finding (docs/robustness.md, finding 1: unbounded facets, gigabytes, an
    // abort; fixed by a facet budget, but such problems still take about a second) shows on
    // badly conditioned cones: torque arms far beyond the object (lambda |p - c| > 20), high
    // friction, or forces over more than 3 decades. With SYNERGRASP_FUZZ_SKIP_KNOWN=1
    // epsilon_cone is left out there, so that the fuzzer looks further.
    let loaded = contacts.iter().filter(|c| c.force > 0.0).map(|c| c.force);
    let (fmin, fmax) = loaded.fold((f64::INFINITY, 0.0f64), |(a, b), f| (a.min(f), b.max(f)));
    let known = p.friction > 100.0
        || fmax > 1e3 * fmin
        || contacts.iter().any(|c| (0..3).any(|k| ((c.position[k] - p.center[k]) * p.torque_scale).abs() > 20.0));
    let cone_ok = !(known && std::env::var_os("SYNERGRASP_FUZZ_SKIP_KNOWN").is_some());
    let r = if cone_ok {
        solver.evaluate(contacts, p)
    } else {
        solver.epsilon(contacts, p).and_then(|epsilon| {
            let epsilon_unit = solver.epsilon_unit(contacts, p)?;
            Ok(synergrasp_quality::GraspQuality { epsilon, epsilon_unit, epsilon_cone: epsilon, force_closure: epsilon_unit > 0.0 })
        })
    };
    if print_inputs() {
        eprintln!("-> {r:?} in {:?}", t0.elapsed());
    }
    match r {
        Ok(q) => {
            assert!(valid, "{what}: invalid input accepted: {contacts:?} {p:?} -> {q:?}");
            for (name, v) in [("epsilon", q.epsilon), ("epsilon_unit", q.epsilon_unit), ("epsilon_cone", q.epsilon_cone)] {
                assert!(v.is_finite() && v >= 0.0, "{what}: {name} = {v} for {contacts:?} {p:?}");
            }
            assert_eq!(q.force_closure, q.epsilon_unit > 0.0, "{what}");
        }
        Err(QualityError::InvalidInput { field, reason }) => {
            assert!(!valid, "{what}: valid input refused: {field}: {reason}; {contacts:?} {p:?}");
            assert!(!field.is_empty() && !reason.is_empty());
        }
        Err(e) => panic!("{what}: epsilon failed with {e} on {contacts:?} {p:?}"),
    }
}

/// Most edges a fuzz input may ask for: beyond this the cost is linear in the count and tells
/// nothing new (see the finding on `cone_edges` in docs/robustness.md).
pub const MAX_FUZZ_CONE_EDGES: usize = 4096;
/// Most contacts per fuzz problem, for the same reason.
pub const MAX_FUZZ_CONTACTS: usize = 4096;

/// The JSON problem parser of `synergrasp quality` and the epsilon computation behind it.
pub fn quality_problem(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match parse_problems(text) {
        Ok((problems, _)) => {
            let mut solver = QualitySolver::new();
            for (i, p) in problems.iter().enumerate() {
                if p.cone_edges > MAX_FUZZ_CONE_EDGES || p.contacts.len() > MAX_FUZZ_CONTACTS {
                    continue;
                }
                check_quality(&mut solver, &p.contacts, &p.params(), &format!("problem {i}"));
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// Arbitrary contact sets (degenerate, huge, subnormal, non-finite values) straight into the
/// solver.
pub fn quality_contacts(data: &[u8]) {
    let mut b = Bytes::new(data);
    let params = QualityParams {
        friction: if b.u8() % 4 == 0 { b.f64(1e3) } else { b.f64(1.0).abs() },
        cone_edges: match b.u8() % 16 {
            0 => b.u8() as usize % 3,
            1 => 3 + b.u16() as usize % 200,
            _ => 3 + b.u8() as usize % 14,
        },
        center: std::array::from_fn(|_| b.f64(0.1)),
        torque_scale: if b.u8() % 4 == 0 { b.f64(1e3) } else { 1.0 + b.f64(50.0).abs() },
    };
    let n = b.u8() as usize % 33;
    let mut contacts = Vec::with_capacity(n);
    for _ in 0..n {
        let scale = if b.u8() % 8 == 0 { 1e6 } else { 0.1 };
        contacts.push(Contact {
            position: std::array::from_fn(|_| b.f64(scale)),
            normal: std::array::from_fn(|_| b.f64(1.0)),
            force: if b.u8() % 8 == 0 { b.f64(1e6) } else { b.f64(1.0).abs() },
        });
    }
    let mut solver = QualitySolver::new();
    check_quality(&mut solver, &contacts, &params, "contacts");
}

fn temp_path(ext: &str) -> PathBuf {
    let t = format!("{:?}", std::thread::current().id()).replace(|c: char| !c.is_ascii_alphanumeric(), "");
    std::env::temp_dir().join(format!("synergrasp-fuzz-{}-{t}.{ext}", std::process::id()))
}

/// `Dataset::load` on arbitrary bytes as a `.npz` file: an error names the file; a data set that
/// loads is valid.
pub fn dataset(data: &[u8]) {
    let path = temp_path("npz");
    std::fs::write(&path, data).expect("temp file");
    let r = Dataset::load(&path);
    let _ = std::fs::remove_file(&path);
    match r {
        Ok(ds) => {
            assert!(ds.max_force_n.is_finite() && ds.max_force_n > 0.0, "max_force_n {}", ds.max_force_n);
            for p in &ds.forces {
                for f in p.iter() {
                    assert!(f.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)), "a loaded data set holds {f:?}");
                }
            }
        }
        Err(e) => {
            let m = e.to_string();
            assert!(m.contains(&*path.to_string_lossy()), "the error does not name the file: {m}");
        }
    }
}

fn shipped() -> Arc<SynergyModels> {
    synergrasp_env::models::shipped().expect("shipped models")
}

/// Every action space over `models`: the decoded targets are finite and in [0, F_max].
fn check_action_maps(models: &Arc<SynergyModels>, types: &[ActionType], what: &str) {
    let f_max = models.static_model.max_force_n;
    assert!(f_max.is_finite() && f_max > 0.0, "{what}: F_max {f_max}");
    let needed: Vec<usize> = GRASP_TYPES.iter().map(|g| g.index).collect();
    for &at in types {
        for mode in [ActionMode::Absolute, ActionMode::Residual] {
            let cfg = EnvConfig { action_type: at, action_mode: mode, ..EnvConfig::default() };
            let Ok(mut map) = ActionMap::new(&cfg, models.clone(), &[]) else { continue };
            let _ = ActionMap::new(&cfg, models.clone(), &needed);
            let dim = map.dim();
            let actions: [Vec<f32>; 4] = [vec![0.0; dim], vec![1.0; dim], vec![-1.0; dim], (0..dim).map(|j| if j % 2 == 0 { 0.7 } else { -0.9 }).collect()];
            let mut out = [0.0; NUM_CHANNELS];
            let types: Vec<_> = GRASP_TYPES.iter().filter(|g| mode == ActionMode::Absolute || map.has_prior(g.index)).collect();
            for g in types {
                for a in &actions {
                    map.reset();
                    for step in 0..NUM_STEPS {
                        map.decode(a, g.index, step, &mut out);
                        assert!(out.iter().all(|v| (0.0..=f_max).contains(v)), "{what}: {at}/{mode:?} {} step {step}: targets {out:?}", g.name);
                    }
                }
                let mut prior = vec![0.0f32; dim];
                map.prior_action(g.index, 10, &mut prior);
                assert!(prior.iter().all(|v| (-1.0..=1.0).contains(v)), "{what}: prior action {prior:?}");
            }
        }
    }
}

fn times() -> Vec<f64> {
    (0..NUM_STEPS).map(step_time).collect()
}

/// `StaticModel::from_bytes`: a model that loads is usable (finite GMR, F_max > 0) and decodes to
/// finite targets in range.
pub fn static_model(data: &[u8]) {
    let Ok(m) = StaticModel::from_bytes(data) else { return };
    assert!(m.max_force_n.is_finite() && m.max_force_n > 0.0, "a static model with F_max {} loaded", m.max_force_n);
    let t = times();
    for g in GRASP_TYPES.iter() {
        if let Ok(tm) = m.type_model(g.feix_id) {
            let (mean, cov) = tm.gmr.evaluate(&t);
            assert!(mean.iter().chain(&cov).all(|v| v.is_finite()), "a static model whose GMR of {} is not finite loaded", g.name);
        }
    }
    let s = shipped();
    if let Ok(models) = SynergyModels::from_parts(m, s.dynamic.clone(), s.temporal.clone()) {
        check_action_maps(&models, &[ActionType::Static, ActionType::Raw], "static model");
    }
}

/// `DynamicModel::from_bytes`: a model that loads decodes any latent in the action box to finite
/// frames.
pub fn dynamic_model(data: &[u8]) {
    let Ok(m) = DynamicModel::from_bytes(data) else { return };
    assert!(m.max_force_n.is_finite() && m.max_force_n > 0.0, "a dynamic model with F_max {} loaded", m.max_force_n);
    assert!(m.params.iter().all(|v| v.is_finite()), "a dynamic model with non-finite weights loaded");
    let mut d = m.decoder();
    for s in [[0.0f32; LATENT], [3.0; LATENT], [-3.0; LATENT]] {
        d.reset();
        for _ in 0..NUM_STEPS {
            let f = d.step(&s);
            assert!(f.iter().all(|v| v.is_finite()), "decoder frame {f:?}");
        }
    }
    let s = shipped();
    if let Ok(models) = SynergyModels::from_parts(s.static_model.clone(), m, s.temporal.clone()) {
        check_action_maps(&models, &[ActionType::Dynamic], "dynamic model");
    }
}

/// `DynamicTemporal::from_bytes`: a model that loads has a finite GMR for every type.
pub fn dynamic_temporal(data: &[u8]) {
    let Ok(m) = DynamicTemporal::from_bytes(data) else { return };
    let t = times();
    for g in GRASP_TYPES.iter() {
        if let Ok(tm) = m.type_model(g.feix_id) {
            let (mean, cov) = tm.gmr.evaluate(&t);
            assert!(mean.iter().chain(&cov).all(|v| v.is_finite()), "a temporal model whose GMR of {} is not finite loaded", g.name);
            assert!(tm.pooled_mean.iter().flatten().chain(tm.pooled_var.iter().flatten()).all(|v| v.is_finite()), "pooled statistics of {}", g.name);
        }
    }
    let s = shipped();
    if let Ok(models) = SynergyModels::from_parts(s.static_model.clone(), s.dynamic.clone(), m) {
        check_action_maps(&models, &[ActionType::Dynamic], "temporal model");
    }
}

/// Whether the file has one of the open MLP findings (docs/robustness.md): `obs_clip` not > 0,
/// `obs_epsilon` not >= 0, or an `obs_rms.var` value with var + eps <= 0. With
/// `SYNERGRASP_FUZZ_SKIP_KNOWN=1` the target skips such files, to look for other bugs.
fn mlp_known_bug(data: &[u8]) -> bool {
    let Some(n) = data.get(..8).map(|b| u64::from_le_bytes(b.try_into().unwrap()) as usize) else { return false };
    let Some(Ok(h)) = data.get(8..8usize.saturating_add(n)).map(serde_json::from_slice::<serde_json::Value>) else { return false };
    let meta = |k: &str| h["__metadata__"][k].as_str().and_then(|v| v.trim().parse::<f32>().ok());
    if h.get("obs_rms.mean").is_none() {
        return false;
    }
    let (clip, eps) = (meta("obs_clip"), meta("obs_epsilon"));
    if clip.is_some_and(|c| !(c > 0.0)) || eps.is_some_and(|e| !(e >= 0.0) || !e.is_finite()) {
        return true;
    }
    let t = &h["obs_rms.var"];
    let (Some(a), Some(b)) = (t["data_offsets"][0].as_u64(), t["data_offsets"][1].as_u64()) else { return false };
    let body = &data[(8 + n).min(data.len())..];
    let Some(bytes) = body.get(a as usize..b as usize) else { return false };
    bytes.chunks_exact(4).any(|c| !(f32::from_le_bytes(c.try_into().unwrap()) + eps.unwrap_or(0.0) > 0.0))
}

/// `Mlp::from_bytes` (the SB3 export): a network that loads maps a finite observation to a
/// finite action in [-1, 1] without panicking.
pub fn mlp(data: &[u8]) {
    if std::env::var_os("SYNERGRASP_FUZZ_SKIP_KNOWN").is_some() && mlp_known_bug(data) {
        return;
    }
    let Ok(mut m) = Mlp::from_bytes(data, "<fuzz>") else { return };
    let (n_in, n_out) = m.dims();
    let mut a = vec![0.0f32; n_out];
    for obs in [vec![0.0f32; n_in], vec![1.0; n_in], (0..n_in).map(|i| (i as f32 * 0.37).sin() * 5.0).collect()] {
        m.predict(&obs, &mut a).expect("dims match");
        assert!(a.iter().all(|v| (-1.0..=1.0).contains(v)), "a loaded MLP maps a finite observation to {a:?}");
    }
}

/// The configurations of the env-step target, built once per process.
pub fn env_configs() -> Vec<EnvConfig> {
    let c = EnvConfig::default;
    vec![
        EnvConfig { action_type: ActionType::Dynamic, ..c() },
        EnvConfig { action_type: ActionType::Dynamic, action_mode: ActionMode::Residual, residual_scale: 5.0, ..c() },
        EnvConfig { action_type: ActionType::Static, ..c() },
        EnvConfig { action_type: ActionType::Static, synergies: 3, action_mode: ActionMode::Residual, ..c() },
        EnvConfig { action_type: ActionType::Raw, ..c() },
        EnvConfig { action_type: ActionType::Raw, action_mode: ActionMode::Residual, object: Some("marker".into()), ..c() },
    ]
}

fn env(i: usize) -> &'static Mutex<GraspEnv> {
    static ENVS: OnceLock<Vec<OnceLock<Mutex<GraspEnv>>>> = OnceLock::new();
    let all = ENVS.get_or_init(|| env_configs().iter().map(|_| OnceLock::new()).collect());
    all[i].get_or_init(|| Mutex::new(GraspEnv::with_models(env_configs()[i].clone(), shipped()).expect("fuzz env configs are valid")))
}

fn data_warnings(env: &GraspEnv) -> i64 {
    env.world().data.ffi().warning.iter().map(|w| w.number as i64).sum()
}

/// Counts MuJoCo warnings of this thread; the fuzz target installs the hook, the regression test
/// does not (it relies on the data's warning counters).
pub static WARNINGS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Env steps with arbitrary action bytes (NaN, inf, huge, subnormal, wrong length): a bad action
/// is an `InvalidAction` error that changes nothing; otherwise the observation, reward and info
/// are finite, the targets in [0, F_max], a MuJoCo warning sets `sim_unstable` and ends the
/// episode, and the next reset is clean.
pub fn env_steps(data: &[u8]) {
    use std::sync::atomic::Ordering::SeqCst;
    let mut b = Bytes::new(data);
    let which = b.u8() as usize % env_configs().len();
    let mut env = env(which).lock().unwrap_or_else(|e| e.into_inner());
    let f_max = env.action_map().max_force_n();
    let dim = env.action_dim();
    env.reset(Some(b.u64())).expect("reset");
    assert_eq!(data_warnings(&env), 0, "a reset left warnings");
    let mut steps = 0;
    while !b.is_empty() && steps < 120 {
        let tag = b.u8();
        let len = match tag % 32 {
            0 => dim + 1 + tag as usize % 3,
            1 => dim.saturating_sub(1 + tag as usize % 3),
            _ => dim,
        };
        let scale = if tag & 0x40 != 0 { 1e6 } else { 1.0 };
        let a: Vec<f32> = (0..len).map(|_| b.f32(scale)).collect();
        let bad = len != dim || a.iter().any(|v| !v.is_finite());
        let before = env.observation().to_vec();
        let w0 = WARNINGS.load(SeqCst);
        match env.step(&a) {
            Err(EnvError::InvalidAction { message }) => {
                assert!(bad, "a valid action {a:?} was refused: {message}");
                assert_eq!(env.observation(), &before[..], "a refused action changed the observation");
                continue;
            }
            Err(e) => panic!("step failed: {e}"),
            Ok(s) => {
                assert!(!bad, "a bad action {a:?} was accepted");
                steps += 1;
                let info = *env.info();
                let obs = env.observation();
                assert!(obs.iter().all(|v| v.is_finite()), "non-finite observation after {a:?}");
                assert!(s.reward.is_finite() && s.reward.to_bits() == info.reward().to_bits(), "reward {} vs terms {:?}", s.reward, info);
                assert!(info.epsilon.is_finite() && info.epsilon >= 0.0 && info.measured_forces.iter().all(|v| v.is_finite()), "{info:?}");
                assert!(info.target_forces.iter().all(|v| (0.0..=f_max).contains(v)), "targets {:?} after {a:?}", info.target_forces);
                let warned = WARNINGS.load(SeqCst) > w0 || data_warnings(&env) > 0;
                assert!(!warned || info.sim_unstable, "a MuJoCo warning without sim_unstable");
                if info.sim_unstable {
                    assert!(s.truncated && !s.terminated, "an unstable step did not truncate: {s:?}");
                }
                if s.terminated || s.truncated {
                    env.reset(if b.u8() % 2 == 0 { None } else { Some(b.u64()) }).expect("reset");
                    assert_eq!(data_warnings(&env), 0, "a reset left warnings");
                    assert!(env.observation().iter().all(|v| v.is_finite()));
                }
            }
        }
    }
}

/// The targets by name, for the fuzz binaries and the regression test.
pub const TARGETS: [(&str, fn(&[u8])); 8] = [
    ("quality_problem", quality_problem),
    ("quality_contacts", quality_contacts),
    ("dataset", dataset),
    ("static_model", static_model),
    ("dynamic_model", dynamic_model),
    ("dynamic_temporal", dynamic_temporal),
    ("mlp", mlp),
    ("env_step", env_steps),
];
