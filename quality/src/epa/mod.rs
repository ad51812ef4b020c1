//! The expanding-polytope search for the distance from the origin to the boundary of a convex
//! set in 6-D, given only its support function (see the crate docs for the maths).
//!
//! The inner polytope P is a simplicial complex: every facet has 6 vertex ids in increasing
//! order, the 6 neighbours across the ridges opposite each vertex, and a plane (unit outward
//! normal `a`, offset `h = a . v`). Facets are stored as a structure of arrays (the plane rows are
//! one 64-byte cache line each: the visibility test reads nothing else) and are never moved or
//! reused within a call: a dead facet keeps its plane, which the new facets' planes are built
//! from, and its leaf in the queue is dropped when popped (lazy deletion). All buffers live in [`Epa`]
//! and are cleared, not freed, between calls, so after the first few calls (warm-up) a call
//! allocates nothing.
//!
//! The parts: this file, the search (the loop of pops, support queries and stops, and the first
//! simplex); [`facet`], a facet's plane and combinatorics and the plane through 6 vertices;
//! [`queue`], the facets by offset; [`insert`], the insertion of a support point (visible
//! region, horizon, new planes); [`faces`], the table that links the new facets.

use super::wrench::W6;

mod faces;
mod facet;
mod insert;
mod queue;
#[cfg(test)]
mod tests;

use faces::{ID_BITS, Slot};
use facet::{Plane, Topo};
use queue::MinTree;

const D: usize = 6;
const NONE: u32 = u32::MAX;
/// `mark` of a facet that has been removed (never a visibility stamp).
const DEAD: u32 = u32::MAX;

// The tolerances, as multiples of the data's scale (the largest norm of a seed point), so that
// the search answers the same for a problem and the problem scaled.
/// Rounding noise: an offset or a gap below `NOISE x scale` is zero. About 45 times the unit
/// roundoff, above the rounding of a 6-D dot product of such points, far below any distance
/// that matters.
const NOISE: f64 = 1e-14;
/// The first simplex: a residual below `RANK_TOL x scale` means the points do not span 6-D.
/// Well above [`NOISE`], as the residuals carry the rounding of several projections.
const RANK_TOL: f64 = 1e-11;
/// Facets with an offset above the best upper bound plus `CUTOFF_MARGIN x scale` stay out of the
/// queue (see `Epa::cutoff`): a margin far above rounding, so no facet that may be the nearest
/// is left out.
const CUTOFF_MARGIN: f64 = 1e-9;
/// A facet sees the point being inserted when the point is more than `VISIBLE_TOL x scale`
/// beyond its plane: above the planes' rounding, so that a point on a facet's plane does not
/// make a sliver facet.
const VISIBLE_TOL: f64 = 1e-13;

/// `(a0 b0 + a2 b2 + a4 b4) + (a1 b1 + a3 b3 + a5 b5)`: the even and the odd terms summed apart,
/// which the compiler turns into three 2-wide products and two 2-wide sums on x86-64 (SSE2 is
/// part of its baseline); the sequential sum it cannot reorder (5 scalar adds in a chain). The
/// dot products are about a sixth of a call's instructions. It rounds differently from the
/// sequential sum (see `quality_properties`' permutation check).
#[inline]
fn dot(a: &W6, b: &W6) -> f64 {
    (a[0] * b[0] + a[2] * b[2] + a[4] * b[4]) + (a[1] * b[1] + a[3] * b[3] + a[5] * b[5])
}

#[inline]
fn norm(a: &W6) -> f64 {
    dot(a, a).sqrt()
}

/// A support function: `support(u, point)` returns max_{x in K} u . x and writes a maximiser
/// into `point`; for a finite point set it also returns the maximiser's index in the seed list
/// given to [`Epa::run`], so that the search knows when the maximiser is already a vertex.
pub(crate) trait Support {
    fn support(&self, dir: &W6, point: &mut W6) -> (f64, Option<usize>);
}

