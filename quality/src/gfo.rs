//! Force closure and grasp-force optimisation (GFO).
//!
//! Given contacts (positions p_i, inward normals n_i; their `force` fields are ignored) and an
//! external wrench w_ext = (F_ext, T_ext about the centre c) acting on the object (for a held
//! object its weight: F_ext = m g, T_ext = (p_com - c) x m g), find contact forces
//! F_i = f_i n_i + a_i t1_i + b_i t2_i (the contract's tangent basis) that
//!
//! ```text
//! minimise    sum_i f_i
//! subject to  sum_i F_i + F_ext = 0,   sum_i (p_i - c) x F_i + T_ext = 0,
//!             |(a_i, b_i)| <= mu f_i,  f_i >= 0            (exact Coulomb cones)
//! ```
//!
//! a second-order cone programme, solved by clarabel (interior point, default tolerances of
//! about 1e-8). The sum of the normal forces is the natural "how hard must the hand squeeze"
//! figure and keeps the problem an SOCP; the largest single normal force would be a max
//! objective (one more variable), not needed by the demonstrator.
//!
//! [`force_closure`] is the contract's `epsilon_unit > 0`; a grasp in force closure can balance
//! every external wrench, one that is not may still balance a particular one (a box resting on a
//! table), which is why the GFO is a separate question.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use serde::{Deserialize, Serialize};

use super::wrench::{cross, prepare};
use super::{Contact, QualityError, QualityParams, QualitySolver, Result};

/// The optimal contact forces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspForces {
    /// Normal force f_i >= 0 per contact (N), in the order of the input.
    pub normal: Vec<f64>,
    /// Tangential force per contact in the contract's (t1, t2) basis (N).
    pub tangential: Vec<[f64; 2]>,
    /// The full force vector per contact, world frame (N).
    pub force: Vec<[f64; 3]>,
    /// The objective: the sum of the normal forces (N).
    pub total_normal: f64,
}

/// The weight of a body of mass `mass` (kg) with its centre of mass at `com`, as an external
/// wrench about `center`, gravity `gravity` (m/s^2, e.g. [0, 0, -9.81]).
pub fn weight_wrench(mass: f64, com: [f64; 3], center: [f64; 3], gravity: [f64; 3]) -> [f64; 6] {
    let f = [mass * gravity[0], mass * gravity[1], mass * gravity[2]];
    let r = [com[0] - center[0], com[1] - center[1], com[2] - center[2]];
    let t = cross(&r, &f);
    [f[0], f[1], f[2], t[0], t[1], t[2]]
}

/// Force closure: `epsilon_unit > 0` for these contacts and parameters.
pub fn force_closure(solver: &mut QualitySolver, contacts: &[Contact], params: &QualityParams) -> Result<bool> {
    Ok(solver.epsilon_unit(contacts, params)? > 0.0)
}

/// The smallest sum of normal forces, within exact friction cones of coefficient `friction`,
/// that balances `external` = (force, torque about `center`). Every contact takes part (a
/// contact with `force` = 0 in the input is still a place where the hand may push).
/// [`QualityError::Infeasible`] when no such forces exist.
pub fn optimal_forces(contacts: &[Contact], friction: f64, center: [f64; 3], external: [f64; 6]) -> Result<GraspForces> {
    if !friction.is_finite() || friction < 0.0 {
        return Err(QualityError::invalid("friction", format!("must be a finite number >= 0, got {friction}")));
    }
    if external.iter().any(|x| !x.is_finite()) {
        return Err(QualityError::invalid("external", "must be six finite numbers"));
    }
    if !center.iter().all(|x| x.is_finite()) {
        return Err(QualityError::invalid("center", "must be three finite numbers"));
    }
    // Validate with every force set to 1 so that no contact is dropped.
    let ones: Vec<Contact> = contacts.iter().map(|c| Contact { force: 1.0, ..*c }).collect();
    let mut prepared = Vec::new();
    prepare(&ones, &center, true, &mut prepared)?;
    let k = prepared.len();
    if k == 0 {
        return Err(QualityError::Infeasible("no contacts".into()));
    }
    let n = 3 * k;
    // Rows: 6 equalities (zero cone), k rows f_i >= 0 (nonnegative cone), 3 k rows of the
    // friction cones (mu f_i, a_i, b_i) in SOC(3). Clarabel's form: A x + s = b, s in K.
    let m = 6 + k + 3 * k;
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for (i, c) in prepared.iter().enumerate() {
        for (j, dir) in [c.n, c.t1, c.t2].iter().enumerate() {
            let t = cross(&c.r, dir);
            for (row, v) in [dir[0], dir[1], dir[2], t[0], t[1], t[2]].into_iter().enumerate() {
                if v != 0.0 {
                    rowval.push(row);
                    nzval.push(v);
                }
            }
            if j == 0 {
                rowval.push(6 + i);
                nzval.push(-1.0);
                if friction > 0.0 {
                    rowval.push(6 + k + 3 * i);
                    nzval.push(-friction);
                }
            } else {
                rowval.push(6 + k + 3 * i + j);
                nzval.push(-1.0);
            }
            colptr.push(rowval.len());
        }
    }
    let a = CscMatrix::new(m, n, colptr, rowval, nzval);
    let p = CscMatrix::zeros((n, n));
    let mut q = vec![0.0; n];
    for i in 0..k {
        q[3 * i] = 1.0;
    }
    let mut b = vec![0.0; m];
    for r in 0..6 {
        b[r] = -external[r];
    }
    let mut cones = vec![SupportedConeT::ZeroConeT(6), SupportedConeT::NonnegativeConeT(k)];
    cones.extend((0..k).map(|_| SupportedConeT::SecondOrderConeT(3)));
    let settings = DefaultSettings { verbose: false, ..DefaultSettings::default() };
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| QualityError::Solver(format!("{e:?}")))?;
    solver.solve();
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(QualityError::Infeasible(
                "the contacts cannot balance the external wrench within their friction cones".into(),
            ));
        }
        s => return Err(QualityError::Solver(format!("clarabel stopped with {s:?}"))),
    }
    let mut out = GraspForces { normal: vec![], tangential: vec![], force: vec![], total_normal: 0.0 };
    for (i, c) in prepared.iter().enumerate() {
        let (f, ta, tb) = (sol.x[3 * i], sol.x[3 * i + 1], sol.x[3 * i + 2]);
        out.normal.push(f);
        out.tangential.push([ta, tb]);
        out.force.push([0, 1, 2].map(|d| f * c.n[d] + ta * c.t1[d] + tb * c.t2[d]));
        out.total_normal += f;
    }
    Ok(out)
}
