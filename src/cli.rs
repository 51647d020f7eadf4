//! Command-line interface.

/// Entry point of the `fibernet` binary.
pub fn main() -> anyhow::Result<()> {
    Ok(())
}
