//! `epsilon_relative`, the quality of the environment's reward v1: scaling every contact force
//! by one factor leaves it unchanged (while `epsilon` scales with the factor), it never exceeds
//! `epsilon_unit`, and equals it when every contact carries the same force.
mod quality_common;
use quality_common::*;
use synergrasp_quality::{Contact, QualityParams, QualitySolver};

/// Relative tolerance of "unchanged": the exact search stops at a relative 1e-11 of the data's
/// scale and the planes are recomputed from their vertices, so two searches over points that
/// differ by one factor agree to some 1e-11; 1e-9 leaves a hundredfold margin.
const SCALE_REL_TOL: f64 = 1e-9;

fn problems() -> Vec<(Vec<Contact>, QualityParams)> {
    let mut r = rng(31);
    let mut out = Vec::new();
    for k in 0..40 {
        let params = QualityParams { friction: 0.3 + 0.02 * k as f64, cone_edges: 8, center: [0.01, -0.02, 0.03], torque_scale: 1.0 / 0.04 };
        let n = 3 + k % 14;
        let contacts = if k % 2 == 0 {
            sphere_contacts(&mut r, n, params.center, 0.04, 0.3, (0.05, 10.0))
        } else {
            cylinder_contacts(&mut r, n, params.center, 0.04, 0.06, (0.05, 10.0))
        };
        out.push((contacts, params));
    }
    out
}

#[test]
fn scaling_every_force_by_one_factor_leaves_epsilon_relative_unchanged() {
    let mut solver = QualitySolver::new();
    let mut closed = 0;
    for (i, (contacts, params)) in problems().iter().enumerate() {
        let q = solver.epsilon_relative(contacts, params).unwrap();
        let e = solver.epsilon(contacts, params).unwrap();
        closed += (q > 0.0) as usize;
        for factor in [1e-3, 0.5, 3.0, 1e3] {
            let scaled: Vec<Contact> = contacts.iter().map(|c| Contact { force: c.force * factor, ..*c }).collect();
            let qs = solver.epsilon_relative(&scaled, params).unwrap();
            assert!((qs - q).abs() <= SCALE_REL_TOL * q, "problem {i}, factor {factor}: {qs} vs {q}");
            // the force-weighted epsilon (reward v0's) grows with the factor instead
            let es = solver.epsilon(&scaled, params).unwrap();
            assert!((es - factor * e).abs() <= SCALE_REL_TOL * factor * e, "problem {i}, factor {factor}: epsilon {es} vs {}", factor * e);
        }
    }
    assert!(closed >= 20, "only {closed} of 40 problems are in force closure: the test would say little");
}

#[test]
fn epsilon_relative_is_at_most_epsilon_unit_and_equal_for_equal_forces() {
    let mut solver = QualitySolver::new();
    for (i, (contacts, params)) in problems().iter().enumerate() {
        let q = solver.epsilon_relative(contacts, params).unwrap();
        let u = solver.epsilon_unit(contacts, params).unwrap();
        assert!(q <= u * (1.0 + SCALE_REL_TOL), "problem {i}: {q} > epsilon_unit {u}");
        let equal: Vec<Contact> = contacts.iter().map(|c| Contact { force: 2.5, ..*c }).collect();
        let qe = solver.epsilon_relative(&equal, params).unwrap();
        assert!((qe - u).abs() <= SCALE_REL_TOL * u, "problem {i}: equal forces give {qe}, epsilon_unit {u}");
    }
}

#[test]
fn a_barely_touching_contact_adds_little_and_no_contact_gives_zero() {
    let mut solver = QualitySolver::new();
    let params = QualityParams { friction: 0.5, cone_edges: 8, center: [0.0; 3], torque_scale: 1.0 / 0.04 };
    assert_eq!(solver.epsilon_relative(&[], &params).unwrap(), 0.0);
    let mut r = rng(5);
    let base = sphere_contacts(&mut r, 6, [0.0; 3], 0.04, 0.2, (1.0, 2.0));
    let q = solver.epsilon_relative(&base, &params).unwrap();
    assert!(q > 0.0);
    // one more contact at 1e-6 of the others' force: epsilon_unit counts it fully, this not
    let mut more = base.clone();
    more.push(Contact { position: [0.0, 0.0, 0.04], normal: [0.0, 0.0, -1.0], force: 1e-6 });
    let qm = solver.epsilon_relative(&more, &params).unwrap();
    assert!((qm - q).abs() <= 1e-5 * q, "{qm} vs {q}");
}
