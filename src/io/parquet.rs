//! Parquet tables with file-level key-value metadata, written atomically.
//!
//! A write goes to a temporary file in the destination directory, is flushed to disk and
//! then renamed over the destination, so a reader (or a later run) never sees a
//! half-written file.

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::Path;

use anyhow::{Context, Result};
use polars::prelude::{
    DataFrame, FileMetadataRef, KeyValueMetadata, ParquetReader, ParquetWriter, SerReader,
};

/// File-level key-value metadata, sorted by key so that files are byte-reproducible.
pub type Metadata = BTreeMap<String, String>;

/// Write `df` with `meta` to `path` atomically (temp file + fsync + rename).
pub fn write_atomic(path: &Path, df: &mut DataFrame, meta: &Metadata) -> Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    fs::create_dir_all(dir).with_context(|| format!("creating directory {}", dir.display()))?;
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("table");
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| -> Result<()> {
        let file = File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        let mut w = BufWriter::new(file);
        let kv = meta.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        ParquetWriter::new(&mut w)
            .set_parallel(false)
            .with_key_value_metadata(Some(KeyValueMetadata::from_static(kv)))
            .finish(df)
            .with_context(|| format!("writing Parquet {}", tmp.display()))?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        fs::rename(&tmp, path).with_context(|| format!("renaming into {}", path.display()))?;
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Read a table and its key-value metadata.
pub fn read(path: &Path) -> Result<(DataFrame, Metadata)> {
    let file = File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let mut reader = ParquetReader::new(file);
    let meta = metadata_of(
        reader
            .get_metadata()
            .with_context(|| format!("reading {}", path.display()))?,
    );
    let df = reader
        .finish()
        .with_context(|| format!("reading {}", path.display()))?;
    Ok((df, meta))
}

/// Read only the key-value metadata of a table.
pub fn read_metadata(path: &Path) -> Result<Metadata> {
    let file = File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let mut reader = ParquetReader::new(file);
    Ok(metadata_of(
        reader
            .get_metadata()
            .with_context(|| format!("reading {}", path.display()))?,
    ))
}

fn metadata_of(m: &FileMetadataRef) -> Metadata {
    m.key_value_metadata()
        .iter()
        .flatten()
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::df;

    #[test]
    fn round_trip_keeps_data_and_metadata() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        let mut df = df!("a" => [1i64, 2, 3], "b" => [0.5f64, 1.5, 2.5]).unwrap();
        let meta = Metadata::from([("fibernet.key".to_string(), "abc".to_string())]);
        write_atomic(&path, &mut df, &meta).unwrap();
        let (back, m) = read(&path).unwrap();
        assert!(back.equals(&df));
        assert_eq!(m.get("fibernet.key").map(String::as_str), Some("abc"));
        let leftovers: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "no temporary file may remain");
    }

    #[test]
    fn same_input_gives_identical_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let (p1, p2) = (dir.path().join("1.parquet"), dir.path().join("2.parquet"));
        let meta = Metadata::from([("k".to_string(), "v".to_string())]);
        for p in [&p1, &p2] {
            let mut df = df!("x" => [1.0f64, 2.0]).unwrap();
            write_atomic(p, &mut df, &meta).unwrap();
        }
        assert_eq!(fs::read(&p1).unwrap(), fs::read(&p2).unwrap());
    }
}
