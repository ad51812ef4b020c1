//! The links between the new facets of an insertion, through the faces they share: an
//! open-addressing table of the faces' packed vertex ids.

use std::hint::select_unpredictable;

use super::{D, Epa, Inconsistent, NONE};

/// Vertex ids of the fast insertion fit in this many bits (the face keys of
/// [`Epa::link_new_facets`] pack four of them and a stamp into one word). Past that (a point set
/// of more than 4,096 points) every insertion is the robust one.
pub(super) const ID_BITS: u32 = 12;
/// The bits of a face key that hold its ids; the stamp of the insertion is above.
const KEY_MASK: u64 = (1 << (4 * ID_BITS)) - 1;
/// Table slots per face side of an insertion's new facets (5 a facet): at most half the sides'
/// faces are in the table at once, so its load stays at most 1/16. Linear probing clusters on
/// these keys, and a fuller table mispredicts more of the probe loops' exits.
const SLOTS_PER_SIDE: usize = 8;
/// 2^64 / the golden ratio: Fibonacci hashing spreads the packed ids, which differ in their
/// low bits, over the table's top bits.
const FIBONACCI: u64 = 0x9E37_79B9_7F4A_7C15;

/// One slot of the open-addressing table that pairs the new facets of an insertion across
/// their shared faces: 16 bytes, so that the table of a typical insertion stays in L1.
#[derive(Clone, Copy, Default)]
pub(super) struct Slot {
    /// The stamp of the insertion that filled the slot (16 bits: the slot is empty unless it is
    /// the current one), above the face's 4 vertex ids besides the new point, in increasing
    /// order, `ID_BITS` each.
    word: u64,
    /// The facet that met the face first, times 8, plus the index of its neighbour slot across
    /// it; `NONE` once the second facet has met it.
    facet_slot: u32,
}

impl Epa {
    /// Links the new facets `first..` to each other. New facet R + p has, across the face
    /// (R without its i-th vertex) + p, the other new facet whose ridge contains that face; the
    /// face is keyed by its 4 vertex ids other than p (increasing, since the facet's are). Each
    /// key must be met exactly twice, else the visible region was not a ball.
    ///
    /// Without a branch on whether a face is met for the first or the second time: that is a
    /// coin toss, and as a branch it mispredicted on every other face.
    #[inline(never)]
    pub(super) fn link_new_facets(&mut self, first: u32) -> Result<(), Inconsistent> {
        let n_new = self.planes.len() - first as usize;
        // At most 5 n / 2 faces are ever in the table (a face leaves it when met the second
        // time): a load of at most 1/16 (see SLOTS_PER_SIDE). Only that prefix of the table is
        // used, so a large insertion once does not slow the later ones (64 KB for a typical
        // insertion; it is touched at one line per face, not in full).
        let size = (n_new * 5).next_power_of_two() * SLOTS_PER_SIDE;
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
                let mut s = (key.wrapping_mul(FIBONACCI) >> shift) as usize;
                // Step over the slots of other faces of this insertion (`taken`: x = 0 is this
                // face, x with bits above KEY_MASK an empty slot, an older stamp, so one
                // compare). The first step is a select, the loop only runs on the second: the
                // first slot is another face's for ~5% of the faces, at random, which as the
                // loop's branch was most of a call's mispredictions.
                // SAFETY (all the unchecked indexing below): `s` is masked to `size` =
                // `table.len()`; `id` < n = `topo.len()` and i < 5; `other` is read only from a
                // slot whose word holds this insertion's stamp, written below in this call with
                // a facet id in first..n and a slot index < 5, and (of, ok) is either that or
                // (id, i). Unchecked: the bounds checks were about a quarter of this function's
                // instructions.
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
                    // `second` once the bounds checks were gone (slower).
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
}
