//! The science stages of the pipeline: each adapts one room of the crate (network,
//! sweep, analysis, plot) to the engine's `Stage` trait. The task shapes and their inputs are
//! laid out in `pipeline::planner`.

mod bench;
mod generate;
mod linear;
mod network_task;
mod params;
mod sweep;

use crate::pipeline::stage::Registry;

/// Every science stage, registered under its name.
pub fn registry() -> Registry {
    let mut r = Registry::new();
    r.register(Box::new(bench::Bench));
    r.register(Box::new(generate::Generate));
    r.register(Box::new(linear::Linear));
    r.register(Box::new(sweep::Sweep));
    r
}
