//! synergrasp-quality: grasp quality without a simulator. The Ferrari-Canny epsilon metric,
//! exactly and fast, its exact-cone variant, a Simox-compatible mode, force closure and a
//! grasp-force optimisation, over contacts given as positions, inward normals and normal forces.
//!
//! ```
//! use synergrasp_quality::{Contact, QualityParams, QualitySolver};
//! // Four fingertips on a sphere of radius 4 cm, pushing 2 N each towards its centre.
//! let contacts: Vec<Contact> = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.2], [0.0, -1.0, -0.2]]
//!     .iter()
//!     .map(|d: &[f64; 3]| Contact { position: d.map(|x| 0.04 * x), normal: d.map(|x| -x), force: 2.0 })
//!     .collect();
//! let params = QualityParams { friction: 0.5, cone_edges: 8, center: [0.0; 3], torque_scale: 1.0 / 0.04 };
//! let mut solver = QualitySolver::new(); // reuse it: after warm-up a call allocates nothing
//! let q = solver.evaluate(&contacts, &params)?;
//! assert!(q.force_closure && q.epsilon > 0.0 && q.epsilon_cone >= q.epsilon);
//! # Ok::<(), synergrasp_quality::QualityError>(())
//! ```
//!
//! The environment (`synergrasp-env`) reads the contacts of a MuJoCo state into [`Contact`]s;
//! nothing here depends on MuJoCo. `synergrasp quality --input FILE.json` evaluates the JSON
//! problems of [`problem`], and Python has the same functions as `synergrasp.quality`.
//!
//! # The contract
//!
//! For contact i with position p_i, unit inward normal n_i (the direction in which the hand
//! pushes on the object), normal force f_i >= 0 and friction coefficient mu, the tangent basis is
//! t1 = normalize(n_i x e), t2 = n_i x t1, where e is the coordinate axis with the smallest
//! |n_i . e| (the first such axis on a tie). The m cone edges are
//!
//! ```text
//! d_ij = n_i + mu (cos(2 pi j / m) t1 + sin(2 pi j / m) t2),   j = 0..m-1
//! ```
//!
//! (normal component exactly 1, not normalised), and the wrench points are
//! w_ij = (f_i d_ij, lambda (p_i - c) x f_i d_ij) with c the object's centre and lambda the torque
//! scale. Contacts with f_i = 0 are left out. Let W = conv{w_ij}.
//!
//! * `epsilon` is the distance from the origin to the nearest facet of W when the origin lies
//!   strictly inside W, and 0 otherwise (also when W is not full-dimensional).
//! * `epsilon_unit` is the same with every f_i > 0 set to 1.
//! * `force_closure` is `epsilon_unit > 0`.
//! * `epsilon_relative` is `epsilon / max_i f_i` (0 when epsilon is 0): scale-free, at most
//!   `epsilon_unit`; the environment's reward (v1) is built on it.
//! * `epsilon_cone` is the same distance for the convex hull of the exact Coulomb cones' rims
//!   {f_i (n_i + mu t) : |t| = 1, t . n_i = 0} (no linearisation).
//!
//! # The maths: a distance from a support function
//!
//! For a convex body K with the origin in its interior, the distance from the origin to the
//! boundary is `min over unit u of h_K(u)`, with h_K(u) = max_{x in K} u . x the support
//! function; when the origin is not in the interior that minimum is <= 0. For the wrench points
//! h_W(u) is a max over 8 m points; for the exact cones it has a closed form per contact:
//!
//! ```text
//! h(u) = max_i f_i (v_i . n_i + mu |v_i - (v_i . n_i) n_i|),   v_i = u_f + lambda u_t x (p_i - c)
//! ```
//!
//! since u . (F, lambda r x F) = F . (u_f + lambda u_t x r).
//!
//! # The algorithm: an exact expanding-polytope search (`src/epa/`)
//!
//! Instead of the full hull (qhull builds ~17,000 facets for 144 points in 6-D), grow an inner
//! polytope P inside W only where W is nearest to the origin:
//!
//! 1. Start from a greedy maximum-spread simplex (the point farthest from the mean, the farthest
//!    from it, then repeatedly the farthest from the affine hull of those chosen). If some step
//!    finds no point farther than 1e-11 x the data's scale from that hull, W is not
//!    full-dimensional and epsilon is 0. The simplex need not contain the origin.
//! 2. Keep P's facets (unit outward normal a, signed offset h = a . x on the facet) in a priority
//!    queue by offset (a tournament tree over the facet ids). Pop the nearest facet and query
//!    the support s = h_W(a).
//!    * s <= 0: W lies in {a . x <= 0}; the origin is not strictly inside: 0.
//!    * s <= h + 1e-11 |h| (+ rounding noise of the data's scale), or the support point is
//!      already a vertex of P: the facet is a facet of W. Every other facet of P has an
//!      offset of at least h, so when h > 0 the origin is inside P, and since P is inside W,
//!      dist(0, boundary W) >= dist(0, boundary P) = h >= dist(0, boundary W): epsilon = h.
//!      When h <= 0 that facet of W leaves the origin outside or on the boundary: 0.
//!    * Otherwise insert the support point: the facets it sees (a breadth-first search from the
//!      popped facet over neighbour links) go, one new facet joins the point to each horizon
//!      ridge, and the new facets are linked to each other through their shared 4-vertex faces
//!      (a hash table of the faces' sorted vertex ids, reused between insertions; each face must
//!      be met exactly twice). A new facet's hyperplane comes from the two facets that share its
//!      ridge, a = d_f a_g - d_g a_f, h = d_f h_g - d_g h_f with d the signed distances of the
//!      new point, with no vertex check: each facet carries a bound on how far rounding may have
//!      moved its plane (propagated through this formula), and a plane whose bound passes
//!      1e-12 x the data's scale is recomputed from its vertices (Gram-Schmidt). The answer is
//!      the offset of the final facet's plane recomputed from its vertices.
//!    * Facets with an offset above the best upper bound (the smallest support value seen)
//!      stay out of the queue: they can never be the nearest.
//! 3. Every insertion adds a point of W that is not yet a vertex, so the search ends after at
//!    most as many insertions as there are points (typically 15-30 of 144).
//!
//! If rounding ever makes a visible region that is not a topological ball (a face met once or
//! three times, a neighbour slot that is not found), the search starts again with an insertion
//! that rescans every facet and cones every ridge of exactly one removed facet (ridges matched
//! by sorted, packed vertex keys); it is slower but cannot go wrong topologically.
//!
//! Cost, 18 contacts x 8 edges on grasp-like sets: about 0.1 ms per call, some 200 times less
//! than qhull's full hull of the same points, and about 0.6 ms for the exact cones
//! (`cargo bench -p synergrasp-quality --bench quality`; the figures and what was tried are in
//! `docs/decisions/epsilon-search.md`).
//!
//! `epsilon_cone` runs the same search with the closed-form support of the exact cones. W is then
//! smooth, the search cannot end on a true facet, and it keeps two bounds instead: the smallest
//! support value seen, an upper bound U (every h(u) >= the distance), and the offset L of the
//! nearest facet of the inner polytope, a lower bound. It stops when U - L <= 1e-8 U and reports
//! U, within a certified relative 1e-8 of the exact value (or after 4096 vertices or 2^19 facets
//! created, whichever comes first, with the gap reached in [`QualitySolver::last_stats`]). It starts from the m-edge pyramid points.
//!
//! All buffers belong to a [`QualitySolver`]; after warm-up a call allocates nothing.
//!
//! # The Simox mode
//!
//! [`simox`] reproduces the epsilon of Simox's GraspStudio (the simulator of the paper); its
//! docs list every difference from the contract above.
//!
//! # The rest
//!
//! * [`gfo`]: the smallest normal forces in exact friction cones that balance an external wrench
//!   (an SOCP solved with clarabel), and force closure.
//! * [`problem`]: the JSON problem of `synergrasp quality`, with validation naming the field.

