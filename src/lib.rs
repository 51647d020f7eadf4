//! fibernet — a reproducible pipeline for the elasticity of sub-isostatic athermal fiber
//! networks (Licup, Sharma, MacKintosh, PRE 93, 012407 (2016)).
//!
//! Rooms: `network` (generation), `mechanics` (energy, stresses, linear response),
//! `linalg` (sparse factorizations), `minimize` (solvers), `conic` (κ = 0 as cone programs), `sweep` (quasi-static protocols),
//! `pipeline` (config, tasks, store, executors), `analysis` (extraction, fits, claims),
//! `plot` (figures), `speed` (the speed-against-error report), `io` (Parquet). See
//! `docs/architecture.md`.

pub mod analysis;
pub mod cli;
pub mod conic;
pub mod export;
pub mod io;
pub mod linalg;
pub mod mechanics;
pub mod minimize;
pub mod network;
pub mod pipeline;
pub mod plot;
pub mod speed;
pub mod stages;
pub mod sweep;
