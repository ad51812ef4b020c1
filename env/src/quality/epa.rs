//! The expanding-polytope search for the distance from the origin to the boundary of a convex
//! set in 6-D, given only its support function (see the module docs of `quality` for the maths).
//!
//! The inner polytope P is a simplicial complex: every facet has 6 vertex ids in increasing
//! order, the 6 neighbours across the ridges opposite each vertex, and a plane (unit outward
//! normal `a`, offset `h = a . v`). Facets are stored as a structure of arrays (the plane rows are
//! one 64-byte cache line each: the visibility test reads nothing else) and are never moved or
//! reused within a call: a dead facet keeps its plane, which the new facets' planes are built
//! from, and its leaf in the queue is dropped when popped (lazy deletion). All buffers live in [`Epa`]
//! and are cleared, not freed, between calls, so after the first few calls (warm-up) a call
//! allocates nothing.

use std::hint::select_unpredictable;

use super::wrench::W6;

const D: usize = 6;
const NONE: u32 = u32::MAX;
/// `mark` of a facet that has been removed (never a visibility stamp).
const DEAD: u32 = u32::MAX;
/// The largest error bound (in units of the data's scale, see [`Epa::err`]) that a facet plane
/// obtained from its parents' planes may carry; above it the plane is recomputed from the
/// vertices. It is the tolerance of the vertex check that the search used before the bound was
/// tracked.
const ERR_MAX: f64 = 1e-12;

/// `(a0 b0 + a2 b2 + a4 b4) + (a1 b1 + a3 b3 + a5 b5)`: the even and the odd terms summed apart,
/// which the compiler turns into three 2-wide products and two 2-wide sums on x86-64 (SSE2 is
/// part of its baseline); the sequential sum it cannot reorder (5 scalar adds in a chain). The
/// dot products are about a sixth of a call's instructions: this order takes a benchmark call
/// from 1.248M to 1.202M instructions (cachegrind). It rounds differently from the sequential
/// sum, which made `quality_properties`' permutation check fail by 1 ulp (see there).
#[inline]
fn dot(a: &W6, b: &W6) -> f64 {
    (a[0] * b[0] + a[2] * b[2] + a[4] * b[4]) + (a[1] * b[1] + a[3] * b[3] + a[5] * b[5])
}

#[inline]
fn norm(a: &W6) -> f64 {
    dot(a, a).sqrt()
}

/// The vertex ids of the facet that joins `p` (larger than every id) to the ridge of a facet
/// with ids `fv` without the `k`-th: increasing again. (Select, not `copy_from_slice`, which
/// calls memcpy for a variable length: 3% of a call.)
#[inline]
fn cone_ridge(fv: &[u32; D], k: usize, p: u32) -> [u32; D] {
    let mut v = [p; D];
    for t in 0..D - 1 {
        v[t] = if t < k { fv[t] } else { fv[t + 1] };
    }
    v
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

/// A facet's hyperplane, one cache line: what the visibility test reads and writes.
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
struct Plane {
    /// Unit outward normal.
    a: W6,
    /// Offset a . v of the facet's vertices.
    h: f64,
    /// Signed distance a . p - h of the point being inserted (scratch, set by the visibility
    /// search on the visible facets and those beyond the horizon).
    d: f64,
}

/// A facet's combinatorics and bookkeeping, the other cache line of a facet.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Topo {
    /// Vertex ids, increasing.
    v: [u32; D],
    /// `nb[k]` is the neighbour across the ridge without `v[k]`, as `id << 3 | j` with `j` the
    /// index of the neighbour's slot that names this facet back (so that replacing a facet in
    /// its neighbour's list needs no search: that search was ~2% of a call's instructions).
    nb: [u32; D],
    /// A bound on max |a . v - h| over the facet's vertices, divided by the data's scale: how
    /// far rounding may have moved the plane (see [`Epa::insert`]).
    err: f64,
    /// `DEAD`, the stamp of the last insertion whose visibility search found the facet
    /// visible, or 0.
    mark: u32,
}

/// The order-preserving integer of a facet offset: the bits of the float, sign flipped for
/// positives and all bits for negatives, sort as the floats do (one integer compare instead of
/// `total_cmp`).
#[inline]
fn offset_key(h: f64) -> u64 {
    let b = h.to_bits();
    if b >> 63 == 0 { b | 1 << 63 } else { !b }
}

