//! Quasi-static shear sweeps: a network is sheared step by step along a strain grid, each
//! step warm-started from the previous relaxed state plus the linear-response tangent, and
//! relaxed under one of three boundary modes. The `fibernet sweep` command and the pipeline's
//! sweep stage both call `run_sweep`.

pub mod affine;
pub mod cli;
pub mod conic_path;
pub mod driver;
pub mod error;
pub mod limit;
pub mod linear;
pub mod protocol;
pub mod record;
pub mod relax;
pub mod row;
pub mod timing;

pub use cli::{SweepArgs, run_sweep_cmd};
pub use conic_path::conic_path;
pub use driver::{FinalState, run_sweep, run_sweep_to_state};
pub use limit::run_sweep_with_limit;
pub use linear::linear_modulus;
pub use protocol::{
    Kappa0Solver, Mode, Ordering, ProtocolError, Solver, StrainGrid, SweepProtocol,
};
pub use record::{RecordRule, WindowRule};
pub use row::{LinearRow, SweepRow, finite_difference_stiffness, rows_to_dataframe};
