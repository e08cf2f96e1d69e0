//! Gathers through the neighbour list against contiguous loads over the
//! cell-ordered storage (a lever of issue 16), measured on the continuity
//! sum (docs/method.md eq. 6), each pair once, on one thread.
//!
//! - `list`: the pipeline's continuity pass (`Pipeline::continuity`) on
//!   the list a run keeps (each pair once, two-byte offsets): each
//!   particle's later neighbours four at a time, their positions,
//!   velocities and masses gathered one by one from the particle arrays,
//!   b's shares added one by one.
//! - `cells_k1`, `cells_k2`: no list. The particles are copied into one
//!   array per component (x, y, u, v, m), sorted by a grid of cells
//!   `radius / k` wide (k = 1: the list's own grid). A particle's later
//!   candidates are then k + 1 contiguous index ranges (the rest of its
//!   grid row up to k cells to its right, and the 2k + 1 cells of each
//!   of the k rows above), read four at a time by plain vector loads,
//!   b's shares added by one vector load, add and store. Every candidate
//!   is evaluated: the kernel, cut at its support, gives zero beyond it.
//! - `cells_k1_skip`, `cells_k2_skip`, `cells_k3_skip`: the same, leaving
//!   out a group whose four candidates all lie beyond the support.
//!
//! Each gives the list's sums to round-off (checked before timing). The
//! throughput of every benchmark is in the list's pairs (each pair once),
//! so the figures compare directly; the candidates per particle are
//! printed. Run with `cargo bench --bench contiguous`.

mod common;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use splashdown::kernel::{Gaussian, Kernel};
use splashdown::lanes::{Isa, Path, F4, LANES};
use splashdown::particles::Particles;
use std::hint::black_box;

/// The particles by component, in the order of a grid of cells
/// `radius / k` wide, with `LANES` padding entries at the end (far away,
/// massless) so that a group of four loads stays in bounds.
struct ByCell {
    x: Vec<f64>,
    y: Vec<f64>,
    u: Vec<f64>,
    v: Vec<f64>,
    m: Vec<f64>,
    /// The particle of `Particles` each entry holds.
    id: Vec<usize>,
    /// cell_start[c]..cell_start[c + 1]: the entries of cell c (row-major).
    cell_start: Vec<usize>,
    ncx: usize,
    ncy: usize,
    k: usize,
}

