//! Table input and output.
pub mod parquet;
