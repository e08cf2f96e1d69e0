//! The cell-grid neighbour search against brute force.

mod common;

use common::Lcg;
use splashdown::dim::Vector;
use splashdown::neighbours::Grid;
use std::collections::BTreeSet;

fn pairs_by_grid(pos: &[Vector], radius: f64) -> (Vec<Vector>, BTreeSet<(usize, usize)>) {
    let (grid, order) = Grid::build(pos, radius);
    let sorted: Vec<Vector> = order.iter().map(|&i| pos[i as usize]).collect();
    let mut pairs = BTreeSet::new();
    for a in 0..sorted.len() {
        for range in grid.candidates(a) {
            for b in range {
                if (sorted[a] - sorted[b]).norm_squared() < radius * radius {
                    // report by original index, so both searches compare alike
                    pairs.insert((order[a] as usize, order[b] as usize));
                }
            }
        }
    }
    (sorted, pairs)
}

fn pairs_brute(pos: &[Vector], radius: f64) -> BTreeSet<(usize, usize)> {
    let mut pairs = BTreeSet::new();
    for a in 0..pos.len() {
        for b in 0..pos.len() {
            if (pos[a] - pos[b]).norm_squared() < radius * radius {
                pairs.insert((a, b));
            }
        }
    }
    pairs
}

#[test]
fn random_points_match_brute_force() {
    let mut rng = Lcg(42);
    let radius = 0.1;
    let mut pos: Vec<Vector> = (0..1500)
        .map(|_| Vector::new(rng.next() * 1.3 - 0.2, rng.next() * 0.7 + 0.05))
        .collect();
    // Points on cell edges and corners (multiples of the radius from the
    // first point's cell origin), and pairs exactly one radius apart.
    let x0 = pos.iter().map(|p| p.x).fold(f64::MAX, f64::min);
    let y0 = pos.iter().map(|p| p.y).fold(f64::MAX, f64::min);
    for i in 0..12 {
        for j in 0..6 {
            pos.push(Vector::new(x0 + i as f64 * radius, y0 + j as f64 * radius));
        }
    }
    pos.push(Vector::new(0.5, 0.5));
    pos.push(Vector::new(0.5 + radius, 0.5));
    let (_, grid_pairs) = pairs_by_grid(&pos, radius);
    let brute = pairs_brute(&pos, radius);
    assert_eq!(grid_pairs, brute);
    assert!(
        brute.len() > 10 * pos.len(),
        "the test should have many pairs"
    );
}

#[test]
fn clustered_and_degenerate_sets() {
    let radius = 0.05;
    // all points in one line (a grid one cell high), and duplicates
    let line: Vec<Vector> = (0..300)
        .map(|i| Vector::new(i as f64 * 0.01, 0.0))
        .collect();
    assert_eq!(pairs_by_grid(&line, radius).1, pairs_brute(&line, radius));
    let dupes = vec![Vector::new(0.3, 0.3); 20];
    assert_eq!(pairs_by_grid(&dupes, radius).1.len(), 400);
    let one = vec![Vector::new(1.0, -2.0)];
    assert_eq!(pairs_by_grid(&one, radius).1.len(), 1);
    assert!(pairs_by_grid(&[], radius).1.is_empty());
}

#[test]
fn order_is_a_stable_counting_sort() {
    let mut rng = Lcg(7);
    let pos: Vec<Vector> = (0..500)
        .map(|_| Vector::new(rng.next(), rng.next()))
        .collect();
    let (grid, order) = Grid::build(&pos, 0.1);
    let mut seen = vec![false; pos.len()];
    for &i in &order {
        assert!(!seen[i as usize], "the order is a permutation");
        seen[i as usize] = true;
    }
    // Within a cell the original order is kept.
    let (ncx, _) = grid.shape();
    let lo = Vector::new(
        pos.iter().map(|p| p.x).fold(f64::MAX, f64::min),
        pos.iter().map(|p| p.y).fold(f64::MAX, f64::min),
    );
    for w in order.windows(2) {
        let (a, b) = (&pos[w[0] as usize], &pos[w[1] as usize]);
        let c = |p: &Vector| {
            let cx = ((p.x - lo.x) / 0.1) as usize;
            let cy = ((p.y - lo.y) / 0.1) as usize;
            cy * ncx + cx
        };
        assert!(c(a) < c(b) || (c(a) == c(b) && w[0] < w[1]));
    }
}

/// The Verlet list holds exactly the pairs within its radius at the build,
/// each particle's neighbours in the grid's order, and stays a superset of
/// the pairs within the support while particles move by less than half the
/// skin.
#[test]
fn verlet_list_holds_every_pair_within_the_support_until_half_the_skin() {
    use splashdown::neighbours::Neighbours;
    use splashdown::particles::{Kind, Particles};
    let mut rng = Lcg(11);
    let (support, skin) = (0.1, 0.02);
    let mut ps = Particles::default();
    for _ in 0..1200 {
        let x = Vector::new(rng.next() * 1.1, rng.next() * 0.6);
        ps.push(Kind::Fluid, x, 1000.0, 1.0);
    }
    let original = ps.pos.clone();
    let (list, order) = Neighbours::build(&mut ps, support + skin);
    assert_eq!(list.len(), ps.len());
    // Exactly the brute-force pairs within support + skin, by original index.
    let mut listed = BTreeSet::new();
    for a in 0..ps.len() {
        let nb = list.of(a).to_vec();
        // Rows come in order and cells within a row, so indices rise.
        assert!(nb.windows(2).all(|w| w[0] < w[1]));
        for b in nb {
            listed.insert((order[a] as usize, order[b as usize] as usize));
        }
    }
    assert_eq!(listed, pairs_brute(&original, support + skin));
    assert_eq!(list.pairs(), listed.len());
    // Move every particle by just under skin / 2 in a random direction:
    // every pair now within the support is still listed.
    for x in ps.pos.iter_mut() {
        let angle = rng.next() * std::f64::consts::TAU;
        *x += Vector::new(angle.cos(), angle.sin()) * (0.499 * skin);
    }
    let mut missing = 0;
    for a in 0..ps.len() {
        let nb: BTreeSet<u32> = list.of(a).to_vec().into_iter().collect();
        for b in 0..ps.len() {
            if (ps.pos[a] - ps.pos[b]).norm() < support && !nb.contains(&(b as u32)) {
                missing += 1;
            }
        }
    }
    assert_eq!(missing, 0, "pairs within the support missing from the list");
}

