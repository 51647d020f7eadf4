//! The `[slurm]` section.

use super::*;
use crate::pipeline::slurm::SlurmSettings;
use toml::Spanned;

impl At<'_> {
    /// The `[slurm]` table, checked; an error points at the offending `key = …` line (or at
    /// the table when the field has its default).
    pub(super) fn slurm(&self, raw: Option<&Spanned<SlurmSettings>>) -> R<SlurmSettings> {
        let Some(s) = raw else {
            return Ok(SlurmSettings::default());
        };
        s.get_ref().validate().map_err(|e| {
            // The table runs from its span's start to the next header (its span may be the header only).
            let start = s.span().start;
            let body_start = self.src[start..]
                .find('\n')
                .map_or(self.src.len(), |n| start + n + 1);
            let end = self.src[body_start..]
                .find("\n[")
                .map_or(self.src.len(), |n| body_start + n);
            let at = self.src[start..end]
                .match_indices(e.name)
                .map(|(i, _)| start + i)
                .find(|&i| {
                    let line_start = self.src[..i].rfind('\n').map_or(0, |n| n + 1);
                    self.src[line_start..i].trim().is_empty()
                        && self.src[i + e.name.len()..].trim_start().starts_with('=')
                })
                .unwrap_or(start);
            self.err(
                at..at,
                format!("slurm.{}", e.name),
                format!("{} is invalid; allowed: {}", e.value, e.allowed),
            )
        })?;
        Ok(s.get_ref().clone())
    }
}
