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
mod grid;
mod rows;

pub use grid::Grid;
pub use rows::Row;

use crate::dim::Vector;
use crate::lanes::{Gather, Path, F4, LANES, V4};
use rows::{fill_rows, Block, Entries, Entry, RowEntries};
use std::mem::MaybeUninit;

/// The neighbours b of a group, one per lane, as a list gives them: each
/// is below the number of particles the list was built for (`bound`), so
/// that a per-particle array of that length is read at them without a
/// test per lane (a test per lane cost the continuity and momentum passes
/// 28 % and 32 % of their time, `benches/passes.rs`).
/// `P` is the path the lanes compute on.
#[derive(Clone, Copy, Debug)]
pub struct Indices<P: Path> {
    b: [u32; LANES],
    bound: usize,
    path: std::marker::PhantomData<P>,
}

impl<P: Path> Indices<P> {
    /// The neighbour of lane j.
    #[inline(always)]
    pub fn index(&self, j: usize) -> usize {
        self.b[j] as usize
    }

    /// 1 in the lanes whose neighbour is a fluid particle, 0 in the
    /// others (a multiplier, not a branch).
    #[inline(always)]
    pub fn fluid(&self, kind: &[crate::particles::Kind]) -> F4<P> {
        let kind = self.gather(kind);
        F4::from_fn(|j| (kind[j] == crate::particles::Kind::Fluid) as i32 as f64)
    }

