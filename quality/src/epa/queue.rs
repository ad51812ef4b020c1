//! The facets by offset, the nearest first: a tournament tree.

use std::hint::select_unpredictable;

/// The order-preserving integer of a facet offset: the bits of the float, sign flipped for
/// positives and all bits for negatives, sort as the floats do (one integer compare instead of
/// `total_cmp`).
#[inline]
pub(super) fn offset_key(h: f64) -> u64 {
    let b = h.to_bits();
    if b >> 63 == 0 { b | 1 << 63 } else { !b }
}

/// Leaves room of the first use, so that the first calls do not grow the tree through many small
/// sizes (a typical call creates some 1,500 facets).
const MIN_LEAVES: usize = 1024;

/// No facet (or one kept out, see `Epa::cutoff`): above every facet's key but a NaN's.
const EMPTY: u64 = u64::MAX;

/// The facets by offset: a tournament tree over the facet ids. Every facet is a leaf with its
/// offset's key (or `EMPTY`), and every node above holds the smaller key of its two children
/// and whose it is: the root is the nearest facet. A facet is removed when popped, dead or
/// alive (lazy deletion, as with a heap).
///
/// Not a binary heap: the data-dependent branches of a heap's sift-up and sift-down were about
/// half of a call's mispredicted branches. The new facets of an insertion are written as leaves
/// (above the cutoff as `EMPTY`) and their nodes recomputed level by level, and a pop recomputes
/// the path of its leaf: loops of fixed length, no data-dependent branch. Ties between facets of
/// equal offset pop in a fixed order, so results are deterministic (the measurements are in
/// `docs/decisions/epsilon-search.md`).
///
/// The levels are stored one after the other, level l with room for `cap >> l` nodes, and only
/// as many levels as the facet count needs are walked, so one large search does not slow the
/// later ones.
#[derive(Default)]
pub(super) struct MinTree {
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
    /// call would be a fill of some 25 KB per call.)
    pub(super) fn clear(&mut self) {
        self.len = 0;
    }

    /// Room for `n` leaves (grows by doubling, keeping the nodes in use).
    pub(super) fn reserve(&mut self, n: usize) {
        if n <= self.cap {
            return;
        }
        let mut cap = self.cap.max(MIN_LEAVES);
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
    pub(super) unsafe fn push_leaf(&mut self, key: u64, keep: bool) {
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
    pub(super) fn update_from(&mut self, first: usize) {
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
    pub(super) fn pop(&mut self) -> Option<u32> {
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
