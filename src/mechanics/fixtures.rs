//! Small hand-built networks for tests and benches (until and beside the generator):
//! a periodic triangular lattice with midpoints (optionally diluted), a 3D cubic lattice with
//! face-diagonal fibers, and a periodic 2D "Mikado-like" set of crossing straight lines with
//! irregular spacings (segment lengths differing by orders of magnitude).
//!
//! All fibers are straight and rest lengths equal reference lengths, so every fixture is
//! stress-free in its reference state.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::network::graph::{Hinge, Network, NodeKind, Segment};

/// Incremental builder: nodes, then segments whose image shifts are found by rounding.
struct Builder {
    net: Network,
}

impl Builder {
    fn new(dim: usize, box_lengths: [f64; 3]) -> Self {
        Builder {
            net: Network {
                dim,
                box_lengths,
                positions: vec![],
                kinds: vec![],
                segments: vec![],
                hinges: vec![],
            },
        }
    }

    fn node(&mut self, x: [f64; 3], kind: NodeKind) -> u32 {
        self.net.positions.push(x);
        self.net.kinds.push(kind);
        (self.net.positions.len() - 1) as u32
    }

    /// Segment a → b whose reference vector is `vector` (up to the periodic images).
    fn segment(&mut self, fiber: u32, a: u32, b: u32, vector: [f64; 3]) -> u32 {
        let (xa, xb) = (
            self.net.positions[a as usize],
            self.net.positions[b as usize],
        );
        let mut shift = [0i32; 3];
        for k in 0..self.net.dim {
            let l = self.net.box_lengths[k];
            shift[k] = ((xa[k] + vector[k] - xb[k]) / l).round() as i32;
        }
        let mut seg = Segment {
            fiber,
            a,
            b,
            shift,
            rest_length: 0.0,
        };
        let d = self.net.reference_vector(&seg);
        seg.rest_length = d.iter().map(|v| v * v).sum::<f64>().sqrt();
        self.net.segments.push(seg);
        (self.net.segments.len() - 1) as u32
    }

    fn hinge(&mut self, seg_in: u32, seg_out: u32) {
        let node = self.net.segments[seg_in as usize].b;
        self.net.hinges.push(Hinge {
            node,
            seg_in,
            seg_out,
        });
    }
}

/// A periodic lattice of straight fibers: `vertices` positions, for each direction k the
/// lattice vector `dirs[k]` and `neighbor(v, k)` the vertex at v + dirs[k]. Every bond gets a
/// midpoint; a bond is kept with probability `p` (seeded). Hinges join consecutive kept
/// segments of one direction.
fn lattice(
    dim: usize,
    box_lengths: [f64; 3],
    vertices: &[[f64; 3]],
    dirs: &[[f64; 3]],
    neighbor: impl Fn(usize, usize) -> usize,
    p: f64,
    seed: u64,
) -> Network {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut b = Builder::new(dim, box_lengths);
    for x in vertices {
        b.node(*x, NodeKind::Crosslink);
    }
    let nv = vertices.len();
    // bonds[v][k] = (first, second) segment of bond v → neighbor(v, k), if kept.
    let mut bonds = vec![vec![None; dirs.len()]; nv];
    for v in 0..nv {
        for (k, e) in dirs.iter().enumerate() {
            if rng.random::<f64>() >= p {
                continue;
            }
            let half = [e[0] / 2.0, e[1] / 2.0, e[2] / 2.0];
            let x = vertices[v];
            let m = b.node(
                [x[0] + half[0], x[1] + half[1], x[2] + half[2]],
                NodeKind::Midpoint,
            );
            let fiber = k as u32;
            let s1 = b.segment(fiber, v as u32, m, half);
            let s2 = b.segment(fiber, m, neighbor(v, k) as u32, half);
            b.hinge(s1, s2);
            bonds[v][k] = Some((s1, s2));
        }
    }
    // The bond arriving at v along k starts at w with neighbor(w, k) = v.
    for w in 0..nv {
        for k in 0..dirs.len() {
            let v = neighbor(w, k);
            if let (Some((_, s2)), Some((s1, _))) = (bonds[w][k], bonds[v][k]) {
                b.hinge(s2, s1);
            }
        }
    }
    b.net
}

