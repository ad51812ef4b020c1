//! The expanding-polytope search for the distance from the origin to the boundary of a convex
//! set in 6-D, given only its support function (see the module docs of `quality` for the maths).
//!
//! The inner polytope P is a simplicial complex: every facet has 6 vertices, a unit outward
//! normal `a`, an offset `h = a . v` and the 6 neighbours across the ridges opposite each vertex.
//! All buffers live in [`Epa`] and are cleared, not freed, between calls, so after the first few
//! calls (warm-up) a call allocates nothing.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::wrench::W6;

const D: usize = 6;
const NONE: u32 = u32::MAX;

#[inline]
fn dot(a: &W6, b: &W6) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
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
    /// or after `max_vertices` vertices (then `Outcome::gap` says how far it got).
    Gap { rel: f64, max_vertices: usize },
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

#[derive(Clone, Copy)]
struct Facet {
    v: [u32; D],
    nb: [u32; D],
    a: W6,
    h: f64,
    /// Signed distance of the point being inserted (scratch, valid while `mark` is current).
    d: f64,
    mark: u32,
    alive: bool,
}

#[derive(Clone, Copy)]
struct Entry {
    h: f64,
    id: u32,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    // BinaryHeap is a max-heap: reverse so that the smallest offset pops first; the id breaks
    // ties so that the order (and so every result) is deterministic.
    fn cmp(&self, o: &Self) -> Ordering {
        o.h.total_cmp(&self.h).then(o.id.cmp(&self.id))
    }
}

/// Why a search could not go on with the fast insertion.
#[derive(Debug)]
struct Inconsistent;

/// The reusable expanding-polytope search.
#[derive(Default)]
pub(crate) struct Epa {
    verts: Vec<W6>,
    facets: Vec<Facet>,
    heap: BinaryHeap<Entry>,
    seed_vertex: Vec<bool>,
    resid: Vec<W6>,
    visible: Vec<u32>,
    horizon: Vec<(u32, u8, u32)>,
    keys: Vec<(u128, u32, u8)>,
    stamp: u32,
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
        self.facets.clear();
        self.heap.clear();
        self.seed_vertex.clear();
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
        let scale = seeds.iter().map(norm).fold(0.0, f64::max);
        if !(scale > 0.0) || !scale.is_finite() {
            return Ok(0.0);
        }
        let noise = 1e-14 * scale;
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
        // vertex u is the facet that leaves out u, i.e. facet u.
        for k in 0..=D {
            let mut v = [0u32; D];
            let mut nb = [0u32; D];
            let mut s = 0;
            for u in 0..=D {
                if u != k {
                    v[s] = u as u32;
                    nb[s] = u as u32;
                    s += 1;
                }
            }
            let Some((a, h)) = self.normal_from_vertices(&v) else {
                return Ok(0.0);
            };
            self.push_facet(v, nb, a, h);
        }

