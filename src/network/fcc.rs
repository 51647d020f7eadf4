//! 3D phantom FCC lattice (Sec. II A): n³ conventional cells of edge a = √2 (nearest-neighbour
//! distance ℓ₀ = 1), 4n³ vertices, periodic cube of side n√2. Fibers run along the six ⟨110⟩
//! directions and close after 2n bonds; at every vertex the six fibers pair at random into
//! three binary cross-links (three coincident nodes, z = 4 each).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::lattice::Lattice;

const DIRS: [[i64; 3]; 6] = [
    [1, 1, 0],
    [1, -1, 0],
    [1, 0, 1],
    [1, 0, -1],
    [0, 1, 1],
    [0, 1, -1],
];

/// Vertices on the grid of half cells: integer (i, j, k) ∈ [0, 2n)³ with i + j + k even.
pub(crate) fn lattice(n: usize) -> Lattice {
    let m = 2 * n as i64;
    let half = std::f64::consts::SQRT_2 / 2.0;
    let mut grid = vec![u32::MAX; (m * m * m) as usize];
    let mut coords = Vec::new();
    for k in 0..m {
        for j in 0..m {
            for i in 0..m {
                if (i + j + k) % 2 == 0 {
                    grid[((k * m + j) * m + i) as usize] = coords.len() as u32;
                    coords.push([i, j, k]);
                }
            }
        }
    }
    let vertices = coords
        .iter()
        .map(|c| [c[0] as f64 * half, c[1] as f64 * half, c[2] as f64 * half])
        .collect();
    let step = |v: usize, dir: usize| {
        let (c, d) = (coords[v], DIRS[dir]);
        let w = |x: usize| (c[x] + d[x]).rem_euclid(m);
        let next = grid[((w(2) * m + w(1)) * m + w(0)) as usize] as usize;
        (
            next,
            [d[0] as f64 * half, d[1] as f64 * half, d[2] as f64 * half],
        )
    };
    let side = n as f64 * std::f64::consts::SQRT_2;
    Lattice::new(3, [side; 3], vertices, 6, 3, step)
}

/// A uniformly random pairing of the six fibers at a vertex into three cross-links.
pub(crate) fn phantomize(rng: &mut ChaCha8Rng, slots: &mut [u8]) {
    let mut order = [0usize, 1, 2, 3, 4, 5];
    for i in (1..6).rev() {
        order.swap(i, rng.random_range(0..=i));
    }
    for (k, &dir) in order.iter().enumerate() {
        slots[dir] = (k / 2) as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn six_lines_of_2n_bonds_through_every_vertex() {
        let lat = lattice(3);
        assert_eq!(lat.vertices.len(), 4 * 27);
        assert!(lat.lines.iter().all(|l| l.vertices.len() == 6));
        assert_eq!(lat.n_bonds(), 6 * 4 * 27);
    }

    #[test]
    fn pairing_gives_three_pairs() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..20 {
            let mut s = [9u8; 6];
            phantomize(&mut rng, &mut s);
            for slot in 0..3 {
                assert_eq!(s.iter().filter(|&&x| x == slot).count(), 2);
            }
        }
    }
}
