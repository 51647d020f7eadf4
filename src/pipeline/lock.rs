//! The run lock `results/.lock`: one `fibernet run` at a time writes through it. Single
//! tasks (`run-task`, Slurm array elements) do not take it: their writes are self-contained.

use std::fs::{self, File, TryLockError};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// Held while a run writes; released on drop (or by the OS when the process dies).
pub struct RunLock {
    _file: File,
}

/// Path of the lock file below `results`.
pub fn lock_path(results: &Path) -> PathBuf {
    results.join(".lock")
}

/// Take the lock. If another process holds it: wait (printing one line saying so) when
/// `wait`, otherwise fail with a message naming the lock file.
pub fn acquire(results: &Path, wait: bool) -> Result<RunLock> {
    fs::create_dir_all(results).with_context(|| format!("creating {}", results.display()))?;
    let path = lock_path(results);
    let file = File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .with_context(|| format!("opening {}", path.display()))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(TryLockError::WouldBlock) if wait => {
            eprintln!("waiting: another fibernet run holds {}", path.display());
            file.lock()
                .with_context(|| format!("locking {}", path.display()))?;
        }
        Err(TryLockError::WouldBlock) => {
            bail!(
                "another fibernet run holds {}; not waiting (--no-wait)",
                path.display()
            )
        }
        Err(TryLockError::Error(e)) => {
            return Err(e).with_context(|| format!("locking {}", path.display()));
        }
    }
    Ok(RunLock { _file: file })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_holder_is_refused_until_first_drops() {
        let dir = tempfile::tempdir().unwrap();
        let first = acquire(dir.path(), false).unwrap();
        let err = acquire(dir.path(), false).err().expect("lock is held");
        assert!(err.to_string().contains(".lock"), "{err}");
        drop(first);
        assert!(acquire(dir.path(), false).is_ok());
    }
}
