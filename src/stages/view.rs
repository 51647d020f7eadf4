//! Stage `view`: one network drawn undeformed and relaxed at a large strain, segment by
//! segment, with each segment's tension μλ (the table behind the `network_<arch>` figures).
//! The strained state is the end of a quasi-static sweep (log grid, 4 steps per decade, Newton)
//! from γ = 1e-3 to the requested γ at the requested κ̃.

use anyhow::Result;
use polars::prelude::{Column, DataFrame};

use super::network_task::{load, u64_of};
use crate::io::schema::col;
use crate::mechanics::{Deformation, Material};
use crate::network::graph::Network;
use crate::pipeline::stage::{Stage, TaskCtx};
use crate::pipeline::task_params::{ViewParams, from_params};
use crate::sweep::{StrainGrid, SweepProtocol, run_sweep_to_state};

pub struct View;

/// Segments kept in the drawing: all in 2D; in 3D the slab of the lowest quarter in z.
fn drawn(net: &Network, i: usize) -> bool {
    if net.dim < 3 {
        return true;
    }
    let s = &net.segments[i];
    let z = 0.5 * (net.positions[s.a as usize][2] + net.positions[s.b as usize][2]);
    z < 0.25 * net.box_lengths[2]
}

/// Segment `i` unwrapped: its start r_a = F X_a + u_a and its vector F D⁰ + u_b − u_a
/// (`u` the displacements of nodes 1.., node 0 pinned; empty: the affine state).
pub(super) fn start_and_vector(
    net: &Network,
    def: &Deformation,
    u: &[f64],
    i: usize,
) -> [[f64; 3]; 2] {
    let d = net.dim;
    let disp = |node: usize| -> [f64; 3] {
        let mut v = [0.0; 3];
        if node > 0 && !u.is_empty() {
            v[..d].copy_from_slice(&u[(node - 1) * d..node * d]);
        }
        v
    };
    let s = &net.segments[i];
    let (xa, d0) = (
        def.apply(net.positions[s.a as usize]),
        def.apply(net.reference_vector(s)),
    );
    let (ua, ub) = (disp(s.a as usize), disp(s.b as usize));
    let a: [f64; 3] = std::array::from_fn(|k| xa[k] + ua[k]);
    [a, std::array::from_fn(|k| d0[k] + ub[k] - ua[k])]
}

/// One row per drawn segment: its end points and its strain λ (μλ, μ = 1).
fn segment_rows(net: &Network, def: &Deformation, u: &[f64], state: &str, rows: &mut Rows) {
    for i in (0..net.segments.len()).filter(|&i| drawn(net, i)) {
        let [a, seg] = start_and_vector(net, def, u, i);
        let len = seg.iter().map(|x| x * x).sum::<f64>().sqrt();
        let rest = net.segments[i].rest_length;
        rows.state.push(state.to_string());
        rows.gamma.push(def.gamma);
        rows.x0.push(a[0]);
        rows.y0.push(a[1]);
        rows.x1.push(a[0] + seg[0]);
        rows.y1.push(a[1] + seg[1]);
        rows.tension.push((len - rest) / rest);
    }
}

#[derive(Default)]
struct Rows {
    state: Vec<String>,
    gamma: Vec<f64>,
    x0: Vec<f64>,
    y0: Vec<f64>,
    x1: Vec<f64>,
    y1: Vec<f64>,
    tension: Vec<f64>,
}

impl Stage for View {
    fn name(&self) -> &str {
        "view"
    }

    fn version(&self) -> u32 {
        3
    }

    fn run(&self, ctx: &TaskCtx, inputs: &[DataFrame]) -> Result<DataFrame> {
        let (net, info) = load(&inputs[0], &ctx.input_files[0])?;
        let p: ViewParams = from_params("view", ctx.params)?;
        let seed = u64_of(&inputs[0], col::SEED)?;
        let grid = StrainGrid {
            gamma_min: 1e-3,
            gamma_max: p.gamma,
            per_decade: 4,
        };
        let mut pr = SweepProtocol::new(
            Material::new(1.0, info.arch.kappa(p.kappa_tilde, info.l_c))?,
            grid.steps(),
        );
        pr.seed = seed;
        pr.tol = 1e-8;
        let (_, last) = run_sweep_to_state(&net, &pr, &mut |_, _| {})?;
        let mut rows = Rows::default();
        segment_rows(&net, &Deformation::shear(0.0), &[], "undeformed", &mut rows);
        segment_rows(
            &net,
            &Deformation {
                gamma: last.gamma,
                eps: last.eps,
            },
            &last.u,
            "strained",
            &mut rows,
        );
        let n = rows.state.len();
        let f = |name: &str, v: Vec<f64>| Column::new(name.into(), v);
        let cols = vec![
            Column::new("set".into(), vec![info.set.as_str(); n]),
            Column::new("arch".into(), vec![info.arch.as_str(); n]),
            Column::new("state".into(), rows.state),
            f("gamma", rows.gamma),
            f("x0", rows.x0),
            f("y0", rows.y0),
            f("x1", rows.x1),
            f("y1", rows.y1),
            f("tension", rows.tension),
        ];
        Ok(DataFrame::new(n, cols)?)
    }
}
