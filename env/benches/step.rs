//! One control step of `GraspEnv` (dynamic space, absolute mode) under uniform random actions,
//! and under the zero action, episodes restarting as they end. `cargo bench -p synergrasp-env`.
use criterion::{Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_env::{EnvConfig, GraspEnv};

fn steps(c: &mut Criterion, name: &str, random: bool) {
    let mut env = GraspEnv::new(EnvConfig::default()).expect("the default env builds");
    env.reset(Some(0)).expect("reset");
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut action = vec![0.0f32; env.action_dim()];
    let mut episode = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            if random {
                action.iter_mut().for_each(|a| *a = 2.0 * rng.random::<f32>() - 1.0);
            }
            let s = env.step(&action).expect("a finite action");
            if s.terminated || s.truncated {
                episode += 1;
                env.reset(Some(episode)).expect("reset");
            }
        })
    });
}

fn bench(c: &mut Criterion) {
    steps(c, "control step, random actions", true);
    steps(c, "control step, zero action", false);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
