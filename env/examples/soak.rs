//! Soak test of [`GraspEnv`]: many env steps with random (and some adversarial) actions and
//! resets, on several threads, checking as it goes that
//! - no observation, reward or info value is NaN or infinite, targets stay in [0, F_max], and the
//!   reward is the sum of its terms;
//! - every MuJoCo warning (caught by a `mju_user_warning` hook, per thread) happens in a step whose
//!   info says `sim_unstable`, that step ends the episode, and the next reset is clean (no warning
//!   counted in the data, a finite observation);
//! - bad actions (NaN, infinity, wrong length) are errors that change nothing;
//! - resident memory (VmRSS) grows less than `--max-rss-growth-mb` after the warm-up.
//!
//! Run by `scripts/soak` (not in CI):
//! `cargo run --release -p synergrasp-env --example soak -- --steps 1000000 --threads 2`.
//! Prints a JSON summary on stdout; exits 1 when a check failed.

use std::cell::Cell;
use std::ffi::{CStr, c_char};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_env::{ActionMode, ActionType, EnvConfig, EnvError, GraspEnv, SynergyModels};

thread_local! {
    static WARNINGS: Cell<u64> = const { Cell::new(0) };
}
static WARNING_TEXTS: Mutex<Vec<(String, u64)>> = Mutex::new(Vec::new());
/// Failed checks and unstable steps so far, over all workers (for the progress lines).
static FAILED: AtomicU64 = AtomicU64::new(0);
static UNSTABLE: AtomicU64 = AtomicU64::new(0);

/// MuJoCo's warning handler, replaced: counts per thread (the thread that called mj_step), keeps
/// the distinct messages (without their numbers) for the report.
unsafe extern "C" fn on_warning(msg: *const c_char) {
    WARNINGS.with(|w| w.set(w.get() + 1));
    // SAFETY: MuJoCo passes a NUL-terminated message
    let text = unsafe { CStr::from_ptr(msg) }.to_string_lossy();
    let kind: String = text.split(|c: char| c.is_ascii_digit()).next().unwrap_or("").trim().to_string();
    let mut t = WARNING_TEXTS.lock().unwrap_or_else(|e| e.into_inner());
    match t.iter_mut().find(|(k, _)| *k == kind) {
        Some((_, n)) => *n += 1,
        None => t.push((kind, 1)),
    }
}

fn warnings_here() -> u64 {
    WARNINGS.with(Cell::get)
}

fn rss_kb() -> u64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines().find_map(|l| l.strip_prefix("VmRSS:")).and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok()).unwrap_or(0)
}

#[derive(Default, Debug, Clone)]
struct Tally {
    steps: u64,
    episodes: u64,
    resets_mid_episode: u64,
    unstable: u64,
    warnings: u64,
    warnings_in_reset: u64,
    unreported_warnings: u64,
    terminated: u64,
    truncated: u64,
    bad_actions: u64,
    bad_action_not_rejected: u64,
    bad_action_changed_state: u64,
    extreme_actions: u64,
    non_finite: u64,
    out_of_range_targets: u64,
    reward_sum_mismatch: u64,
    unclean_resets: u64,
    unstable_not_ended: u64,
    errors: Vec<String>,
    unstable_by_object: Vec<(String, u64)>,
}

impl Tally {
    fn fail(&mut self, what: String) {
        FAILED.fetch_add(1, Ordering::Relaxed);
        if self.errors.len() < 20 {
            self.errors.push(what);
        }
    }
    fn add(&mut self, o: &Tally) {
        macro_rules! sum { ($($f:ident),*) => { $(self.$f += o.$f;)* } }
        sum!(steps, episodes, resets_mid_episode, unstable, warnings, warnings_in_reset, unreported_warnings, terminated, truncated, bad_actions,
            bad_action_not_rejected, bad_action_changed_state, extreme_actions, non_finite, out_of_range_targets, reward_sum_mismatch, unclean_resets,
            unstable_not_ended);
        self.errors.extend(o.errors.iter().cloned());
        for (k, n) in &o.unstable_by_object {
            match self.unstable_by_object.iter_mut().find(|(j, _)| j == k) {
                Some((_, m)) => *m += n,
                None => self.unstable_by_object.push((k.clone(), *n)),
            }
        }
    }
    fn failures(&self) -> u64 {
        self.unreported_warnings
            + self.bad_action_not_rejected
            + self.bad_action_changed_state
            + self.non_finite
            + self.out_of_range_targets
            + self.reward_sum_mismatch
            + self.unclean_resets
            + self.unstable_not_ended
            + self.warnings_in_reset
            + self.errors.len() as u64
    }
}

