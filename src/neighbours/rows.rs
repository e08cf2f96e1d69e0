//! How the neighbour list holds its rows: blocks of compressed rows,
//! each entry in two bytes (its offset from its particle) where the
//! block's candidates reach, else in four, and how a block is filled from
//! the grid's candidates.

use super::grid::Grid;
use crate::dim::Vector;
use crate::lanes::LANES;
use std::ops::Range;

/// The rows of `BLOCK` consecutive particles: the neighbours of the i-th
/// are `entries[start[i]..start[i + 1]]`.
#[derive(Clone, Debug, Default)]
pub(super) struct Block {
    pub(super) start: Vec<u32>,
    pub(super) entries: Entries,
}

/// A block's entries: each neighbour b of a particle a as its offset
/// b - a in two bytes (`Near`: a block whose candidates all lie within
/// 32767 places of their particle, which is every block unless two grid
/// rows hold more particles than that), or as b itself in four (`Far`).
#[derive(Clone, Debug)]
pub(super) enum Entries {
    Near(Vec<i16>),
    Far(Vec<u32>),
}

impl Default for Entries {
    fn default() -> Self {
        Entries::Near(Vec::new())
    }
}

/// How a row holds the neighbour b of particle a (`Entries`).
pub(super) trait Entry: Copy {
    /// The largest |b - a| an entry holds.
    const REACH: usize;
    fn new(a: usize, b: usize) -> Self;
    fn b(self, a: usize) -> usize;
}

impl Entry for i16 {
    const REACH: usize = i16::MAX as usize;
    #[inline(always)]
    fn new(a: usize, b: usize) -> Self {
        (b as isize - a as isize) as i16
    }
    #[inline(always)]
    fn b(self, a: usize) -> usize {
        (a as isize + self as isize) as usize
    }
}

impl Entry for u32 {
    const REACH: usize = u32::MAX as usize;
    #[inline(always)]
    fn new(_a: usize, b: usize) -> Self {
        b as u32
    }
    #[inline(always)]
    fn b(self, _a: usize) -> usize {
        self as usize
    }
}

/// The row of particle a: its neighbours b, in the list's order.
#[derive(Clone, Copy, Debug)]
pub struct Row<'l> {
    pub(super) a: usize,
    pub(super) entries: RowEntries<'l>,
}

#[derive(Clone, Copy, Debug)]
pub(super) enum RowEntries<'l> {
    Near(&'l [i16]),
    Far(&'l [u32]),
}

impl<'l> Row<'l> {
    /// The number of neighbours in the row.
    pub fn len(&self) -> usize {
        match self.entries {
            RowEntries::Near(e) => e.len(),
            RowEntries::Far(e) => e.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The i-th neighbour of the row.
    #[inline(always)]
    pub fn get(&self, i: usize) -> usize {
        match self.entries {
            RowEntries::Near(e) => e[i].b(self.a),
            RowEntries::Far(e) => e[i].b(self.a),
        }
    }

    /// The row's last neighbour, if any.
    pub fn last(&self) -> Option<usize> {
        self.len().checked_sub(1).map(|i| self.get(i))
    }

    /// The neighbours in order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + 'l {
        let row = *self;
        (0..row.len()).map(move |i| row.get(i))
    }

    /// The neighbours in order, as indices.
    pub fn to_vec(&self) -> Vec<u32> {
        self.iter().map(|b| b as u32).collect()
    }

    /// The part of the row after a: the b > a (rows are in increasing
    /// index order).
    pub(super) fn after_a(self) -> Row<'l> {
        let a = self.a;
        let entries = match self.entries {
            RowEntries::Near(e) => RowEntries::Near(&e[e.partition_point(|&d| d <= 0)..]),
            RowEntries::Far(e) => RowEntries::Far(&e[e.partition_point(|&b| b as usize <= a)..]),
        };
        Row { a, entries }
    }
}

/// Lists the rows of the particles `of` (a block) into `start` and
/// `index`, as `Neighbours::refill` describes; false, the rows left
/// incomplete, where a candidate lies beyond the entries' reach.
#[allow(clippy::too_many_arguments)]
pub(super) fn fill_rows<E: Entry>(
    start: &mut Vec<u32>,
    index: &mut Vec<E>,
    grid: &Grid,
    pos: &[Vector],
    of: Range<usize>,
    after_only: bool,
    radius2: f64,
) -> bool {
    start.clear();
    start.reserve_exact(of.len() + 1);
    index.clear();
    start.push(0u32);
    for a in of {
        // Every candidate of a range lies within reach if its two ends do.
        let reaches = |r: &Range<usize>| {
            r.is_empty() || (a.abs_diff(r.start) <= E::REACH && a.abs_diff(r.end - 1) <= E::REACH)
        };
        let [below, row, above] = grid.candidates(a);
        if after_only {
            // a lies in its own row's range; the row below holds only b < a.
            let (row, above) = (a + 1..row.end, above);
            if !(reaches(&row) && reaches(&above)) {
                return false;
            }
            push_within(index, pos, a, row, radius2);
            push_within(index, pos, a, above, radius2);
        } else {
            if ![&below, &row, &above].into_iter().all(reaches) {
                return false;
            }
            for range in [below, row, above] {
                push_within(index, pos, a, range, radius2);
            }
        }
        start.push(index.len() as u32);
    }
    // Growth doubles the capacity; give back what the list does not use
    // (in place), keeping a margin for the next build.
    if index.capacity() > index.len() + index.len() / 4 {
        index.shrink_to(index.len() + index.len() / 8);
    }
    true
}

/// Appends to `index` the candidates b in `range` with |x_a - x_b|^2 <
/// `radius2`, in index order. The candidates are tested `LANES` at a time,
/// lane by lane with the arithmetic of `Vector::norm_squared` (so the list
/// is the one a test of each candidate makes). Room for every candidate is
/// reserved first; a group with none inside writes nothing (inside and
/// outside come in runs along a row, so that branch is predictable), any
/// other writes each of its candidates and advances the end past those
/// inside, without a branch. (Pushing candidate by candidate through a
/// filter took more than twice as long as a sweep that only counts them:
/// about 33 against 12.5 ms at 160k particles, `benches/neighbours.rs`;
/// this takes about 20-23.)
#[inline(always)]
fn push_within<E: Entry>(
    index: &mut Vec<E>,
    pos: &[Vector],
    a: usize,
    range: Range<usize>,
    radius2: f64,
) {
    let xa = pos[a];
    let inside = |x: &Vector| {
        let d = xa - x;
        d.x * d.x + d.y * d.y < radius2
    };
    let candidates = &pos[range.clone()];
    index.reserve(candidates.len());
    let len = index.len();
    let room = &mut index.spare_capacity_mut()[..candidates.len()];
    let mut k = 0;
    let mut b = range.start;
    let mut groups = candidates.chunks_exact(LANES);
    for g in &mut groups {
        let hit: [bool; LANES] = std::array::from_fn(|j| inside(&g[j]));
        if hit.iter().any(|&h| h) {
            for (j, &h) in hit.iter().enumerate() {
                room[k].write(E::new(a, b + j));
                k += h as usize;
            }
        }
        b += LANES;
    }
    for x in groups.remainder() {
        room[k].write(E::new(a, b));
        k += inside(x) as usize;
        b += 1;
    }
    // SAFETY: the first k slots past `len` were written above, and k is at
    // most the candidates' count, which was reserved.
    unsafe { index.set_len(len + k) };
}
