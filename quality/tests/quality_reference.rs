//! Epsilon against an independent reference: qhull's full 6-D hull.
mod quality_common;
use quality_common::*;
use synergrasp_quality::QualitySolver;

#[test]
fn epsilon_matches_qhull_full_hull_on_random_problems() {
    let mut rng = rng(20240603);
    let mut solver = QualitySolver::new();
    let (mut positive, mut zero, mut worst) = (0, 0, 0.0f64);
    for case in 0..400 {
        let (contacts, params) = random_problem(&mut rng);
        for unit in [false, true] {
            let pts = solver.wrench_points(&contacts, &params, unit).unwrap();
            let reference = qhull_epsilon(&pts).expect("qhull failed on a full-dimensional problem");
            let ours = if unit {
                solver.epsilon_unit(&contacts, &params).unwrap()
            } else {
                solver.epsilon(&contacts, &params).unwrap()
            };
            if reference > 0.0 {
                positive += 1;
                let rel = (ours - reference).abs() / reference;
                worst = worst.max(rel);
                assert!(rel <= 1e-9, "case {case} unit {unit}: ours {ours:e} qhull {reference:e} rel {rel:e} (n {}, m {})", contacts.len(), params.cone_edges);
            } else {
                zero += 1;
                assert_eq!(ours, 0.0, "case {case} unit {unit}: qhull says the origin is outside, ours {ours:e}");
            }
        }
    }
    eprintln!("{positive} positive, {zero} zero, worst relative difference {worst:e}");
    assert!(positive > 300, "too few force-closure cases to be a test: {positive}");
}
