//! What the batch tests share: scratch folders and reading a CSV column.

/// A fresh scratch folder `dem-batch-{test}-{pid}-{name}` in the system's temporary directory.
pub fn folder(test: &str, name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("dem-batch-{test}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The column `name` of `csv`, one string per row.
pub fn column(csv: &str, name: &str) -> Vec<String> {
    let mut lines = csv.lines();
    let k = lines.next().unwrap().split(',').position(|h| h == name).unwrap_or_else(|| panic!("{name} in {csv}"));
    lines.map(|l| l.split(',').nth(k).unwrap().to_string()).collect()
}
