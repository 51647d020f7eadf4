//! The science stages of the pipeline: each adapts one room of the crate (network,
//! sweep, analysis, plot) to the engine's `Stage` trait. The task shapes and their inputs are
//! laid out in `pipeline::planner`.

mod backbone;
mod bench;
pub mod claims;
mod curves;
pub mod documents;
mod extract;
mod fit;
mod generate;
mod globalfit;
mod linear;
mod network_task;
mod plot;
mod rigidity;
mod sweep;
mod view;

use crate::pipeline::stage::Registry;

/// Every science stage, registered under its name.
pub fn registry() -> Registry {
    let mut r = Registry::new();
    r.register(Box::new(bench::Bench));
    r.register(Box::new(backbone::Backbone));
    r.register(Box::new(generate::Generate));
    r.register(Box::new(linear::Linear));
    r.register(Box::new(rigidity::Rigidity));
    r.register(Box::new(sweep::Sweep));
    r.register(Box::new(curves::Curves));
    r.register(Box::new(extract::Extract));
    r.register(Box::new(fit::Fit));
    r.register(Box::new(globalfit::GlobalFit));
    r.register(Box::new(claims::Claims));
    r.register(Box::new(view::View));
    r.register(Box::new(plot::Plot));
    r.set_claim_rules(claims::RULES);
    r.set_documents(documents::write);
    r
}
