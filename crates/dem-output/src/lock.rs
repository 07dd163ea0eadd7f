//! A run's claim on its output folder: a lock file created exclusively and holding the process id. The
//! whole folder's lock is `DIR/.dem.lock`; a part of a run that shares its folder with the other parts (a
//! shard of a sweep) holds `DIR/.dem.PART.lock` instead, so the parts run side by side but each only once.

use crate::error::{OutputError, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A run's claim on its output folder: `DIR/.dem.lock` (or a part's `DIR/.dem.PART.lock`), created
/// exclusively and holding the process id, removed when the run ends (dropped). A second run into the same
/// folder (or part) is refused while the first is alive; a lock left by a killed run (its process gone) is
/// taken over.
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
}

impl OutputLock {
    /// Locks `folder` (creating it), or its `part`, for this process.
    pub fn acquire(folder: &Path, part: Option<&str>) -> Result<Self> {
        fs::create_dir_all(folder).map_err(OutputError::io("create", folder))?;
        let path = folder.join(lock_name(part));
        for _ in 0..2 {
            match fs::OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut file) => {
                    write!(file, "{}", std::process::id()).map_err(OutputError::io("write", &path))?;
                    return Ok(Self { path });
                }
                Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = fs::read_to_string(&path).unwrap_or_default();
                    let alive = holder.trim().parse::<u32>().is_ok_and(|pid| pid == std::process::id() || running(pid));
                    if alive {
                        return Err(OutputError::Refused(format!(
                            "{}{} is being written by another run (process {}); choose another --out, or wait for it",
                            folder.display(),
                            part.map(|p| format!(" ({p})")).unwrap_or_default(),
                            holder.trim()
                        )));
                    }
                    // The run that held it is gone (killed): take it over.
                    let _ = fs::remove_file(&path);
                }
                Err(error) => return Err(OutputError::io("create", &path)(error)),
            }
        }
        Err(OutputError::Refused(format!("cannot lock {}: another run keeps taking it", folder.display())))
    }
}

/// The lock file's name: `.dem.lock`, or a part's `.dem.PART.lock`.
fn lock_name(part: Option<&str>) -> String {
    part.map_or_else(|| ".dem.lock".to_string(), |part| format!(".dem.{part}.lock"))
}

/// Whether a name in an output folder is a lock file.
pub fn is_lock(name: &str) -> bool {
    name.starts_with(".dem.") && name.ends_with(".lock")
}

/// Whether process `pid` runs (Linux: it has a `/proc` entry that is not a zombie's). Elsewhere a lock
/// file is taken to be held while it exists.
pub fn running(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    match fs::read_to_string(format!("/proc/{pid}/stat")) {
        // `pid (name) state ...`: the state follows the last parenthesis.
        Ok(stat) => stat.rsplit(')').next().and_then(|rest| rest.split_whitespace().next()).is_some_and(|s| s != "Z"),
        Err(_) => false,
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_locked_folder_is_refused_until_its_run_ends_and_a_dead_run_lock_is_taken_over() {
        let folder = std::env::temp_dir().join(format!("dem-lock-test-{}", std::process::id()));
        let _ = fs::remove_dir_all(&folder);
        fs::create_dir_all(&folder).unwrap();
        // A lock held by a live process other than this one (process 1 is always alive) is refused.
        fs::write(folder.join(".dem.lock"), "1").unwrap();
        let error = OutputLock::acquire(&folder, None).unwrap_err().to_string();
        assert!(error.contains("being written by another run (process 1)"), "{error}");
        // A part's lock is its own: the whole folder's lock does not hold it, nor another part's.
        let part = OutputLock::acquire(&folder, Some("shard-1-of-2")).unwrap();
        assert!(folder.join(".dem.shard-1-of-2.lock").exists() && is_lock(".dem.shard-1-of-2.lock"));
        let error = OutputLock::acquire(&folder, Some("shard-1-of-2")).unwrap_err().to_string();
        assert!(error.contains("(shard-1-of-2) is being written by another run"), "{error}");
        drop(OutputLock::acquire(&folder, Some("shard-2-of-2")).unwrap());
        drop(part);
        // A lock whose process is gone is taken over, and released when dropped.
        fs::write(folder.join(".dem.lock"), "4294967295").unwrap();
        let lock = OutputLock::acquire(&folder, None).unwrap();
        assert_eq!(fs::read_to_string(folder.join(".dem.lock")).unwrap(), std::process::id().to_string());
        drop(lock);
        assert!(!folder.join(".dem.lock").exists());
        fs::remove_dir_all(&folder).unwrap();
    }
}
