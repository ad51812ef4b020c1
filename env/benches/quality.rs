//! Epsilon of 18 contacts x 8 cone edges on grasp-like contact sets: the expanding-polytope
//! search against qhull's full hull, in the same run.
//!
//! `cargo bench -p synergrasp-env --bench quality -- --warm-up-time 1 --measurement-time 3`
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use synergrasp_env::quality::{Contact, QualityParams, QualitySolver};

#[path = "../tests/quality_common/mod.rs"]
mod quality_common;
use quality_common::*;

/// 32 grasp-like problems: 18 contacts on a cylinder (r 30 mm, h 120 mm) or a sphere (r 40 mm),
/// normals inward, forces 0.5..10 N, mu 0.5, m 8, lambda 1 / the largest distance from c.
fn problems() -> Vec<(Vec<Contact>, QualityParams)> {
    let mut rng = rng(7);
    (0..32)
        .map(|k| {
            let c = [0.1, -0.2, 0.05];
            let (contacts, reach) = if k % 2 == 0 {
                (cylinder_contacts(&mut rng, 18, c, 0.03, 0.06, (0.5, 10.0)), (0.03f64.powi(2) + 0.06f64.powi(2)).sqrt())
            } else {
                (sphere_contacts(&mut rng, 18, c, 0.04, 0.2, (0.5, 10.0)), 0.04)
            };
            (contacts, QualityParams { friction: 0.5, cone_edges: 8, center: c, torque_scale: 1.0 / reach })
        })
        .collect()
}

fn bench(cr: &mut Criterion) {
    let probs = problems();
    let mut solver = QualitySolver::new();
    let points: Vec<Vec<[f64; 6]>> = probs.iter().map(|(c, p)| solver.wrench_points(c, p, false).unwrap()).collect();
    // The two must agree before their times mean anything.
    let mut closure = 0;
    for ((c, p), pts) in probs.iter().zip(&points) {
        let ours = solver.epsilon(c, p).unwrap();
        let reference = qhull_epsilon(pts).unwrap();
        assert!((ours - reference).abs() <= 1e-9 * reference.max(1e-300), "{ours} vs {reference}");
        closure += (ours > 0.0) as usize;
    }
    eprintln!("{closure} of {} problems in force closure", probs.len());
    // The work per call, for the cost model in the module docs.
    let (mut ins, mut fac) = (0, 0);
    for (c, p) in &probs {
        solver.epsilon(c, p).unwrap();
        let st = solver.last_stats();
        ins += st.vertices - 7;
        fac += st.facets_created;
    }
    let n = probs.len() as f64;
    eprintln!("per call: {:.1} insertions, {:.0} facets created", ins as f64 / n, fac as f64 / n);
    let mut i = 0;
    cr.bench_function("epsilon_18x8_epa", |b| {
        b.iter(|| {
            i = (i + 1) % probs.len();
            let (c, p) = &probs[i];
            black_box(solver.epsilon(black_box(c), p).unwrap())
        })
    });
    let mut i = 0;
    cr.bench_function("epsilon_cone_18", |b| {
        b.iter(|| {
            i = (i + 1) % probs.len();
            let (c, p) = &probs[i];
            black_box(solver.epsilon_cone(black_box(c), p).unwrap())
        })
    });
    let mut i = 0;
    cr.bench_function("epsilon_18x8_qhull_full_hull", |b| {
        b.iter(|| {
            i = (i + 1) % points.len();
            black_box(qhull_epsilon(black_box(&points[i])).unwrap())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
