//! Table input and output, and the tidy tables' columns.
pub mod parquet;
pub mod schema;