// `!(x > tol)` is meant: it is also true for NaN, which must take the safe branch; and the
// small fixed-size 6-D loops read better with indices.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

mod cone;
mod epa;
pub mod gfo;
pub mod problem;
pub mod simox;
mod wrench;

pub use epa::EpaStats;
pub use wrench::tangent_basis;

use serde::{Deserialize, Serialize};
use wrench::{Prepared, W6};

/// One contact of the hand on the object.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// Contact point (m), in the frame of `QualityParams::center`; within 1e150 of the centre in
    /// every coordinate.
    pub position: [f64; 3],
    /// Inward normal: the direction in which the hand pushes on the object. Need not be unit
    /// length (it is normalised), but must not be zero.
    pub normal: [f64; 3],
    /// Normal force f >= 0 (N). Contacts with f = 0 are left out of the wrench space.
    pub force: f64,
}

/// Parameters of the wrench space.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct QualityParams {
    /// Coulomb friction coefficient mu in [0, 100]. Default 0.5, a typical value for skin or a rubber
    /// pad on wood, plastic or metal (MuJoCo's own default, 1, is rather high for those).
    pub friction: f64,
    /// Number m >= 3 of edges of each linearised friction cone. Default 8.
    pub cone_edges: usize,
    /// Object centre c (m), the point torques are taken about. Default the origin.
    pub center: [f64; 3],
    /// Torque scale lambda > 0 (1/m). Default 1; the environment uses 1 / the object's largest
    /// distance from c to its surface, which makes epsilon independent of the object's size.
    pub torque_scale: f64,
}