/// The support function of a finite point set (the linearised cones): a max over the points.
pub(crate) struct PointSet<'a>(pub &'a [W6]);

impl Support for PointSet<'_> {
    #[inline]
    fn support(&self, dir: &W6, point: &mut W6) -> (f64, Option<usize>) {
        let mut best = f64::NEG_INFINITY;
        let mut arg = 0;
        for (i, p) in self.0.iter().enumerate() {
            let s = dot(dir, p);
            if s > best {
                best = s;
                arg = i;
            }
        }
        *point = self.0[arg];
        (best, Some(arg))
    }
}

/// When the search stops.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Stop {
    /// Finite point set: stop at the first popped facet whose support exceeds its offset by at
    /// most `rel |h|` (plus floating-point noise of the data's scale) or whose support point is
    /// already a vertex. That facet is then a facet of the hull, and its offset is exact.
    Exact { rel: f64 },
    /// Smooth set: stop when the best upper bound (the smallest support value seen) and the lower
    /// bound (the smallest facet offset of the inner polytope) are within `rel` of each other,
    /// or after `max_vertices` vertices or `max_facets` facets created (then the answer is the
    /// upper bound and `EpaStats::gap` says how far it got). The facet budget bounds the memory:
    /// in 6-D the facets can grow far faster than the vertices (badly conditioned cones reached
    /// gigabytes before 4,096 vertices), and every facet ever created is kept within a call.
    Gap { rel: f64, max_vertices: usize, max_facets: usize },
}

/// What a search found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EpaStats {
    /// Vertices of the final inner polytope (7 for the first simplex plus one per insertion).
    pub vertices: usize,
    /// Facets created in all.
    pub facets_created: usize,
    /// Support queries made.
    pub support_queries: usize,
    /// Certified relative gap (upper - lower) / upper at the stop; 0 for an exact stop.
    pub gap: f64,
    /// Whether the robust (slower) insertion was needed after a topological inconsistency.
    pub robust: bool,
}

/// Why a search could not go on with the fast insertion.
#[derive(Debug)]
struct Inconsistent;

/// The reusable expanding-polytope search.
#[derive(Default)]
pub(crate) struct Epa {
    verts: Vec<W6>,
    // The facets, a structure of arrays indexed by facet id.
    planes: Vec<Plane>,
    topo: Vec<Topo>,
    /// The facets by offset (the nearest first).
    queue: MinTree,
    seed_vertex: Vec<bool>,
    resid: Vec<W6>,
    visible: Vec<u32>,
    /// (visible facet, index of the ridge, the facet beyond it as in `Topo::nb`).
    horizon: Vec<(u32, u8, u32)>,
    /// The length in use of `horizon` (`visible` and `horizon` are buffers kept long enough for
    /// the worst case of an insertion).
    n_horizon: usize,
    table: Vec<Slot>,
    table_stamp: u64,
    keys: Vec<(u128, u32, u8)>,
    stamp: u32,
    /// Facets with a larger offset are kept out of the queue: the best upper bound U (the
    /// smallest support value seen) plus a margin far above rounding. They would never be
    /// popped: the nearest facet of P has an offset of at most dist(0, boundary P) <=
    /// dist(0, boundary K) <= U when the origin is inside P, and at most 0 otherwise.
    cutoff: f64,
    interior: W6,
    robust: bool,
    pub(crate) stats: EpaStats,
}

/// Outcome of [`Epa::run`]: the distance (0 when the origin is not strictly inside).
pub(crate) type Outcome = f64;

impl Epa {
    /// The distance from the origin to the boundary of K = conv(support) when the origin is
    /// strictly inside K, else 0 (also when K is not full-dimensional). `seeds` are points of K
    /// from which the first simplex is chosen; for a finite set they are the set itself, and the
    /// indices the support function returns refer to them.
    pub(crate) fn run<S: Support>(&mut self, seeds: &[W6], support: &S, stop: Stop) -> Outcome {
        self.robust = false;
        match self.run_once(seeds, support, stop) {
            Ok(v) => v,
            Err(Inconsistent) => {
                // Rounding made the visible region of some insertion not a topological ball.
                // Start again with the insertion that rescans every facet and needs no
                // neighbour links (slower, but it cannot become inconsistent).
                self.robust = true;
                self.run_once(seeds, support, stop).unwrap_or(0.0)
            }
        }
    }