/// No facet (or one kept out, see [`Epa::cutoff`]): above every facet's key but a NaN's.
const EMPTY: u64 = u64::MAX;

/// The facets by offset: a tournament tree over the facet ids. Every facet is a leaf with its
/// offset's key (or `EMPTY`), and every node above holds the smaller key of its two children
/// and whose it is: the root is the nearest facet. A facet is removed when popped, dead or
/// alive (lazy deletion, as with a heap).
///
/// It replaced a binary heap (`std`'s `BinaryHeap`) of the facets under the cutoff: a heap push
/// is a sift-up whose length goes either way, and whether a facet is under the cutoff too, about
/// 760 mispredicted branches per benchmark call of ~1,900 (cachegrind), and a pop, one of ~200
/// per call (most of them dead facets), another ~170. Here the new facets of an insertion are
/// written as leaves (above the cutoff as `EMPTY`) and their nodes recomputed level by level,
/// and a pop recomputes the path of its leaf: loops of fixed length, no data-dependent branch.
/// Measured on the benchmark's problems: 1,915 -> 1,369 mispredicted branches and 1.077M ->
/// 1.108M instructions per call (cachegrind), 97-99 -> 85 us of CPU time per call (best of 10
/// blocks, the two builds alternated three times on the loaded machine). Ties between facets
/// of equal offset now pop in another order: 37 of 4,533 test problems (the benchmark's, 2,000
/// random ones both ways, 500 grasp-like) end on another facet, whose offset differs in the
/// last bits: up to 42 ulp (1e-14 relative).
///
/// The levels are stored one after the other, level l with room for `cap >> l` nodes, and only
/// as many levels as the facet count needs are walked, so one large search does not slow the
/// later ones.
#[derive(Default)]
struct MinTree {
    key: Vec<u64>,
    id: Vec<u32>,
    /// Leaves room (a power of two, 0 before the first use); `key` and `id` hold 2 `cap`.
    cap: usize,
    /// Leaves in use (the facet count). Level l uses ceil(len / 2^l) nodes, and the node after
    /// them (if there is room) is `EMPTY`.
    len: usize,
}

impl MinTree {
    /// The level of the root for `n` leaves: ceil(log2 n).
    #[inline]
    fn top(n: usize) -> u32 {
        if n <= 1 { 0 } else { (n - 1).ilog2() + 1 }
    }

    /// Empties the tree. Nothing is reset: a node in use is written (by `push_leaf` or
    /// `update_from`) before it is read, and `update_from` writes `EMPTY` past the used end of
    /// each level, the only node beyond it that is ever read. (Resetting the nodes of the last
    /// call was a 25 KB fill per benchmark call.)
    fn clear(&mut self) {
        self.len = 0;
    }

    /// Room for `n` leaves (grows by doubling, keeping the nodes in use).
    fn reserve(&mut self, n: usize) {
        if n <= self.cap {
            return;
        }
        let mut cap = self.cap.max(1024);
        while cap < n {
            cap *= 2;
        }
        let (mut key, mut id) = (vec![EMPTY; 2 * cap], vec![0; 2 * cap]);
        let (mut off_old, mut off_new, mut m) = (0, 0, self.len);
        let (mut c_old, mut c_new) = (self.cap, cap);
        while m > 0 && c_old > 0 {
            key[off_new..off_new + m].copy_from_slice(&self.key[off_old..off_old + m]);
            id[off_new..off_new + m].copy_from_slice(&self.id[off_old..off_old + m]);
            off_old += c_old;
            off_new += c_new;
            c_old >>= 1;
            c_new >>= 1;
            m = if m == 1 { 0 } else { m.div_ceil(2) };
        }
        (self.key, self.id, self.cap) = (key, id, cap);
    }

    /// Appends the leaf of the next facet id (`len`; room reserved) with `key`, or `EMPTY` when
    /// `keep` is false, without updating the nodes above: [`MinTree::update_from`] does, for
    /// all new leaves at once.
    ///
    /// # Safety
    /// Room must be reserved: `len < cap`.
    #[inline]
    unsafe fn push_leaf(&mut self, key: u64, keep: bool) {
        let i = self.len;
        debug_assert!(i < self.cap && self.key.len() == 2 * self.cap && self.id.len() == 2 * self.cap);
        // SAFETY: i < cap <= both lengths (the caller's contract).
        unsafe {
            *self.key.get_unchecked_mut(i) = select_unpredictable(keep, key, EMPTY);
            *self.id.get_unchecked_mut(i) = i as u32;
        }
        self.len = i + 1;
    }