impl Default for QualityParams {
    fn default() -> Self {
        Self { friction: 0.5, cone_edges: 8, center: [0.0; 3], torque_scale: 1.0 }
    }
}

/// The grasp-quality figures of one contact set.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspQuality {
    /// Ferrari-Canny epsilon of the linearised cones with the contact forces.
    pub epsilon: f64,
    /// The same with every positive force set to 1.
    pub epsilon_unit: f64,
    /// Epsilon of the exact Coulomb cones with the contact forces (certified relative 1e-8).
    pub epsilon_cone: f64,
    /// `epsilon_unit > 0`: the contacts can resist any wrench.
    pub force_closure: bool,
}

/// Errors of the grasp-quality functions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QualityError {
    /// A field of the input is out of range; `field` names it (`contacts[3].normal`, `friction`).
    #[error("{field}: {reason}")]
    InvalidInput {
        /// Path of the offending field.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The grasp-force optimisation has no solution: the contacts cannot balance the wrench.
    #[error("infeasible: {0}")]
    Infeasible(String),
    /// The convex solver failed for another reason.
    #[error("solver: {0}")]
    Solver(String),
}

impl QualityError {
    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidInput { field: field.into(), reason: reason.into() }
    }
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, QualityError>;

/// Relative stop of the exact search (see the crate docs).
const EXACT_REL: f64 = 1e-11;
/// Certified relative gap of `epsilon_cone`.
pub const CONE_GAP: f64 = 1e-8;
/// Vertex cap of the exact-cone search.
const CONE_MAX_VERTICES: usize = 4096;
/// Facet budget of the exact-cone search: about 230-260 bytes per facet created (both facet
/// cache lines, the horizon buffer, the queue's tree of 24-48 bytes a facet), so some 135 MB at
/// most. Without it badly conditioned cones (long torque arms, forces over several decades)
/// grew to gigabytes before the vertex cap and aborted (docs/robustness.md, finding 1).
const CONE_MAX_FACETS: usize = 1 << 19;

/// Reusable buffers for the epsilon computations: create one per thread and reuse it; after the
/// first calls (warm-up) a call allocates nothing.
#[derive(Default)]
pub struct QualitySolver {
    epa: epa::Epa,
    prepared: Vec<Prepared>,
    points: Vec<W6>,
    angles: Vec<(f64, f64)>,
}

