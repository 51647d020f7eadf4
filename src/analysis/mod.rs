//! Extraction of observables from sweep curves, fits over ensembles, and the claims scorecard
//! (issue 5). Pure functions on slices and small structs: no I/O and no physics solves; the
//! pipeline stages feed them tables (`docs/tables.md`) through the adapters in `frames`.
//! Conventions are written down in `docs/model.md`, section "Sweeps, ensembles and extraction".

pub mod bootstrap;
pub mod branches;
pub mod claims;
pub mod collapse;
pub mod conic_readings;
pub mod critical;
pub mod density_collapse;
pub mod ensemble;
pub mod error;
pub mod exponents;
pub mod family_fits;
pub mod fit_options;
pub mod fit_rows;
pub mod frames;
pub mod global_fits;
pub mod linear;
pub mod observe;
pub mod onset;
pub mod onset_fit;
pub mod regime_ii;
pub mod regression;
pub mod rigidity;
pub mod scorecard;
pub mod size_step;
pub mod susceptibility;
pub mod window;

pub use error::AnalysisError;
