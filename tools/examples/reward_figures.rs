//! The figures behind reward v1 (docs/decisions/reward.md): the candidate quality terms and the
//! returns of both reward versions, for the human prior, for the prior's forces squeezed harder,
//! and for random forces.
//!
//! `cargo run --release -p synergrasp-tools --example reward_figures -- pairs [EPISODES]`
//!   per default (object, grasp type) pair, the human prior in the default (dynamic) space,
//!   residual mode: hold rate, the last step's epsilon (/ F_max), epsilon_unit, epsilon / the
//!   largest force (v1's quality), epsilon / the total normal force, and the mean returns of v0
//!   and v1 with v1's terms.
//! `... -- squeeze [EPISODES]`
//!   the raw-space human prior on the can's large diameter with every target multiplied by 1, 2
//!   1.5, 2 and 3 (clipped at F_max): the same figures.
//! `... -- random [EPISODES]`
//!   raw space, all default pairs: random actions against the human prior, mean and standard
//!   deviation of the return per episode, both versions (sizes the test of that claim).
//!
//! Episode e of each run is reset with seed e.

use synergrasp_env::{ActionMode, ActionType, EnvConfig, GraspEnv, RewardVersion};
use synergrasp_policies::{HumanPrior, Policy, Random};

#[derive(Default, Clone, Copy)]
struct Sums {
    n: f64,
    held: f64,
    eps: f64,
    unit: f64,
    quality: f64,
    per_total: f64,
    ret: f64,
    ret2: f64,
    quality_term: f64,
    hold_term: f64,
    effort_term: f64,
    drop_term: f64,
}

/// Runs one episode; `scale` multiplies a raw-space action's targets. Returns the figures of
/// the last step and the return.
fn episode(env: &mut GraspEnv, policy: &mut dyn Policy, seed: u64, scale: f64, s: &mut Sums) {
    let mut obs = env.reset(Some(seed)).unwrap().to_vec();
    policy.reset(env).unwrap();
    let mut a = vec![0.0f32; env.action_dim()];
    let (mut ret, mut terms) = (0.0, [0.0; 4]);
    loop {
        policy.act(env, &obs, &mut a).unwrap();
        if scale != 1.0 {
            // raw absolute: target = (a + 1) / 2 F_max
            for v in a.iter_mut() {
                *v = ((*v as f64 + 1.0) * scale - 1.0).min(1.0) as f32;
            }
        }
        let st = env.step(&a).unwrap();
        obs = env.observation().to_vec();
        let i = *env.info();
        ret += st.reward;
        terms[0] += i.reward_quality + i.reward_epsilon;
        terms[1] += i.reward_hold;
        terms[2] += i.reward_effort;
        terms[3] += i.reward_drop;
        if st.terminated || st.truncated {
            break;
        }
    }
    let i = *env.info();
    let w = env.world();
    let total: f64 = {
        let mut hc = Vec::new();
        synergrasp_env::contacts::object_contacts(&w.data, w.ids.object_body, &w.ids.hand_bodies, &mut hc);
        hc.iter().map(|h| h.contact.force).sum::<f64>() / env.action_map().max_force_n()
    };
    s.n += 1.0;
    s.held += i.is_success as u8 as f64;
    s.eps += i.epsilon;
    s.unit += i.epsilon_unit;
    s.quality += i.quality;
    s.per_total += if total > 0.0 { i.epsilon / total } else { 0.0 };
    s.ret += ret;
    s.ret2 += ret * ret;
    s.quality_term += terms[0];
    s.hold_term += terms[1];
    s.effort_term += terms[2];
    s.drop_term += terms[3];
}

fn run(cfg: &EnvConfig, policy: &mut dyn Policy, episodes: u64, scale: f64) -> (Sums, Sums) {
    let mut out = [Sums::default(); 2];
    for (k, version) in [RewardVersion::V0, RewardVersion::V1].into_iter().enumerate() {
        let mut env = GraspEnv::new(EnvConfig { reward: version, ..cfg.clone() }).unwrap();
        for e in 0..episodes {
            episode(&mut env, policy, e, scale, &mut out[k]);
        }
    }
    (out[0], out[1])
}

fn row(label: &str, v0: &Sums, v1: &Sums) {
    let n = v1.n;
    println!(
        "| {label} | {:.0} % | {:.4} | {:.4} | {:.4} | {:.4} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
        100.0 * v1.held / n,
        v1.eps / n,
        v1.unit / n,
        v1.quality / n,
        v1.per_total / n,
        v0.ret / n,
        v1.ret / n,
        v1.quality_term / n,
        v1.hold_term / n,
        v1.effort_term / n,
        v1.drop_term / n
    );
}

const HEADER: &str = "| pair | held | epsilon (/F_max) | epsilon_unit | quality (eps / max f) | eps / total f | v0 return | v1 return | v1 quality | v1 success | v1 effort | v1 drop |\n|---|---|---|---|---|---|---|---|---|---|---|---|";

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(String::as_str).unwrap_or("pairs");
    let episodes: u64 = args.get(2).map(|s| s.parse().expect("EPISODES is a number")).unwrap_or(4);
    match what {
        "pairs" => {
            let base = EnvConfig { action_mode: ActionMode::Residual, ..EnvConfig::default() };
            let pairs = GraspEnv::new(base.clone()).unwrap().scenarios();
            println!("{HEADER}");
            for (o, g) in pairs {
                let cfg = EnvConfig { object: Some(o.into()), grasp_type: Some(g.into()), ..base.clone() };
                let (v0, v1) = run(&cfg, &mut HumanPrior, episodes, 1.0);
                row(&format!("{o}/{g}"), &v0, &v1);
            }
        }
        "squeeze" => {
            let cfg = EnvConfig { action_type: ActionType::Raw, object: Some("can".into()), grasp_type: Some("large_diameter".into()), ..EnvConfig::default() };
            println!("{HEADER}");
            for scale in [1.0, 1.5, 2.0, 3.0] {
                let (v0, v1) = run(&cfg, &mut HumanPrior, episodes, scale);
                row(&format!("can/large_diameter x {scale}"), &v0, &v1);
            }
        }
        "random" => {
            let cfg = EnvConfig { action_type: ActionType::Raw, ..EnvConfig::default() };
            println!("{HEADER}");
            let mut random = Random::new(0);
            for (name, policy) in [("human prior", &mut HumanPrior as &mut dyn Policy), ("random", &mut random)] {
                let (v0, v1) = run(&cfg, policy, episodes, 1.0);
                row(name, &v0, &v1);
                let sd = |s: &Sums| (s.ret2 / s.n - (s.ret / s.n).powi(2)).max(0.0).sqrt();
                println!("  {name}: v0 return {:.2} sd {:.2}; v1 return {:.2} sd {:.2} over {} episodes", v0.ret / v0.n, sd(&v0), v1.ret / v1.n, sd(&v1), v1.n);
            }
        }
        _ => panic!("pairs, squeeze or random"),
    }
}