impl QualitySolver {
    /// A solver with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    fn angles(&mut self, m: usize) {
        if self.angles.len() != m {
            wrench::edge_angles(m, &mut self.angles);
        }
    }

    fn build_points(&mut self, params: &QualityParams) {
        self.angles(params.cone_edges);
        self.points.clear();
        for c in &self.prepared {
            wrench::push_edge_wrenches(c, params.friction, params.torque_scale, &self.angles, &mut self.points);
        }
    }

    fn linear(&mut self, contacts: &[Contact], params: &QualityParams, unit: bool) -> Result<f64> {
        wrench::validate_params(params)?;
        wrench::prepare(contacts, &params.center, unit, &mut self.prepared)?;
        self.build_points(params);
        let points = std::mem::take(&mut self.points);
        let e = self.epa.run(&points, &epa::PointSet(&points), epa::Stop::Exact { rel: EXACT_REL });
        self.points = points;
        Ok(e)
    }

    /// `epsilon` of the contract (forces as given).
    pub fn epsilon(&mut self, contacts: &[Contact], params: &QualityParams) -> Result<f64> {
        self.linear(contacts, params, false)
    }

    /// `epsilon_unit` of the contract (every positive force set to 1).
    pub fn epsilon_unit(&mut self, contacts: &[Contact], params: &QualityParams) -> Result<f64> {
        self.linear(contacts, params, true)
    }

    /// `epsilon_relative`: `epsilon` of the forces divided by the largest of them, i.e. the
    /// epsilon of the same contacts once every force is scaled so that the most loaded contact
    /// carries 1. It does not change when every force is scaled by one factor (epsilon is
    /// homogeneous of degree 1 in the forces), so squeezing harder does not raise it; it is at
    /// most `epsilon_unit`, with equality when every touching contact carries the same force, and
    /// a contact that barely touches adds little (its wrenches are short), unlike in
    /// `epsilon_unit`. 0 without force closure or without a touching contact.
    pub fn epsilon_relative(&mut self, contacts: &[Contact], params: &QualityParams) -> Result<f64> {
        let e = self.epsilon(contacts, params)?;
        Ok(relative_to_peak(e, contacts))
    }

    /// `epsilon_cone`: the exact Coulomb cones, to a certified relative gap of [`CONE_GAP`].
    ///
    /// On badly conditioned problems (torque arms far beyond the object, forces over several
    /// decades, very high friction) the search may reach its vertex cap (4,096) or its facet
    /// budget (2^19 facets, about 100 MB) first; it then stops and returns the best upper bound
    /// found (the smallest support value seen: never below the exact value), with the certified
    /// relative gap (upper - lower) / upper reached in [`QualitySolver::last_stats`]`().gap`
    /// (larger than [`CONE_GAP`] exactly when a cap was hit).
    pub fn epsilon_cone(&mut self, contacts: &[Contact], params: &QualityParams) -> Result<f64> {
        wrench::validate_params(params)?;
        wrench::prepare(contacts, &params.center, false, &mut self.prepared)?;
        self.build_points(params);
        let points = std::mem::take(&mut self.points);
        let prepared = std::mem::take(&mut self.prepared);
        let cones = cone::Cones { contacts: &prepared, mu: params.friction, lambda: params.torque_scale };
        let e = self.epa.run(&points, &cones, epa::Stop::Gap { rel: CONE_GAP, max_vertices: CONE_MAX_VERTICES, max_facets: CONE_MAX_FACETS });
        self.points = points;
        self.prepared = prepared;
        Ok(e)
    }

    /// All figures of one contact set.
    pub fn evaluate(&mut self, contacts: &[Contact], params: &QualityParams) -> Result<GraspQuality> {
        let epsilon = self.epsilon(contacts, params)?;
        let epsilon_unit = self.epsilon_unit(contacts, params)?;
        let epsilon_cone = self.epsilon_cone(contacts, params)?;
        Ok(GraspQuality { epsilon, epsilon_unit, epsilon_cone, force_closure: epsilon_unit > 0.0 })
    }

    /// Epsilon of an arbitrary finite set of 6-D points: the distance from the origin to the
    /// boundary of their convex hull when the origin is strictly inside, else 0. Non-finite
    /// points are an error.
    pub fn hull_epsilon(&mut self, points: &[[f64; 6]]) -> Result<f64> {
        if let Some(i) = points.iter().position(|p| p.iter().any(|x| !x.is_finite())) {
            return Err(QualityError::invalid(format!("points[{i}]"), "must be six finite numbers"));
        }
        Ok(self.epa.run(points, &epa::PointSet(points), epa::Stop::Exact { rel: EXACT_REL }))
    }

    /// The wrench points of the contract for these contacts (for references and plots).
    pub fn wrench_points(&mut self, contacts: &[Contact], params: &QualityParams, unit: bool) -> Result<Vec<[f64; 6]>> {
        wrench::validate_params(params)?;
        wrench::prepare(contacts, &params.center, unit, &mut self.prepared)?;
        self.build_points(params);
        Ok(self.points.clone())
    }

    /// Counters of the last search (vertices inserted, facets created, support queries, gap).
    pub fn last_stats(&self) -> EpaStats {
        let mut s = self.epa.stats;
        s.vertices = self.epa.vertex_count();
        s
    }
}

/// `epsilon / max_i f_i` for an `epsilon` of `contacts` (0 when either is 0): see
/// [`QualitySolver::epsilon_relative`]. For callers that already have the epsilon.
pub fn relative_to_peak(epsilon: f64, contacts: &[Contact]) -> f64 {
    let peak = contacts.iter().fold(0.0_f64, |m, c| m.max(c.force));
    if epsilon > 0.0 && peak > 0.0 { epsilon / peak } else { 0.0 }
}

/// `epsilon` with a fresh solver (allocates; use a [`QualitySolver`] in loops).
pub fn epsilon(contacts: &[Contact], params: &QualityParams) -> Result<f64> {
    QualitySolver::new().epsilon(contacts, params)
}

/// All figures with a fresh solver (allocates; use a [`QualitySolver`] in loops).
pub fn evaluate(contacts: &[Contact], params: &QualityParams) -> Result<GraspQuality> {
    QualitySolver::new().evaluate(contacts, params)
}
