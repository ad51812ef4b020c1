//! The hot path allocates nothing after reset: GraspEnv::step (decoder, force control,
//! physics, contacts, epsilon, observation) and VecEnv::step, counted with a global allocator.

use synergrasp_env::{ActionType, EnvConfig, GraspEnv, VecEnv};

use synergrasp_test_support::counting::{assert_counting, counted, run_tests};

synergrasp_test_support::counting_allocator!();

fn steps_allocate_nothing() {
    assert_counting();
    for at in [ActionType::Dynamic, ActionType::Static, ActionType::Raw] {
        let mut env = GraspEnv::new(EnvConfig { action_type: at, ..EnvConfig::default() }).unwrap();
        let a = vec![0.2f32; env.action_dim()];
        // warm-up: the contact and epsilon buffers grow to their size
        for e in 0..4 {
            env.reset(Some(e)).unwrap();
            while !env.step(&a).map(|s| s.terminated || s.truncated).unwrap() {}
        }
        // an episode that the physics ends early (a light object squeezed hard: the raw action
        // presses every channel) is counted too, its unstable end is a path of the step as well
        let mut long = 0;
        for e in 0..4 {
            env.reset(Some(e)).unwrap();
            let (steps, n) = counted(|| {
                let mut k = 0;
                while !env.step(&a).map(|s| s.terminated || s.truncated).unwrap() {
                    k += 1;
                }
                k
            });
            assert_eq!(n, 0, "{at}: {n} allocations in {steps} steps of episode {e}");
            assert!(steps > 10 || env.info().sim_unstable, "{at}: episode {e} ended after {steps} steps");
            long += (steps > 10) as usize;
        }
        assert!(long >= 3, "{at}: only {long} of the 4 episodes ran more than 10 steps");
    }
    // a reset allocates nothing either (the VecEnv resets finished environments inside step),
    // once the epsilon buffers have seen its contact set: the same reset twice, the second counted
    let mut env = GraspEnv::new(EnvConfig::default()).unwrap();
    for seed in 0..6 {
        env.reset(Some(seed)).unwrap();
        let (_, n) = counted(|| env.reset(Some(seed)).map(|_| ()).unwrap());
        assert_eq!(n, 0, "reset {seed}: {n} allocations");
    }
    // VecEnv: the same 630 batch steps (about 27 auto-resets) twice from the same seed; the
    // first run grows the buffers (contacts, the epsilon search's polytope) to their high-water
    // mark, the second must allocate nothing. Stepped from inside a rayon pool: called from
    // outside one, rayon's global injector queue allocates a block now and then (measured: 10
    // allocations in 630 bare `par_iter_mut` calls); that is rayon's, not the environment's.
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    pool.install(|| {
        let mut venv = VecEnv::new(EnvConfig::default(), 2).unwrap();
        let a = vec![0.1f32; 16];
        venv.reset(Some(0)).unwrap();
        for _ in 0..630 {
            venv.step(&a).unwrap();
        }
        venv.reset(Some(0)).unwrap();
        let (_, n) = counted(|| {
            for _ in 0..630 {
                venv.step(&a).unwrap();
            }
        });
        assert_eq!(n, 0, "VecEnv: {n} allocations in 630 batch steps");
    });
}

// without libtest (harness = false): see counting_alloc.rs
fn main() {
    run_tests(&[("steps_allocate_nothing", steps_allocate_nothing)]);
}
