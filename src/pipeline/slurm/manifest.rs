//! The manifest of one array job: which task keys each array element runs.
//!
//! Format: text, one line per task in element order, columns separated by one tab:
//! `element key name`, after a `#` header line, e.g. `0<TAB>3f2a…<TAB>network tri-w16 r0`.

use super::plan::ArrayPlan;
use anyhow::{Context, bail};
use std::path::Path;

const HEADER: &str = "# fibernet slurm manifest: element\tkey\tname\n";

/// The manifest text of `plan`.
pub fn manifest_text(plan: &ArrayPlan) -> String {
    let mut out = String::from(HEADER);
    for (i, element) in plan.elements.iter().enumerate() {
        for t in element {
            out.push_str(&format!("{i}\t{}\t{}\n", t.key, t.name));
        }
    }
    out
}

/// The keys that array element `index` of the manifest at `path` runs, in order — what
/// `fibernet run-task --manifest FILE --index I` needs. Errors if the element has no tasks.
pub fn element_keys(path: &Path, index: usize) -> anyhow::Result<Vec<String>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading manifest {}", path.display()))?;
    let mut keys = Vec::new();
    for (n, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#'))
    {
        let mut cols = line.splitn(3, '\t');
        let (Some(element), Some(key)) = (cols.next(), cols.next()) else {
            bail!(
                "manifest {} line {}: expected element<TAB>key<TAB>name",
                path.display(),
                n + 1
            );
        };
        let element: usize = element.parse().with_context(|| {
            format!(
                "manifest {} line {}: element {element:?}",
                path.display(),
                n + 1
            )
        })?;
        if element == index {
            keys.push(key.to_string());
        }
    }
    if keys.is_empty() {
        bail!("manifest {} has no element {index}", path.display());
    }
    Ok(keys)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::slurm::plan::PlannedTask;

    #[test]
    fn manifest_round_trips_every_element() {
        let t = |k: &str| PlannedTask {
            key: k.into(),
            name: format!("name of {k}"),
            est_seconds: 1.0,
        };
        let plan = ArrayPlan {
            elements: vec![vec![t("a"), t("b")], vec![t("c")]],
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("manifest.tsv");
        std::fs::write(&path, manifest_text(&plan)).unwrap();
        assert_eq!(element_keys(&path, 0).unwrap(), ["a", "b"]);
        assert_eq!(element_keys(&path, 1).unwrap(), ["c"]);
        let e = element_keys(&path, 2).unwrap_err().to_string();
        assert!(e.contains("no element 2"), "{e}");
    }

    #[test]
    fn malformed_manifest_lines_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.tsv");
        std::fs::write(&path, "x\tkey\tname\n").unwrap();
        assert!(element_keys(&path, 0).is_err());
        std::fs::write(&path, "0\n").unwrap();
        assert!(
            element_keys(&path, 0)
                .unwrap_err()
                .to_string()
                .contains("line 1")
        );
    }
}
