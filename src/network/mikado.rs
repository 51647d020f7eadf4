//! 2D Mikado network (Sec. II A): rods of length L = 1 deposited at uniform random centers
//! and orientations in a periodic W × W box; a freely hinged cross-link at every crossing.
//!
//! Crossings are found with a cell list (cells of side ≥ L, so crossing rods have centers in
//! neighbouring cells); for every candidate pair all periodic images that can reach are tried,
//! so a rod longer than half the box may cross another one more than once.
//! Policies: rods with |sin θ| < 1e-12 between them are parallel and never cross (an overlap has
//! probability zero); crossings closer than [`COINCIDENT`] along a rod are one cross-link.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::pruning::find;
use super::topology::{Chain, Draft, image_shift, wrap};

/// Crossings closer than this along a rod (in units of L) are merged into one node.
pub const COINCIDENT: f64 = 1e-9;
const PARALLEL: f64 = 1e-12;

/// A rod of unit length: center in the box and unit direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rod {
    pub center: [f64; 2],
    pub dir: [f64; 2],
}

/// Rods drawn lazily from one stream in a fixed order: rod k takes the k-th triple (x, y, θ),
/// so the first n rods of a larger deposit are the deposit of n rods.
pub struct Deposit {
    w: f64,
    rng: ChaCha8Rng,
    rods: Vec<Rod>,
}

impl Deposit {
    pub fn new(w: f64, rng: ChaCha8Rng) -> Self {
        Deposit {
            w,
            rng,
            rods: Vec::new(),
        }
    }