/// Periodic triangular lattice, `w` × `h` vertices (h even), spacing ℓ₀ = 1, with midpoints;
/// bonds kept with probability `p` (p = 1: the full lattice). Vertex 0 is at the origin.
pub fn triangular(w: usize, h: usize, p: f64, seed: u64) -> Network {
    assert!(
        h % 2 == 0 && w >= 2 && h >= 2,
        "fixture needs even h >= 2 and w >= 2"
    );
    let s3 = 3f64.sqrt() / 2.0;
    let idx = |i: usize, j: usize| j * w + i;
    let vertices: Vec<[f64; 3]> = (0..h)
        .flat_map(|j| (0..w).map(move |i| [i as f64 + 0.5 * (j % 2) as f64, j as f64 * s3, 0.0]))
        .collect();
    let dirs = [[1.0, 0.0, 0.0], [0.5, s3, 0.0], [-0.5, s3, 0.0]];
    let neighbor = |v: usize, k: usize| {
        let (i, j) = (v % w, v / w);
        let odd = j % 2;
        let (di, dj): (isize, usize) = match k {
            0 => (1, 0),
            1 => (odd as isize, 1),
            _ => (odd as isize - 1, 1),
        };
        idx(
            (i as isize + di).rem_euclid(w as isize) as usize,
            (j + dj) % h,
        )
    };
    lattice(
        2,
        [w as f64, h as f64 * s3, 1.0],
        &vertices,
        &dirs,
        neighbor,
        p,
        seed,
    )
}

/// Periodic simple-cubic lattice n³ with fibers along x, y, z and the face diagonals
/// (1,1,0), (0,1,1), (1,0,1), midpoints on every bond, bonds kept with probability p.
pub fn cubic_3d(n: usize, p: f64, seed: u64) -> Network {
    let idx = |i: usize, j: usize, k: usize| (k * n + j) * n + i;
    let mut vertices = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                vertices.push([i as f64, j as f64, k as f64]);
            }
        }
    }
    let steps = [
        [1, 0, 0],
        [0, 1, 0],
        [0, 0, 1],
        [1, 1, 0],
        [0, 1, 1],
        [1, 0, 1],
    ];
    let dirs: Vec<[f64; 3]> = steps
        .iter()
        .map(|s| [s[0] as f64, s[1] as f64, s[2] as f64])
        .collect();
    let neighbor = |v: usize, d: usize| {
        let (i, j, k) = (v % n, (v / n) % n, v / (n * n));
        let s = steps[d];
        idx((i + s[0]) % n, (j + s[1]) % n, (k + s[2]) % n)
    };
    let l = n as f64;
    lattice(3, [l, l, l], &vertices, &dirs, neighbor, p, seed)
}

/// Periodic 2D network of straight closed fibers in an `l` × `l` box: horizontal lines at
/// heights `ys`, vertical lines at `xs`, and diagonal lines x − y = c for c in `cs` (each
/// wraps once). Every crossing is a cross-link; consecutive crossings along a line are joined
/// by a segment, and every node carries a hinge on each line through it. Irregular offsets
/// give segment lengths that differ by orders of magnitude.
pub fn crossing_lines(l: f64, ys: &[f64], xs: &[f64], cs: &[f64]) -> Network {
    let mut b = Builder::new(2, [l, l, 1.0]);
    let wrap = |v: f64| v.rem_euclid(l);
    // (direction, length, node list with their parameter along the line).
    let r2 = 2f64.sqrt();
    let mut lines: Vec<([f64; 3], f64, Vec<(f64, u32)>)> = Vec::new();
    for _ in ys {
        lines.push(([1.0, 0.0, 0.0], l, vec![]));
    }
    for _ in xs {
        lines.push(([0.0, 1.0, 0.0], l, vec![]));
    }
    for _ in cs {
        lines.push(([1.0 / r2, 1.0 / r2, 0.0], l * r2, vec![]));
    }
    let (nh, nv) = (ys.len(), xs.len());
    for (a, &y) in ys.iter().enumerate() {
        for (c, &x) in xs.iter().enumerate() {
            let n = b.node([wrap(x), wrap(y), 0.0], NodeKind::Crosslink);
            lines[a].2.push((wrap(x), n));
            lines[nh + c].2.push((wrap(y), n));
        }
        for (c, &cc) in cs.iter().enumerate() {
            // x − y = cc on y: x = y + cc; parameter along the diagonal from (cc, 0) is y·√2.
            let n = b.node([wrap(y + cc), wrap(y), 0.0], NodeKind::Crosslink);
            lines[a].2.push((wrap(y + cc), n));
            lines[nh + nv + c].2.push((wrap(y) * r2, n));
        }
    }
    for (a, &x) in xs.iter().enumerate() {
        for (c, &cc) in cs.iter().enumerate() {
            let y = wrap(x - cc);
            let n = b.node([wrap(x), y, 0.0], NodeKind::Crosslink);
            lines[nh + a].2.push((y, n));
            lines[nh + nv + c].2.push((y * r2, n));
        }
    }
    for (f, (dir, len, mut nodes)) in lines.into_iter().enumerate() {
        nodes.sort_by(|p, q| p.0.total_cmp(&q.0));
        let m = nodes.len();
        let mut segs = Vec::with_capacity(m);
        for i in 0..m {
            let (t0, a) = nodes[i];
            let (t1, c) = nodes[(i + 1) % m];
            let dt = if i + 1 < m { t1 - t0 } else { t1 + len - t0 };
            segs.push(b.segment(f as u32, a, c, [dir[0] * dt, dir[1] * dt, 0.0]));
        }
        for i in 0..m {
            b.hinge(segs[i], segs[(i + 1) % m]);
        }
    }
    b.net
}

