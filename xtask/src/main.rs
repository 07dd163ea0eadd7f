//! `cargo xtask <task>`: project chores that chain several commands.
//!
//! - `figures`: runs the Fig. 2–3 and Fig. 5 sweeps, the kinetic-theory validation, the stability map, the
//!   speed–accuracy sweeps, the settling box and the rotating drum in release mode and copies their CSV and
//!   charts (and the two scenes' pictures) to `figures/`;
//! - `bench`: runs the criterion benches and `dem bench`;
//! - `ci`: runs `.ci/run` (format, lint, tests);
//! - `slurm-check`: runs a small sweep as a 2-task job array and a shear flow as one job of 2 MPI ranks on a
//!   real one-node SLURM (installed here) and compares their results with the unsharded, one-rank runs'.

mod slurm_check;

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

const TASKS: [(&str, &str); 4] = [
    (
        "figures",
        "run the Fig. 2-3 and Fig. 5 sweeps, the validation, the stability map, the speed-accuracy sweeps, the settling box and the drum; copy CSV and charts to figures/",
    ),
    ("bench", "criterion benches, then `dem bench` (sphere-steps per second)"),
    ("ci", "format check, clippy with warnings as errors, and the test suite (.ci/run)"),
    ("slurm-check", "install SLURM (apt-get, root), start a one-node cluster, submit a sweep and an MPI run, compare"),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask sits in the workspace").to_path_buf()
}

fn run(program: &str, args: &[&str]) -> Result<()> {
    eprintln!("$ {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .current_dir(root())
        .status()
        .with_context(|| format!("cannot run {program}"))?;
    if !status.success() {
        bail!("{program} {} failed with {status}", args.join(" "));
    }
    Ok(())
}

fn figures() -> Result<()> {
    // Each study's folder, its command, and the files copied under another name (a sweep's `results.csv`,
    // and Fig. 2's energy histories: cases 006 and 045 of the Fig. 3 sweep, E_b = 1e8 Pa with beta_b 0 and
    // 0.676); every other CSV and SVG at the folder's top keeps its name, except for the general scenes (the
    // settling box and the drum), whose files have generic names: only the renamed ones are copied.
    type Study<'a> = (&'a str, &'a [&'a str], &'a [(&'a str, &'a str)]);
    let studies: [Study; 8] = [
        (
            "out/fig3",
            &["sweep", "configs/fig3_cor_sweep.ron"],
            &[
                ("results.csv", "cor_sweep.csv"),
                ("cases/006/energy.csv", "energy_beta_b_0.csv"),
                ("cases/006/energy.svg", "fig2_energy_beta_b_0.svg"),
                ("cases/045/energy.csv", "energy_beta_b_0.676.csv"),
                ("cases/045/energy.svg", "fig2_energy_beta_b_0.676.svg"),
            ],
        ),
        ("out/fig5", &["sweep", "configs/fig5_shear_sweep.ron"], &[("results.csv", "shear_sweep.csv")]),
        ("out/lun", &["sweep", "configs/lun_validation.ron"], &[("results.csv", "lun_validation.csv")]),
        ("out/stability", &["stability"], &[]),
        ("out/accuracy_cor", &["sweep", "configs/accuracy_cor.ron"], &[("results.csv", "accuracy_cor.csv")]),
        ("out/accuracy_shear", &["sweep", "configs/accuracy_shear.ron"], &[("results.csv", "accuracy_shear.csv")]),
        ("out/settle", &["run", "configs/settle_box.ron", "--snapshot-every", "0"], &[("scene.svg", "settle_box.svg")]),
        (
            "out/drum",
            &["run", "configs/rotating_drum.ron", "--snapshot-every", "0"],
            &[
                ("scene.svg", "rotating_drum.svg"),
                ("measurements.svg", "rotating_drum_angle.svg"),
                ("measurements.csv", "rotating_drum_angle.csv"),
            ],
        ),
    ];
    let target = root().join("figures");
    std::fs::create_dir_all(&target)?;
    for (out, command, renamed) in studies {
        // A scratch folder of this task's own (it may predate manifests): cleared so every figure is re-measured.
        let _ = std::fs::remove_dir_all(root().join(out));
        let mut args = vec!["run", "--release", "--quiet", "-p", "dem-cli", "--"];
        args.extend_from_slice(command);
        // Always measured afresh: `--force` replaces the results (and a sweep's kept cases) of the last time.
        args.extend_from_slice(&["--out", out, "--force"]);
        run("cargo", &args)?;
        for entry in std::fs::read_dir(root().join(out))? {
            let path = entry?.path();
            let name = path.file_name().expect("a file").to_string_lossy().to_string();
            let kept = renamed.iter().any(|(from, _)| *from == name);
            let general = command[0] == "run";
            if !kept && !general && path.extension().is_some_and(|e| e == "svg" || e == "csv") {
                std::fs::copy(&path, target.join(name))?;
            }
        }
        for (from, to) in renamed {
            std::fs::copy(root().join(out).join(from), target.join(to))
                .with_context(|| format!("cannot copy {out}/{from} to figures/{to}"))?;
        }
    }
    eprintln!("figures written to {}", target.display());
    Ok(())
}

fn main() -> Result<()> {
    match std::env::args().nth(1).as_deref() {
        Some("figures") => figures(),
        Some("bench") => {
            run("cargo", &["bench", "--workspace", "--", "--warm-up-time", "1", "--measurement-time", "3"])?;
            run("cargo", &["run", "--release", "--quiet", "-p", "dem-cli", "--", "bench"])
        }
        Some("ci") => run("bash", &[".ci/run"]),
        Some("slurm-check") => slurm_check::slurm_check(&root()),
        other => {
            if let Some(task) = other {
                eprintln!("unknown task `{task}`\n");
            }
            eprintln!("usage: cargo xtask <task>\n\ntasks:");
            for (name, what) in TASKS {
                eprintln!("  {name:<10} {what}");
            }
            if other.is_some() { bail!("unknown task") } else { Ok(()) }
        }
    }
}
