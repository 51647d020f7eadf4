//! The κ̃ → 0 limit of a sweep's stretched regime (issue 30; docs/model.md, "The κ̃ → 0 limit
//! above 3 γ_c", registered in docs/claims.md before any result): strains at or above
//! `from` × the realization's own γ_c (the cone program's, `conic::critical_strain_of`) are
//! not relaxed with bending; their rows are the κ = 0 minimum's (`conic_rows`) with status
//! `kappa0_limit`. Such a row has σ, τ, K and U of the κ = 0 state and u_bend = NaN (the
//! limit does not give it). Where γ_c is not found (never rigid, or its program not solved)
//! every strain is the full model's. Every reader that keeps `converged` rows only leaves them out,
//! so no scene reads them unless it says so.

use anyhow::{Result, bail};

use super::conic_path::conic_rows;
use super::driver::run_sweep;
use super::protocol::{Mode, SweepProtocol};
use super::row::{SweepRow, set_stiffness_fd};
use crate::conic::solver::ordering_for;
use crate::conic::{ConicError, critical_strain_of, reduce};
use crate::minimize::Status;
use crate::network::graph::Network;

/// The largest κ̃ the limit is registered for: its error grows about in proportion to κ̃.
pub const MAX_KAPPA_TILDE: f64 = 1e-6;

/// Strains from this multiple of γ_c on may be taken from the limit (docs/claims.md).
pub const MIN_FROM: f64 = 3.0;

/// The rows of `p` on `net`: the full model below `from`·γ_c, the κ = 0 limit from there on.
pub fn run_sweep_with_limit(net: &Network, p: &SweepProtocol, from: f64) -> Result<Vec<SweepRow>> {
    if p.mode != Mode::Fixed {
        bail!(
            "the κ̃ → 0 limit needs fixed normal strain; got mode {}",
            p.mode
        );
    }
    if !(from >= MIN_FROM && from.is_finite()) {
        bail!("kappa0_limit = {from}: must be a finite multiple of γ_c ≥ {MIN_FROM}");
    }
    let ordering = ordering_for(net.dim);
    let reduced = reduce(net)?;
    // Never rigid, or γ_c not solved: the full model at every strain.
    let split = match critical_strain_of(net, &reduced, p.direction, ordering) {
        Ok(r) => from * r.gamma_c.abs(),
        Err(ConicError::NeverRigid { .. } | ConicError::NotSolved { .. }) => f64::INFINITY,
        Err(e) => return Err(e.into()),
    };
    let n_full = p.gammas.partition_point(|&g| g < split);
    let mut rows = Vec::new();
    if n_full > 0 {
        let full = SweepProtocol {
            gammas: p.gammas[..n_full].to_vec(),
            ..p.clone()
        };
        rows = run_sweep(net, &full, &mut |_, _| {})?;
    }
    // Every strain from `split` on is above γ_c: no floppy row, and no second γ_c program.
    let how = (p.direction, p.material.mu);
    let limit = conic_rows(net, &reduced, &p.gammas[n_full..], 0.0, how, ordering)?;
    rows.extend(limit.into_iter().map(limit_row));
    set_stiffness_fd(&mut rows, (0.0, 0.0));
    Ok(rows)
}

/// A κ = 0 row standing for the κ̃ > 0 one: `kappa0_limit` where it was resolved.
fn limit_row(mut r: SweepRow) -> SweepRow {
    if r.status == Status::Converged {
        r.status = Status::Kappa0Limit;
    }
    r.u_bend = f64::NAN;
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::Material;
    use crate::network::generate::generate;
    use crate::network::spec::{Architecture, NetworkSpec, Target};
    use crate::sweep::StrainGrid;

    fn network() -> Network {
        let spec = NetworkSpec {
            arch: Architecture::Triangular { w: 12 },
            target: Target::Z(3.2),
        };
        generate(&spec, 3).unwrap().network
    }

    /// The lattice's protocol at κ̃ (κ = κ̃ on lattices, Eq. 2).
    fn protocol(kappa_tilde: f64) -> SweepProtocol {
        let grid = StrainGrid {
            gamma_min: 1e-2,
            gamma_max: 10.0,
            per_decade: 4,
        };
        let mut p = SweepProtocol::new(Material::new(1.0, kappa_tilde).unwrap(), grid.steps());
        p.tol = 1e-8;
        p
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// The test network's rows at κ̃ without and with the limit from 3 γ_c.
    fn full_and_limited(kappa_tilde: f64) -> (Vec<SweepRow>, Vec<SweepRow>) {
        let net = network();
        let p = protocol(kappa_tilde);
        let full = run_sweep(&net, &p, &mut |_, _| {}).unwrap();
        (full, run_sweep_with_limit(&net, &p, MIN_FROM).unwrap())
    }

    /// Below 3 γ_c the rows are the full model's, bit for bit; from there on they are marked,
    /// have no u_bend, and agree with the full model within the registered bound (σ 1e-4,
    /// K 1e-2 relative at κ̃ = 1e-6; docs/claims.md).
    #[test]
    fn the_limit_rows_stand_for_the_full_model_within_the_bound() {
        let (full, limited) = full_and_limited(1e-6);
        assert_eq!(full.len(), limited.len());
        let n_limit = limited
            .iter()
            .filter(|r| r.status == Status::Kappa0Limit)
            .count();
        assert!(n_limit >= 3, "{n_limit} limit rows");
        for (f, l) in full.iter().zip(&limited) {
            assert_eq!(f.gamma, l.gamma);
            if l.status == Status::Kappa0Limit {
                assert!(l.u_bend.is_nan());
                assert!(rel(l.sigma, f.sigma) <= 1e-4, "σ at γ = {}", f.gamma);
                assert!(
                    rel(l.stiffness, f.stiffness) <= 1e-2,
                    "K at γ = {}",
                    f.gamma
                );
            } else {
                assert_eq!(
                    (l.sigma, l.stiffness, l.u_bend),
                    (f.sigma, f.stiffness, f.u_bend)
                );
            }
        }
    }

    /// At κ̃ = 1e-2 the bending part of the stretched states is not small: the limit rows
    /// miss the full model's K by more than the bound, which is why the limit is registered
    /// for κ̃ ≤ 1e-6 only.
    #[test]
    fn the_limit_misses_the_full_model_at_a_large_kappa() {
        let (full, limited) = full_and_limited(1e-2);
        let worst = full
            .iter()
            .zip(&limited)
            .filter(|(_, l)| l.status == Status::Kappa0Limit)
            .map(|(f, l)| rel(l.stiffness, f.stiffness))
            .fold(0.0, f64::max);
        assert!(worst > 1e-2, "worst K deviation {worst}");
    }

    #[test]
    fn the_limit_refuses_free_boundaries_and_a_small_multiple() {
        let net = network();
        let mut p = protocol(1e-6);
        assert!(run_sweep_with_limit(&net, &p, 2.0).is_err());
        p.mode = Mode::Free;
        assert!(run_sweep_with_limit(&net, &p, MIN_FROM).is_err());
    }
}
