//! Fixed-radius neighbour search on a uniform cell grid.
//!
//! The cell size equals the kernel support, so every neighbour of a particle
//! lies in its own cell or one of the eight around it. Particles are sorted
//! by cell with a counting sort (stable, so the order is a function of the
//! positions and the previous order only), and `Particles::permute` applies
//! that order to storage. Cells are numbered row by row, so the three cells
//! of one grid row around a particle are one contiguous index range: a
//! particle's candidates are three ranges.
//!
//! From the grid, `Neighbours` lists each particle's neighbours within the
//! kernel support plus a skin, once every few steps (a Verlet list): the
//! passes then walk a list of about pi (3.25 h)^2 / dx^2 entries with no
//! distance test, instead of testing about 9 (3.25 h)^2 / dx^2 candidates
//! with an unpredictable branch in every pass. Cells stay in row order:
//! the three rows a particle reads span a few hundred kilobytes even at
//! 640k particles, so no space-filling curve is needed for the caches
//! (`benches/step.rs` shows the cost per particle flat from 10k to 640k).

use crate::dim::Vector;
use crate::lanes::{Gather, F4, LANES, V4};
use std::ops::Range;

/// The cell grid of one neighbour rebuild.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    origin: Vector,
    inv_cell: f64,
    ncx: usize,
    ncy: usize,
    /// Particles of cell `c` (after sorting) are `cell_start[c]..cell_start[c + 1]`.
    cell_start: Vec<u32>,
    /// The cell of each (sorted) particle.
    cell_of: Vec<u32>,
    radius: f64,
}

impl Grid {
    /// Bins `pos` into cells of size `radius` and returns the grid with the
    /// sorting permutation: sorted index `i` holds particle `order[i]`. The
    /// grid refers to the sorted order, so apply `order` to the particle
    /// arrays before querying.
    pub fn build(pos: &[Vector], radius: f64) -> (Grid, Vec<u32>) {
        assert!(radius > 0.0, "neighbour radius must be positive");
        let (mut lo, mut hi) = (Vector::repeat(f64::MAX), Vector::repeat(f64::MIN));
        for x in pos {
            lo = lo.inf(x);
            hi = hi.sup(x);
        }
        if pos.is_empty() {
            lo = Vector::zeros();
            hi = Vector::zeros();
        }
        let inv_cell = 1.0 / radius;
        let ncx = (((hi.x - lo.x) * inv_cell).floor() as usize) + 1;
        let ncy = (((hi.y - lo.y) * inv_cell).floor() as usize) + 1;
        let ncells = ncx * ncy;
        let cell_index = |x: &Vector| -> u32 {
            let cx = (((x.x - lo.x) * inv_cell) as usize).min(ncx - 1);
            let cy = (((x.y - lo.y) * inv_cell) as usize).min(ncy - 1);
            (cy * ncx + cx) as u32
        };
        let cells: Vec<u32> = pos.iter().map(cell_index).collect();
        // Counting sort: histogram, exclusive prefix sum, stable scatter.
        let mut cell_start = vec![0u32; ncells + 1];
        for &c in &cells {
            cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            cell_start[c + 1] += cell_start[c];
        }
        let mut next = cell_start.clone();
        let mut order = vec![0u32; pos.len()];
        let mut cell_of = vec![0u32; pos.len()];
        for (i, &c) in cells.iter().enumerate() {
            let slot = next[c as usize] as usize;
            order[slot] = i as u32;
            cell_of[slot] = c;
            next[c as usize] += 1;
        }
        let grid = Grid {
            origin: lo,
            inv_cell,
            ncx,
            ncy,
            cell_start,
            cell_of,
            radius,
        };
        (grid, order)
    }

    /// The search radius (the cell size).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Bytes held by the grid.
    pub fn bytes(&self) -> usize {
        4 * (self.cell_start.capacity() + self.cell_of.capacity())
    }

    /// Where each grid row's particles start, and the end: row r holds
    /// the particles `starts[r]..starts[r + 1]`.
    pub fn row_starts(&self) -> Vec<usize> {
        (0..=self.ncy)
            .map(|r| self.cell_start[r * self.ncx] as usize)
            .collect()
    }

    /// Number of cells in x and y.
    pub fn shape(&self) -> (usize, usize) {
        (self.ncx, self.ncy)
    }

