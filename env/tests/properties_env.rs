//! Property tests (proptest) of the invariants the hardening issue names that
//! `quality/tests/quality_properties.rs` does not already cover (it has translation invariance of epsilon and
//! rotation invariance of epsilon_cone):
//! - epsilon, epsilon_unit and epsilon_cone are 0 without force closure;
//! - the decoders give finite frames for any finite input of the action box, and the action map
//!   gives finite targets in [0, F_max] for any finite action (huge and subnormal included), also
//!   through `GraspEnv::step`;
//! - VecEnv environment i equals a single environment seeded seed + i, for arbitrary seeds.
//!
//! The environments are built once per test and the seed varied (building one costs seconds).

use std::cell::RefCell;
use std::sync::Arc;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use synergrasp_env::actions::ActionMap;
use synergrasp_env::{ActionMode, ActionType, EnvConfig, GraspEnv, SynergyModels, VecEnv};
use synergrasp_quality::{Contact, QualityParams, QualitySolver};
use synergrasp_synergies::dynamic::LATENT;
use synergrasp_synergies::{GRASP_TYPES, NUM_CHANNELS, NUM_STEPS};

fn models() -> Arc<SynergyModels> {
    synergrasp_env::models::shipped().expect("shipped models")
}

/// Any finite f32: normal, subnormal, zero, of either sign, up to f32::MAX.
fn finite_f32() -> impl Strategy<Value = f32> {
    use proptest::num::f32 as f;
    prop_oneof![
        3 => -1.5f32..1.5,
        1 => f::POSITIVE | f::NEGATIVE | f::NORMAL | f::SUBNORMAL | f::ZERO,
        1 => prop::sample::select(vec![f32::MAX, f32::MIN, f32::MIN_POSITIVE, -f32::MIN_POSITIVE, 1e-45, -1e-45, -0.0, 1.0, -1.0]),
    ]
}

