//! GraspEnv and VecEnv: determinism, the reward terms, the observation's structure, episode end
//! and bad input. With the shipped synergy models.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_env::{ActionType, EnvConfig, EnvError, GraspEnv, VecEnv};
use synergrasp_synergies::{GRASP_TYPES, NUM_CHANNELS};

fn random_action(rng: &mut ChaCha8Rng, dim: usize) -> Vec<f32> {
    (0..dim).map(|_| 2.0 * rng.random::<f32>() - 1.0).collect()
}

/// Everything an episode produces, as exact bits.
fn episode_record(env: &mut GraspEnv, seed: u64, rng: &mut ChaCha8Rng) -> Vec<String> {
    let mut out = vec![format!("{:?}", env.reset(Some(seed)).unwrap().iter().map(|v| v.to_bits()).collect::<Vec<_>>())];
    loop {
        let a = random_action(rng, env.action_dim());
        let s = env.step(&a).unwrap();
        out.push(format!("{:?} {} {} {}", env.observation().iter().map(|v| v.to_bits()).collect::<Vec<_>>(), s.reward.to_bits(), s.terminated, s.truncated));
        out.push(format!("{:?}", env.info()));
        if s.terminated || s.truncated {
            return out;
        }
    }
}

#[test]
fn same_seed_same_episodes_bit_for_bit() {
    for at in [ActionType::Dynamic, ActionType::Static, ActionType::Raw] {
        let cfg = EnvConfig { action_type: at, ..EnvConfig::default() };
        let (mut a, mut b) = (GraspEnv::new(cfg.clone()).unwrap(), GraspEnv::new(cfg).unwrap());
        let (mut ra, mut rb) = (ChaCha8Rng::seed_from_u64(7), ChaCha8Rng::seed_from_u64(7));
        let mut scenarios = std::collections::BTreeSet::new();
        for e in 0..10 {
            let x = episode_record(&mut a, 100 + e, &mut ra);
            let y = episode_record(&mut b, 100 + e, &mut rb);
            assert_eq!(x, y, "{at}: episode {e} differs");
            scenarios.insert(format!("{}/{}", a.info().object, a.info().grasp_type));
        }
        assert!(scenarios.len() > 3, "{at}: 10 seeds drew only {scenarios:?}");
        // a different seed gives a different episode
        let x = episode_record(&mut a, 1, &mut ChaCha8Rng::seed_from_u64(1));
        let y = episode_record(&mut b, 2, &mut ChaCha8Rng::seed_from_u64(1));
        assert_ne!(x, y);
    }
}

