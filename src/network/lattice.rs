//! Phantom lattices shared by the 2D triangular and 3D FCC architectures: periodic lines,
//! the quenched randomness (phantomization, cuts, dilution uniforms) and the draft for a p.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::topology::{Chain, Draft, image_shift, runs_of_line};

/// A periodic straight line of lattice bonds; bond k joins `vertices[k] → vertices[k+1 mod n]`.
pub(crate) struct Line {
    pub dir: usize,
    pub vertices: Vec<u32>,
    pub shifts: Vec<[i32; 3]>,
}

/// A full lattice: vertices in the box, every line direction traced through every vertex.
pub(crate) struct Lattice {
    pub dim: usize,
    pub box_lengths: [f64; 3],
    pub vertices: Vec<[f64; 3]>,
    pub lines: Vec<Line>,
    pub n_dirs: usize,
    /// Coincident nodes per vertex after phantomization (2D: 2, FCC: 3).
    pub n_slots: usize,
}

impl Lattice {
    /// Trace the lines: `step(v, dir)` gives the next vertex along `dir` and the bond vector.
    pub fn new(
        dim: usize,
        box_lengths: [f64; 3],
        vertices: Vec<[f64; 3]>,
        n_dirs: usize,
        n_slots: usize,
        step: impl Fn(usize, usize) -> (usize, [f64; 3]),
    ) -> Self {
        let mut visited = vec![false; vertices.len() * n_dirs];
        let mut lines = Vec::new();
        for v in 0..vertices.len() {
            for dir in 0..n_dirs {
                if visited[v * n_dirs + dir] {
                    continue;
                }
                let mut line = Line {
                    dir,
                    vertices: Vec::new(),
                    shifts: Vec::new(),
                };
                let mut cur = v;
                loop {
                    visited[cur * n_dirs + dir] = true;
                    let (next, d) = step(cur, dir);
                    line.vertices.push(cur as u32);
                    line.shifts.push(image_shift(
                        vertices[cur],
                        vertices[next],
                        d,
                        box_lengths,
                        dim,
                    ));
                    cur = next;
                    if cur == v {
                        break;
                    }
                }
                lines.push(line);
            }
        }
        Lattice {
            dim,
            box_lengths,
            vertices,
            lines,
            n_dirs,
            n_slots,
        }
    }

    pub fn n_bonds(&self) -> usize {
        self.lines.iter().map(|l| l.vertices.len()).sum()
    }
}

/// Everything random about a lattice network, drawn once from the seed in a fixed order:
/// the node slot of each (vertex, direction), one cut bond per line, and one uniform per bond.
/// A bond survives dilution iff its uniform is < p, so networks for different p are nested.
pub(crate) struct Quenched {
    slot: Vec<u8>,
    cut: Vec<usize>,
    uniform: Vec<Vec<f64>>,
}

impl Quenched {
    /// `phantomize(rng, slots)` fills the slot (coincident node) of each direction at one vertex.
    pub fn draw(
        lat: &Lattice,
        rng: &mut ChaCha8Rng,
        phantomize: impl Fn(&mut ChaCha8Rng, &mut [u8]),
    ) -> Self {
        let mut slot = vec![0u8; lat.vertices.len() * lat.n_dirs];
        for s in slot.chunks_mut(lat.n_dirs) {
            phantomize(rng, s);
        }
        let cut = lat
            .lines
            .iter()
            .map(|l| rng.random_range(0..l.vertices.len()))
            .collect();
        let uniform = lat
            .lines
            .iter()
            .map(|l| (0..l.vertices.len()).map(|_| rng.random::<f64>()).collect())
            .collect();
        Quenched { slot, cut, uniform }
    }
}

/// The draft network at bond probability p: node `v·n_slots + slot` for every vertex slot,
/// one bond cut on every line (if `cut`), each other bond kept iff its uniform < p.
pub(crate) fn draft(lat: &Lattice, q: &Quenched, p: f64, cut: bool) -> Draft {
    let positions = lat
        .vertices
        .iter()
        .flat_map(|&x| std::iter::repeat_n(x, lat.n_slots))
        .collect();
    let mut chains: Vec<Chain> = Vec::new();
    for (li, line) in lat.lines.iter().enumerate() {
        let node =
            |v: u32| v * lat.n_slots as u32 + q.slot[v as usize * lat.n_dirs + line.dir] as u32;
        let nodes: Vec<u32> = line.vertices.iter().map(|&v| node(v)).collect();
        let present: Vec<bool> = (0..nodes.len())
            .map(|k| q.uniform[li][k] < p && !(cut && k == q.cut[li]))
            .collect();
        chains.extend(runs_of_line(li as u32, &nodes, &line.shifts, &present));
    }
    Draft {
        dim: lat.dim,
        box_lengths: lat.box_lengths,
        positions,
        chains,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// A 1D ring of 5 vertices, one direction: the smallest lattice.
    fn ring() -> Lattice {
        let v = (0..5).map(|i| [i as f64, 0.0, 0.0]).collect();
        Lattice::new(2, [5.0, 1.0, 1.0], v, 1, 1, |i, _| {
            ((i + 1) % 5, [1.0, 0.0, 0.0])
        })
    }

    #[test]
    fn lines_close_through_the_box() {
        let lat = ring();
        assert_eq!(lat.lines.len(), 1);
        assert_eq!(
            lat.lines[0].shifts,
            vec![[0; 3], [0; 3], [0; 3], [0; 3], [1, 0, 0]]
        );
    }

    #[test]
    fn networks_are_nested_in_p() {
        let lat = ring();
        let q = Quenched::draw(&lat, &mut ChaCha8Rng::seed_from_u64(3), |_, s| s.fill(0));
        let bonds = |p| {
            draft(&lat, &q, p, true)
                .chains
                .iter()
                .map(|c| c.n_bonds())
                .sum::<usize>()
        };
        assert_eq!(bonds(1.0), 4, "one bond is cut on the line");
        let counts: Vec<usize> = [0.2, 0.4, 0.6, 0.8, 1.0]
            .iter()
            .map(|&p| bonds(p))
            .collect();
        assert!(counts.windows(2).all(|w| w[0] <= w[1]), "{counts:?}");
    }
}