    /// Recomputes the nodes above leaves `first..len`, level by level.
    fn update_from(&mut self, first: usize) {
        if first >= self.len {
            return;
        }
        let top = Self::top(self.len);
        let (mut lo, mut hi) = (first, self.len - 1);
        let (mut off, mut c) = (0, self.cap);
        assert!(self.key.len() == 2 * self.cap && self.id.len() == 2 * self.cap);
        let (key, id) = (self.key.as_mut_ptr(), self.id.as_mut_ptr());
        for _ in 0..top {
            if hi + 1 < c {
                // SAFETY: off + hi + 1 < off + c <= 2 cap.
                unsafe { *key.add(off + hi + 1) = EMPTY };
            }
            let up = off + c;
            (lo, hi) = (lo >> 1, hi >> 1);
            for i in lo..=hi {
                // SAFETY: level l starts at `off` with room for c nodes (c even below the
                // root's level), its last used node is the old hi, and 2 i + 1 <= old hi + 1,
                // which is below c when old hi is even; the level above starts at off + c with
                // room for c / 2 > hi nodes; all levels end by 2 cap (both buffers' length).
                unsafe {
                    let (l, r) = (off + 2 * i, off + 2 * i + 1);
                    let right = *key.add(r) < *key.add(l);
                    let j = select_unpredictable(right, r, l);
                    *key.add(up + i) = *key.add(j);
                    *id.add(up + i) = *id.add(j);
                }
            }
            off = up;
            c >>= 1;
        }
    }

    /// Removes and returns the facet of the smallest key (`None` when there is none left).
    #[inline]
    fn pop(&mut self) -> Option<u32> {
        let top = Self::top(self.len);
        let root = 2 * self.cap - ((2 * self.cap) >> top);
        if self.len == 0 || self.key[root] == EMPTY {
            return None;
        }
        let leaf = self.id[root] as usize;
        // Its leaf becomes empty and the path above it is recomputed.
        let (key, id) = (self.key.as_mut_ptr(), self.id.as_mut_ptr());
        let (mut kc, mut ic) = (EMPTY, leaf as u32);
        let (mut off, mut c, mut i) = (0, self.cap, leaf);
        // SAFETY: the root was read (bounds checked) at the start of level `top`; the path of
        // leaf < len stays in the levels below it (i < c at every level).
        unsafe {
            *key.add(leaf) = EMPTY;
            for _ in 0..top {
                let s = i ^ 1;
                let (ks, is) = (*key.add(off + s), *id.add(off + s));
                // The sibling wins when smaller: on a tie the node keeps the facet of this path,
                // whichever side it is on (not the left one's, as in `update_from`: that test
                // was 5 of a level's 17 instructions). The facet a tie goes to then depends on
                // the order of the updates, which is fixed by the search: still deterministic.
                let sib = ks < kc;
                kc = select_unpredictable(sib, ks, kc);
                ic = select_unpredictable(sib, is, ic);
                off += c;
                c >>= 1;
                i >>= 1;
                *key.add(off + i) = kc;
                *id.add(off + i) = ic;
            }
        }
        Some(leaf as u32)
    }
}

/// Vertex ids of the fast insertion fit in this many bits (the face keys of
/// [`Epa::link_new_facets`] pack four of them and a stamp into one word). Past that (a point set
/// of more than 4,096 points) every insertion is the robust one.
const ID_BITS: u32 = 12;
/// The bits of a face key that hold its ids; the stamp of the insertion is above.
const KEY_MASK: u64 = (1 << (4 * ID_BITS)) - 1;

/// One slot of the open-addressing table that pairs the new facets of an insertion across
/// their shared faces: 16 bytes, so that the table of a typical insertion stays in L1.
#[derive(Clone, Copy, Default)]
struct Slot {
    /// The stamp of the insertion that filled the slot (16 bits: the slot is empty unless it is
    /// the current one), above the face's 4 vertex ids besides the new point, in increasing
    /// order, `ID_BITS` each.
    word: u64,
    /// The facet that met the face first, times 8, plus the index of its neighbour slot across
    /// it; `NONE` once the second facet has met it.
    facet_slot: u32,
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
            self.cutoff = upper + 1e-9 * scale;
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

