//! The cell grid of a neighbour rebuild: particles binned into cells as
//! wide as the search radius, sorted by cell with a stable counting sort,
//! and queried for the three contiguous index ranges (one per grid row)
//! that hold a particle's or a point's candidates.

use crate::dim::Vector;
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
