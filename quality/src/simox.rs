//! The `simox` mode: epsilon as Simox's GraspStudio computes it (the simulator of the paper),
//! so that the paper's Fig. 11 (0.337 vs 0.338) can be compared like for like.
//!
//! What Simox does (see `reference/simox-epsilon-and-hand.md`; no Simox code is used here):
//! wrench points `w = (d, k (p x -d))` with `p` the contact relative to the mean of the object's
//! mesh vertices, `d` the unit cone edge directions about the *outward* normal,
//! `k = 2 / (largest side of the mesh's bounding box)`; the GWS value is the distance from the
//! mean of the hull's vertices to its nearest facet; epsilon = GWS value / the same value of an
//! "object wrench space" (OWS) built the same way from surface samples with unit forces.
//!
//! # Differences from the contract of [`super`], one by one
//! 1. **Cone angle**: Simox's rim points have radius = height, a 45 degree half-angle whatever mu
//!    is ([`SimoxParams::quirk`] = true, the default). With `quirk` = false the half-angle is
//!    atan(mu) (the "true cone" column of the reference table). Simox's default mu is 0.35.
//! 2. **Edges are unit vectors**, and the contact force only switches a contact on or off: a
//!    contact with force > 0 gives the same wrenches whatever the force. A contact with force 0
//!    gives a zero wrench (a point at the origin), which changes the result only when the
//!    origin is outside the hull of the others (it then becomes a hull vertex).
//! 3. **Tangent frame**: Simox rotates the cone from +z onto the normal
//!    (`MathTools::getRotation`); here that is the shortest-arc rotation (an assumption: the
//!    reference does not say which rotation). It fixes the azimuth of the m edges, which moves
//!    epsilon at the order of the linearisation error.
//! 4. **Signs**: outward normals and torques of -d. Both flips together are an isometry of
//!    wrench space, so distances are unchanged; they are kept for fidelity.
//! 5. **Torque scale** 2 / the largest bounding-box side (instead of 1 / the largest distance
//!    from the centre), and the centre is the mean of the mesh vertices, not the centre of mass.
//! 6. **Distance from the hull's vertex centroid**, not from the origin: the value is positive for
//!    any full-dimensional hull, force closure or not (Simox does not check it); use
//!    [`SimoxQuality::force_closure`], Simox's separate `isGraspForceClosure` (origin inside).
//! 7. **Normalised by the OWS** value. Simox samples up to 300 mesh triangles with `rand()`,
//!    so its OWS differs between runs; here the caller passes the samples (e.g. every triangle's
//!    centroid and normal), the OWS is deterministic, and [`SimoxObject`] caches it.
//! 8. **The hull**: Simox calls qhull with `QJ` (joggled input), which makes every point that is
//!    on the hull boundary a vertex or not at random; here hull vertices are the extreme points
//!    (each point is tested with a small LP, solved by clarabel; exact duplicates count once).
//!    The vertex centroid, and so the value, can differ from a given Simox run where points lie
//!    on a facet without being extreme (symmetric grasps).
//! 9. A hull that is not full-dimensional gives 0 here; qhull would fail on it.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use serde::{Deserialize, Serialize};

use super::wrench::{W6, cross, norm3};
use super::{Contact, QualityError, QualitySolver, Result};

/// Parameters of the Simox mode.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimoxParams {
    /// Friction coefficient; Simox's default 0.35. Used for the cone only when `quirk` is false.
    pub friction: f64,
    /// Edges per cone; Simox's default 8.
    pub cone_edges: usize,
    /// Reproduce Simox's 45 degree cones (default true).
    pub quirk: bool,
}

impl Default for SimoxParams {
    fn default() -> Self {
        Self { friction: 0.35, cone_edges: 8, quirk: true }
    }
}

/// A point of the object's surface with its outward unit normal, for the OWS.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SurfaceSample {
    /// Point on the surface (m), object frame.
    pub point: [f64; 3],
    /// Outward normal there.
    pub normal: [f64; 3],
}

/// Simox's figures for one contact set.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimoxQuality {
    /// Simox's epsilon: GWS value / OWS value (the raw GWS value when the OWS value is 0).
    pub epsilon: f64,
    /// The GWS value: distance from the hull's vertex centroid to its nearest facet.
    pub gws: f64,
    /// Distance from the origin to the GWS hull's boundary (0 unless in force closure): the
    /// classic, not normalised epsilon of Simox's wrenches.
    pub classic: f64,
    /// The origin strictly inside the GWS hull.
    pub force_closure: bool,
}

/// An object as Simox sees it: centre, torque factor and the cached OWS value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimoxObject {
    /// Mean of the mesh vertices (m).
    pub center: [f64; 3],
    /// 2 / the largest side of the mesh's bounding box (1/m).
    pub torque_factor: f64,
    /// GWS value of the object wrench space.
    pub ows: f64,
    /// The parameters the OWS was built with (and the grasps are scored with).
    pub params: SimoxParams,
}

