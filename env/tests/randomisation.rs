//! The object's randomisation at reset: an object that the episode's size scale enlarged does
//! not start inside the hand (`World::open_out_of_object`), the opening step changes nothing where
//! nothing is inside, and a changed mass keeps the physics stable (the solver's constants are
//! recomputed).
use synergrasp_env::contacts::object_contacts;
use synergrasp_env::preshape::IK_PENETRATION_M;
use synergrasp_env::randomise::OpenOutBuffers;
use synergrasp_env::{EnvConfig, GraspEnv};
use synergrasp_synergies::GRASP_TYPES;

/// The deepest hand-object contact (m, positive inside) in the env's current state.
fn deepest(env: &GraspEnv) -> f64 {
    let w = env.world();
    let mut hand = Vec::new();
    object_contacts(&w.data, w.ids.object_body, &w.ids.hand_bodies, &mut hand);
    hand.iter().map(|h| -w.data.contact()[h.index].dist).fold(0.0, f64::max)
}

fn all_types() -> Vec<String> {
    GRASP_TYPES.iter().map(|g| g.name.to_string()).collect()
}

#[test]
fn an_enlarged_object_starts_at_most_as_deep_in_the_hand_as_the_pre_shapes_allow() {
    // every (object, grasp type) pair, its object 10 % larger (the default range's top): the
    // reset leaves no hand geom deeper in it than the pre-shapes' own inverse kinematics may
    // place a pad (3 mm), up to the linearised step's residual (0.1 mm). Without the opening
    // step the deepest start is 16 mm (the bottle's small diameter, its palm arch).
    let cfg = EnvConfig { grasp_types: all_types(), size_scale_range: [1.1, 1.1], ..EnvConfig::default() };
    let mut env = GraspEnv::new(cfg).unwrap();
    let n = env.scenarios().len();
    let mut seen = std::collections::BTreeSet::new();
    for seed in 0..(6 * n as u64) {
        env.reset(Some(seed)).unwrap();
        let pair = format!("{}/{}", env.world().object.name, env.grasp_type().name);
        let depth = deepest(&env);
        assert!(depth <= IK_PENETRATION_M + 1e-4, "{pair} (seed {seed}): a hand geom starts {:.2} mm inside the enlarged object", depth * 1e3);
        seen.insert(pair);
    }
    assert_eq!(seen.len(), n, "every pair was reset");
}

#[test]
fn opening_out_moves_nothing_where_nothing_is_inside_and_widens_the_posture_where_it_is() {
    let cfg = EnvConfig { object: Some("tennis_ball".into()), grasp_type: Some("tripod".into()), reset_noise_scale: 0.0, ..EnvConfig::default() };
    let mut env = GraspEnv::new(cfg).unwrap();
    env.reset(Some(0)).unwrap();
    let joints = env.world().hand_joints();
    let nv = env.world().model().ffi().nv as usize;
    let mut buf = OpenOutBuffers::new(nv);
    let w = env.world_mut();
    let (qpos, ctrl) = (w.data.qpos().to_vec(), w.data.ctrl().to_vec());
    // nothing is 5 cm inside: no round, no change
    assert_eq!(w.open_out_of_object(&joints, 0.05, &mut buf), 0);
    assert_eq!(w.data.qpos(), &qpos[..]);
    assert_eq!(w.data.ctrl(), &ctrl[..]);
    // the tripod's pads start up to 3 mm inside the ball (placed by inverse kinematics): held to
    // 0.5 mm, the hand opens, and the posture servos' targets follow their joints
    let before = deepest(&env);
    assert!(before > 0.001, "the tripod's pads start {:.2} mm inside the ball", before * 1e3);
    let w = env.world_mut();
    let rounds = w.open_out_of_object(&joints, 0.0005, &mut buf);
    assert!(rounds >= 1);
    assert_ne!(w.data.qpos(), &qpos[..]);
    for s in &w.ids.posture {
        assert_eq!(w.data.ctrl()[s.actuator], w.data.qpos()[s.qpos]);
    }
    w.data.forward();
    let after = deepest(&env);
    assert!(after <= 0.0005 + 1e-4, "{:.2} mm inside after opening", after * 1e3);
}

#[test]
fn a_lighter_or_heavier_object_keeps_the_physics_stable() {
    // the card (12 g) at 0.6 and 1.5 times its mass, the human prior: with the compiled object's
    // constants 25 and 37 of 40 such episodes went unstable
    for mass in [0.6, 1.5] {
        let cfg = EnvConfig { object: Some("card".into()), mass_scale_range: [mass, mass], size_scale_range: [1.0, 1.0], ..EnvConfig::default() };
        let mut env = GraspEnv::new(cfg).unwrap();
        let mut action = vec![0.0f32; env.action_dim()];
        for seed in 0..12 {
            env.reset(Some(seed)).unwrap();
            loop {
                env.action_map().prior_action(env.grasp_type().index, env.step_index(), &mut action);
                let s = env.step(&action).unwrap();
                assert!(!env.info().sim_unstable, "mass x{mass}, seed {seed}: unstable at step {}", env.step_index());
                if s.terminated || s.truncated {
                    break;
                }
            }
        }
    }
}