/// The configurations each worker cycles through, one environment each.
fn configs() -> Vec<EnvConfig> {
    vec![
        EnvConfig { action_type: ActionType::Dynamic, ..EnvConfig::default() },
        EnvConfig { action_type: ActionType::Static, action_mode: ActionMode::Residual, residual_scale: 3.0, ..EnvConfig::default() },
        EnvConfig { action_type: ActionType::Raw, ..EnvConfig::default() },
        EnvConfig { action_type: ActionType::Static, synergies: 3, size_scale_range: [0.97, 1.03], ..EnvConfig::default() },
    ]
}

const SPECIAL: [f32; 10] = [f32::MAX, f32::MIN, f32::MIN_POSITIVE, 1e-45, -1e-45, -0.0, 1e30, -1e30, 1.0, -1.0];

/// A random action: mostly uniform in [-1, 1], sometimes far outside it, bang-bang, or made of
/// extreme finite values (huge, subnormal, -0); `extreme` says whether it left [-1, 1].
fn action(rng: &mut ChaCha8Rng, dim: usize, out: &mut Vec<f32>) -> bool {
    out.clear();
    let r: f64 = rng.random();
    if r < 0.90 {
        out.extend((0..dim).map(|_| rng.random_range(-1.0f32..=1.0)));
        false
    } else if r < 0.94 {
        out.extend((0..dim).map(|_| rng.random_range(-100.0f32..100.0)));
        true
    } else if r < 0.97 {
        out.extend((0..dim).map(|_| if rng.random::<bool>() { 1.0 } else { -1.0 }));
        false
    } else {
        out.extend((0..dim).map(|_| SPECIAL[rng.random_range(0..SPECIAL.len())]));
        true
    }
}

fn bad_action(rng: &mut ChaCha8Rng, dim: usize) -> Vec<f32> {
    let mut a: Vec<f32> = (0..dim).map(|_| rng.random_range(-1.0f32..1.0)).collect();
    match rng.random_range(0..4) {
        0 => a[rng.random_range(0..dim)] = f32::NAN,
        1 => a[rng.random_range(0..dim)] = f32::INFINITY,
        2 => a[rng.random_range(0..dim)] = f32::NEG_INFINITY,
        _ => {
            let n = if rng.random::<bool>() { dim + 1 } else { dim - 1 };
            a.resize(n, 0.0);
        }
    }
    a
}

fn data_warnings(env: &GraspEnv) -> i64 {
    env.world().data.ffi().warning.iter().map(|w| w.number as i64).sum()
}

fn check_step(env: &GraspEnv, t: &mut Tally, f_max: f64, reward: f64, what: &str) {
    if let Some(i) = env.observation().iter().position(|v| !v.is_finite()) {
        t.non_finite += 1;
        t.fail(format!("{what}: observation[{i}] = {}", env.observation()[i]));
    }
    let info = env.info();
    let finite = reward.is_finite()
        && [info.epsilon, info.epsilon_unit, info.quality, info.displacement_m, info.reward_quality, info.reward_epsilon, info.reward_hold, info.reward_effort, info.reward_drop].iter().all(|v| v.is_finite())
        && info.measured_forces.iter().all(|v| v.is_finite());
    if !finite {
        t.non_finite += 1;
        t.fail(format!("{what}: non-finite reward or info: reward {reward}, {info:?}"));
    }
    if info.target_forces.iter().any(|v| !(0.0..=f_max).contains(v)) {
        t.out_of_range_targets += 1;
        t.fail(format!("{what}: target forces outside [0, {f_max}]: {:?}", info.target_forces));
    }
    if reward.to_bits() != info.reward().to_bits() {
        t.reward_sum_mismatch += 1;
        t.fail(format!("{what}: reward {reward} != sum of terms {}", info.reward()));
    }
}