/// A normal whose z is within this of -1 is taken as antiparallel to +z, where the shortest-arc
/// rotation's formula divides by 1 + z, about 0.
const ANTIPARALLEL_TOL: f64 = 1e-12;
/// A vector shorter than this carries no direction.
const MIN_LENGTH: f64 = 1e-12;

/// Rotation matrix taking +z to the unit vector `n` along the shortest arc.
fn rotation_z_to(n: &[f64; 3]) -> [[f64; 3]; 3] {
    let (x, y, z) = (n[0], n[1], n[2]);
    if z < -1.0 + ANTIPARALLEL_TOL {
        // Antiparallel: a half turn about x.
        return [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    }
    // Rodrigues with axis z x n = (-y, x, 0), cos = z, written without the angle.
    let k = 1.0 / (1.0 + z);
    [[1.0 - k * x * x, -k * x * y, x], [-k * x * y, 1.0 - k * y * y, y], [-x, -y, z]]
}

fn push_cone(p: &[f64; 3], outward: &[f64; 3], params: &SimoxParams, factor: f64, out: &mut Vec<W6>) {
    let r = rotation_z_to(outward);
    // Half-angle 45 degrees (quirk) or atan(mu): unit edge (sin a cos t, sin a sin t, cos a).
    let (sa, ca) = if params.quirk {
        (std::f64::consts::FRAC_1_SQRT_2, std::f64::consts::FRAC_1_SQRT_2)
    } else {
        let a = params.friction.atan();
        (a.sin(), a.cos())
    };
    for j in 0..params.cone_edges {
        let t = 2.0 * std::f64::consts::PI * j as f64 / params.cone_edges as f64;
        let e = [sa * t.cos(), sa * t.sin(), ca];
        let d: [f64; 3] = std::array::from_fn(|i| r[i][0] * e[0] + r[i][1] * e[1] + r[i][2] * e[2]);
        let tq = cross(p, &[-d[0], -d[1], -d[2]]);
        out.push([d[0], d[1], d[2], factor * tq[0], factor * tq[1], factor * tq[2]]);
    }
}

/// Separation margin above which a point counts as extreme (above the LP solver's noise).
const EXTREME_MARGIN: f64 = 1e-7;

/// Whether `points[k]` is an extreme point of the hull of `points`: the LP
/// max t s.t. u . (w_j - w_k) / scale + t <= 0 for all j != k, -1 <= u <= 1 has t > [`EXTREME_MARGIN`].
///
/// Solved by constraint generation, because large wrench spaces (the bowl's object wrench
/// space has 6,336 points) took minutes with all n - 1 rows in each of their n LPs (the figures
/// are in `docs/decisions/epsilon-search.md`). The LP over a working set of the other points (first those furthest along the direction from
/// `mean` to `points[k]`) is a relaxation, so its t bounds the full LP's from above: at or below
/// the margin, the point is not extreme. Otherwise the points whose separation its solution
/// violates most join the set; when it violates none by more than `VIOLATION`, its u is feasible
/// for the full LP with t - `VIOLATION`, and the point is extreme if that clears the margin (a
/// closer call is decided on all rows, as before).
fn is_extreme(points: &[W6], k: usize, scale: f64, mean: &W6) -> Result<bool> {
    // A separation row counts as violated beyond this: small against EXTREME_MARGIN, so that
    // the working set's answer (t - VIOLATION against the margin) nearly always decides.
    const VIOLATION: f64 = 1e-9;
    // Rows added per round: the first working set and the most violated rows of each round.
    const BATCH: usize = 24;
    let n = points.len();
    let d: W6 = std::array::from_fn(|i| points[k][i] - mean[i]);
    let along = |j: usize| (0..6).map(|i| points[j][i] * d[i]).sum::<f64>();
    let mut order: Vec<usize> = (0..n).filter(|&j| j != k).collect();
    order.sort_by(|&a, &b| along(b).total_cmp(&along(a)));
    let mut set: Vec<usize> = order.into_iter().take(BATCH).collect();
    let mut in_set = vec![false; n];
    for &j in &set {
        in_set[j] = true;
    }
    loop {
        let (u, t) = separation(points, k, scale, &set)?;
        if t <= EXTREME_MARGIN {
            return Ok(false);
        }
        if set.len() == n - 1 {
            return Ok(true);
        }
        let slack = |j: usize| (0..6).map(|c| u[c] * (points[j][c] - points[k][c]) / scale).sum::<f64>() + t;
        let mut violated: Vec<(f64, usize)> = (0..n).filter(|&j| j != k && !in_set[j]).map(|j| (slack(j), j)).filter(|v| v.0 > VIOLATION).collect();
        if violated.is_empty() {
            if t - VIOLATION > EXTREME_MARGIN {
                return Ok(true);
            }
            // too close to call on the working set: on all rows
            set = (0..n).filter(|&j| j != k).collect();
            continue;
        }
        violated.sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(_, j) in violated.iter().take(BATCH) {
            set.push(j);
            in_set[j] = true;
        }
    }
}

/// The LP of [`is_extreme`] over the separation rows of the points `rows_of` (indices into
/// `points`, not `k`): its optimal (u, t).
fn separation(points: &[W6], k: usize, scale: f64, rows_of: &[usize]) -> Result<([f64; 6], f64)> {
    // Variables x = (u_0..u_5, t); rows: the separations, 12 box rows, all nonnegative cone.
    let rows = rows_of.len() + 12;
    let mut trip = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::with_capacity(rows);
    let mut row = 0;
    for &j in rows_of {
        let w = &points[j];
        for c in 0..6 {
            let v = (w[c] - points[k][c]) / scale;
            if v != 0.0 {
                trip.0.push(row);
                trip.1.push(c);
                trip.2.push(v);
            }
        }
        trip.0.push(row);
        trip.1.push(6);
        trip.2.push(1.0);
        b.push(0.0);
        row += 1;
    }
    for c in 0..6 {
        for s in [1.0, -1.0] {
            trip.0.push(row);
            trip.1.push(c);
            trip.2.push(s);
            b.push(1.0);
            row += 1;
        }
    }
    let a = CscMatrix::new_from_triplets(rows, 7, trip.0, trip.1, trip.2);
    let p = CscMatrix::zeros((7, 7));
    let q = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0];
    let settings = DefaultSettings { verbose: false, ..DefaultSettings::default() };
    let mut s = DefaultSolver::new(&p, &q, &a, &b, &[SupportedConeT::NonnegativeConeT(rows)], settings)
        .map_err(|e| QualityError::Solver(format!("{e:?}")))?;
    s.solve();
    match s.solution.status {
        // t is bounded by the box on u
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok((std::array::from_fn(|c| s.solution.x[c]), s.solution.x[6])),
        st => Err(QualityError::Solver(format!("vertex test: clarabel stopped with {st:?}"))),
    }
}