fn unit3(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / l, v[1] / l, v[2] / l]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// A unit vector at angle `alpha` from the unit `axis`, turned by `phi` about it.
fn tilted(axis: [f64; 3], alpha: f64, phi: f64) -> [f64; 3] {
    let helper = if axis[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let e1 = unit3(cross(axis, helper));
    let e2 = cross(axis, e1);
    std::array::from_fn(|k| alpha.cos() * axis[k] + alpha.sin() * (phi.cos() * e1[k] + phi.sin() * e2[k]))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Every friction-cone edge d = n + mu t has u . d >= cos(a) - mu sin(a) > 0 when each normal
    /// is within a < atan(1 / mu) of one direction u: no force can pull along -u, so there is no
    /// closure, whatever the positions, forces and cone resolution.
    #[test]
    fn epsilon_is_zero_when_all_cones_lie_in_a_half_space(
        axis in prop::array::uniform3(-1.0f64..1.0).prop_filter("not tiny", |v| v.iter().map(|x| x * x).sum::<f64>() > 0.01),
        mu in 0.0f64..2.0,
        cone_edges in 3usize..17,
        contacts in prop::collection::vec((prop::array::uniform3(-0.1f64..0.1), 0.0f64..0.98, 0.0f64..std::f64::consts::TAU, 0.0f64..10.0), 1..24),
        center in prop::array::uniform3(-0.05f64..0.05),
        torque_scale in 0.1f64..100.0,
    ) {
        let u = unit3(axis);
        let a_max = (1.0 / mu).atan();
        let cs: Vec<Contact> = contacts.iter().map(|&(p, frac, phi, f)| Contact { position: p, normal: tilted(u, frac * a_max, phi), force: f }).collect();
        let params = QualityParams { friction: mu, cone_edges, center, torque_scale };
        let q = QualitySolver::new().evaluate(&cs, &params).unwrap();
        prop_assert_eq!((q.epsilon, q.epsilon_unit, q.epsilon_cone, q.force_closure), (0.0, 0.0, 0.0, false), "{:?}", q);
    }

    /// Without friction each contact adds one wrench point: fewer than 7 points cannot hold the
    /// origin of R^6 in their hull's interior.
    #[test]
    fn epsilon_is_zero_for_six_or_fewer_frictionless_contacts(
        contacts in prop::collection::vec((prop::array::uniform3(-0.1f64..0.1), prop::array::uniform3(-1.0f64..1.0), 0.01f64..10.0), 0..7),
        cone_edges in 3usize..9,
    ) {
        let cs: Vec<Contact> = contacts
            .iter()
            .filter(|c| c.1.iter().map(|x| x * x).sum::<f64>() > 1e-6)
            .map(|&(p, n, f)| Contact { position: p, normal: n, force: f })
            .collect();
        let params = QualityParams { friction: 0.0, cone_edges, ..QualityParams::default() };
        let q = QualitySolver::new().evaluate(&cs, &params).unwrap();
        prop_assert_eq!((q.epsilon, q.epsilon_unit, q.epsilon_cone), (0.0, 0.0, 0.0));
    }

    /// f = mu + W_k^T s is finite for every k and any s in a box far wider than the action
    /// box (+-1e4 against the human-like +-3 sd).
    #[test]
    fn static_decoder_is_finite_in_a_wide_box(k in 1usize..=NUM_CHANNELS, s in prop::collection::vec(-1e4f32..1e4, NUM_CHANNELS)) {
        let pca = models().static_model.pca.with_k(k).unwrap();
        let mut out = [0.0f32; NUM_CHANNELS];
        pca.decode_into(&s[..k], &mut out);
        prop_assert!(out.iter().all(|v| v.is_finite()), "{:?}", out);
    }

    /// The LSTM decoder, stepped through a whole episode of latents in +-1e4, stays finite.
    #[test]
    fn dynamic_decoder_is_finite_over_an_episode(latents in prop::collection::vec(prop::array::uniform8(-1e4f32..1e4), NUM_STEPS)) {
        let mut d = models().dynamic.decoder();
        for s in &latents {
            let f = d.step(s);
            prop_assert!(f.iter().all(|v| v.is_finite()), "{:?}", f);
        }
    }
}

/// Every action space and mode: any finite action sequence decodes to targets in [0, F_max].
#[test]
fn action_map_targets_are_finite_and_in_range_for_any_finite_action() {
    let models = models();
    let f_max = models.static_model.max_force_n;
    for (at, k) in [(ActionType::Dynamic, 8), (ActionType::Static, 8), (ActionType::Static, 2), (ActionType::Static, 18), (ActionType::Raw, 8)] {
        for mode in [ActionMode::Absolute, ActionMode::Residual] {
            let cfg = EnvConfig { action_type: at, synergies: k, action_mode: mode, residual_scale: 4.0, ..EnvConfig::default() };
            let mut map = ActionMap::new(&cfg, models.clone(), &[]).unwrap_or_else(|e| panic!("{at} k={k} {mode:?}: {e}"));
            let dim = map.dim();
            let types: Vec<usize> = GRASP_TYPES.iter().map(|g| g.index).filter(|&g| mode == ActionMode::Absolute || map.has_prior(g)).collect();
            if types.is_empty() {
                // residual static with k beyond the model's: no prior of any type (an env refuses it)
                assert!(at == ActionType::Static && k > models.static_model.k(), "{at} k={k} {mode:?} has no prior");
                continue;
            }
            let mut runner = TestRunner::new(Config { cases: 24, ..Config::default() });
            let strategy = (prop::sample::select(types), prop::collection::vec(prop::collection::vec(finite_f32(), dim), NUM_STEPS));
            let map = RefCell::new(&mut map);
            runner
                .run(&strategy, |(g, actions)| {
                    let mut map = map.borrow_mut();
                    map.reset();
                    let mut out = [0.0; NUM_CHANNELS];
                    for (step, a) in actions.iter().enumerate() {
                        map.decode(a, g, step, &mut out);
                        prop_assert!(out.iter().all(|v| (0.0..=f_max).contains(v)), "{} {:?} step {}: {:?} -> {:?}", at, mode, step, a, out);
                    }
                    Ok(())
                })
                .unwrap_or_else(|e| panic!("{at} k={k} {mode:?}: {e}"));
        }
    }
}

/// The same through `GraspEnv::step`: info's targets are finite and in [0, F_max], the
/// observation finite, for any finite actions (two environments, built once, seeds varied).
#[test]
fn env_step_targets_are_in_range_for_any_finite_action() {
    for cfg in [
        EnvConfig::default(),
        EnvConfig { action_type: ActionType::Raw, action_mode: ActionMode::Residual, residual_scale: 10.0, ..EnvConfig::default() },
    ] {
        let mut env = GraspEnv::new(cfg.clone()).unwrap();
        let (dim, f_max) = (env.action_dim(), env.action_map().max_force_n());
        let mut runner = TestRunner::new(Config { cases: 8, ..Config::default() });
        let strategy = (any::<u64>(), prop::collection::vec(prop::collection::vec(finite_f32(), dim), 1..30));
        let env = RefCell::new(&mut env);
        runner
            .run(&strategy, |(seed, actions)| {
                let mut env = env.borrow_mut();
                env.reset(Some(seed)).map_err(|e| TestCaseError::fail(e.to_string()))?;
                for a in &actions {
                    let s = env.step(a).map_err(|e| TestCaseError::fail(e.to_string()))?;
                    let i = env.info();
                    prop_assert!(i.target_forces.iter().all(|v| (0.0..=f_max).contains(v)), "{:?} -> {:?}", a, i.target_forces);
                    prop_assert!(env.observation().iter().all(|v| v.is_finite()) && s.reward.is_finite());
                    if s.terminated || s.truncated {
                        break;
                    }
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{} {:?}: {e}", cfg.action_type, cfg.action_mode));
    }
}

/// VecEnv(i) == GraspEnv(seed + i), bit for bit, for arbitrary seeds (the wrap-around at
/// u64::MAX included), through episode ends and auto-resets.
#[test]
fn vec_env_i_equals_env_seed_plus_i_for_any_seed() {
    let cfg = EnvConfig { action_type: ActionType::Raw, ..EnvConfig::default() };
    let n = 3;
    let mut venv = VecEnv::new(cfg.clone(), n).unwrap();
    let mut singles: Vec<GraspEnv> = (0..n).map(|_| GraspEnv::new(cfg.clone()).unwrap()).collect();
    let (d, a) = (singles[0].observation_dim(), singles[0].action_dim());
    let mut runner = TestRunner::new(Config { cases: 5, ..Config::default() });
    let seeds = prop_oneof![any::<u64>(), (u64::MAX - 2)..=u64::MAX, 0u64..4];
    let strategy = (seeds, any::<u64>());
    let state = RefCell::new((&mut venv, &mut singles));
    runner
        .run(&strategy, |(seed, action_seed)| {
            use rand::{RngExt, SeedableRng};
            let mut state = state.borrow_mut();
            let (venv, singles) = &mut *state;
            let obs = venv.reset(Some(seed)).unwrap().to_vec();
            for (i, s) in singles.iter_mut().enumerate() {
                prop_assert_eq!(s.reset(Some(seed.wrapping_add(i as u64))).unwrap(), &obs[i * d..(i + 1) * d], "reset of env {}", i);
            }
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(action_seed);
            // long enough for every env to finish an episode (46 steps) and auto-reset
            for _ in 0..60 {
                let actions: Vec<f32> = (0..n * a).map(|_| rng.random_range(-1.0f32..=1.0)).collect();
                venv.step(&actions).unwrap();
                for (i, s) in singles.iter_mut().enumerate() {
                    let st = s.step(&actions[i * a..(i + 1) * a]).unwrap();
                    let slot = &venv.slots()[i];
                    prop_assert_eq!((slot.reward.to_bits(), slot.terminated, slot.truncated), (st.reward.to_bits(), st.terminated, st.truncated));
                    prop_assert_eq!(format!("{:?}", slot.info), format!("{:?}", s.info()));
                    if st.terminated || st.truncated {
                        prop_assert_eq!(&slot.terminal_observation[..], s.observation());
                        s.reset(None).unwrap();
                    }
                    prop_assert_eq!(&venv.observations()[i * d..(i + 1) * d], s.observation(), "env {}", i);
                }
            }
            Ok(())
        })
        .unwrap();
}

/// Not a proptest but the same family: an action far outside the box decodes as the clipped one
/// (the decoders only ever see the box), so a huge input cannot reach the LSTM's overflow.
#[test]
fn huge_actions_decode_as_their_clipped_values() {
    let models = models();
    for at in [ActionType::Dynamic, ActionType::Static, ActionType::Raw] {
        let cfg = EnvConfig { action_type: at, ..EnvConfig::default() };
        let (mut m1, mut m2) = (ActionMap::new(&cfg, models.clone(), &[]).unwrap(), ActionMap::new(&cfg, models.clone(), &[]).unwrap());
        let dim = m1.dim();
        let huge: Vec<f32> = (0..dim).map(|j| if j % 2 == 0 { f32::MAX } else { -1e30 }).collect();
        let clipped: Vec<f32> = huge.iter().map(|v| v.clamp(-1.0, 1.0)).collect();
        let (mut o1, mut o2) = ([0.0; NUM_CHANNELS], [0.0; NUM_CHANNELS]);
        for step in 0..NUM_STEPS {
            m1.decode(&huge, 0, step, &mut o1);
            m2.decode(&clipped, 0, step, &mut o2);
            assert_eq!(o1, o2, "{at} step {step}");
        }
    }
    let _ = LATENT;
}
