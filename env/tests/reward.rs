//! What reward v1 means (see `GraspEnv`'s "Rewards"): its quality does not grow with squeeze,
//! among grasps that hold the better quality earns more, and random raw forces earn less than
//! the human prior. Also: the versions' weights are checked, and v0 is the first release's.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_env::contacts::object_contacts;
use synergrasp_env::{ActionType, EnvConfig, GraspEnv, RewardVersion};
use synergrasp_quality::{Contact, QualitySolver};

/// Relative tolerance of "unchanged to rounding" (as in quality/tests/quality_scale_free.rs: the
/// exact search agrees with itself to some 1e-11 on points scaled by one factor).
const SCALE_REL_TOL: f64 = 1e-9;

/// The human prior's action at the current step.
fn prior(env: &GraspEnv, a: &mut [f32]) {
    env.action_map().prior_action(env.grasp_type().index, env.step_index(), a);
}

struct Episode {
    ret: f64,
    quality_term: f64,
    effort_term: f64,
    hold_term: f64,
    held: bool,
}

fn run(env: &mut GraspEnv, seed: u64, mut act: impl FnMut(&GraspEnv, &mut [f32])) -> Episode {
    env.reset(Some(seed)).unwrap();
    let mut a = vec![0.0f32; env.action_dim()];
    let mut e = Episode { ret: 0.0, quality_term: 0.0, effort_term: 0.0, hold_term: 0.0, held: false };
    loop {
        act(env, &mut a);
        let s = env.step(&a).unwrap();
        let i = env.info();
        e.ret += s.reward;
        e.quality_term += i.reward_quality;
        e.effort_term += i.reward_effort;
        e.hold_term += i.reward_hold;
        if s.terminated || s.truncated {
            e.held = i.is_success;
            return e;
        }
    }
}

#[test]
fn scaling_the_contact_forces_of_real_grasps_leaves_the_quality_unchanged() {
    let mut solver = QualitySolver::new();
    let mut checked = 0;
    for (object, grasp) in [("can", "large_diameter"), ("tennis_ball", "prismatic_3_finger"), ("box", "parallel_extension")] {
        // no friction or size randomisation, so that the world's own quality parameters are the env's
        let cfg = EnvConfig {
            action_type: ActionType::Raw,
            object: Some(object.into()),
            grasp_type: Some(grasp.into()),
            friction_scale_range: [1.0, 1.0],
            size_scale_range: [1.0, 1.0],
            ..EnvConfig::default()
        };
        let mut env = GraspEnv::new(cfg).unwrap();
        env.reset(Some(0)).unwrap();
        let f_max = env.action_map().max_force_n();
        let mut a = vec![0.0f32; 18];
        let mut hc = Vec::new();
        loop {
            prior(&env, &mut a);
            let s = env.step(&a).unwrap();
            let w = env.world();
            object_contacts(&w.data, w.ids.object_body, &w.ids.hand_bodies, &mut hc);
            let contacts: Vec<Contact> = hc.iter().map(|h| Contact { force: h.contact.force / f_max, ..h.contact }).collect();
            let params = w.quality_params();
            let q = solver.epsilon_relative(&contacts, &params).unwrap();
            // the env reports this very figure
            assert!((env.info().quality - q).abs() <= SCALE_REL_TOL * q, "{object}/{grasp}: info {} vs {q}", env.info().quality);
            if q > 0.0 {
                checked += 1;
                let e = solver.epsilon(&contacts, &params).unwrap();
                for factor in [0.5, 2.0, 3.0, 10.0] {
                    let scaled: Vec<Contact> = contacts.iter().map(|c| Contact { force: c.force * factor, ..*c }).collect();
                    let qs = solver.epsilon_relative(&scaled, &params).unwrap();
                    assert!((qs - q).abs() <= SCALE_REL_TOL * q, "{object}/{grasp} step {}: x{factor} gives {qs}, not {q}", env.step_index());
                    // reward v0's epsilon grows with the squeeze
                    let es = solver.epsilon(&scaled, &params).unwrap();
                    assert!((es - factor * e).abs() <= SCALE_REL_TOL * factor * e);
                }
            }
            if s.terminated || s.truncated {
                break;
            }
        }
    }
    assert!(checked >= 30, "only {checked} steps in force closure: the test would say little");
}