/// Distance from the hull's vertex centroid to its nearest facet (Simox's `minOffset`), and
/// the classic distance from the origin. 0, 0 for a hull that is not full-dimensional.
pub fn centroid_offset(solver: &mut QualitySolver, points: &[[f64; 6]]) -> Result<(f64, f64)> {
    let mut uniq: Vec<W6> = Vec::with_capacity(points.len());
    for p in points {
        if !uniq.contains(p) {
            uniq.push(*p);
        }
    }
    let classic = solver.hull_epsilon(&uniq)?;
    if uniq.len() < 7 {
        return Ok((0.0, classic));
    }
    let scale = uniq.iter().map(|p| p.iter().map(|x| x * x).sum::<f64>().sqrt()).fold(0.0, f64::max);
    let mut c = [0.0; 6];
    let mut count = 0.0;
    let mean: W6 = std::array::from_fn(|i| uniq.iter().map(|p| p[i]).sum::<f64>() / uniq.len() as f64);
    for k in 0..uniq.len() {
        if is_extreme(&uniq, k, scale, &mean)? {
            for i in 0..6 {
                c[i] += uniq[k][i];
            }
            count += 1.0;
        }
    }
    let shifted: Vec<W6> = uniq.iter().map(|p| std::array::from_fn(|i| p[i] - c[i] / count)).collect();
    Ok((solver.hull_epsilon(&shifted)?, classic))
}

fn unit(v: &[f64; 3], field: &str) -> Result<[f64; 3]> {
    let l = norm3(v);
    if !v.iter().all(|x| x.is_finite()) || !(l > MIN_LENGTH) {
        return Err(QualityError::invalid(field, "must be a finite non-zero vector"));
    }
    Ok([v[0] / l, v[1] / l, v[2] / l])
}

