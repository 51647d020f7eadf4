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

/// The FCC lattice with the shear plane a {111} plane (issue 20): x ∥ [11-2] (the shear
/// direction), y ∥ [111] (the plane's normal, the Lees–Edwards direction), z ∥ [1-10]. The
/// orthorhombic cell √3 × √6 × 1 (in ℓ₀) holds 6 vertices; N₁ × N₂ × N₃ cells with sides
/// closest to the cubic box n√2: N₁ = round(n√(2/3)), N₂ = round(n/√3), N₃ = round(n√2).
/// Under this shear 3 of the 6 ⟨110⟩ directions stretch at first order (cube-face shear: 2).
pub(crate) fn lattice_111(n: usize) -> Lattice {
    let cells = cells_111(n);
    // Integer coordinates of vertex (i, j, k) (i + j + k even): s = i + j − 2k, q = i + j + k,
    // p = i − j; position (s/(2√3), q/√6, p/2); periods 6N₁, 6N₂, 2N₃.
    let per = [6 * cells[0], 6 * cells[1], 2 * cells[2]];
    let index = |c: [i64; 3]| ((c[2] * per[1] + c[1]) * per[0] + c[0]) as usize;
    let mut grid = vec![u32::MAX; (per[0] * per[1] * per[2]) as usize];
    let mut coords = Vec::new();
    for p in 0..per[2] {
        for q in (0..per[1]).step_by(2) {
            for s in 0..per[0] {
                let k3 = q - s;
                if k3.rem_euclid(3) == 0 && (p - (q - k3 / 3)).rem_euclid(2) == 0 {
                    grid[index([s, q, p])] = coords.len() as u32;
                    coords.push([s, q, p]);
                }
            }
        }
    }
    let scale = [1.0 / (2.0 * 3f64.sqrt()), 1.0 / 6f64.sqrt(), 0.5];
    let real = |c: [i64; 3]| std::array::from_fn(|x| c[x] as f64 * scale[x]);
    let vertices = coords.iter().map(|&c| real(c)).collect();
    let step = |v: usize, dir: usize| {
        let (c, d) = (coords[v], DIRS[dir]);
        let delta = [d[0] + d[1] - 2 * d[2], d[0] + d[1] + d[2], d[0] - d[1]];
        let next: [i64; 3] = std::array::from_fn(|x| (c[x] + delta[x]).rem_euclid(per[x]));
        (grid[index(next)] as usize, real(delta))
    };
    let sides = std::array::from_fn(|x| per[x] as f64 * scale[x]);
    Lattice::new(3, sides, vertices, 6, 3, step)
}

/// The {111} box's cells N₁ × N₂ × N₃ (each ≥ 1) for the cubic n (`lattice_111`).
fn cells_111(n: usize) -> [i64; 3] {
    let r = |x: f64| (x.round() as i64).max(1);
    let nf = n as f64;
    [
        r(nf * (2.0f64 / 3.0).sqrt()),
        r(nf / 3f64.sqrt()),
        r(nf * 2f64.sqrt()),
    ]
}

/// The {111} box's sides √3 N₁, √6 N₂, N₃ (ℓ₀) for the cubic n.
pub(crate) fn sides_111(n: usize) -> [f64; 3] {
    let c = cells_111(n);
    [
        3f64.sqrt() * c[0] as f64,
        6f64.sqrt() * c[1] as f64,
        c[2] as f64,
    ]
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
    use super::super::lattice::Line;
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn six_lines_of_2n_bonds_through_every_vertex() {
        let lat = lattice(3);
        assert_eq!(lat.vertices.len(), 4 * 27);
        assert!(lat.lines.iter().all(|l| l.vertices.len() == 6));
        assert_eq!(lat.n_bonds(), 6 * 4 * 27);
    }

    /// The vector of bond k of `line`, across the periodic boundary by its image shift.
    fn bond(lat: &Lattice, line: &Line, k: usize) -> [f64; 3] {
        let (v, w) = (
            line.vertices[k] as usize,
            line.vertices[(k + 1) % line.vertices.len()] as usize,
        );
        std::array::from_fn(|x| {
            lat.vertices[w][x] - lat.vertices[v][x] + line.shifts[k][x] as f64 * lat.box_lengths[x]
        })
    }

    #[test]
    fn the_111_lattice_has_six_vertices_per_cell_and_unit_bonds() {
        for n in [3, 6] {
            let lat = lattice_111(n);
            let cells: f64 = lat.box_lengths.iter().product::<f64>() / (3f64.sqrt() * 6f64.sqrt());
            assert_eq!(lat.vertices.len() as f64, 6.0 * cells.round());
            // Every vertex on six lines, every bond a nearest-neighbour vector of length ℓ₀ = 1.
            assert_eq!(lat.n_bonds(), 6 * lat.vertices.len());
            for (side, want) in sides_111(n).iter().zip(lat.box_lengths) {
                assert!(
                    (side - want).abs() < 1e-12,
                    "{side} vs the lattice's {want}"
                );
            }
            for line in &lat.lines {
                for k in 0..line.vertices.len() {
                    let d = bond(&lat, line, k);
                    let len = d.iter().map(|x| x * x).sum::<f64>().sqrt();
                    assert!((len - 1.0).abs() < 1e-12, "bond length {len}");
                }
            }
        }
    }

    /// Directions whose length changes at first order under xy shear: t̂_x t̂_y ≠ 0.
    fn stretched_directions(lat: &Lattice) -> usize {
        (0..6)
            .filter(|&dir| {
                let d = bond(lat, lat.lines.iter().find(|l| l.dir == dir).unwrap(), 0);
                (d[0] * d[1]).abs() > 1e-9
            })
            .count()
    }

    #[test]
    fn shear_in_a_111_plane_stretches_three_fiber_directions_a_cube_face_two() {
        assert_eq!(stretched_directions(&lattice(3)), 2);
        assert_eq!(stretched_directions(&lattice_111(3)), 3);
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
