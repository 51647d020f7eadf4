//! Extraction of observables from sweep curves, fits over ensembles, and the claims scorecard
//! (issue 5). Pure functions on slices and small structs: no I/O and no physics solves; the
//! pipeline stages feed them tables (`docs/tables.md`) through the adapters in `frames`.
//! Conventions are written down in `docs/model.md`, section "Sweeps, ensembles and extraction".
//!
//! - `curve`: estimators of one curve (where γ₀, γ_c, G, χ are estimated);
//! - `ensemble`: means over realizations and ±γ, and the bootstrap;
//! - `fit`: fits within a family over κ̃ and across families;
//! - `definitions`: the registered γ₀ rule, κ̃ set and window of each counted claim;
//! - `scorecard`: the paper's claims, their registry and how each is scored;
//! - `frames` (tables ↔ structs), `regression` (least-squares kernels), `error`.

pub mod curve;
pub mod definitions;
pub mod ensemble;
pub mod error;
pub mod fit;
pub mod frames;
pub mod regression;
pub mod scorecard;

pub use error::AnalysisError;