impl SimoxObject {
    /// Centre and torque factor from the mesh vertices, OWS from the surface samples.
    pub fn new(solver: &mut QualitySolver, vertices: &[[f64; 3]], samples: &[SurfaceSample], params: SimoxParams) -> Result<Self> {
        if params.cone_edges < 3 {
            return Err(QualityError::invalid("cone_edges", "must be at least 3"));
        }
        if !params.friction.is_finite() || params.friction < 0.0 {
            return Err(QualityError::invalid("friction", "must be a finite number >= 0"));
        }
        if vertices.is_empty() || vertices.iter().any(|v| !v.iter().all(|x| x.is_finite())) {
            return Err(QualityError::invalid("vertices", "must be a non-empty list of finite points"));
        }
        let n = vertices.len() as f64;
        let center: [f64; 3] = std::array::from_fn(|i| vertices.iter().map(|v| v[i]).sum::<f64>() / n);
        let side = (0..3)
            .map(|i| {
                let (lo, hi) = vertices.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v[i]), b.max(v[i])));
                hi - lo
            })
            .fold(0.0, f64::max);
        if !(side > 0.0) {
            return Err(QualityError::invalid("vertices", "span no extent"));
        }
        let torque_factor = 2.0 / side;
        let mut pts = Vec::with_capacity(samples.len() * params.cone_edges);
        for (i, s) in samples.iter().enumerate() {
            let nrm = unit(&s.normal, &format!("samples[{i}].normal"))?;
            if !s.point.iter().all(|x| x.is_finite()) {
                return Err(QualityError::invalid(format!("samples[{i}].point"), "must be three finite numbers"));
            }
            let p = [s.point[0] - center[0], s.point[1] - center[1], s.point[2] - center[2]];
            push_cone(&p, &nrm, &params, torque_factor, &mut pts);
        }
        let (ows, _) = centroid_offset(solver, &pts)?;
        Ok(Self { center, torque_factor, ows, params })
    }

    /// Simox's wrench points of these contacts (inward normals as in [`Contact`]).
    pub fn wrench_points(&self, contacts: &[Contact]) -> Result<Vec<[f64; 6]>> {
        let mut pts = Vec::with_capacity(contacts.len() * self.params.cone_edges);
        let mut zero = false;
        for (i, c) in contacts.iter().enumerate() {
            if !c.force.is_finite() || c.force < 0.0 {
                return Err(QualityError::invalid(format!("contacts[{i}].force"), "must be a finite number >= 0"));
            }
            let n = unit(&c.normal, &format!("contacts[{i}].normal"))?;
            if !c.position.iter().all(|x| x.is_finite()) {
                return Err(QualityError::invalid(format!("contacts[{i}].position"), "must be three finite numbers"));
            }
            if c.force == 0.0 {
                zero = true;
                continue;
            }
            let p = [c.position[0] - self.center[0], c.position[1] - self.center[1], c.position[2] - self.center[2]];
            push_cone(&p, &[-n[0], -n[1], -n[2]], &self.params, self.torque_factor, &mut pts);
        }
        if zero {
            pts.push([0.0; 6]);
        }
        Ok(pts)
    }

    /// Simox's epsilon of a contact set.
    pub fn quality(&self, solver: &mut QualitySolver, contacts: &[Contact]) -> Result<SimoxQuality> {
        let pts = self.wrench_points(contacts)?;
        let (gws, classic) = centroid_offset(solver, &pts)?;
        let epsilon = if self.ows > 0.0 { gws / self.ows } else { gws };
        Ok(SimoxQuality { epsilon, gws, classic, force_closure: classic > 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The constraint generation decides as the LP over all rows did, on a cloud where most
    /// points are extreme and on one where most are not.
    #[test]
    fn vertex_test_agrees_with_the_lp_over_all_rows() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut uniform = move || rng.random::<f64>() - 0.5;
        let sphere: Vec<W6> = (0..300)
            .map(|_| {
                let v: W6 = std::array::from_fn(|_| uniform());
                let l = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                std::array::from_fn(|i| v[i] / l * (1.0 + 0.2 * uniform()))
            })
            .collect();
        let mut mixed = sphere[..40].to_vec();
        for _ in 0..260 {
            let (a, b, c) = ((uniform() + 0.5) * 39.0, (uniform() + 0.5) * 39.0, uniform() + 0.5);
            mixed.push(std::array::from_fn(|i| c * sphere[a as usize][i] + (1.0 - c) * sphere[b as usize][i]));
        }
        let mut counts = Vec::new();
        for points in [sphere, mixed] {
            let scale = points.iter().map(|p| p.iter().map(|x| x * x).sum::<f64>().sqrt()).fold(0.0, f64::max);
            let mean: W6 = std::array::from_fn(|i| points.iter().map(|p| p[i]).sum::<f64>() / points.len() as f64);
            let mut extreme = 0;
            for k in 0..points.len() {
                let all: Vec<usize> = (0..points.len()).filter(|&j| j != k).collect();
                let full = separation(&points, k, scale, &all).unwrap().1 > EXTREME_MARGIN;
                assert_eq!(is_extreme(&points, k, scale, &mean).unwrap(), full, "point {k}");
                extreme += full as usize;
            }
            counts.push(extreme);
        }
        // mostly vertices, then mostly not: both answers are tested
        assert!(counts[0] > 200 && counts[1] > 0 && counts[1] < 100, "{counts:?} extreme of 300 each");
    }
}