#[test]
fn vec_env_i_equals_a_single_env_seeded_seed_plus_i() {
    let cfg = EnvConfig { action_type: ActionType::Static, ..EnvConfig::default() };
    let n = 3;
    let mut venv = VecEnv::new(cfg.clone(), n).unwrap();
    let mut singles: Vec<GraspEnv> = (0..n).map(|_| GraspEnv::new(cfg.clone()).unwrap()).collect();
    let obs = venv.reset(Some(40)).unwrap().to_vec();
    let d = singles[0].observation_dim();
    for (i, s) in singles.iter_mut().enumerate() {
        assert_eq!(s.reset(Some(40 + i as u64)).unwrap(), &obs[i * d..(i + 1) * d]);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut finished = 0;
    // 10 episodes' worth of steps for each: 46 steps at most per episode
    for _ in 0..(10 * 46) / 3 {
        let actions: Vec<f32> = (0..n).flat_map(|_| random_action(&mut rng, singles[0].action_dim())).collect();
        venv.step(&actions).unwrap();
        for (i, s) in singles.iter_mut().enumerate() {
            let st = s.step(&actions[i * 8..(i + 1) * 8]).unwrap();
            let slot = &venv.slots()[i];
            assert_eq!((slot.reward.to_bits(), slot.terminated, slot.truncated), (st.reward.to_bits(), st.terminated, st.truncated));
            assert_eq!(format!("{:?}", slot.info), format!("{:?}", s.info()));
            if st.terminated || st.truncated {
                finished += 1;
                assert_eq!(slot.terminal_observation, s.observation());
                s.reset(None).unwrap();
            } else {
                assert!(slot.terminal_observation.is_empty());
            }
            assert_eq!(&venv.observations()[i * d..(i + 1) * d], s.observation(), "env {i}");
        }
    }
    assert!(finished >= 6, "only {finished} episodes ended");
}

#[test]
fn reward_terms_sum_and_observation_slices_match_the_structure() {
    let mut env = GraspEnv::new(EnvConfig { action_type: ActionType::Raw, ..EnvConfig::default() }).unwrap();
    let st = env.observation_structure().to_vec();
    let mut next = 0;
    for s in &st {
        assert_eq!(s.start, next, "{} does not follow the previous slice", s.name);
        next += s.len;
    }
    assert_eq!(next, env.observation_dim());
    let slice = |name: &str| st.iter().find(|s| s.name == name).map(|s| s.start..s.start + s.len).unwrap();
    let f_max = env.action_map().max_force_n();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut nonzero = [0usize; 5];
    for e in 0..6 {
        env.reset(Some(e)).unwrap();
        loop {
            let a = random_action(&mut rng, 18);
            let s = env.step(&a).unwrap();
            let (i, o) = (*env.info(), env.observation().to_vec());
            assert_eq!(s.reward, i.reward_quality + i.reward_epsilon + i.reward_hold + i.reward_effort + i.reward_drop);
            // reward v1 (the default): v0's epsilon term is 0
            assert_eq!(i.reward_epsilon, 0.0);
            for (k, v) in [i.reward_quality, i.reward_epsilon, i.reward_hold, -i.reward_effort, -i.reward_drop].iter().enumerate() {
                assert!(*v >= 0.0, "term {k} has the wrong sign: {v}");
                nonzero[k] += (*v != 0.0) as usize;
            }
            for c in 0..NUM_CHANNELS {
                assert_eq!(o[slice("measured_forces")][c], (i.measured_forces[c] / f_max) as f32);
                assert_eq!(o[slice("target_forces")][c], (i.target_forces[c] / f_max) as f32);
                // raw absolute: target = (a + 1) / 2 F_max
                assert!((i.target_forces[c] - (a[c] as f64 + 1.0) / 2.0 * f_max).abs() < 1e-5 * f_max);
            }
            assert_eq!(&o[slice("previous_action")], &a[..]);
            assert_eq!(o[slice("phase")][0], (i.step as f64 / 46.0) as f32);
            let onehot = &o[slice("grasp_type")];
            let g = GRASP_TYPES.iter().position(|g| g.name == i.grasp_type).unwrap();
            assert!(onehot.iter().enumerate().all(|(k, &v)| v == if k == g { 1.0 } else { 0.0 }));
            let q = &o[slice("object_quat")];
            assert!((q.iter().map(|v| v * v).sum::<f32>() - 1.0).abs() < 1e-5);
            assert!(o.iter().all(|v| v.is_finite()));
            if s.terminated || s.truncated {
                break;
            }
        }
    }
    assert!(nonzero[0] > 0 && nonzero[3] > 0, "the quality and effort terms never counted: {nonzero:?}");
}

#[test]
fn an_open_hand_drops_the_object_and_the_episode_terminates() {
    // raw absolute a = -1: every target 0 N; the mount lifts, the object stays on the table
    let mut env = GraspEnv::new(EnvConfig { action_type: ActionType::Raw, object: Some("can".into()), ..EnvConfig::default() }).unwrap();
    env.reset(Some(0)).unwrap();
    let a = [-1.0f32; 18];
    let mut last = None;
    for i in 0..46 {
        let s = env.step(&a).unwrap();
        if s.terminated || s.truncated {
            last = Some((i, s));
            break;
        }
    }
    let (i, s) = last.expect("the episode ended");
    assert!(s.terminated && !s.truncated, "{s:?}");
    assert!(i >= 31 && i < 45, "dropped at step {i}");
    let info = env.info();
    assert!(info.dropped && !info.is_success && info.displacement_m > 0.03);
    assert_eq!(info.reward_drop, -env.config().drop_weight);
    assert!(matches!(env.step(&a), Err(EnvError::NeedsReset { .. })));
}

#[test]
fn a_whole_episode_is_46_steps_and_truncates() {
    let mut env = GraspEnv::new(EnvConfig { object: Some("card".into()), ..EnvConfig::default() }).unwrap();
    env.reset(Some(0)).unwrap();
    let mut policy_action = vec![0.0f32; 8];
    for i in 0..46 {
        env.action_map().prior_action(env.grasp_type().index, env.step_index(), &mut policy_action);
        let s = env.step(&policy_action).unwrap();
        assert_eq!(s.truncated, i == 45, "step {i}: {s:?}");
        if s.terminated {
            panic!("the card was dropped at step {i}");
        }
    }
}

#[test]
fn bad_input_is_an_error_and_changes_nothing() {
    let cfg = EnvConfig { action_type: ActionType::Static, synergies: 4, ..EnvConfig::default() };
    let mut env = GraspEnv::new(cfg.clone()).unwrap();
    assert!(matches!(env.step(&[0.0; 4]), Err(EnvError::NeedsReset { .. })));
    let mut twin = GraspEnv::new(cfg).unwrap();
    env.reset(Some(5)).unwrap();
    twin.reset(Some(5)).unwrap();
    for bad in [vec![0.0f32; 3], vec![0.0; 8], vec![0.0, f32::NAN, 0.0, 0.0], vec![f32::INFINITY, 0.0, 0.0, 0.0]] {
        let e = env.step(&bad).unwrap_err();
        assert!(matches!(e, EnvError::InvalidAction { .. }), "{e}");
        let m = e.to_string();
        assert!(m.contains("action"), "{m}");
    }
    let a = [0.3f32, -0.2, 0.1, 0.9];
    for _ in 0..5 {
        let (x, y) = (env.step(&a).unwrap(), twin.step(&a).unwrap());
        assert_eq!(x, y);
        assert_eq!(env.observation(), twin.observation());
    }
    for (json, field) in [
        (r#"{"action_type": "joint"}"#, "action_type"),
        (r#"{"frame_skipp": 3}"#, "frame_skip"),
        (r#"{"object": "spoon"}"#, "marker"),
        (r#"{"grasp_type": "lateral", "object": "bowl"}"#, "bowl"),
        (r#"{"frame_skip": 0}"#, "frame_skip"),
        (r#"{"mass_scale_range": [1.2, 0.8]}"#, "mass_scale_range"),
    ] {
        let e = EnvConfig::from_json(json).and_then(GraspEnv::new).err().unwrap_or_else(|| panic!("{json} was accepted"));
        assert!(e.to_string().contains(field), "{json}: {e}");
    }
}

#[test]
fn unstable_physics_truncates_with_a_finite_observation() {
    let mut env = GraspEnv::new(EnvConfig { object: Some("marker".into()), ..EnvConfig::default() }).unwrap();
    env.reset(Some(1)).unwrap();
    env.step(&[0.0; 8]).unwrap();
    let w = env.world_mut();
    let dof = w.data.qvel().len() - 1;
    w.data.qvel_mut()[dof] = f64::NAN;
    let s = env.step(&[0.0; 8]).unwrap();
    assert!(s.truncated && !s.terminated, "{s:?}");
    assert!(env.info().sim_unstable);
    assert!(env.observation().iter().all(|v| v.is_finite()));
    // and the next episode is normal
    env.reset(Some(1)).unwrap();
    let s = env.step(&[0.0; 8]).unwrap();
    assert!(!s.truncated && !env.info().sim_unstable);
}

#[test]
fn residual_zero_is_the_human_prior_in_every_space() {
    for at in [ActionType::Dynamic, ActionType::Static, ActionType::Raw] {
        let abs = EnvConfig { action_type: at, object: Some("box".into()), grasp_type: Some("parallel_extension".into()), ..EnvConfig::default() };
        let res = EnvConfig { action_mode: synergrasp_env::ActionMode::Residual, ..abs.clone() };
        let (mut a, mut r) = (GraspEnv::new(abs).unwrap(), GraspEnv::new(res).unwrap());
        a.reset(Some(3)).unwrap();
        r.reset(Some(3)).unwrap();
        let mut act = vec![0.0f32; a.action_dim()];
        let zero = vec![0.0f32; a.action_dim()];
        for _ in 0..10 {
            a.action_map().prior_action(a.grasp_type().index, a.step_index(), &mut act);
            a.step(&act).unwrap();
            r.step(&zero).unwrap();
            let (ta, tr) = (a.info().target_forces, r.info().target_forces);
            // the absolute prior action is clipped to [-1, 1] and rounded to f32
            for c in 0..NUM_CHANNELS {
                assert!((ta[c] - tr[c]).abs() < 1e-3 * a.action_map().max_force_n(), "{at}: channel {c}: {} vs {}", ta[c], tr[c]);
            }
        }
    }
}