#[test]
fn among_grasps_that_hold_the_better_quality_earns_more() {
    // The tripod's human prior on four objects: the same targets, so the same effort; the
    // contacts, and so the quality, differ with the object.
    let mut held = Vec::new();
    for object in ["marker", "tennis_ball", "apple", "wood_block"] {
        let cfg = EnvConfig { action_type: ActionType::Raw, object: Some(object.into()), grasp_type: Some("tripod".into()), ..EnvConfig::default() };
        let mut env = GraspEnv::new(cfg).unwrap();
        for seed in 0..2 {
            let e = run(&mut env, seed, prior);
            if e.held {
                held.push((format!("{object} seed {seed}"), e));
            }
        }
    }
    assert!(held.len() >= 4, "only {} tripod episodes held", held.len());
    let effort = held[0].1.effort_term;
    for (name, e) in &held {
        assert!((e.effort_term - effort).abs() <= 1e-9 * effort.abs(), "{name}: effort {} vs {effort}", e.effort_term);
    }
    let mut distinct = 0;
    for (na, a) in &held {
        for (nb, b) in &held {
            if a.quality_term > b.quality_term * (1.0 + 1e-6) {
                distinct += 1;
                assert!(a.ret > b.ret, "{na} has the better quality ({} vs {}) but earns {} vs {nb}'s {}", a.quality_term, b.quality_term, a.ret, b.ret);
            }
        }
    }
    assert!(distinct >= 3, "the held grasps' qualities hardly differ: the test would say little");
}

/// Episodes per policy: the measured returns (docs/decisions/reward.md, `reward_figures random
/// 40`) are 19.6 (sd 18.6) for the prior and -1.3 (sd 15.1) for random forces, so with 20 each the
/// difference is about 3.9 of its standard errors: a chance failure has a probability near 5e-5.
const EPISODES: u64 = 20;

#[test]
fn random_raw_forces_earn_less_than_the_human_prior_on_average() {
    let cfg = EnvConfig { action_type: ActionType::Raw, ..EnvConfig::default() };
    let mut env = GraspEnv::new(cfg).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (mut prior_sum, mut random_sum) = (0.0, 0.0);
    for seed in 0..EPISODES {
        prior_sum += run(&mut env, seed, prior).ret;
        random_sum += run(&mut env, seed, |_, a| a.iter_mut().for_each(|v| *v = 2.0 * rng.random::<f32>() - 1.0)).ret;
    }
    let (p, r) = (prior_sum / EPISODES as f64, random_sum / EPISODES as f64);
    assert!(p > r, "the human prior's mean return {p:.2} is not above random forces' {r:.2}");
}

#[test]
fn reward_v0_is_the_first_release_s_and_the_versions_weights_are_checked() {
    let cfg = EnvConfig { action_type: ActionType::Raw, object: Some("can".into()), grasp_type: Some("large_diameter".into()), ..EnvConfig::default() };
    let mut v0 = GraspEnv::new(EnvConfig { reward: RewardVersion::V0, ..cfg.clone() }).unwrap();
    let mut v1 = GraspEnv::new(cfg.clone()).unwrap();
    let (e0, e1) = (run(&mut v0, 0, prior), run(&mut v1, 0, prior));
    // the same physics: only the reward differs
    assert_eq!(v0.info().measured_forces, v1.info().measured_forces);
    assert_eq!(e0.effort_term, e1.effort_term);
    assert_eq!(e0.quality_term, 0.0);
    assert!(e1.quality_term > 0.0);
    // v0's hold term is 1 per lifting step held; v1's success bonus is paid once
    assert!(e0.held && e1.held);
    assert!(e0.hold_term > 10.0, "{}", e0.hold_term);
    assert_eq!(e1.hold_term, cfg.success_weight);
    for (field, c) in [
        ("epsilon_weight", EnvConfig { epsilon_weight: 5.0, ..cfg.clone() }),
        ("hold_weight", EnvConfig { hold_weight: 2.0, ..cfg.clone() }),
        ("quality_weight", EnvConfig { reward: RewardVersion::V0, quality_weight: 1.0, ..cfg.clone() }),
        ("success_weight", EnvConfig { reward: RewardVersion::V0, success_weight: 1.0, ..cfg.clone() }),
    ] {
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains(field) && e.contains("reward"), "{e}");
    }
    let e = EnvConfig::from_json(r#"{"reward": "v2"}"#).unwrap_err().to_string();
    assert!(e.contains("reward") && e.contains("v0") && e.contains("v1"), "{e}");
    let c = EnvConfig::from_json(r#"{"reward": "v0", "epsilon_weight": 3.0}"#).unwrap();
    assert_eq!((c.reward, c.epsilon_weight), (RewardVersion::V0, 3.0));
}