    fn clear(&mut self) {
        self.verts.clear();
        self.planes.clear();
        self.topo.clear();
        self.queue.clear();
        self.seed_vertex.clear();
        self.stamp = 0;
        self.cutoff = f64::INFINITY;
        self.stats = EpaStats { robust: self.robust, ..EpaStats::default() };
    }

    fn run_once<S: Support>(&mut self, seeds: &[W6], support: &S, stop: Stop) -> Result<Outcome, Inconsistent> {
        self.clear();
        self.seed_vertex.resize(seeds.len(), false);
        if seeds.len() < D + 1 {
            return Ok(0.0);
        }
        // The scale of the data: tolerances below are multiples of the rounding error of
        // quantities of this size.
        // (One square root: sqrt is monotone and correctly rounded, so this is exactly the
        // largest norm.)
        let scale = seeds.iter().map(|p| dot(p, p)).fold(0.0, f64::max).sqrt();
        if !(scale > 0.0) || !scale.is_finite() {
            return Ok(0.0);
        }
        let noise = NOISE * scale;
        let Some(simplex) = self.first_simplex(seeds, scale) else {
            return Ok(0.0); // not full-dimensional
        };
        for &i in &simplex {
            self.seed_vertex[i] = true;
            self.verts.push(seeds[i]);
        }
        let mut c = [0.0; D];
        for v in &self.verts {
            for k in 0..D {
                c[k] += v[k] / (D + 1) as f64;
            }
        }
        self.interior = c;
        // Facet k of the simplex leaves out vertex k; its neighbour across the ridge opposite
        // vertex u is the facet that leaves out u, i.e. facet u. Vertex ids come out increasing.
        for k in 0..=D {
            let mut v = [0u32; D];
            let mut nb = [0u32; D];
            let mut s = 0;
            for u in 0..=D {
                if u != k {
                    v[s] = u as u32;
                    // Facet u names facet k in the slot of vertex k among its own.
                    nb[s] = (u as u32) << 3 | (if k < u { k } else { k - 1 }) as u32;
                    s += 1;
                }
            }
            let Some((a, h, e)) = self.plane_from_vertices(&v, scale) else {
                return Ok(0.0);
            };
            self.push_facet(v, nb, a, h, e);
        }
        self.queue.update_from(0);

        let mut point = [0.0; D];
        let mut upper = f64::INFINITY;
        loop {
            let Some(e) = self.queue.pop() else {
                return Ok(0.0);
            };
            let id = e as usize;
            if self.topo[id].mark == DEAD {
                continue;
            }
            let f = self.planes[id];
            let (s, idx) = support.support(&f.a, &mut point);
            self.stats.support_queries += 1;
            if !(s > 0.0) {
                // All of K lies in {x : a . x <= s <= 0}: the origin is not strictly inside.
                // (A NaN support also ends here rather than looping.)
                return Ok(0.0);
            }
            upper = upper.min(s);
            self.cutoff = upper + CUTOFF_MARGIN * scale;
            match stop {
                Stop::Exact { rel } => {
                    let is_vertex = idx.is_some_and(|i| self.seed_vertex[i]);
                    if is_vertex || s - f.h <= rel * f.h.abs() + noise {
                        // The offset of a plane built from its parents' planes may carry up to
                        // ERR_MAX x scale of accumulated rounding; the answer is the plane
                        // through the facet's vertices, computed afresh.
                        let h = self.final_offset(id, scale);
                        return Ok(if h > noise { h } else { 0.0 });
                    }
                }
                Stop::Gap { rel, max_vertices, max_facets } => {
                    let lower = f.h;
                    let gap = upper - lower;
                    if gap <= rel * upper + noise {
                        self.stats.gap = if upper > 0.0 { gap.max(0.0) / upper } else { 0.0 };
                        return Ok(if upper > noise { upper } else { 0.0 });
                    }
                    if self.verts.len() >= max_vertices || self.planes.len() >= max_facets {
                        self.stats.gap = gap / upper;
                        return Ok(upper);
                    }
                }
            }
            if let Some(i) = idx {
                self.seed_vertex[i] = true;
            }
            let p = self.verts.len() as u32;
            self.verts.push(point);
            self.planes[id].d = s - f.h;
            if self.robust || p >= 1 << ID_BITS {
                self.insert_robust(p, scale);
            } else {
                self.insert(e, p, scale)?;
            }
        }
    }