    /// v[b] of each lane's neighbour b, in lanes. `v` must hold a value
    /// for every particle of the list (it panics otherwise).
    #[inline(always)]
    pub fn gather<G: Gather>(&self, v: &[G]) -> G::Lanes<P> {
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
pub struct Group<P: Path> {
    pub b: Indices<P>,
    /// r_ab = x_a - x_b and r_ab^2.
    pub r_ab: V4<P>,
    pub r2: F4<P>,
    /// The kernel's gradient factor (grad_a W_ab = r_ab g) and value W_ab,
    /// as the pass asked for them (`Factors`; zero where it did not).
    pub g: F4<P>,
    pub w: F4<P>,
    /// 1 / (r_ab^2 + eta^2) if asked for, else zero.
    pub inv_r2_eta2: F4<P>,
    /// How many of the lanes hold a neighbour (the rest pad the group).
    pub len: usize,
}

/// The kernel factors of a group's r^2 that a pass's terms read, as its
/// kernel closure gives them to `Neighbours::for_each_lanes`: the gradient
/// factor g (grad_a W_ab = r_ab g) and the value W_ab, each zero where
/// none of the terms reads it (a constant, whose store into the batch
/// cost the continuity and momentum passes nothing measurable).
#[derive(Clone, Copy, Debug)]
pub struct Factors {
    pub g: [f64; LANES],
    pub w: [f64; LANES],
}

impl Factors {
    /// The gradient factor alone (the continuity and momentum passes).
    #[inline(always)]
    pub fn gradient(g: [f64; LANES]) -> Self {
        Factors { g, w: [0.0; LANES] }
    }

    /// The value alone (the filter pass's LANS and XSPH terms).
    #[inline(always)]
    pub fn value(w: [f64; LANES]) -> Self {
        Factors { g: [0.0; LANES], w }
    }
}

/// One group of `for_each_lanes`: the first `len` of the neighbours `c`
/// of the particle at `xa` (the rest pads the group), all below `n`,
/// with `pos` holding at least `n` positions.
#[inline(always)]
fn group<P: Path>(
    xa: Vector,
    pos: &[Vector],
    n: usize,
    c: &[u32; LANES],
    len: usize,
    kernel: &impl Fn(&[f64; LANES]) -> Factors,
    eta2: Option<f64>,
) -> Group<P> {
    // The four positions as lanes of x and y (`Path::to_lanes`), then
    // r_ab and r^2 in lanes.
    let xb = std::array::from_fn(|k| {
        // SAFETY: c[k] < n <= pos.len() (the caller's contract).
        unsafe { *pos.get_unchecked(c[k] as usize) }
    });
    let (bx, by) = P::to_lanes(xb);
    let r_ab = V4 {
        x: F4::splat(xa.x) - F4::new(bx),
        y: F4::splat(xa.y) - F4::new(by),
    };
    let r2 = r_ab.x * r_ab.x + r_ab.y * r_ab.y;
    let b = Indices {
        b: *c,
        bound: n,
        path: std::marker::PhantomData,
    };
    // The padding lanes' factors are zero, which zeroes their terms.
    let Factors { mut g, mut w } = kernel(&r2.0);
    for j in len..LANES {
        (g[j], w[j]) = (0.0, 0.0);
    }
    let inv_r2_eta2 = match eta2 {
        Some(eta2) => 1.0 / (r2 + eta2),
        None => F4::default(),
    };
    Group {
        b,
        r_ab,
        r2,
        g: F4::new(g),
        w: F4::new(w),
        inv_r2_eta2,
        len,
    }
}

/// Groups of one particle whose geometry and kernel `for_each_lanes`
/// computes before it hands any of them on. In a loop that does only
/// that, the CPU overlaps one group's kernel, a long chain of dependent
/// operations (the Gaussian's exponential), with the next group's, which
/// it does not across the pair terms of a whole pass: the seed case at
/// dx = 1 cm, fastest of five runs each, old and new interleaved, the
/// continuity pass 4 and 8 % faster, momentum 8 and 11 %, the same groups
/// in the same order (the same bits).
const BATCH: usize = 8;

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

    /// As `for_each`, over `row` (a's whole row, `of(a)`, or its
    /// neighbours b > a, `after(a)`), for a sum split in `LANES` partial
    /// sums, in the form its block holds it: the neighbours are taken
    /// `LANES` at a time, in list order, as a `Group` (the group's j-th
    /// neighbour in lane j) with the kernel factors the pass reads
    /// (`Factors`: the gradient factor, the value, or both) computed from
    /// r^2 for the group at once by `kernel`, and `f(group)` called; the last
    /// group, of fewer than `LANES`, fills lanes 0, 1, ... in order and
    /// pads the rest with a itself (r = 0), with its kernel factors set
    /// to zero, which zeroes every term of those lanes (each carries the
    /// kernel) and leaves the sums' bits as without them. A caller that
    /// keeps one partial sum per lane and adds them in lane order
    /// (`lanes::Summed`) gets a sum whose lanes are independent, so that
    /// they are computed in one vector register; it differs from
    /// `for_each`'s sequential sum by round-off only,
    /// and does not depend on the thread count.
    ///
    /// With `eta2` given, the group also holds 1 / (r2 + eta2) (zero
    /// without). The groups' geometry and kernel are computed `BATCH` groups
    /// ahead of `f` (they depend on the positions alone): `f` sees the
    /// same groups in the same order.
    #[inline(always)]
    pub fn for_each_lanes<P: Path>(
        &self,
        row: Row<'_>,
        pos: &[Vector],
        kernel: impl Fn(&[f64; LANES]) -> Factors,
        eta2: Option<f64>,
        mut f: impl FnMut(&Group<P>),
    ) {
        match row.entries {
            RowEntries::Near(e) => self.lanes_of(row.a, e, pos, &kernel, eta2, &mut f),
            RowEntries::Far(e) => self.lanes_of(row.a, e, pos, &kernel, eta2, &mut f),
        }
    }

    /// `for_each_lanes` over the entries `list` of a. `kernel` and `f` are
    /// taken by reference, so that they are called directly (not through
    /// the shim of a reference to a closure, which the compiler does not
    /// always inline).
    #[inline(always)]
    fn lanes_of<P: Path, E: Entry, K: Fn(&[f64; LANES]) -> Factors, F: FnMut(&Group<P>)>(
        &self,
        a: usize,
        list: &[E],
        pos: &[Vector],
        kernel: &K,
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
        let mut ready = [const { MaybeUninit::<Group<P>>::uninit() }; BATCH];
        for batch in full.chunks(BATCH) {
            for (slot, c) in ready.iter_mut().zip(batch) {
                let c = c.map(|e| e.b(a) as u32);
                slot.write(group(xa, pos, self.n, &c, LANES, kernel, eta2));
            }
            for slot in &ready[..batch.len()] {
                // SAFETY: the loop above wrote the first batch.len() slots.
                f(unsafe { slot.assume_init_ref() });
            }
        }
        if !rest.is_empty() {
            let mut c = [a as u32; LANES];
            for (c, e) in c.iter_mut().zip(rest) {
                *c = e.b(a) as u32;
            }
            f(&group(xa, pos, self.n, &c, rest.len(), kernel, eta2));
        }
    }
}