    /// The candidate neighbours of sorted particle `a`: three index ranges
    /// (one per grid row) that hold every particle within `radius` of it,
    /// itself included. Callers test the distance.
    #[inline(always)]
    pub fn candidates(&self, a: usize) -> [Range<usize>; 3] {
        let c = self.cell_of[a] as usize;
        let (cx, cy) = (c % self.ncx, c / self.ncx);
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(self.ncx - 1);
        let row = |dy: isize| -> Range<usize> {
            let y = cy as isize + dy;
            if y < 0 || y >= self.ncy as isize {
                return 0..0;
            }
            let base = y as usize * self.ncx;
            self.cell_start[base + x0] as usize..self.cell_start[base + x1 + 1] as usize
        };
        [row(-1), row(0), row(1)]
    }

    /// The candidates of an arbitrary point (for probes).
    pub fn candidates_of_point(&self, x: &Vector) -> [Range<usize>; 3] {
        let fx = ((x.x - self.origin.x) * self.inv_cell).floor();
        let fy = ((x.y - self.origin.y) * self.inv_cell).floor();
        let empty = || [0..0, 0..0, 0..0];
        if !(fx.is_finite() && fy.is_finite())
            || fx < -1.0
            || fy < -1.0
            || fx > self.ncx as f64
            || fy > self.ncy as f64
        {
            return empty();
        }
        let (fx, fy) = (fx as isize, fy as isize);
        let x0 = (fx - 1).max(0) as usize;
        let x1 = ((fx + 1).min(self.ncx as isize - 1)).max(0) as usize;
        if fx + 1 < 0 || fx - 1 > self.ncx as isize - 1 {
            return empty();
        }
        let row = |dy: isize| -> Range<usize> {
            let y = fy + dy;
            if y < 0 || y >= self.ncy as isize {
                return 0..0;
            }
            let base = y as usize * self.ncx;
            self.cell_start[base + x0] as usize..self.cell_start[base + x1 + 1] as usize
        };
        [row(-1), row(0), row(1)]
    }
}

/// The neighbours b of a group, one per lane, as a list gives them: each
/// is below the number of particles the list was built for (`bound`), so
/// that a per-particle array of that length is read at them without a
/// test per lane (a test per lane cost the continuity and momentum passes
/// 28 % and 32 % of their time, `benches/passes.rs`).
#[derive(Clone, Copy, Debug)]
pub struct Indices {
    b: [u32; LANES],
    bound: usize,
}

impl Indices {
    /// The neighbour of lane j.
    #[inline(always)]
    pub fn index(&self, j: usize) -> usize {
        self.b[j] as usize
    }

    /// 1 in the lanes whose neighbour is a fluid particle, 0 in the
    /// others (a multiplier, not a branch).
    #[inline(always)]
    pub fn fluid(&self, kind: &[crate::particles::Kind]) -> F4 {
        let kind = self.gather(kind);
        F4::from_fn(|j| (kind[j] == crate::particles::Kind::Fluid) as i32 as f64)
    }

    /// v[b] of each lane's neighbour b, in lanes. `v` must hold a value
    /// for every particle of the list (it panics otherwise).
    #[inline(always)]
    pub fn gather<G: Gather>(&self, v: &[G]) -> G::Lanes {
        assert!(
            v.len() >= self.bound,
            "a per-particle array shorter than the list"
        );
        G::lanes(std::array::from_fn(|j| {
            // SAFETY: b[j] < bound (the list's invariant: `Neighbours`
            // lists only particles below its length, and pads with the
            // particle itself, below it too) and bound <= v.len().
            unsafe { *v.get_unchecked(self.b[j] as usize) }
        }))
    }
}

/// `LANES` neighbours b of a particle a, one per lane, as
/// `Neighbours::for_each_lanes` gives them.
#[derive(Clone, Copy, Debug)]
pub struct Group {
    pub b: Indices,
    /// r_ab = x_a - x_b and r_ab^2.
    pub r_ab: V4,
    pub r2: F4,
    /// The kernel value or gradient factor the caller asked for.
    pub g: F4,
    /// 1 / (r_ab^2 + eta^2) if asked for, else zero.
    pub inv_r2_eta2: F4,
    /// How many of the lanes hold a neighbour (the rest pad the group).
    pub len: usize,
}

