//! A shear flow's snapshots as ParaView opens them: `.vtp` files listed with their simulation times in
//! `snapshots/shear.pvd` (one time series), or the legacy `.vtk` with `--snapshot-format vtk`; a resume keeps
//! the format its run was started with.

use std::path::Path;
use std::process::{Command, Output};

use crate::common::scratch;

fn dem(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dem")).args(args).output().unwrap()
}

fn tiny_shear() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tiny_shear.ron").display().to_string()
}

/// `(time, file)` of every `<DataSet …/>` of a collection.
fn data_sets(pvd: &str) -> Vec<(f64, String)> {
    let attribute = |line: &str, name: &str| {
        let start = line.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        line[start..start + line[start..].find('"').unwrap()].to_string()
    };
    pvd.lines()
        .filter(|l| l.trim_start().starts_with("<DataSet "))
        .map(|l| (attribute(l, "timestep").parse().unwrap(), attribute(l, "file")))
        .collect()
}

#[test]
fn a_shear_flow_writes_one_time_series_of_vtp_snapshots_with_their_times() {
    let root = scratch("series");
    let out = root.join("run");
    let output = dem(&["run", &tiny_shear(), "--snapshot-every", "2", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let pvd = std::fs::read_to_string(out.join("snapshots/shear.pvd")).unwrap();
    assert!(pvd.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\""), "{pvd}");
    let sets = data_sets(&pvd);
    let mut files: Vec<String> = std::fs::read_dir(out.join("snapshots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".vtp"))
        .collect();
    files.sort();
    assert!(files.len() >= 3, "{files:?}");
    assert_eq!(sets.iter().map(|(_, f)| f.clone()).collect::<Vec<_>>(), files);
    assert!(sets.windows(2).all(|w| w[1].0 > w[0].0), "times not increasing: {sets:?}");
    for (time, file) in &sets {
        let bytes = std::fs::read(out.join("snapshots").join(file)).unwrap();
        let header = String::from_utf8_lossy(&bytes[..bytes.len().min(400)]).into_owned();
        assert!(header.contains("<VTKFile type=\"PolyData\""), "{file}: {header}");
        // The time of the collection is the time of the snapshot itself (its `TimeValue`, the first array).
        let at = bytes.windows(13).position(|w| w == b"<AppendedData").unwrap();
        let data = at + bytes[at..].iter().position(|&b| b == b'_').unwrap() + 1;
        assert_eq!(u64::from_le_bytes(bytes[data..data + 8].try_into().unwrap()), 8);
        assert_eq!(f64::from_le_bytes(bytes[data + 8..data + 16].try_into().unwrap()), *time, "{file}");
    }
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn the_legacy_format_is_kept_behind_an_option_and_kept_by_a_resume() {
    let root = scratch("legacy");
    let out = root.join("run");
    let args = ["run", &tiny_shear(), "--snapshot-every", "2", "--snapshot-format", "vtk", "--checkpoint-every", "2"];
    let output = dem(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let snapshots = out.join("snapshots");
    assert!(snapshots.join("shear_00000.vtk").exists() && !snapshots.join("shear.pvd").exists());
    let text = std::fs::read_to_string(snapshots.join("shear_00000.vtk")).unwrap();
    assert!(text.starts_with("# vtk DataFile Version 3.0\n") && text.contains("\nASCII\n"), "{text}");
    let checkpoint = out.join("checkpoint.ron");
    let refused = dem(&["run", "--resume", checkpoint.to_str().unwrap(), "--snapshot-format", "vtp"]);
    assert!(!refused.status.success());
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(message.contains("was started with `--snapshot-format vtk`, not vtp"), "{message}");
    let unknown = dem(&["run", &tiny_shear(), "--snapshot-format", "png", "--out", root.join("x").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("`png` is not a snapshot format"));
    std::fs::remove_dir_all(&root).unwrap();
}
