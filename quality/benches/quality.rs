//! Epsilon of 18 contacts x 8 cone edges on grasp-like contact sets: the expanding-polytope
//! search against qhull's full hull, in the same run.
//!
//! `cargo bench -p synergrasp-quality --bench quality -- --warm-up-time 1 --measurement-time 3`
//!
//! Besides criterion's wall-clock figures it prints the ratio of the two in thread CPU time,
//! from interleaved blocks (the best block of each): on this shared machine the wall-clock
//! medians of one run swung from 154x to 320x with the load of other jobs, which the thread's
//! own CPU time does not count.
use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use synergrasp_quality::{Contact, QualityParams, QualitySolver};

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
    // The work per call, for the cost model of docs/decisions/epsilon-search.md.
    let (mut ins, mut fac) = (0, 0);
    for (c, p) in &probs {
        solver.epsilon(c, p).unwrap();
        let st = solver.last_stats();
        ins += st.vertices - 7;
        fac += st.facets_created;
    }
    let n = probs.len() as f64;
    eprintln!("per call: {:.1} insertions, {:.0} facets created", ins as f64 / n, fac as f64 / n);
    same_run_cpu_ratio(&probs, &points, &mut solver);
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

/// CPU time of the calling thread.
fn thread_cpu() -> Duration {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid clock id and a valid pointer to a timespec.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

/// Epsilon and the full hull per call in thread CPU time: 7 interleaved blocks, each all 32
/// problems (epsilon 20 times over, the hull once); the best block of each and their ratio.
fn same_run_cpu_ratio(probs: &[(Vec<Contact>, QualityParams)], points: &[Vec<[f64; 6]>], solver: &mut QualitySolver) {
    let (mut ours, mut hull) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..7 {
        let t = thread_cpu();
        for _ in 0..20 {
            for (c, p) in probs {
                black_box(solver.epsilon(black_box(c), p).unwrap());
            }
        }
        ours = ours.min((thread_cpu() - t).as_secs_f64() / (20 * probs.len()) as f64);
        let t = thread_cpu();
        for pts in points {
            black_box(qhull_epsilon(black_box(pts)).unwrap());
        }
        hull = hull.min((thread_cpu() - t).as_secs_f64() / points.len() as f64);
    }
    eprintln!(
        "thread CPU time per call, best of 7 interleaved blocks: epsilon {:.1} us, qhull full hull {:.2} ms: {:.0}x",
        1e6 * ours,
        1e3 * hull,
        hull / ours
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