fn worker(id: usize, steps: u64, models: std::sync::Arc<SynergyModels>, done: &AtomicU64, ready: &AtomicU64, stop: &AtomicBool) -> Tally {
    let mut t = Tally::default();
    let mut envs: Vec<GraspEnv> = configs().into_iter().map(|c| GraspEnv::with_models(c, models.clone()).expect("soak configurations are valid")).collect();
    ready.fetch_add(1, Ordering::SeqCst);
    let f_max = envs[0].action_map().max_force_n();
    let mut rng = ChaCha8Rng::seed_from_u64(0x50a6 + id as u64);
    let mut a = Vec::new();
    let mut k = 0;
    let mut unstable_objects: Vec<(String, u64)> = Vec::new();
    'episodes: while t.steps < steps && !stop.load(Ordering::Relaxed) {
        k = (k + 1) % envs.len();
        let env = &mut envs[k];
        let seed = if rng.random::<f64>() < 0.5 { Some(rng.random::<u64>()) } else { None };
        let w0 = warnings_here();
        if let Err(e) = env.reset(seed) {
            t.fail(format!("reset({seed:?}) failed: {e}"));
            continue;
        }
        let w_reset = warnings_here() - w0;
        t.warnings += w_reset;
        t.warnings_in_reset += w_reset;
        if data_warnings(env) != 0 || env.info().sim_unstable {
            t.unclean_resets += 1;
            t.fail(format!("reset({seed:?}) left {} warnings in the data", data_warnings(env)));
        }
        check_step(env, &mut t, f_max, 0.0, "reset");
        t.episodes += 1;
        let dim = env.action_dim();
        loop {
            if t.steps >= steps || stop.load(Ordering::Relaxed) {
                break 'episodes;
            }
            let r: f64 = rng.random();
            if r < 0.002 {
                // a bad action: an error, and the observation stays what it was
                t.bad_actions += 1;
                let before = env.observation().to_vec();
                let step_before = env.step_index();
                match env.step(&bad_action(&mut rng, dim)) {
                    Err(EnvError::InvalidAction { .. }) => {}
                    other => {
                        t.bad_action_not_rejected += 1;
                        t.fail(format!("a bad action gave {other:?}"));
                        continue 'episodes;
                    }
                }
                if env.observation() != &before[..] || env.step_index() != step_before {
                    t.bad_action_changed_state += 1;
                    t.fail("a rejected action changed the observation".into());
                }
                continue;
            }
            if r < 0.004 {
                t.resets_mid_episode += 1;
                continue 'episodes;
            }
            t.extreme_actions += action(&mut rng, dim, &mut a) as u64;
            let w0 = warnings_here();
            let s = match env.step(&a) {
                Ok(s) => s,
                Err(e) => {
                    t.fail(format!("step failed: {e}"));
                    continue 'episodes;
                }
            };
            t.steps += 1;
            if t.steps.is_multiple_of(100) {
                done.fetch_add(100, Ordering::Relaxed);
            }
            let w = warnings_here() - w0;
            t.warnings += w;
            let info = *env.info();
            check_step(env, &mut t, f_max, s.reward, "step");
            if w > 0 && !info.sim_unstable {
                t.unreported_warnings += w;
                t.fail(format!("{w} MuJoCo warning(s) in a step whose info has sim_unstable = false ({}/{})", info.object, info.grasp_type));
            }
            if info.sim_unstable {
                t.unstable += 1;
                UNSTABLE.fetch_add(1, Ordering::Relaxed);
                match unstable_objects.iter_mut().find(|(o, _)| o == info.object) {
                    Some((_, n)) => *n += 1,
                    None => unstable_objects.push((info.object.to_string(), 1)),
                }
                if !s.truncated || s.terminated {
                    t.unstable_not_ended += 1;
                    t.fail(format!("an unstable step did not truncate: {s:?}"));
                }
            }
            if s.terminated {
                t.terminated += 1;
            }
            if s.truncated {
                t.truncated += 1;
            }
            if s.terminated || s.truncated {
                continue 'episodes;
            }
        }
    }
    done.fetch_add(t.steps % 100, Ordering::Relaxed);
    t.unstable_by_object = unstable_objects;
    t
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    match args.iter().position(|a| a == name) {
        Some(i) => args.get(i + 1).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("{name} needs a value")),
        None => default,
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "-h" || a == "--help") {
        eprintln!("soak [--steps N (1000000)] [--threads T (2)] [--max-seconds S (3600)] [--warmup N (50000)] [--max-rss-growth-mb MB (5)]");
        return;
    }
    let steps: u64 = arg(&args, "--steps", 1_000_000);
    let threads: usize = arg(&args, "--threads", 2).max(1);
    let max_s: f64 = arg(&args, "--max-seconds", 3600.0);
    let warmup: u64 = arg(&args, "--warmup", 50_000u64.min(steps / 10));
    let max_growth_mb: f64 = arg(&args, "--max-rss-growth-mb", 5.0);
    // SAFETY: set once, before any MuJoCo call; the handler is thread-safe
    unsafe {
        mujoco_rs::mujoco_c::mju_user_warning = Some(on_warning);
    }
    let rss_start = rss_kb();
    let models = synergrasp_env::models::shipped().expect("shipped models");
    let done = AtomicU64::new(0);
    let ready = AtomicU64::new(0);
    let mut stepping_since: Option<Instant> = None;
    let stop = AtomicBool::new(false);
    let t0 = Instant::now();
    let per = steps.div_ceil(threads as u64);
    let mut samples: Vec<(u64, f64, u64)> = Vec::new();
    let mut baseline: Option<(u64, u64)> = None;
    let tallies: Vec<Tally> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|i| {
                let (m, d, r, st) = (models.clone(), &done, &ready, &stop);
                s.spawn(move || worker(i, per.min(steps - per * i as u64), m, d, r, st))
            })
            .collect();
        let mut last_print = Instant::now();
        while !handles.iter().all(|h| h.is_finished()) {
            std::thread::sleep(Duration::from_millis(200));
            if stepping_since.is_none() && ready.load(Ordering::SeqCst) == threads as u64 {
                stepping_since = Some(Instant::now());
            }
            let (n, el, rss) = (done.load(Ordering::Relaxed), t0.elapsed().as_secs_f64(), rss_kb());
            if baseline.is_none() && n >= warmup {
                baseline = Some((n, rss));
            }
            if samples.last().is_none_or(|l| el - l.1 >= 5.0) {
                samples.push((n, el, rss));
            }
            if last_print.elapsed().as_secs_f64() >= 60.0 {
                last_print = Instant::now();
                eprintln!("[soak] {n} steps, {el:.0} s, VmRSS {rss} kB, {} unstable steps, {} failed checks", UNSTABLE.load(Ordering::Relaxed), FAILED.load(Ordering::Relaxed));
            }
            if el > max_s {
                stop.store(true, Ordering::Relaxed);
            }
        }
        handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Tally { errors: vec!["a worker panicked".into()], ..Tally::default() })).collect()
    });
    let elapsed = t0.elapsed().as_secs_f64();
    let stepping = stepping_since.map_or(elapsed, |s| s.elapsed().as_secs_f64());
    let rss_end = rss_kb();
    let mut t = Tally::default();
    for x in &tallies {
        t.add(x);
    }
    let (warm_steps, rss_warm) = baseline.unwrap_or((0, rss_end));
    let rss_max_after = samples.iter().filter(|s| s.0 >= warm_steps).map(|s| s.2).chain([rss_end]).max().unwrap_or(rss_end);
    let growth_mb = (rss_end as f64 - rss_warm as f64) / 1024.0;
    let max_growth_seen = (rss_max_after as f64 - rss_warm as f64) / 1024.0;
    // the largest RSS after the warm-up counts (at the end, finished workers have freed their envs)
    let rss_ok = max_growth_seen < max_growth_mb && growth_mb < max_growth_mb && baseline.is_some();
    let complete = t.steps >= steps;
    let texts = WARNING_TEXTS.lock().unwrap_or_else(|e| e.into_inner()).clone();
    let ok = t.failures() == 0 && rss_ok;
    let q = |s: &str| serde_json::to_string(s).unwrap_or_default();
    println!("{{");
    println!("  \"steps\": {}, \"target_steps\": {steps}, \"complete\": {complete}, \"threads\": {threads}, \"seconds\": {elapsed:.1}, \"construction_s\": {:.1}, \"steps_per_s\": {:.1},", t.steps, elapsed - stepping, t.steps as f64 / stepping);
    println!("  \"episodes\": {}, \"terminated\": {}, \"truncated\": {}, \"resets_mid_episode\": {},", t.episodes, t.terminated, t.truncated, t.resets_mid_episode);
    println!("  \"sim_unstable_steps\": {}, \"unstable_by_object\": {{{}}},", t.unstable, t.unstable_by_object.iter().map(|(o, n)| format!("{}: {n}", q(o))).collect::<Vec<_>>().join(", "));
    println!("  \"mujoco_warnings\": {}, \"warning_kinds\": {{{}}}, \"warnings_in_reset\": {}, \"unreported_warnings\": {},", t.warnings, texts.iter().map(|(k, n)| format!("{}: {n}", q(k))).collect::<Vec<_>>().join(", "), t.warnings_in_reset, t.unreported_warnings);
    println!("  \"extreme_finite_actions\": {}, \"bad_actions\": {}, \"bad_action_not_rejected\": {}, \"bad_action_changed_state\": {},", t.extreme_actions, t.bad_actions, t.bad_action_not_rejected, t.bad_action_changed_state);
    println!("  \"non_finite\": {}, \"out_of_range_targets\": {}, \"reward_sum_mismatch\": {}, \"unclean_resets\": {}, \"unstable_not_ended\": {},", t.non_finite, t.out_of_range_targets, t.reward_sum_mismatch, t.unclean_resets, t.unstable_not_ended);
    println!("  \"rss_start_kb\": {rss_start}, \"rss_after_warmup_kb\": {rss_warm}, \"warmup_steps\": {warm_steps}, \"rss_end_kb\": {rss_end}, \"rss_max_after_warmup_kb\": {rss_max_after}, \"rss_growth_mb\": {growth_mb:.3}, \"rss_max_growth_mb\": {max_growth_seen:.3},");
    println!("  \"rss_samples\": [{}],", samples.iter().map(|(n, s, r)| format!("[{n}, {s:.0}, {r}]")).collect::<Vec<_>>().join(", "));
    println!("  \"errors\": [{}],", t.errors.iter().map(|e| q(e)).collect::<Vec<_>>().join(", "));
    println!("  \"ok\": {ok}");
    println!("}}");
    if !ok {
        std::process::exit(1);
    }
}
