//! See docs/architecture.md.
pub mod graph;
