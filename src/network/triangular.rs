//! 2D phantom triangular lattice (Sec. II A): W × W vertices, row j at x = i + (j mod 2)/2,
//! y = j√3/2, periodic box W × W√3/2, spacing ℓ₀ = 1. Lines run at 0°, 60° and 120°; the
//! slanted ones close after 2W bonds. At every vertex one of the three fibers passes as a
//! phantom (node slot 1) and the other two share a freely hinged cross-link (slot 0).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::lattice::Lattice;

const H: f64 = 0.866_025_403_784_438_6; // √3/2

pub(crate) fn lattice(w: usize) -> Lattice {
    let idx = |i: usize, j: usize| (j % w) * w + (i % w);
    let vertices = (0..w * w).map(|v| {
        let (i, j) = (v % w, v / w);
        [i as f64 + (j % 2) as f64 * 0.5, j as f64 * H, 0.0]
    });
    let step = move |v: usize, dir: usize| {
        let (i, j) = (v % w, v / w);
        let odd = j % 2;
        match dir {
            0 => (idx(i + 1, j), [1.0, 0.0, 0.0]),
            1 => (idx(i + odd, j + 1), [0.5, H, 0.0]),
            _ => (idx(i + w - 1 + odd, j + 1), [-0.5, H, 0.0]),
        }
    };
    Lattice::new(
        2,
        [w as f64, w as f64 * H, 1.0],
        vertices.collect(),
        3,
        2,
        step,
    )
}

/// One uniformly chosen fiber of the three passes as a phantom; the other two cross-link.
pub(crate) fn phantomize(rng: &mut ChaCha8Rng, slots: &mut [u8]) {
    slots.fill(0);
    slots[rng.random_range(0..3)] = 1;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_counts_and_lengths() {
        let lat = lattice(8);
        let by_dir = |d| {
            lat.lines
                .iter()
                .filter(|l| l.dir == d)
                .map(|l| l.vertices.len())
                .collect::<Vec<_>>()
        };
        assert_eq!(by_dir(0), vec![8; 8]);
        assert_eq!(by_dir(1), vec![16; 4]);
        assert_eq!(by_dir(2), vec![16; 4]);
        assert_eq!(lat.n_bonds(), 3 * 64);
    }
}
