//! The science stages of the pipeline: each adapts one room of the crate (network,
//! sweep, analysis, plot) to the engine's `Stage` trait. The task shapes and their inputs are
//! laid out in `pipeline::planner`.

mod network_task;
mod params;

use crate::pipeline::stage::Registry;

/// Every science stage, registered under its name.
pub fn registry() -> Registry {
    let r = Registry::new();
    r
}