/// One group of `for_each_lanes`: the first `len` of the neighbours `c`
/// of the particle at `xa` (the rest pads the group), all below `n`,
/// with `pos` holding at least `n` positions.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn group(
    xa: Vector,
    pos: &[Vector],
    n: usize,
    c: &[u32; LANES],
    len: usize,
    g: &impl Fn(&[f64; LANES]) -> [f64; LANES],
    eta2: Option<f64>,
    f: &mut impl FnMut(&Group),
) {
    // Scalar loads and differences, then lanes: the continuity and
    // momentum passes measured 17 % and 20 % faster so than with the
    // positions gathered into lanes first (`benches/passes.rs`).
    let (mut rx, mut ry, mut r2) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
    for k in 0..LANES {
        // SAFETY: c[k] < n <= pos.len() (the caller's contract).
        let xb = unsafe { *pos.get_unchecked(c[k] as usize) };
        rx[k] = xa.x - xb.x;
        ry[k] = xa.y - xb.y;
        r2[k] = rx[k] * rx[k] + ry[k] * ry[k];
    }
    let (b, r_ab, r2) = (
        Indices { b: *c, bound: n },
        V4 {
            x: F4(rx),
            y: F4(ry),
        },
        F4(r2),
    );
    let mut gv = F4(g(&r2.0));
    for v in &mut gv.0[len..] {
        *v = 0.0;
    }
    let inv_r2_eta2 = match eta2 {
        Some(eta2) => 1.0 / (r2 + eta2),
        None => F4::default(),
    };
    f(&Group {
        b,
        r_ab,
        r2,
        g: gv,
        inv_r2_eta2,
        len,
    });
}

/// Particles per block of the list (a power of two: a particle's block and
/// its place in it are a shift and a mask).
const BLOCK_BITS: u32 = 9;
const BLOCK: usize = 1 << BLOCK_BITS;

/// A Verlet neighbour list: for every particle a, the particles that were
/// within `radius` (the kernel support plus a skin) of it when the list was
/// built, in the cell grid's fixed order, itself included.
///
/// The list stays valid, holding every pair now closer than the kernel
/// support, as long as no particle has moved more than half the skin since
/// the build: two particles then close in by at most the skin. The caller
/// keeps that count (`Simulation::step`) and rebuilds in time. Pairs in the
/// skin are summed too: every pair term carries the kernel or its gradient,
/// which vanish beyond the support, so the passes need no distance test.
/// Storage is compressed rows in blocks of `BLOCK` particles, each block
/// built by one task and kept as it was built (no copy into one array),
/// each entry in two bytes where it can be (`Entries`).
///
/// A list can hold each pair once instead (`set_after_only`): for every
/// particle a only the b > a, which are all a scene needs when every pass
/// that walks the list takes each pair once (`Pipeline::reads_each_pair_once`).
/// Each row is then exactly `after` of the full list, in its order, so the
/// passes give the same bits; the list takes half the memory and half the
/// build (a's row from a on, and the row above: the candidates below a are
/// never tested).
#[derive(Clone, Debug, Default)]
pub struct Neighbours {
    /// The cell grid of the build (cells of size `radius`), for point queries.
    pub grid: Grid,
    blocks: Vec<Block>,
    /// Number of particles listed.
    n: usize,
    /// Support plus skin (m).
    radius: f64,
    /// Whether each row holds only the b > a (`set_after_only`).
    after_only: bool,
}

/// The rows of `BLOCK` consecutive particles: the neighbours of the i-th
/// are `entries[start[i]..start[i + 1]]`.
#[derive(Clone, Debug, Default)]
struct Block {
    start: Vec<u32>,
    entries: Entries,
}

/// A block's entries: each neighbour b of a particle a as its offset
/// b - a in two bytes (`Near`: a block whose candidates all lie within
/// 32767 places of their particle, which is every block unless two grid
/// rows hold more particles than that), or as b itself in four (`Far`).
#[derive(Clone, Debug)]
enum Entries {
    Near(Vec<i16>),
    Far(Vec<u32>),
}

impl Default for Entries {
    fn default() -> Self {
        Entries::Near(Vec::new())
    }
}

/// How a row holds the neighbour b of particle a (`Entries`).
trait Entry: Copy {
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
    a: usize,
    entries: RowEntries<'l>,
}

