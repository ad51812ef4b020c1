//! The insertion of a support point: the facets it sees go, one new facet joins it to each
//! horizon ridge (its plane from the two planes through that ridge), and the new facets are
//! linked; the robust insertion that rescans every facet, used after an inconsistency.

use super::facet::{ERR_MAX, cone_ridge};
use super::{D, DEAD, Epa, Inconsistent, NONE, VISIBLE_TOL, dot, norm};

/// A new facet's plane from the pencil of its ridge's two planes is kept only if the combined
/// normal keeps more than `PENCIL_MIN_REL` of the weights' length: below, the two planes were
/// nearly parallel (a sharp ridge) and the combination is mostly rounding.
const PENCIL_MIN_REL: f64 = 1e-9;

impl Epa {
    /// Inserts vertex `p`, seen from facet `f0`: the visible region by breadth-first search over
    /// neighbour links from `f0`, one new facet per horizon ridge, links between the new facets
    /// through their shared faces (a hash table of the faces' vertex ids).
    ///
    /// This is the hot path: some 20 insertions and 1,500 facets created per call on grasp-like
    /// problems, most of a call's time here and in the face links. What it costs, where, and
    /// the alternatives measured slower are in `docs/decisions/epsilon-search.md`.
    pub(super) fn insert(&mut self, f0: u32, p: u32, scale: f64) -> Result<(), Inconsistent> {
        self.find_visible(f0, p, scale);
        let first_new = self.planes.len() as u32;
        self.planes.reserve(self.n_horizon);
        self.topo.reserve(self.n_horizon);
        self.queue.reserve(first_new as usize + self.n_horizon);
        for hi in 0..self.n_horizon {
            // SAFETY (the unchecked reads here and the write to g's links below): hi <
            // n_horizon <= horizon.len(); f (a visible facet) and g (a neighbour of one, named
            // by a link of a live facet) are ids of existing facets, and facets are never
            // removed within a call; `gl & 7` is a back index, < 6 (see `Topo::nb`). Unchecked:
            // the bounds checks were ~20 instructions per new facet.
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
            if l > PENCIL_MIN_REL * w && e <= ERR_MAX {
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
    /// polytope is connected) and the horizon ridges (into `horizon[..n_horizon]`); the visible
    /// facets are marked dead.
    ///
    /// Without data-dependent branches: whether a neighbour sees p, and whether it was seen
    /// before, go either way at random (as branches they mispredicted more than once per facet
    /// created). Every neighbour's distance is computed (again, when it was seen from
    /// another visible facet than its finder: it comes out the same), and the pushes write
    /// unconditionally and advance by the condition, into buffers kept long enough for the
    /// worst case.
    #[inline(never)]
    fn find_visible(&mut self, f0: u32, p: u32, scale: f64) {
        let vis_tol = VISIBLE_TOL * scale;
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
        // seen, so its check is skipped, 5 checks per facet instead of 6 (all 6 for f0), with
        // the same results.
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
        // instructions.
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

    /// The insertion used after an inconsistency: every facet that sees `p` goes, and every
    /// ridge of exactly one removed facet is coned to `p` (mod 2 the removed region's boundary is
    /// always a closed cycle, so the surface stays closed whatever rounding decides).
    pub(super) fn insert_robust(&mut self, p: u32, scale: f64) {
        let vis_tol = VISIBLE_TOL * scale;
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
}
