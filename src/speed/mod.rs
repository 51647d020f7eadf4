//! The speed-against-error report (issue 7; method in docs/speed.md, columns in docs/tables.md
//! "speed_vs_error"). A case sweeps one network at one κ̃ with every solver setting and compares
//! σ, τ, K on the shared strain points and the extracted G, γ₀, γ_c, χ with the reference (the
//! tightest Newton solve on the densest grid); a scaling series times the default setting on one
//! family at several sizes. Wall times are measured, so its table is not deterministic.

mod case;
mod errors;
pub mod params;
mod row;
mod runner;
mod scaling;
mod settings;

pub use case::run_case;
pub use params::{BenchCase, BenchCommon, BenchScaling, BenchSetting};
pub use row::{BenchRow, rows_to_dataframe};
pub use scaling::run_scaling;