    /// The first `n` rods, drawing more from the stream if needed.
    pub fn first(&mut self, n: usize) -> &[Rod] {
        while self.rods.len() < n {
            let (x, y) = (
                self.w * self.rng.random::<f64>(),
                self.w * self.rng.random::<f64>(),
            );
            let th = std::f64::consts::PI * self.rng.random::<f64>();
            self.rods.push(Rod {
                center: [x, y],
                dir: [th.cos(), th.sin()],
            });
        }
        &self.rods[..n]
    }
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// One crossing of rods i and j: arc positions along each (∈ [0, 1]) and the point unwrapped
/// in rod i's frame (rod i's center in the box).
struct Crossing {
    rods: [usize; 2],
    arc: [f64; 2],
    point_i: [f64; 2],
    /// Image of rod j that crosses: the point in rod j's frame is `point_i − image·W`.
    image: [i32; 2],
}

/// Crossings of rod i with the images of rod j that reach it. The in-segment tests compare
/// orientation numerators with the denominator (no division), so the decision carries no
/// rounding from a quotient; the numerators are ordinary floating-point cross products.
fn crossings_of(rods: &[Rod], i: usize, j: usize, w: f64, out: &mut Vec<Crossing>) {
    let (a, b) = (rods[i], rods[j]);
    let den = cross(a.dir, b.dir);
    if den.abs() < PARALLEL {
        return;
    }
    let d = [b.center[0] - a.center[0], b.center[1] - a.center[1]];
    let range = |dk: f64| ((-1.0 - dk) / w).ceil() as i32..=((1.0 - dk) / w).floor() as i32;
    for kx in range(d[0]) {
        for ky in range(d[1]) {
            let p = [a.center[0] - 0.5 * a.dir[0], a.center[1] - 0.5 * a.dir[1]];
            let q = [
                b.center[0] + kx as f64 * w - 0.5 * b.dir[0],
                b.center[1] + ky as f64 * w - 0.5 * b.dir[1],
            ];
            let r = [q[0] - p[0], q[1] - p[1]];
            let (ns, nt) = (cross(r, b.dir), cross(r, a.dir));
            let inside = |num: f64| {
                if den > 0.0 {
                    (0.0..=den).contains(&num)
                } else {
                    (den..=0.0).contains(&num)
                }
            };
            if inside(ns) && inside(nt) {
                let (s, t) = (ns / den, nt / den);
                out.push(Crossing {
                    rods: [i, j],
                    arc: [s, t],
                    point_i: [p[0] + s * a.dir[0], p[1] + s * a.dir[1]],
                    image: [kx, ky],
                });
            }
        }
    }
}

/// All crossings, found through a cell list with cells of side ≥ 1 (all pairs if < 3 cells).
fn all_crossings(rods: &[Rod], w: f64) -> Vec<Crossing> {
    let nc = (w.floor() as usize).max(1);
    let mut out = Vec::new();
    if nc < 3 {
        for i in 0..rods.len() {
            for j in i + 1..rods.len() {
                crossings_of(rods, i, j, w, &mut out);
            }
        }
        return out;
    }
    let cell_of = |x: f64| ((x / w * nc as f64) as usize).min(nc - 1);
    let mut cells: Vec<Vec<u32>> = vec![Vec::new(); nc * nc];
    for (k, r) in rods.iter().enumerate() {
        cells[cell_of(r.center[1]) * nc + cell_of(r.center[0])].push(k as u32);
    }
    let mut near: Vec<u32> = Vec::new();
    for (i, r) in rods.iter().enumerate() {
        let (cx, cy) = (cell_of(r.center[0]), cell_of(r.center[1]));
        near.clear();
        for dy in [nc - 1, 0, 1] {
            for dx in [nc - 1, 0, 1] {
                near.extend(
                    cells[((cy + dy) % nc) * nc + (cx + dx) % nc]
                        .iter()
                        .filter(|&&j| j as usize > i),
                );
            }
        }
        near.sort_unstable();
        for &j in &near {
            crossings_of(rods, i, j as usize, w, &mut out);
        }
    }
    out
}

/// The draft network of a deposit: one node per crossing (coincident ones merged), one chain
/// per rod from its first to its last crossing (the ends beyond are dangling and dropped).
pub(crate) fn draft(rods: &[Rod], w: f64) -> Draft {
    let box_lengths = [w, w, 1.0];
    let xs = all_crossings(rods, w);
    // On every rod: (arc, crossing, point unwrapped in the rod's frame).
    let mut along: Vec<Vec<(f64, u32, [f64; 2])>> = vec![Vec::new(); rods.len()];
    for (k, c) in xs.iter().enumerate() {
        let pj = [
            c.point_i[0] - c.image[0] as f64 * w,
            c.point_i[1] - c.image[1] as f64 * w,
        ];
        along[c.rods[0]].push((c.arc[0], k as u32, c.point_i));
        along[c.rods[1]].push((c.arc[1], k as u32, pj));
    }
    let mut parent: Vec<u32> = (0..xs.len() as u32).collect();
    for list in &mut along {
        list.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for pair in list.windows(2) {
            if pair[1].0 - pair[0].0 < COINCIDENT {
                let (ra, rb) = (find(&mut parent, pair[0].1), find(&mut parent, pair[1].1));
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
    }
    let positions: Vec<[f64; 3]> = xs
        .iter()
        .map(|c| wrap([c.point_i[0], c.point_i[1], 0.0], box_lengths, 2).0)
        .collect();
    let mut chains = Vec::new();
    for (rod, list) in along.iter().enumerate() {
        let mut chain = Chain {
            line: rod as u32,
            nodes: Vec::new(),
            shifts: Vec::new(),
            closed: false,
        };
        let mut prev: Option<(u32, [f64; 2])> = None;
        for &(_, k, pt) in list {
            let node = find(&mut parent, k);
            match prev {
                Some((pn, _)) if pn == node => continue,
                Some((pn, pp)) => {
                    let d = [pt[0] - pp[0], pt[1] - pp[1], 0.0];
                    chain.shifts.push(image_shift(
                        positions[pn as usize],
                        positions[node as usize],
                        d,
                        box_lengths,
                        2,
                    ));
                }
                None => {}
            }
            chain.nodes.push(node);
            prev = Some((node, pt));
        }
        if chain.n_bonds() > 0 {
            chains.push(chain);
        }
    }
    Draft {
        dim: 2,
        box_lengths,
        positions,
        chains,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn rod(cx: f64, cy: f64, th: f64) -> Rod {
        Rod {
            center: [cx, cy],
            dir: [th.cos(), th.sin()],
        }
    }

    #[test]
    fn cell_list_finds_the_same_crossings_as_all_pairs() {
        let w = 7.0;
        let rods = Deposit::new(w, ChaCha8Rng::seed_from_u64(5))
            .first(300)
            .to_vec();
        let key = |xs: Vec<Crossing>| {
            let mut k: Vec<(usize, usize, i32, i32)> = xs
                .iter()
                .map(|c| (c.rods[0], c.rods[1], c.image[0], c.image[1]))
                .collect();
            k.sort();
            k
        };
        let mut brute = Vec::new();
        for i in 0..rods.len() {
            for j in i + 1..rods.len() {
                crossings_of(&rods, i, j, w, &mut brute);
            }
        }
        let fast = key(all_crossings(&rods, w));
        assert!(fast.len() > 300);
        assert_eq!(fast, key(brute));
    }

    #[test]
    fn nearly_parallel_rods_cross_where_they_should() {
        let eps = 1e-9;
        let rods = [rod(2.0, 2.0, 0.0), rod(2.3, 2.0, eps)];
        let mut xs = Vec::new();
        crossings_of(&rods, 0, 1, 5.0, &mut xs);
        assert_eq!(xs.len(), 1);
        assert!((xs[0].point_i[0] - 2.3).abs() < 1e-6 && (xs[0].point_i[1] - 2.0).abs() < 1e-12);
        let parallel = [rod(2.0, 2.0, 0.3), rod(2.2, 2.0, 0.3)];
        crossings_of(&parallel, 0, 1, 5.0, &mut xs);
        assert_eq!(xs.len(), 1, "exactly parallel rods never cross");
    }

    #[test]
    fn crossing_at_a_box_corner_is_found_once() {
        let w = 4.0;
        let rods = [
            rod(0.1, 0.1, std::f64::consts::FRAC_PI_4),
            rod(3.9, 0.1, 3.0 * std::f64::consts::FRAC_PI_4),
        ];
        let xs = all_crossings(&rods, w);
        assert_eq!(xs.len(), 1);
        let (x, _) = wrap([xs[0].point_i[0], xs[0].point_i[1], 0.0], [w, w, 1.0], 2);
        assert!(x[0].abs() < 1e-12 || (x[0] - w).abs() < 1e-12, "{x:?}");
    }

    #[test]
    fn a_rod_longer_than_half_the_box_crosses_twice() {
        // Box 1.5 < 2L: rods at ±30° cross at arc 0.067 and 0.933 of rod 0, through the images
        // (0, 0) and (1, 0) of rod 1 (separation Δs u_0 − Δt u_1 = (1.5, 0) with Δs = −Δt = √3/2).
        let w = 1.5;
        let a = std::f64::consts::FRAC_PI_6;
        let rods = [rod(0.85, 0.75, a), rod(0.1, 0.75, -a)];
        let xs = all_crossings(&rods, w);
        let mut images: Vec<[i32; 2]> = xs.iter().map(|c| c.image).collect();
        images.sort();
        assert_eq!(images, vec![[0, 0], [1, 0]]);
        let d = draft(&rods, w);
        assert!(
            d.chains
                .iter()
                .all(|c| c.n_bonds() == 1 && c.nodes[0] != c.nodes[1])
        );
    }

    #[test]
    fn coincident_crossings_merge_into_one_node() {
        // Three rods through (2, 2): the three crossings are one cross-link.
        let rods = [
            rod(2.0, 2.0, 0.0),
            rod(2.0, 2.0, 1.0),
            rod(2.0, 2.0, 2.0),
            rod(2.3, 2.0, 1.5),
        ];
        let d = draft(&rods, 5.0);
        let on0 = &d.chains.iter().find(|c| c.line == 0).unwrap().nodes;
        assert_eq!(on0.len(), 2, "{on0:?}");
        for c in &d.chains {
            if c.line != 3 {
                assert!(c.nodes.contains(&on0[0]) || c.nodes.contains(&on0[1]));
            }
        }
    }
}