        let mut point = [0.0; D];
        let mut upper = f64::INFINITY;
        loop {
            let Some(e) = self.heap.pop() else {
                return Ok(0.0);
            };
            let f = self.facets[e.id as usize];
            if !f.alive {
                continue;
            }
            let (s, idx) = support.support(&f.a, &mut point);
            self.stats.support_queries += 1;
            if !(s > 0.0) {
                // All of K lies in {x : a . x <= s <= 0}: the origin is not strictly inside.
                // (A NaN support also ends here rather than looping.)
                return Ok(0.0);
            }
            upper = upper.min(s);
            match stop {
                Stop::Exact { rel } => {
                    let is_vertex = idx.is_some_and(|i| self.seed_vertex[i]);
                    if is_vertex || s - f.h <= rel * f.h.abs() + noise {
                        return Ok(if f.h > noise { f.h } else { 0.0 });
                    }
                }
                Stop::Gap { rel, max_vertices } => {
                    let lower = f.h;
                    let gap = upper - lower;
                    if gap <= rel * upper + noise {
                        self.stats.gap = if upper > 0.0 { gap.max(0.0) / upper } else { 0.0 };
                        return Ok(if upper > noise { upper } else { 0.0 });
                    }
                    if self.verts.len() >= max_vertices {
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
            self.facets[e.id as usize].d = s - f.h;
            if self.robust {
                self.insert_robust(p, scale);
            } else {
                self.insert(e.id, p, scale)?;
            }
        }
    }

    fn push_facet(&mut self, v: [u32; D], nb: [u32; D], a: W6, h: f64) -> u32 {
        let id = self.facets.len() as u32;
        self.facets.push(Facet { v, nb, a, h, d: 0.0, mark: 0, alive: true });
        self.heap.push(Entry { h, id });
        self.stats.facets_created += 1;
        id
    }

    /// Greedy maximum-spread simplex: the point farthest from the mean, the point farthest from
    /// it, then repeatedly the point farthest from the affine hull of those chosen. None when
    /// the points do not span 6-D (the farthest residual is rounding noise).
    fn first_simplex(&mut self, pts: &[W6], scale: f64) -> Option<[usize; D + 1]> {
        let n = pts.len();
        let mut mean = [0.0; D];
        for p in pts {
            for k in 0..D {
                mean[k] += p[k] / n as f64;
            }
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
        for p in pts {
            let mut r = [0.0; D];
            for k in 0..D {
                r[k] = p[k] - o[k];
            }
            self.resid.push(r);
        }
        let tol = 1e-11 * scale;
        for step in 1..=D {
            let mut best = -1.0;
            let mut arg = 0;
            for (i, r) in self.resid.iter().enumerate() {
                let d = dot(r, r);
                if d > best {
                    best = d;
                    arg = i;
                }
            }
            if !(best.sqrt() > tol) {
                return None;
            }
            chosen[step] = arg;
            let mut q = self.resid[arg];
            let l = norm(&q);
            for k in 0..D {
                q[k] /= l;
            }
            // Project the new direction out of every residual (Gram-Schmidt on the fly); the
            // residuals stay orthogonal to the chosen flat to rounding, which is all the
            // greedy choice needs.
            for r in self.resid.iter_mut() {
                let c = dot(r, &q);
                for k in 0..D {
                    r[k] -= c * q[k];
                }
            }
        }
        Some(chosen)
    }

    /// Unit normal of the hyperplane through 6 vertices (modified Gram-Schmidt, twice, on the
    /// edge vectors, then the coordinate axis least in their span, projected out), oriented
    /// away from the interior point. None for a degenerate (rank < 5) vertex set.
    fn normal_from_vertices(&self, v: &[u32; D]) -> Option<(W6, f64)> {
        let o = self.verts[v[0] as usize];
        let mut q = [[0.0; D]; D - 1];
        for i in 1..D {
            let p = self.verts[v[i] as usize];
            let mut e = [0.0; D];
            for k in 0..D {
                e[k] = p[k] - o[k];
            }
            let l0 = norm(&e);
            for _ in 0..2 {
                for qj in &q[..i - 1] {
                    let c = dot(&e, qj);
                    for k in 0..D {
                        e[k] -= c * qj[k];
                    }
                }
            }
            let l = norm(&e);
            if !(l > 1e-13 * l0) || l == 0.0 {
                return None;
            }
            for k in 0..D {
                e[k] /= l;
            }
            q[i - 1] = e;
        }
        let mut axis = 0;
        let mut best = f64::INFINITY;
        for k in 0..D {
            let s: f64 = q.iter().map(|qj| qj[k] * qj[k]).sum();
            if s < best {
                best = s;
                axis = k;
            }
        }
        let mut a = [0.0; D];
        a[axis] = 1.0;
        for _ in 0..2 {
            for qj in &q {
                let c = dot(&a, qj);
                for k in 0..D {
                    a[k] -= c * qj[k];
                }
            }
        }
        let l = norm(&a);
        for k in 0..D {
            a[k] /= l;
        }
        let mut h = 0.0;
        for &i in v {
            h += dot(&a, &self.verts[i as usize]);
        }
        h /= D as f64;
        if dot(&a, &self.interior) > h {
            for k in 0..D {
                a[k] = -a[k];
            }
            h = -h;
        }
        Some((a, h))
    }

    /// Inserts vertex `p`, seen from facet `f0`: the visible region by breadth-first search over
    /// neighbour links, one new facet per horizon ridge, links between the new facets by their
    /// shared 4-vertex faces (found by rotating about each face).
    fn insert(&mut self, f0: u32, p: u32, scale: f64) -> Result<(), Inconsistent> {
        let vis_tol = 1e-13 * scale;
        let chk_tol = 1e-12 * scale;
        self.stamp = self.stamp.wrapping_add(2);
        if self.stamp == 0 {
            // After a wrap, old marks could collide with new stamps.
            for f in self.facets.iter_mut() {
                f.mark = 0;
            }
            self.stamp = 2;
        }
        let (vis, inv) = (self.stamp, self.stamp + 1);
        let pt = self.verts[p as usize];
        self.visible.clear();
        self.horizon.clear();
        self.facets[f0 as usize].mark = vis;
        self.visible.push(f0);
        let mut i = 0;
        while i < self.visible.len() {
            let f = self.visible[i];
            i += 1;
            for k in 0..D {
                let g = self.facets[f as usize].nb[k];
                let gf = &mut self.facets[g as usize];
                if gf.mark == vis {
                    continue;
                }
                if gf.mark != inv {
                    gf.d = dot(&gf.a, &pt) - gf.h;
                    if gf.d > vis_tol {
                        gf.mark = vis;
                        self.visible.push(g);
                        continue;
                    }
                    gf.mark = inv;
                }
                self.horizon.push((f, k as u8, g));
            }
        }
        for &f in &self.visible {
            self.facets[f as usize].alive = false;
        }
        for hi in 0..self.horizon.len() {
            let (f, k, g) = self.horizon[hi];
            let ff = self.facets[f as usize];
            let gf = self.facets[g as usize];
            let k = k as usize;
            let mut v = ff.v;
            v[k] = p;
            // The new facet's hyperplane is in the pencil of the two planes through its ridge:
            // a = d_f a_g - d_g a_f vanishes at p and is a positive combination of two outward
            // normals (d_f > 0 >= d_g). Checked on the vertices; recomputed when rounding bites.
            let mut a = [0.0; D];
            for c in 0..D {
                a[c] = ff.d * gf.a[c] - gf.d * ff.a[c];
            }
            let l = norm(&a);
            let mut ok = l > 1e-9 * (ff.d - gf.d);
            let mut h = 0.0;
            if ok {
                for c in 0..D {
                    a[c] /= l;
                }
                h = dot(&a, &pt);
                for &u in &v {
                    if (dot(&a, &self.verts[u as usize]) - h).abs() > chk_tol {
                        ok = false;
                        break;
                    }
                }
            }
            if !ok {
                match self.normal_from_vertices(&v) {
                    Some((a2, h2)) => {
                        a = a2;
                        h = h2;
                    }
                    None => return Err(Inconsistent),
                }
            }
            let mut nb = [NONE; D];
            nb[k] = g;
            let id = self.push_facet(v, nb, a, h);
            let gn = &mut self.facets[g as usize].nb;
            match gn.iter().position(|&x| x == f) {
                Some(j) => gn[j] = id,
                None => return Err(Inconsistent),
            }
            // The dead facet's slot now names its replacement, for the linking below.
            self.facets[f as usize].nb[k] = id;
            self.horizon[hi].2 = id;
        }
        // Link the new facets to each other. The new facet F on the ridge f \ {v_k} and the
        // face S + p of F (S = f \ {v_k, u}) has as neighbour the new facet on the other horizon
        // ridge that contains S. Rotate around S through visible facets from f: leave each one
        // across its other ridge that contains S until the facet beyond is not visible; the
        // slot crossed last holds the new facet (set above).
        let vis = self.stamp;
        for hi in 0..self.horizon.len() {
            let (f, k, id) = self.horizon[hi];
            let k = k as usize;
            let fv = self.facets[f as usize].v;
            for j in 0..D {
                if j == k {
                    continue;
                }
                let (vk, u) = (fv[k], fv[j]);
                let in_s = |w: u32| w != vk && w != u && fv.contains(&w);
                let mut cur = f;
                let mut x_in = u;
                let mut exit = j;
                let mut steps = 0;
                let other = loop {
                    let nxt = self.facets[cur as usize].nb[exit];
                    if self.facets[nxt as usize].mark != vis {
                        break nxt;
                    }
                    // In nxt, the vertex shared with cur outside S is cur's other non-S vertex.
                    let cv = self.facets[cur as usize].v;
                    let shared = cv.iter().copied().find(|&w| w != x_in && !in_s(w));
                    let Some(shared) = shared else { return Err(Inconsistent) };
                    let nv = self.facets[nxt as usize].v;
                    let Some(e) = nv.iter().position(|&w| w == shared) else { return Err(Inconsistent) };
                    cur = nxt;
                    x_in = shared;
                    exit = e;
                    steps += 1;
                    if steps > self.facets.len() {
                        return Err(Inconsistent);
                    }
                };
                self.facets[id as usize].nb[j] = other;
            }
        }
        // Every link must be mutual, else rounding broke the visible region's topology.
        for hi in 0..self.horizon.len() {
            let id = self.horizon[hi].2;
            for j in 0..D {
                let o = self.facets[id as usize].nb[j];
                if o == NONE || !self.facets[o as usize].nb.contains(&id) {
                    return Err(Inconsistent);
                }
            }
        }
        Ok(())
    }

    /// The insertion used after an inconsistency: every facet that sees `p` goes, and every
    /// ridge of exactly one removed facet is coned to `p` (mod 2 the removed region's boundary is
    /// always a closed cycle, so the surface stays closed whatever rounding decides).
    fn insert_robust(&mut self, p: u32, scale: f64) {
        let vis_tol = 1e-13 * scale;
        let pt = self.verts[p as usize];
        self.visible.clear();
        for (i, f) in self.facets.iter().enumerate() {
            if f.alive && dot(&f.a, &pt) - f.h > vis_tol {
                self.visible.push(i as u32);
            }
        }
        self.keys.clear();
        for &f in &self.visible {
            let ff = &self.facets[f as usize];
            for k in 0..D {
                let mut key = [0u32; D - 1];
                let mut c = 0;
                for (t, &u) in ff.v.iter().enumerate() {
                    if t != k {
                        key[c] = u;
                        c += 1;
                    }
                }
                key.sort_unstable();
                let mut packed = 0u128;
                for u in key {
                    packed = packed << 25 | u as u128;
                }
                self.keys.push((packed, f, k as u8));
            }
        }
        for &f in &self.visible {
            self.facets[f as usize].alive = false;
        }
        self.keys.sort_unstable_by_key(|x| x.0);
        let n = self.keys.len();
        let mut i = 0;
        while i < n {
            let mut j = i + 1;
            while j < n && self.keys[j].0 == self.keys[i].0 {
                j += 1;
            }
            if j - i == 1 {
                let (_, f, k) = self.keys[i];
                let mut v = self.facets[f as usize].v;
                v[k as usize] = p;
                if let Some((a, h)) = self.normal_from_vertices(&v) {
                    self.push_facet(v, [NONE; D], a, h);
                }
            }
            i = j;
        }
        
    }

    /// Vertices of the last search's inner polytope.
    pub(crate) fn vertex_count(&self) -> usize {
        self.verts.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of a fixed pseudo-random cloud (a linear congruential generator: no dependency).
    fn cloud(n: usize, seed: u64, shift: f64) -> Vec<W6> {
        let mut s = seed;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        (0..n).map(|_| std::array::from_fn(|k| next() + if k == 0 { shift } else { 0.0 })).collect()
    }

    #[test]
    fn robust_insertion_agrees_with_the_fast_one() {
        let mut e = Epa::default();
        for (seed, shift) in [(1, 0.0), (2, 0.3), (3, -0.5), (4, 2.0), (5, 0.1)] {
            let pts = cloud(80, seed, shift);
            let fast = e.run(&pts, &PointSet(&pts), Stop::Exact { rel: 1e-11 });
            assert!(!e.stats.robust);
            e.robust = true;
            let slow = e.run_once(&pts, &PointSet(&pts), Stop::Exact { rel: 1e-11 }).unwrap();
            assert!(e.stats.robust);
            assert!((fast - slow).abs() <= 1e-12 * fast.max(1e-300), "seed {seed}: {fast} vs {slow}");
            if shift.abs() < 1.0 {
                assert!(fast > 0.0, "seed {seed}");
            } else {
                assert_eq!(fast, 0.0);
            }
        }
    }
}
