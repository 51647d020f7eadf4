//! The pipeline engine: a declarative `pipeline.toml`, tasks keyed by content hash, a
//! verified Parquet store, a lock, a planner that builds the DAG from what figures need,
//! a local parallel executor and a Slurm executor. See docs/architecture.md and README "Running the pipeline".
//!
//! The engine is generic: a [`stage::Stage`] is any pure function from its parameters and
//! its inputs' tables to one table. Science stages register themselves in a
//! [`stage::Registry`]; the engine never knows what they compute.

pub mod config;
pub mod cost;
pub mod dag;
pub mod executor;
pub mod gc;
pub mod key;
pub mod location;
pub mod lock;
pub mod plan_progress;
pub mod planner;
pub mod progress;
pub mod publish;
pub mod slurm;
pub mod slurm_executor;
pub mod stage;
pub mod status;
pub mod store;
pub mod task_params;
pub mod tidy;
pub mod tree;
pub mod validate;
