//! The claims scorecard: the registry of claims and the rendering of CLAIMS.md (`claims`), the
//! input tables and families (`tables`), the pre-registered rules (`rules`), the superseded and unchanged
//! measures (`measures`), every claim measured (`score`), the scope of single-family rows (`scope`), the rows that read a box too small
//! (`box_size`) and the known reasons a claim is not
//! reproduced (`why`). The `claims` stage only reads its parameters and tables, calls
//! `measure_all` and writes the scorecard.

pub mod box_size;
pub mod claims;
pub mod measures;
pub mod rules;
pub mod scope;
pub mod score;
pub mod tables;
pub mod why;
