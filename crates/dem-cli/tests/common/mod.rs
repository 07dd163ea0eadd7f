//! What the CLI's test files share: a fresh scratch folder per test.

use std::path::PathBuf;

/// An empty folder `dem-TESTFILE-PID-name` under the temporary directory (removed first if left over).
pub fn scratch(name: &str) -> PathBuf {
    let folder = std::env::temp_dir().join(format!("dem-{}-{}-{name}", env!("CARGO_CRATE_NAME"), std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).unwrap();
    folder
}