impl ByCell {
    fn new(ps: &Particles, radius: f64, k: usize) -> ByCell {
        let cell = radius / k as f64;
        let (mut lo, mut hi) = (ps.pos[0], ps.pos[0]);
        for p in &ps.pos {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let ncx = ((hi.x - lo.x) / cell).floor() as usize + 1;
        let ncy = ((hi.y - lo.y) / cell).floor() as usize + 1;
        let cell_of: Vec<usize> = (ps.pos.iter())
            .map(|p| {
                let cx = ((p.x - lo.x) / cell).floor() as usize;
                let cy = ((p.y - lo.y) / cell).floor() as usize;
                cy * ncx + cx
            })
            .collect();
        let mut cell_start = vec![0usize; ncx * ncy + 1];
        for &c in &cell_of {
            cell_start[c + 1] += 1;
        }
        for c in 0..ncx * ncy {
            cell_start[c + 1] += cell_start[c];
        }
        let mut next = cell_start.clone();
        let mut id = vec![0usize; ps.len()];
        for (i, &c) in cell_of.iter().enumerate() {
            id[next[c]] = i;
            next[c] += 1;
        }
        let pad = |f: &dyn Fn(usize) -> f64, far: f64| -> Vec<f64> {
            let mut v: Vec<f64> = id.iter().map(|&i| f(i)).collect();
            v.extend([far; LANES]);
            v
        };
        ByCell {
            x: pad(&|i| ps.pos[i].x, 1e30),
            y: pad(&|i| ps.pos[i].y, 1e30),
            u: pad(&|i| ps.vel_half[i].x, 0.0),
            v: pad(&|i| ps.vel_half[i].y, 0.0),
            m: pad(&|i| ps.mass[i], 0.0),
            id,
            cell_start,
            ncx,
            ncy,
            k,
        }
    }

    /// The candidates b > a of entry `a` in cell (cx, cy), as index ranges.
    fn ranges(&self, a: usize, cx: usize, cy: usize, out: &mut Vec<(usize, usize)>) {
        out.clear();
        let k = self.k;
        let (x0, x1) = (cx.saturating_sub(k), (cx + k).min(self.ncx - 1));
        out.push((a + 1, self.cell_start[cy * self.ncx + x1 + 1]));
        for y in cy + 1..=(cy + k).min(self.ncy - 1) {
            let base = y * self.ncx;
            out.push((self.cell_start[base + x0], self.cell_start[base + x1 + 1]));
        }
    }

    /// Average candidates b > a per particle.
    fn candidates(&self) -> f64 {
        let mut ranges = Vec::new();
        let mut total = 0;
        for cy in 0..self.ncy {
            for cx in 0..self.ncx {
                let c = cy * self.ncx + cx;
                for a in self.cell_start[c]..self.cell_start[c + 1] {
                    self.ranges(a, cx, cy, &mut ranges);
                    total += ranges.iter().map(|(s, e)| e - s).sum::<usize>();
                }
            }
        }
        total as f64 / self.id.len() as f64
    }
}

/// Four consecutive values from `v[i]` (in bounds by the padding).
#[inline(always)]
fn load<P: Path>(v: &[f64], i: usize) -> F4<P> {
    assert!(i + LANES <= v.len());
    // SAFETY: i + LANES <= v.len(), checked above.
    F4::new(unsafe { *(v.as_ptr().add(i) as *const [f64; LANES]) })
}

/// Adds `d` to the four values from `v[i]`.
#[inline(always)]
fn add_to<P: Path>(v: &mut [f64], i: usize, d: F4<P>) {
    assert!(i + LANES <= v.len());
    // SAFETY: i + LANES <= v.len(), checked above.
    let s = unsafe { &mut *(v.as_mut_ptr().add(i) as *mut [f64; LANES]) };
    *s = (F4::new(*s) + d).0;
}

/// drho of every entry of `c` (eq. 6, each pair once), into `drho`
/// (entry order, `LANES` padding at the end).
#[inline(always)]
fn continuity_by_cell<P: Path>(
    c: &ByCell,
    kernel: &Gaussian,
    skip_beyond: Option<f64>,
    drho: &mut Vec<f64>,
) {
    drho.clear();
    drho.resize(c.x.len(), 0.0);
    let mut ranges = Vec::with_capacity(c.k + 1);
    for cy in 0..c.ncy {
        for cx in 0..c.ncx {
            let cell = cy * c.ncx + cx;
            for a in c.cell_start[cell]..c.cell_start[cell + 1] {
                c.ranges(a, cx, cy, &mut ranges);
                let (xa, ya, ua, va, ma) = (c.x[a], c.y[a], c.u[a], c.v[a], c.m[a]);
                let mut sum = F4::<P>::splat(0.0);
                for &(start, end) in &ranges {
                    let mut b = start;
                    while b < end {
                        let rx = F4::splat(xa) - load(&c.x, b);
                        let ry = F4::splat(ya) - load(&c.y, b);
                        let r2 = rx * rx + ry * ry;
                        if let Some(radius2) = skip_beyond {
                            if r2.0.iter().all(|&r2| r2 >= radius2) {
                                b += LANES;
                                continue;
                            }
                        }
                        let mut g = F4::<P>::new(kernel.grad_factor_lanes::<P, LANES>(&r2.0));
                        for j in (end - b).min(LANES)..LANES {
                            g.0[j] = 0.0;
                        }
                        let ux = F4::splat(ua) - load(&c.u, b);
                        let uy = F4::splat(va) - load(&c.v, b);
                        // u_ab . grad_a W_ab, grad_a W_ab = r_ab g.
                        let ug = (ux * rx + uy * ry) * g;
                        sum += load(&c.m, b) * ug;
                        add_to(drho, b, ug * ma);
                        b += LANES;
                    }
                }
                drho[a] += sum.total();
            }
        }
    }
}

fn contiguous(c: &mut Criterion) {
    let mut group = common::one_core_group(c, "contiguous");
    let one = common::one_thread();
    for target in [40_000, 160_000] {
        let (mut ps, list, mut pl) = common::setup_each_pair_once(target);
        let n = ps.len();
        let kernel = Gaussian::new(pl.h);
        let isa = Isa::chosen();
        one.install(|| pl.continuity(&mut ps, &list));
        let scale = ps.drho.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        group.throughput(Throughput::Elements(list.pairs() as u64));
        group.bench_function(BenchmarkId::new("list", n), |b| {
            b.iter(|| one.install(|| pl.continuity(&mut ps, black_box(&list))))
        });
        // A hair above the support squared, so that no group the kernel
        // counts as inside (its own test, r^2 < 9 h^2) is left out.
        let support2 = kernel.support().powi(2) * (1.0 + 1e-12);
        for (k, skip) in [
            (1, None),
            (2, None),
            (1, Some(support2)),
            (2, Some(support2)),
            (3, Some(support2)),
        ] {
            let cells = ByCell::new(&ps, list.radius(), k);
            let mut drho = Vec::new();
            splashdown::with_path!(isa, P => P::run(|| continuity_by_cell::<P>(&cells, &kernel, skip, &mut drho)));
            let worst = (cells.id.iter().enumerate())
                .map(|(e, &i)| (drho[e] - ps.drho[i]).abs())
                .fold(0.0f64, f64::max);
            assert!(
                worst <= 1e-10 * scale,
                "cells of radius/{k}: drho off by {worst:e} (largest {scale:e})"
            );
            eprintln!(
                "contiguous: {n} particles, {:.1} pairs per particle in the list, {:.1} candidates in cells of radius/{k}, drho within {:.1e} of the list's",
                list.pairs() as f64 / n as f64,
                cells.candidates(),
                worst / scale
            );
            let name = format!("cells_k{k}{}", if skip.is_some() { "_skip" } else { "" });
            group.bench_function(BenchmarkId::new(name, n), |b| {
                b.iter(|| {
                    splashdown::with_path!(isa, P => P::run(
                        #[inline(always)]
                        || continuity_by_cell::<P>(black_box(&cells), &kernel, skip, &mut drho)
                    ))
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, contiguous);
criterion_main!(benches);