    #[inline]
    fn push_facet(&mut self, v: [u32; D], nb: [u32; D], a: W6, h: f64, err: f64) -> u32 {
        let id = self.planes.len() as u32;
        self.planes.push(Plane { a, h, d: 0.0 });
        self.topo.push(Topo { v, nb, err, mark: 0 });
        // A facet beyond the best upper bound can never be the nearest one (see `cutoff`):
        // it stays in the complex, out of the queue (an `EMPTY` leaf).
        self.queue.reserve(id as usize + 1);
        // SAFETY: room reserved on the line above.
        unsafe { self.queue.push_leaf(offset_key(h), h <= self.cutoff) };
        self.stats.facets_created += 1;
        id
    }

    /// `push_facet` without the capacity checks of the two facet vectors: without a possible
    /// reallocation call between, the compiler stores the facet straight from registers
    /// instead of building it on the stack and copying it (cachegrind: 1.155M -> 1.135M
    /// instructions per benchmark call).
    ///
    /// # Safety
    /// `planes` and `topo` (always of equal length) and `queue` must have room for one more
    /// element.
    #[inline]
    unsafe fn push_facet_reserved(&mut self, v: [u32; D], nb: [u32; D], a: W6, h: f64, err: f64) -> u32 {
        let n = self.planes.len();
        debug_assert!(self.topo.len() == n && n < self.planes.capacity() && n < self.topo.capacity());
        // SAFETY: the caller reserved the room; the elements are written before the lengths
        // grow over them.
        unsafe {
            self.planes.as_mut_ptr().add(n).write(Plane { a, h, d: 0.0 });
            self.planes.set_len(n + 1);
            self.topo.as_mut_ptr().add(n).write(Topo { v, nb, err, mark: 0 });
            self.topo.set_len(n + 1);
        }
        // SAFETY: the caller reserved room in the tree too (see `insert`).
        unsafe { self.queue.push_leaf(offset_key(h), h <= self.cutoff) };
        self.stats.facets_created += 1;
        n as u32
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
        // Summed, then one division per coordinate (not one per point: 864 divisions were ~1%
        // of a benchmark call's time).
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
        let tol = 1e-11 * scale;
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

    /// Unit normal of the hyperplane through 6 vertices (modified Gram-Schmidt, twice, on the
    /// edge vectors, then the coordinate axis least in their span, projected out), oriented
    /// away from the interior point, its offset and its measured error (max |a . v - h| over
    /// the vertices, over `scale`). None for a degenerate (rank < 5) vertex set.
    fn plane_from_vertices(&self, v: &[u32; D], scale: f64) -> Option<(W6, f64, f64)> {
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
        let mut dots = [0.0; D];
        let mut h = 0.0;
        for (t, &i) in v.iter().enumerate() {
            dots[t] = dot(&a, &self.verts[i as usize]);
            h += dots[t];
        }
        h /= D as f64;
        let err = dots.iter().map(|x| (x - h).abs()).fold(0.0, f64::max) / scale + 4.0 * f64::EPSILON;
        if dot(&a, &self.interior) > h {
            for k in 0..D {
                a[k] = -a[k];
            }
            h = -h;
        }
        Some((a, h, err))
    }

    /// The offset of facet `id`'s plane recomputed from its vertices (oriented like the stored
    /// normal), or the stored offset if they are degenerate.
    fn final_offset(&self, id: usize, scale: f64) -> f64 {
        let pl = &self.planes[id];
        match self.plane_from_vertices(&self.topo[id].v, scale) {
            Some((a, h, _)) => {
                if dot(&a, &pl.a) >= 0.0 {
                    h
                } else {
                    -h
                }
            }
            None => pl.h,
        }
    }

    /// Inserts vertex `p`, seen from facet `f0`: the visible region by breadth-first search over
    /// neighbour links from `f0`, one new facet per horizon ridge, links between the new facets
    /// through their shared faces (a hash table of the faces' vertex ids).
    ///
    /// This is the hot path. Measured on the benchmark's problems (18 x 8, ~20.5 insertions and
    /// ~1,549 facets created per call): 1.134M instructions per call (cachegrind; 1.311M before
    /// the changes listed on the functions, 1.077M before the tournament tree and the face
    /// table's select, which traded instructions for mispredictions), ~730 per facet: the face
    /// links ~43%, this function (new planes, pushes, the queue's updates) ~25%, the visibility
    /// search ~17%, support queries and pops ~9%, the first simplex 3%; ~650 mispredicted
    /// branches per call (~1,900 before those two). About 80-90 us per call on the loaded 2-core
    /// machine (95-99 us before those two and the visibility search's skipped checks, best
    /// blocks of CPU time; 100-120 us earlier).
    /// Tried and measured slower: linking by rotation about the faces through the removed
    /// facets (pointer chasing: 250 us), direct links between the new facets of one removed
    /// facet (branches: +15%), reusing dead facet slots through a free list (no gain), the
    /// visibility marks in an array of their own (one cache line a neighbour instead of two, in
    /// principle: cachegrind counted 3% more L1 misses). Unchecked indexing in
    /// `link_new_facets` was first measured +18% slower: without the bounds checks the compiler
    /// turned the selects on `second` into branches (cachegrind: 2,300 -> 5,700 mispredicted
    /// branches per call); with `select_unpredictable` it is 4% fewer instructions per call.
    /// Starting from the simplex plus the support points of the 12 +-axis directions created
    /// 35% more facets (2,094 per call) and a simplex of the support points of the 7 vertex
    /// directions of a regular simplex 7% more (1,663): the greedy maximum-spread simplex
    /// stays. Measured no faster (CPU time, alternated): leaves in the queue's tree only for the
    /// facets under the cutoff (1.2% fewer instructions, ties in another order), the face table
    /// at a load of 1/8 or 1/4 once its first probe step was a select, both probe slots' words
    /// read before that select (~900 more L1 misses per call), `cone_ridge` by indexed loads
    /// (0.3% fewer instructions).
    fn insert(&mut self, f0: u32, p: u32, scale: f64) -> Result<(), Inconsistent> {
        self.find_visible(f0, p, scale);
        let first_new = self.planes.len() as u32;
        self.planes.reserve(self.n_horizon);
        self.topo.reserve(self.n_horizon);
        self.queue.reserve(first_new as usize + self.n_horizon);
        for hi in 0..self.n_horizon {
            // SAFETY (the unchecked reads here and the write to g's links below): hi <
            // n_horizon <= horizon.len(); f (a visible facet) and g (a neighbour of one, named
            // by a link of a live facet) are ids of existing facets, and facets are never
            // removed within a call; `gl & 7` is a back index, < 6 (see `Topo::nb`). The
            // bounds checks were ~20 instructions per new facet (cachegrind: 1.188M -> 1.155M
            // instructions per benchmark call).
            let (f, k, gl) = unsafe { *self.horizon.get_unchecked(hi) };
            let (fu, gu, k) = (f as usize, (gl >> 3) as usize, k as usize);
            debug_assert!(fu < self.topo.len() && gu < self.topo.len() && (gl & 7) < D as u32);
            // The new facet's vertices: the ridge (f's without the k-th, still increasing) and
            // then p, the largest id so far. Its neighbour across the ridge (opposite p) is g.
            let (tf, tg) = unsafe { (self.topo.get_unchecked(fu), self.topo.get_unchecked(gu)) };
            let v = cone_ridge(&tf.v, k, p);
            let (pf, pg) = unsafe { (self.planes.get_unchecked(fu), self.planes.get_unchecked(gu)) };
            // The new facet's hyperplane is in the pencil of the two planes through its ridge:
            // a = d_f a_g - d_g a_f, h = d_f h_g - d_g h_f (d the signed distances of p, d_f > 0
            // and d_g <= the visibility tolerance) vanishes at p and on the ridge, with no
            // vertex check. Its error at a ridge vertex is (d_f err_g + |d_g| err_f) / |a|, at p
            // the rounding of d_f, d_g, plus the rounding of the combination: the bound `e`,
            // tracked per facet. A plane whose bound passes ERR_MAX (a sharp ridge, |a| small,
            // or a long chain of such), is recomputed from its vertices.
            let (df, dg) = (pf.d, pg.d);
            let mut a = [0.0; D];
            for c in 0..D {
                a[c] = df * pg.a[c] - dg * pf.a[c];
            }
            let mut h = df * pg.h - dg * pf.h;
            let l = norm(&a);
            let w = df + dg.abs();
            let inv_l = 1.0 / l;
            let mut e = (df * tg.err + dg.abs() * tf.err + 16.0 * f64::EPSILON * w) * inv_l + 4.0 * f64::EPSILON;
            if l > 1e-9 * w && e <= ERR_MAX {
                for c in 0..D {
                    a[c] *= inv_l;
                }
                h *= inv_l;
            } else {
                match self.plane_from_vertices(&v, scale) {
                    Some((a2, h2, e2)) => (a, h, e) = (a2, h2, e2),
                    None => return Err(Inconsistent),
                }
            }
            let mut nb = [NONE; D];
            nb[D - 1] = gl;
            // SAFETY: room for n_horizon facets is reserved before the loop.
            let id = unsafe { self.push_facet_reserved(v, nb, a, h, e) };
            // g's slot that named f (index `gl & 7`) now names the new facet, whose slot of g
            // is its last.
            // SAFETY: as above.
            let slot = unsafe { self.topo.get_unchecked_mut(gu).nb.get_unchecked_mut((gl & 7) as usize) };
            debug_assert_eq!(*slot >> 3, f);
            *slot = id << 3 | (D - 1) as u32;
        }
        self.queue.update_from(first_new as usize);
        self.link_new_facets(first_new)
    }

    /// The facets that see `p` (their links into the start of `visible`, from `f0`, which
    /// does, by breadth-first search over neighbour links: the visible region of a convex
    /// polytope is connected) and the horizon ridges (into `horizon[..n_horizon]`); the visible facets are
    /// marked dead.
    ///
    /// Without data-dependent branches: whether a neighbour sees p, and whether it was seen
    /// before, go either way at random (callgrind: 1.3 mispredictions per facet created, some
    /// 15% of a call). Every neighbour's distance is computed (again, when it was seen from
    /// another visible facet than its finder: it comes out the same), and the pushes write
    /// unconditionally and advance by the condition, into buffers kept long enough for the
    /// worst case.
    #[inline(never)]
    fn find_visible(&mut self, f0: u32, p: u32, scale: f64) {
        let vis_tol = 1e-13 * scale;
        self.next_stamp();
        let vis = self.stamp;
        let cap = self.planes.len();
        // Room for every facet (and every ridge of every facet): the unchecked writes below
        // stay in bounds.
        if self.visible.len() < cap + 1 {
            self.visible.resize(cap + 1, 0);
        }
        if self.horizon.len() < D * cap {
            self.horizon.resize(D * cap, (0, 0, 0));
        }
        let pt = self.verts[p as usize];
        // f0 counts as seen: its support gap passed a finer test than vis_tol.
        self.topo[f0 as usize].mark = vis;
        // `visible` holds the links by which the facets were found (facet << 3 | its slot
        // naming the facet it was found from, see `Topo::nb`): that neighbour is visible and
        // seen, so its check is skipped, 5 checks per facet instead of 6 (all 6 for f0), the
        // same results (cachegrind: 1.159M -> 1.134M instructions per benchmark call; CPU time
        // 81.4-83.0 -> 79.7-82.0 us per call, best blocks, alternated three times).
        self.visible[0] = f0 << 3;
        let (mut nv, mut nh) = (1, 0);
        let (planes, topo) = (&mut self.planes[..], &mut self.topo[..]);
        let (visible, horizon) = (&mut self.visible[..], &mut self.horizon[..]);
        // The check of the neighbour of f across its ridge k.
        // SAFETY (of each use): the neighbour links of live facets name facets
        // (`link_new_facets` checks that every link was made), k < D, each facet is pushed to
        // `visible` at most once (marked seen), so nv <= cap (`visible` holds cap + 1), and nh
        // is below the number of checks made, at most D + (D - 1) (nv - 1) <= D cap (the
        // length of `horizon`). Unchecked: the bounds checks were a third of this function's
        // instructions (measured 111 -> 107 us per call).
        macro_rules! check {
            ($f:expr, $k:expr) => {{
                let (f, k): (u32, usize) = ($f, $k);
                let gl = *topo.get_unchecked(f as usize).nb.get_unchecked(k);
                let g_ = (gl >> 3) as usize;
                debug_assert!(g_ < cap && nv <= cap && nh < D * cap);
                let pl = planes.get_unchecked_mut(g_);
                let d = dot(&pl.a, &pt) - pl.h;
                let t = topo.get_unchecked_mut(g_);
                let seen = t.mark == vis;
                pl.d = d;
                let sees = d > vis_tol;
                *visible.get_unchecked_mut(nv) = gl;
                nv += (sees & !seen) as usize;
                t.mark = if sees | seen { vis } else { 0 };
                *horizon.get_unchecked_mut(nh) = (f, k as u8, gl);
                nh += !(sees | seen) as usize;
            }};
        }
        // SAFETY: see `check`.
        unsafe {
            for k in 0..D {
                check!(f0, k);
            }
            let mut i = 1;
            while i < nv {
                let e = *visible.get_unchecked(i);
                i += 1;
                let (f, j) = (e >> 3, (e & 7) as usize);
                // The other ridges in increasing order (the horizon's order as with all six).
                for t in 0..D - 1 {
                    check!(f, t + (t >= j) as usize);
                }
            }
        }
        for &e in &self.visible[..nv] {
            self.topo[(e >> 3) as usize].mark = DEAD;
        }
        self.n_horizon = nh;
    }

    /// Links the new facets `first..` to each other. New facet R + p has, across the face
    /// (R without its i-th vertex) + p, the other new facet whose ridge contains that face; the
    /// face is keyed by its 4 vertex ids other than p (increasing, since the facet's are). Each
    /// key must be met exactly twice, else the visible region was not a ball.
    ///
    /// Without a branch on whether a face is met for the first or the second time (a coin toss:
    /// as a branch it was a misprediction on every other face, 1.1 of the 1.8 per facet
    /// created, some 20% of a call): measured about 116 -> 110 us per call.
    #[inline(never)]
    fn link_new_facets(&mut self, first: u32) -> Result<(), Inconsistent> {
        let n_new = self.planes.len() - first as usize;
        // At most 5 n / 2 faces are ever in the table (a face leaves it when met the second
        // time). Linear probing clusters on these keys: a load of at most 1/8 measured 10%
        // faster per call than 1/4, and 1/4 than 1/2; at most 1/16 (now) takes the mispredicted
        // probe-loop exits from ~1,200 to ~800 per call (cachegrind's branch model) for ~400
        // more L1 misses (the table is touched at one line per face, not in full). Only that
        // prefix of the table is used, so a large insertion once does not slow the later ones
        // (64 KB for a typical insertion).
        let size = (n_new * 5).next_power_of_two() * 8;
        if self.table.len() < size {
            self.table.clear();
            self.table.resize(size, Slot::default());
            self.table_stamp = 0;
        }
        self.table_stamp += 1;
        if self.table_stamp >> (64 - 4 * ID_BITS) != 0 {
            self.table.fill(Slot::default());
            self.table_stamp = 1;
        }
        let stamp = self.table_stamp << (4 * ID_BITS);
        let mask = size - 1;
        let shift = 64 - mask.count_ones();
        let mut matched = 0;
        let n = self.planes.len();
        let (table, topo) = (&mut self.table[..size], &mut self.topo[..n]);
        for id in first..n as u32 {
            // SAFETY: id < n = topo.len().
            let v = unsafe { topo.get_unchecked(id as usize).v };
            // This facet's own links, written once after its faces (a face met the first time
            // leaves NONE; `of` below is never this facet when `pair`: it met the face before).
            let mut own = [NONE; D - 1];
            // The 5 face keys, written out (from a loop that skips id i the compiler made a
            // jump table once the probe below had two reads).
            let (a, b, c, d, e) = (v[0] as u64, v[1] as u64, v[2] as u64, v[3] as u64, v[4] as u64);
            let (ab, cd) = (a << ID_BITS | b, c << ID_BITS | d);
            let abc = ab << ID_BITS | c;
            let keys = [
                (b << (2 * ID_BITS) | cd) << ID_BITS | e,
                (a << (2 * ID_BITS) | cd) << ID_BITS | e,
                (ab << ID_BITS | d) << ID_BITS | e,
                abc << ID_BITS | e,
                abc << ID_BITS | d,
            ];
            for (i, &key) in keys.iter().enumerate() {
                let word = stamp | key;
                // Fibonacci hashing of the packed ids.
                let mut s = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> shift) as usize;
                // Step over the slots of other faces of this insertion (`taken`: x = 0 is this
                // face, x with bits above KEY_MASK an empty slot, an older stamp, so one
                // compare). The first step is a select, the loop only runs on the second: the
                // first slot is another face's for ~5% of the faces, which as the loop's branch
                // was ~780 mispredictions per benchmark call, 57% of them (cachegrind: 1,369 ->
                // 657 per call for 1.108M -> 1.159M instructions; CPU time 85.4-87.9 -> 83.1-83.8
                // us per call, best blocks, alternated three times).
                // SAFETY (all the unchecked indexing below): `s` is masked to `size` =
                // `table.len()`; `id` < n = `topo.len()` and i < 5; `other` is read only from a
                // slot whose word holds this insertion's stamp, written below in this call with
                // a facet id in first..n and a slot index < 5, and (of, ok) is either that or
                // (id, i). Measured: the bounds checks were ~25% of this function's instructions
                // (cachegrind).
                unsafe {
                    let taken = |s: usize| (table.get_unchecked(s).word ^ word).wrapping_sub(1) < KEY_MASK;
                    s = select_unpredictable(taken(s), (s + 1) & mask, s);
                    while taken(s) {
                        s = (s + 1) & mask;
                    }
                    // Either the face's first facet (the slot is empty: claim it) or its second
                    // (link both ways, close the slot); when first, the "other" side written is
                    // this facet's own slot, with NONE.
                    let slot = table.get_unchecked_mut(s);
                    let second = slot.word == word;
                    let other = slot.facet_slot;
                    // A third (fourth...) facet on the face finds the slot closed: it links
                    // nothing and leaves it closed, so it is not counted in `matched` and the
                    // count check after the loop fails. (Not an early return: the compiler then
                    // branched on `second`, a coin toss.)
                    let pair = second & (other != NONE);
                    let me = id << 3 | i as u32;
                    // `select_unpredictable`: without it the selects became branches on
                    // `second` once the bounds checks were gone (15% slower).
                    *slot = Slot { word, facet_slot: select_unpredictable(second, NONE, me) };
                    let of = select_unpredictable(pair, other >> 3, id);
                    let ok = select_unpredictable(pair, other & 7, i as u32);
                    debug_assert!((of as usize) < n && ok < 5);
                    // Links with back indices (see `Topo::nb`): `other` is (of, ok) packed so.
                    own[i] = select_unpredictable(pair, other, NONE);
                    // (When not a pair this writes into this facet's own slot i, which `own`
                    // overwrites below.)
                    *topo.get_unchecked_mut(of as usize).nb.get_unchecked_mut(ok as usize) = me;
                    matched += pair as usize;
                }
            }
            // SAFETY: as above.
            unsafe { topo.get_unchecked_mut(id as usize).nb[..D - 1].copy_from_slice(&own) };
        }
        // Every face side is either in a pair or not: 2 matched = 5 n exactly when every face
        // was met twice (a face met once or three times or more leaves a side unpaired).
        if 2 * matched != 5 * n_new {
            return Err(Inconsistent); // a face met once only, or three times or more
        }
        Ok(())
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

    /// The insertion used after an inconsistency: every facet that sees `p` goes, and every
    /// ridge of exactly one removed facet is coned to `p` (mod 2 the removed region's boundary is
    /// always a closed cycle, so the surface stays closed whatever rounding decides).
    fn insert_robust(&mut self, p: u32, scale: f64) {
        let vis_tol = 1e-13 * scale;
        let pt = self.verts[p as usize];
        self.visible.clear();
        for (i, f) in self.planes.iter().enumerate() {
            if self.topo[i].mark != DEAD && dot(&f.a, &pt) - f.h > vis_tol {
                self.visible.push(i as u32);
            }
        }
        let first_new = self.planes.len();
        self.keys.clear();
        for &f in &self.visible {
            let fv = &self.topo[f as usize].v;
            for k in 0..D {
                // The ridge's ids, increasing (the facet's are), 25 bits each.
                let mut packed = 0u128;
                for (t, &u) in fv.iter().enumerate() {
                    if t != k {
                        packed = packed << 25 | u as u128;
                    }
                }
                self.keys.push((packed, f, k as u8));
            }
        }
        for &f in &self.visible {
            self.topo[f as usize].mark = DEAD;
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
                let (fv, k) = (self.topo[f as usize].v, k as usize);
                let v = cone_ridge(&fv, k, p);
                if let Some((a, h, e)) = self.plane_from_vertices(&v, scale) {
                    self.push_facet(v, [NONE; D], a, h, e);
                }
            }
            i = j;
        }
        self.queue.update_from(first_new);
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
