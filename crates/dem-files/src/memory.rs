//! The memory a run may use, which its plan is checked against.

/// Memory this process may use, bytes: `MemAvailable` of `/proc/meminfo` (Linux), else unlimited.
pub fn memory_limit() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|info| {
            let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
            let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(kib * 1024.0)
        })
        .unwrap_or(f64::INFINITY)
}