/// A `crossing_lines` network whose shortest and longest segments differ by about 10³, with
/// the longest segment of each horizontal and vertical line cut out, so the lines become
/// finite fibers and the response is non-affine (a network of uncut straight lines deforms
/// affinely).
pub fn mikado_like() -> Network {
    let net = crossing_lines(
        3.0,
        &[0.31, 1.17, 2.05],
        &[0.2, 1.3, 1.3012, 2.4],
        &[0.55, 1.9],
    );
    let cut: Vec<usize> = (0..7u32)
        .filter_map(|f| {
            let on_fiber = net
                .segments
                .iter()
                .enumerate()
                .filter(|(_, s)| s.fiber == f);
            on_fiber
                .max_by(|a, b| a.1.rest_length.total_cmp(&b.1.rest_length))
                .map(|(j, _)| j)
        })
        .collect();
    without_segments(&net, &cut)
}

/// `net` with the segments `cut` and every hinge using them removed.
pub fn without_segments(net: &Network, cut: &[usize]) -> Network {
    let mut new_index = vec![u32::MAX; net.segments.len()];
    let mut out = Network {
        segments: vec![],
        hinges: vec![],
        ..net.clone()
    };
    for (j, s) in net.segments.iter().enumerate() {
        if !cut.contains(&j) {
            new_index[j] = out.segments.len() as u32;
            out.segments.push(*s);
        }
    }
    for h in &net.hinges {
        let (i, o) = (new_index[h.seg_in as usize], new_index[h.seg_out as usize]);
        if i != u32::MAX && o != u32::MAX {
            out.hinges.push(Hinge {
                node: h.node,
                seg_in: i,
                seg_out: o,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_hinges(net: &Network) {
        for h in &net.hinges {
            assert_eq!(net.segments[h.seg_in as usize].b, h.node);
            assert_eq!(net.segments[h.seg_out as usize].a, h.node);
        }
        for s in &net.segments {
            let d = net.reference_vector(s);
            let l = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!(
                (l - s.rest_length).abs() < 1e-12,
                "shift/rest length mismatch"
            );
        }
    }

    #[test]
    fn triangular_counts() {
        let net = triangular(4, 4, 1.0, 0);
        assert_eq!(net.n_nodes(), 16 + 48);
        assert_eq!(net.segments.len(), 96);
        assert_eq!(net.hinges.len(), 48 + 48);
        check_hinges(&net);
    }

    #[test]
    fn cubic_and_lines_are_consistent() {
        check_hinges(&cubic_3d(3, 0.8, 1));
        let m = mikado_like();
        check_hinges(&m);
        let ls: Vec<f64> = m.segments.iter().map(|s| s.rest_length).collect();
        let ratio = ls.iter().cloned().fold(0.0, f64::max)
            / ls.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(ratio > 500.0, "length ratio {ratio}");
    }
}
