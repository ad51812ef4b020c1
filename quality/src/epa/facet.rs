//! A facet of the inner polytope: its plane (one cache line), its combinatorics (the other), and
//! the plane through 6 vertices.

use super::queue::offset_key;
use super::{D, Epa, W6, dot, norm};

/// The largest error bound (in units of the data's scale, see [`Topo::err`]) that a facet plane
/// obtained from its parents' planes may carry; above it the plane is recomputed from the
/// vertices. It is the tolerance of the vertex check that the search used before the bound was
/// tracked, so the planes are as accurate as they were then.
pub(super) const ERR_MAX: f64 = 1e-12;

/// The 5 edge vectors of a facet's vertices are degenerate (rank < 5) when one keeps less than
/// `DEGENERATE_REL` of its length after the others are projected out: what is left is rounding.
const DEGENERATE_REL: f64 = 1e-13;

/// The vertex ids of the facet that joins `p` (larger than every id) to the ridge of a facet
/// with ids `fv` without the `k`-th: increasing again. (Select, not `copy_from_slice`, which
/// calls memcpy for a variable length.)
#[inline]
pub(super) fn cone_ridge(fv: &[u32; D], k: usize, p: u32) -> [u32; D] {
    let mut v = [p; D];
    for t in 0..D - 1 {
        v[t] = if t < k { fv[t] } else { fv[t + 1] };
    }
    v
}

/// A facet's hyperplane, one cache line: what the visibility test reads and writes.
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
pub(super) struct Plane {
    /// Unit outward normal.
    pub(super) a: W6,
    /// Offset a . v of the facet's vertices.
    pub(super) h: f64,
    /// Signed distance a . p - h of the point being inserted (scratch, set by the visibility
    /// search on the visible facets and those beyond the horizon).
    pub(super) d: f64,
}

/// A facet's combinatorics and bookkeeping, the other cache line of a facet.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
pub(super) struct Topo {
    /// Vertex ids, increasing.
    pub(super) v: [u32; D],
    /// `nb[k]` is the neighbour across the ridge without `v[k]`, as `id << 3 | j` with `j` the
    /// index of the neighbour's slot that names this facet back (so that replacing a facet in
    /// its neighbour's list needs no search).
    pub(super) nb: [u32; D],
    /// A bound on max |a . v - h| over the facet's vertices, divided by the data's scale: how
    /// far rounding may have moved the plane (see [`Epa::insert`]).
    pub(super) err: f64,
    /// `DEAD`, the stamp of the last insertion whose visibility search found the facet
    /// visible, or 0.
    pub(super) mark: u32,
}

impl Epa {
    #[inline]
    pub(super) fn push_facet(&mut self, v: [u32; D], nb: [u32; D], a: W6, h: f64, err: f64) -> u32 {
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
    /// instead of building it on the stack and copying it.
    ///
    /// # Safety
    /// `planes` and `topo` (always of equal length) and `queue` must have room for one more
    /// element.
    #[inline]
    pub(super) unsafe fn push_facet_reserved(&mut self, v: [u32; D], nb: [u32; D], a: W6, h: f64, err: f64) -> u32 {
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

    /// Unit normal of the hyperplane through 6 vertices (modified Gram-Schmidt, twice, on the
    /// edge vectors, then the coordinate axis least in their span, projected out), oriented
    /// away from the interior point, its offset and its measured error (max |a . v - h| over
    /// the vertices, over `scale`). None for a degenerate (rank < 5) vertex set.
    pub(super) fn plane_from_vertices(&self, v: &[u32; D], scale: f64) -> Option<(W6, f64, f64)> {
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
            if !(l > DEGENERATE_REL * l0) || l == 0.0 {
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
    pub(super) fn final_offset(&self, id: usize, scale: f64) -> f64 {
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
}