/// A list that holds each pair once (`Neighbours::set_after_only`) holds,
/// for every particle, exactly the full list's neighbours after it, in
/// their order; it counts the full list's ordered pairs, takes less
/// memory, and refuses to be read as a full list.
#[test]
fn a_list_of_each_pair_once_holds_the_full_lists_later_neighbours() {
    use splashdown::neighbours::Neighbours;
    use splashdown::particles::{Kind, Particles};
    let mut rng = Lcg(5);
    let mut ps = Particles::default();
    for _ in 0..3000 {
        // Clustered at one end, sparse at the other, with empty cells.
        let u = rng.next();
        let x = Vector::new(u * u * 1.3, rng.next() * 0.7);
        ps.push(Kind::Fluid, x, 1000.0, 1.0);
    }
    let radius = 0.06;
    let (full, _) = Neighbours::build(&mut ps, radius);
    let mut once = Neighbours::default();
    once.set_after_only(true);
    once.refill(full.grid.clone(), &ps.pos);
    assert!(once.after_only() && !full.after_only());
    let mut held = 0;
    for a in 0..ps.len() {
        assert_eq!(
            once.after(a).to_vec(),
            full.after(a).to_vec(),
            "particle {a}"
        );
        assert!(once.after(a).iter().all(|b| b > a));
        held += once.after(a).len();
    }
    assert_eq!(once.pairs(), held);
    assert_eq!(once.ordered_pairs(), full.pairs());
    assert_eq!(2 * held + ps.len(), full.pairs());
    assert!(
        once.bytes() < full.bytes() * 6 / 10,
        "{} of {} bytes",
        once.bytes(),
        full.bytes()
    );
    let read_as_full = std::panic::catch_unwind(|| once.of(0).len());
    assert!(read_as_full.is_err());
}

/// A row holds its neighbours as two-byte offsets from its particle where
/// they reach (32767 places) and as indices where they do not: on a strip
/// so wide that a grid row holds more than 32767 particles, the rows of
/// both lists (full and each pair once) are still exactly the pairs
/// within the radius, and the list takes more than two bytes an entry;
/// on a tank of usual proportions it takes two (plus the row starts).
#[test]
fn rows_beyond_an_offsets_reach_are_held_as_indices() {
    use splashdown::neighbours::Neighbours;
    use splashdown::particles::{Kind, Particles};
    let dx = 1.0;
    let radius = 1.5 * dx;
    let strip = |columns: usize, rows: usize| {
        let mut ps = Particles::default();
        for j in 0..rows {
            for i in 0..columns {
                // A little off the lattice, so distances are not ties.
                let x = Vector::new(i as f64 * dx + 0.01 * j as f64, j as f64 * dx * 0.9);
                ps.push(Kind::Fluid, x, 1000.0, 1.0);
            }
        }
        ps
    };
    for (columns, rows, far) in [(40_000, 3, true), (200, 100, false)] {
        let mut ps = strip(columns, rows);
        let original = ps.pos.clone();
        let brute: BTreeSet<(usize, usize)> = {
            // The lattice's neighbours lie within two columns and two rows.
            let mut pairs = BTreeSet::new();
            for a in 0..original.len() {
                let (ia, ja) = (a % columns, a / columns);
                for jb in ja.saturating_sub(2)..(ja + 3).min(rows) {
                    for ib in ia.saturating_sub(2)..(ia + 3).min(columns) {
                        let b = jb * columns + ib;
                        if (original[a] - original[b]).norm_squared() < radius * radius {
                            pairs.insert((a, b));
                        }
                    }
                }
            }
            pairs
        };
        let (full, order) = Neighbours::build(&mut ps, radius);
        let mut once = Neighbours::default();
        once.set_after_only(true);
        once.refill(full.grid.clone(), &ps.pos);
        let (mut listed, mut held) = (BTreeSet::new(), BTreeSet::new());
        for a in 0..ps.len() {
            for b in full.of(a).iter() {
                listed.insert((order[a] as usize, order[b] as usize));
            }
            assert_eq!(once.after(a).to_vec(), full.after(a).to_vec());
            for b in once.after(a).iter() {
                held.insert((order[a] as usize, order[b] as usize));
                held.insert((order[b] as usize, order[a] as usize));
            }
            held.insert((order[a] as usize, order[a] as usize));
        }
        assert_eq!(listed, brute, "{columns} x {rows}: the full list");
        assert_eq!(held, brute, "{columns} x {rows}: each pair once");
        // The row starts: one per particle and one per block of 512.
        let starts = 4 * (ps.len() + ps.len().div_ceil(512));
        let per_entry = (once.bytes() - once.grid.bytes() - starts) as f64 / once.pairs() as f64;
        if far {
            assert!(per_entry > 3.0, "{per_entry} bytes an entry");
        } else {
            assert!(per_entry < 3.0, "{per_entry} bytes an entry");
        }
    }
}