    /// Greedy maximum-spread simplex: the point farthest from the mean, the point farthest from
    /// it, then repeatedly the point farthest from the affine hull of those chosen. None when
    /// the points do not span 6-D (the farthest residual is rounding noise).
    fn first_simplex(&mut self, pts: &[W6], scale: f64) -> Option<[usize; D + 1]> {
        let n = pts.len();
        let mut mean = [0.0; D];
        for p in pts {
            for k in 0..D {
                mean[k] += p[k];
            }
        }
        // Summed, then one division per coordinate (not one per point: the divisions were a
        // measurable share of a call).
        for k in 0..D {
            mean[k] /= n as f64;
        }
        let far = |from: &W6| {
            let mut best = -1.0;
            let mut arg = 0;
            for (i, p) in pts.iter().enumerate() {
                let mut d = 0.0;
                for k in 0..D {
                    d += (p[k] - from[k]) * (p[k] - from[k]);
                }
                if d > best {
                    best = d;
                    arg = i;
                }
            }
            arg
        };
        let mut chosen = [0usize; D + 1];
        chosen[0] = far(&mean);
        let o = pts[chosen[0]];
        self.resid.clear();
        // The squared residual norms and their argmax are computed in the same pass as the
        // residuals (and, below, as each projection): one pass over the points a step instead
        // of two, and no projection after the last choice (same arithmetic, same choices).
        let (mut best, mut arg) = (-1.0, 0);
        for (i, p) in pts.iter().enumerate() {
            let mut r = [0.0; D];
            for k in 0..D {
                r[k] = p[k] - o[k];
            }
            let d = dot(&r, &r);
            if d > best {
                best = d;
                arg = i;
            }
            self.resid.push(r);
        }
        let tol = RANK_TOL * scale;
        for step in 1..=D {
            if !(best.sqrt() > tol) {
                return None;
            }
            chosen[step] = arg;
            if step == D {
                break;
            }
            let mut q = self.resid[arg];
            let l = norm(&q);
            for k in 0..D {
                q[k] /= l;
            }
            // Project the new direction out of every residual (Gram-Schmidt on the fly); the
            // residuals stay orthogonal to the chosen flat to rounding, which is all the
            // greedy choice needs.
            (best, arg) = (-1.0, 0);
            for (i, r) in self.resid.iter_mut().enumerate() {
                let c = dot(r, &q);
                for k in 0..D {
                    r[k] -= c * q[k];
                }
                let d = dot(r, r);
                if d > best {
                    best = d;
                    arg = i;
                }
            }
        }
        Some(chosen)
    }

    /// Moves to a fresh visibility stamp, resetting the marks on a wrap.
    fn next_stamp(&mut self) {
        if self.stamp >= DEAD - 1 {
            for t in self.topo.iter_mut() {
                if t.mark != DEAD {
                    t.mark = 0;
                }
            }
            self.stamp = 0;
        }
        self.stamp += 1;
    }

    /// Vertices of the last search's inner polytope.
    pub(crate) fn vertex_count(&self) -> usize {
        self.verts.len()
    }
}
