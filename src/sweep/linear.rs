//! The linear shear modulus G from one linear-response solve at γ = 0: the undeformed
//! network is stress-free and already at its minimum (u = 0), so no sweep is needed.

use anyhow::Result;

use super::relax::response_status;
use super::row::LinearRow;
use crate::mechanics::{Deformation, FiberProblem, Material, linear_response};
use crate::minimize::Problem;
use crate::network::graph::Network;
use crate::network::stats::g_aff;

/// G = K(γ = 0) and G_aff of `net` of fibers of `material`.
pub fn linear_modulus(net: &Network, material: Material) -> Result<LinearRow> {
    let p = FiberProblem::new(
        net,
        material,
        Deformation {
            gamma: 0.0,
            eps: 0.0,
        },
    )?;
    let u = vec![0.0; p.n_dof()];
    let r = linear_response(&p, &u);
    Ok(LinearRow {
        g: r.stiffness,
        g_aff: g_aff(net),
        status: response_status(r.status),
    })
}
