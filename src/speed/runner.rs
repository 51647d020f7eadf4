//! One bench sweep: a setting on a network over a strain grid, timed.

use std::time::Instant;

use anyhow::Result;

use super::params::{BenchCommon, BenchSetting as Setting};
use crate::mechanics::Material;
use crate::network::graph::Network;
use crate::sweep::{Mode, StrainGrid, SweepProtocol, SweepRow, run_sweep};

/// The fixed parts of every bench sweep: strain range, boundary mode, material, iteration cap.
pub(super) struct Sweeps {
    pub(super) gamma_min: f64,
    pub(super) gamma_max: f64,
    pub(super) mode: Mode,
    pub(super) eps0: f64,
    pub(super) material: Material,
    pub(super) max_iter: usize,
}

impl Sweeps {
    pub(super) fn of(p: &BenchCommon, material: Material) -> Self {
        Sweeps {
            gamma_min: p.gamma_min,
            gamma_max: p.gamma_max,
            mode: p.mode,
            eps0: p.eps0,
            material,
            max_iter: p.max_iter as usize,
        }
    }

    pub(super) fn gammas(&self, s: &Setting) -> Vec<f64> {
        let grid = StrainGrid {
            gamma_min: self.gamma_min,
            gamma_max: self.gamma_max,
            per_decade: s.per_decade,
        };
        grid.steps()
    }

    /// Sweep `net` with setting `s` over `gammas`, starting no step after `limit_s` seconds; the
    /// rows and the wall time of the whole sweep.
    pub(super) fn run(
        &self,
        net: &Network,
        s: &Setting,
        gammas: Vec<f64>,
        limit_s: Option<f64>,
    ) -> Result<(Vec<SweepRow>, f64)> {
        let mut pr = SweepProtocol::new(self.material, gammas);
        pr.mode = self.mode;
        pr.eps0 = self.eps0;
        pr.solver = s.solver;
        pr.tol = s.tol;
        pr.max_iter = self.max_iter;
        pr.refine = s.refine;
        let clock = Instant::now();
        pr.deadline = limit_s.map(|t| clock + std::time::Duration::from_secs_f64(t));
        let rows = run_sweep(net, &pr, &mut |_, _| {})?;
        Ok((rows, clock.elapsed().as_secs_f64()))
    }
}
