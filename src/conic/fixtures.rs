//! Hand-built networks with known κ = 0 answers, for the tests of the cone programs.

use crate::network::graph::{Network, NodeKind, Segment};

/// One closed strand of `n` equal segments of total contour length `contour` in a 2D box
/// `l_x × l_y`, its nodes on the line x = 0; the last segment closes on the first node's
/// image `shift`. With shift (0, 1) its end-to-end vector is F·(0, L_y), of length
/// L_y √(1 + γ²), so it turns taut at γ_c = √((ℓ/L_y)² − 1).
pub fn strand(n: usize, l_x: f64, l_y: f64, contour: f64, shift: [i32; 2]) -> Network {
    let span = [shift[0] as f64 * l_x, shift[1] as f64 * l_y];
    let positions = (0..n)
        .map(|j| {
            let f = j as f64 / n as f64;
            [f * span[0], f * span[1], 0.0]
        })
        .collect();
    let segments = (0..n as u32)
        .map(|j| Segment {
            fiber: 0,
            a: j,
            b: (j + 1) % n as u32,
            shift: if j + 1 == n as u32 {
                [shift[0], shift[1], 0]
            } else {
                [0; 3]
            },
            rest_length: contour / n as f64,
        })
        .collect();
    Network {
        dim: 2,
        box_lengths: [l_x, l_y, 1.0],
        positions,
        kinds: vec![NodeKind::Midpoint; n],
        segments,
        hinges: Vec::new(),
    }
}

/// `net` with a dangling chain of `len` segments hung from node `at`.
pub fn with_dangling_chain(net: &Network, at: u32, len: usize) -> Network {
    let mut out = net.clone();
    let mut prev = at;
    for k in 0..len {
        let p = net.positions[at as usize];
        out.positions.push([p[0] + 0.1 * (k + 1) as f64, p[1], 0.0]);
        out.kinds.push(NodeKind::Midpoint);
        let next = out.positions.len() as u32 - 1;
        out.segments.push(Segment {
            fiber: 1,
            a: prev,
            b: next,
            shift: [0; 3],
            rest_length: 0.1,
        });
        prev = next;
    }
    out
}
