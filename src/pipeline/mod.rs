//! See docs/architecture.md.

pub mod slurm;