#[derive(Clone, Copy, Debug)]
enum RowEntries<'l> {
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
    fn after_a(self) -> Row<'l> {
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
fn fill_rows<E: Entry>(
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

impl Neighbours {
    /// Sorts `ps` by cell (see `Grid::build`) and lists the neighbours of
    /// every particle within `radius`. Returns the list and the sorting
    /// order (new index `i` holds old particle `order[i]`), which the caller
    /// applies to any other per-particle array it keeps.
    pub fn build(ps: &mut crate::particles::Particles, radius: f64) -> (Neighbours, Vec<u32>) {
        let mut list = Neighbours::default();
        let order = list.rebuild(ps, radius);
        (list, order)
    }

    /// As `build`, into this list: its storage is reused, so a run's
    /// rebuilds allocate nothing once the list has grown to its size.
    pub fn rebuild(&mut self, ps: &mut crate::particles::Particles, radius: f64) -> Vec<u32> {
        let (grid, order) = Grid::build(&ps.pos, radius);
        ps.permute(&order);
        self.refill(grid, &ps.pos);
        order
    }

    /// The list on positions already sorted by `grid`'s order.
    pub fn on_sorted(grid: Grid, pos: &[Vector]) -> Neighbours {
        let mut list = Neighbours::default();
        list.refill(grid, pos);
        list
    }

    /// Lists every particle's neighbours within the grid's radius, on
    /// positions already sorted by the grid, into this list's blocks
    /// (keeping what it holds: `set_after_only`).
    pub fn refill(&mut self, grid: Grid, pos: &[Vector]) {
        use rayon::prelude::*;
        let after_only = self.after_only;
        let radius = grid.radius();
        let radius2 = radius * radius;
        let n = pos.len();
        self.blocks.resize_with(n.div_ceil(BLOCK), Block::default);
        // Each task lists one block, in index order: the list does not
        // depend on the thread count. A block is listed in offsets where
        // they reach, else in indices.
        self.blocks
            .par_iter_mut()
            .enumerate()
            .for_each(|(blk, Block { start, entries })| {
                let of = blk * BLOCK..((blk + 1) * BLOCK).min(n);
                let mut near = match std::mem::take(entries) {
                    Entries::Near(v) => v,
                    Entries::Far(_) => Vec::new(),
                };
                *entries = if fill_rows(
                    start,
                    &mut near,
                    &grid,
                    pos,
                    of.clone(),
                    after_only,
                    radius2,
                ) {
                    Entries::Near(near)
                } else {
                    let mut far = Vec::new();
                    fill_rows(start, &mut far, &grid, pos, of, after_only, radius2);
                    Entries::Far(far)
                };
            });
        self.grid = grid;
        self.n = n;
        self.radius = radius;
    }

    /// The radius of the list: kernel support plus skin (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Number of particles listed.
    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Total number of entries held: the ordered pairs (self pairs
    /// included) of a full list, each pair once of a list after a only.
    pub fn pairs(&self) -> usize {
        (self.blocks.iter())
            .map(|b| match &b.entries {
                Entries::Near(e) => e.len(),
                Entries::Far(e) => e.len(),
            })
            .sum()
    }

    /// The ordered pairs (a, b) within the list's radius, self pairs
    /// included, whichever way the list holds them: the full list's
    /// entries (the test of a pair is symmetric, so a list after a only
    /// holds each of them but the self pairs exactly once).
    pub fn ordered_pairs(&self) -> usize {
        if self.after_only {
            2 * self.pairs() + self.n
        } else {
            self.pairs()
        }
    }

    /// Has the list hold, from its next build on, only the neighbours b > a
    /// of each particle a (each pair once), or every neighbour (the
    /// default). A change empties the list (its grid too), which must
    /// then be rebuilt.
    pub fn set_after_only(&mut self, yes: bool) {
        if yes != self.after_only {
            *self = Neighbours {
                after_only: yes,
                ..Neighbours::default()
            };
        }
    }

    /// Whether the list holds only the b > a of each a (`set_after_only`).
    pub fn after_only(&self) -> bool {
        self.after_only
    }

    /// Bytes held by the list and its grid.
    pub fn bytes(&self) -> usize {
        let rows: usize = (self.blocks.iter())
            .map(|b| {
                4 * b.start.capacity()
                    + match &b.entries {
                        Entries::Near(e) => 2 * e.capacity(),
                        Entries::Far(e) => 4 * e.capacity(),
                    }
            })
            .sum();
        rows + self.grid.bytes()
    }

    /// The neighbours of particle a (indices into the sorted arrays), of a
    /// full list: a list that holds each pair once has no such row (a
    /// caller that asks is a defect, and stops here).
    #[inline(always)]
    pub fn of(&self, a: usize) -> Row<'_> {
        assert!(
            !self.after_only,
            "a list of each pair once read as a full list"
        );
        self.row(a)
    }

    /// The entries held for particle a.
    #[inline(always)]
    fn row(&self, a: usize) -> Row<'_> {
        let block = &self.blocks[a >> BLOCK_BITS];
        let i = a & (BLOCK - 1);
        let held = block.start[i] as usize..block.start[i + 1] as usize;
        let entries = match &block.entries {
            Entries::Near(e) => RowEntries::Near(&e[held]),
            Entries::Far(e) => RowEntries::Far(&e[held]),
        };
        Row { a, entries }
    }

    /// Calls `f(b, r_ab, r2)` for every listed neighbour b of a (a itself
    /// included, at r = 0), with r_ab = x_a - x_b at the positions `pos`,
    /// in the list's fixed order. There is no distance test: pairs in the
    /// skin are visited too (see the type's documentation).
    #[inline(always)]
    pub fn for_each(&self, a: usize, pos: &[Vector], mut f: impl FnMut(usize, Vector, f64)) {
        let xa = pos[a];
        for b in self.of(a).iter() {
            let r_ab = xa - pos[b];
            f(b, r_ab, r_ab.norm_squared());
        }
    }

    /// As `for_each`, for a sum split in `LANES` partial sums: the
    /// neighbours are taken `LANES` at a time, in list order, as a
    /// `Group` (the group's j-th neighbour in lane j) with `g` (a kernel
    /// value or gradient factor of r^2, `Kernel::grad_factor_lanes`)
    /// computed for the group at once, and `f(group)` called; the last
    /// group, of fewer than `LANES`, fills lanes 0, 1,
    /// ... in order and pads the rest with a itself (r = 0), with its
    /// kernel value set to zero, which zeroes every term of those lanes
    /// (each carries the kernel) and leaves the sums' bits as without
    /// them. A caller that keeps one partial sum per lane and adds them
    /// in lane order (`lanes::Summed`) gets a sum whose lanes are
    /// independent, so that they are computed in one vector register; it
    /// differs from `for_each`'s sequential sum by round-off only,
    /// and does not depend on the thread count.
    ///
    /// With `eta2` given, the group also holds 1 / (r2 + eta2) (zero
    /// without).
    #[inline(always)]
    pub fn for_each_lanes(
        &self,
        a: usize,
        pos: &[Vector],
        g: impl Fn(&[f64; LANES]) -> [f64; LANES],
        eta2: Option<f64>,
        mut f: impl FnMut(&Group),
    ) {
        self.lanes_over(self.of(a), pos, &g, eta2, &mut f)
    }

    /// The neighbours of a after it in the list's order: the b > a, since
    /// each list is in increasing index order (the candidates' three row
    /// ranges are, and follow each other). Over all a, each pair of the
    /// list once.
    #[inline(always)]
    pub fn after(&self, a: usize) -> Row<'_> {
        let l = self.row(a);
        if self.after_only {
            return l;
        }
        l.after_a()
    }

    /// As `for_each_lanes`, over the neighbours b > a only.
    #[inline(always)]
    pub fn for_each_lanes_after(
        &self,
        a: usize,
        pos: &[Vector],
        g: impl Fn(&[f64; LANES]) -> [f64; LANES],
        eta2: Option<f64>,
        mut f: impl FnMut(&Group),
    ) {
        self.lanes_over(self.after(a), pos, &g, eta2, &mut f)
    }

    /// `for_each_lanes` over `row` (a's row or part of it), in the form
    /// its block holds it.
    #[inline(always)]
    fn lanes_over<G: Fn(&[f64; LANES]) -> [f64; LANES], F: FnMut(&Group)>(
        &self,
        row: Row<'_>,
        pos: &[Vector],
        g: &G,
        eta2: Option<f64>,
        f: &mut F,
    ) {
        match row.entries {
            RowEntries::Near(e) => self.lanes_of(row.a, e, pos, g, eta2, f),
            RowEntries::Far(e) => self.lanes_of(row.a, e, pos, g, eta2, f),
        }
    }

    /// `for_each_lanes` over the entries `list` of a. `g` and `f` are
    /// taken by reference, so that they are called directly (not through
    /// the shim of a reference to a closure, which the compiler does not
    /// always inline).
    #[inline(always)]
    fn lanes_of<E: Entry, G: Fn(&[f64; LANES]) -> [f64; LANES], F: FnMut(&Group)>(
        &self,
        a: usize,
        list: &[E],
        pos: &[Vector],
        g: &G,
        eta2: Option<f64>,
        f: &mut F,
    ) {
        // Every index of the list, and a, are below n (`Indices`).
        assert!(
            a < self.n && pos.len() >= self.n,
            "positions not those of the list"
        );
        let xa = pos[a];
        let (full, rest) = list.as_chunks::<LANES>();
        for c in full {
            let c = c.map(|e| e.b(a) as u32);
            group(xa, pos, self.n, &c, LANES, g, eta2, f);
        }
        if !rest.is_empty() {
            let mut c = [a as u32; LANES];
            for (c, e) in c.iter_mut().zip(rest) {
                *c = e.b(a) as u32;
            }
            group(xa, pos, self.n, &c, rest.len(), g, eta2, f);
        }
    }
}
