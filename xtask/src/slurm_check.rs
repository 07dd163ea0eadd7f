//! `cargo xtask slurm-check`: `dem sweep --slurm --submit` and `dem run --slurm --submit` against a real
//! one-node SLURM on this machine.
//!
//! Installs Debian's `slurm-wlm`, `munge` and Open MPI (apt-get; needs root), writes a one-node `slurm.conf`
//! for localhost (the node's CPUs and memory as `slurmd -C` reports them, no accounting), starts `munged`,
//! `slurmctld` and `slurmd` in the foreground as children of this task, builds `dem` in release with MPI, runs
//! a small collision sweep unsharded, submits it as a 2-task job array plus its merge, waits for both
//! (`squeue`), and compares the merged results with the unsharded ones (the wall-time column dropped); then
//! submits the MPI check's shear flow as one job of 2 ranks, started by `srun --mpi=pmix` and by `mpirun` in
//! the allocation, and compares every file each writes with the one-rank run's, byte for byte (the wall-time
//! line of `summary.txt` aside): PASS or FAIL. The daemons it started are stopped at the end.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The sweep submitted: 9 cases of unequal cost (bond damping × bond modulus, and rigid rods), each
/// calibrating `beta_c`.
const SWEEP: &str = "Sweep((
    base: TwoRodCollision((
        rod: (spheres: 6, sphere_diameter: 1.0e-3, density: 2500.0),
        model: Flexible((youngs_modulus: 1.0e8, poisson_ratio: 0.3, damping_ratio: 0.0)),
        contact: (youngs_modulus: 1.0e8, poisson_ratio: 0.3, friction: 0.0, damping_ratio: 0.0),
        calibrate_rigid_cor: Some(0.95),
        impact_speed: 1.0,
        gap: 0.05e-3,
        separation_distance: 3.0e-3,
        max_time: 0.05,
    )),
    cases: [
        Grid([(\"model.Flexible.damping_ratio\", [0.0, 0.676]), (\"model.Flexible.youngs_modulus\", [1.0e6, 1.0e7, 1.0e8, 1.0e9])]),
        Zip([(\"model\", [Rigid])]),
    ],
    charts: [(file: \"cor\", y: \"cor\", x: \"model.Flexible.youngs_modulus\", curves: \"model.Flexible.damping_ratio\")],
))
";

/// The daemons started here, stopped (by their process ids) when dropped.
struct Daemons(Vec<(String, Child)>);

impl Drop for Daemons {
    fn drop(&mut self) {
        for (name, child) in self.0.iter_mut().rev() {
            let _ = Command::new("kill").arg(child.id().to_string()).status();
            let _ = child.wait();
            eprintln!("stopped {name} (process {})", child.id());
        }
    }
}

fn output(program: &str, args: &[&str]) -> Result<String> {
    let out = Command::new(program).args(args).output().with_context(|| format!("cannot run {program}"))?;
    if !out.status.success() {
        bail!("{program} {} failed ({}): {}", args.join(" "), out.status, String::from_utf8_lossy(&out.stderr).trim());
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn step(program: &str, args: &[&str], root: &Path) -> Result<()> {
    eprintln!("$ {program} {}", args.join(" "));
    let status =
        Command::new(program).args(args).current_dir(root).status().with_context(|| format!("cannot run {program}"))?;
    if !status.success() {
        bail!("{program} {} failed with {status}", args.join(" "));
    }
    Ok(())
}

fn start(daemons: &mut Daemons, name: &str, program: &str, args: &[&str], log: &Path) -> Result<()> {
    eprintln!("$ {program} {} (log {})", args.join(" "), log.display());
    let log_file = std::fs::File::create(log)?;
    let child = Command::new(program)
        .args(args)
        .stdout(log_file.try_clone()?)
        .stderr(log_file)
        .stdin(Stdio::null())
        .spawn()
        .with_context(|| format!("cannot start {program}"))?;
    daemons.0.push((name.to_string(), child));
    Ok(())
}

/// The one-node configuration for this machine: `node` is the `NodeName=… CPUs=… RealMemory=…` line of
/// `slurmd -C`.
fn slurm_conf(node: &str, host: &str, state: &Path) -> String {
    format!(
        "# Written by `cargo xtask slurm-check`: one node, localhost, no accounting.\n\
         ClusterName=demcheck\nSlurmctldHost={host}\nSlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\n\
         StateSaveLocation={s}/slurmctld\nSlurmdSpoolDir={s}/slurmd\nSlurmctldPidFile={s}/slurmctld.pid\n\
         SlurmdPidFile={s}/slurmd.pid\nProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
         SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\nSchedulerType=sched/backfill\n\
         AccountingStorageType=accounting_storage/none\nJobAcctGatherType=jobacct_gather/none\nMpiDefault=none\n\
         ReturnToService=2\nSlurmctldTimeout=30\nSlurmdTimeout=30\n{node} State=UNKNOWN\n\
         PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
        s = state.display()
    )
}

/// `results.csv` of `folder` without its wall-time column (the last but one).
fn results(folder: &Path) -> Result<Vec<String>> {
    let path = folder.join("results.csv");
    let text = std::fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
    Ok(text
        .lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            if cells.len() >= 2 {
                cells.remove(cells.len() - 2);
            }
            cells.join(",")
        })
        .collect())
}

pub fn slurm_check(root: &Path) -> Result<()> {
    let started = Instant::now();
    step("apt-get", &["update", "-qq"], root)?;
    let packages = ["slurm-wlm", "munge", "libopenmpi-dev", "openmpi-bin", "libclang-dev"];
    step("apt-get", &[&["install", "-y", "-qq"][..], &packages[..]].concat(), root)?;
    let work = root.join("target/slurm-check");
    let _ = std::fs::remove_dir_all(&work);
    let state = work.join("state");
    for folder in ["slurmctld", "slurmd"] {
        std::fs::create_dir_all(state.join(folder))?;
    }
    let host = output("hostname", &["-s"])?.trim().to_string();
    let node = output("slurmd", &["-C"])?.lines().next().context("`slurmd -C` printed nothing")?.to_string();
    let conf = slurm_conf(&node, &host, &state);
    std::fs::create_dir_all("/etc/slurm")?;
    std::fs::write("/etc/slurm/slurm.conf", &conf).context("cannot write /etc/slurm/slurm.conf (run as root)")?;
    eprintln!("/etc/slurm/slurm.conf:\n{conf}");
    std::fs::create_dir_all("/run/munge")?;
    let mut daemons = Daemons(Vec::new());
    start(&mut daemons, "munged", "munged", &["-F", "--force"], &work.join("munged.log"))?;
    std::thread::sleep(Duration::from_secs(1));
    start(&mut daemons, "slurmctld", "slurmctld", &["-D", "-i"], &work.join("slurmctld.log"))?;
    std::thread::sleep(Duration::from_secs(2));
    start(&mut daemons, "slurmd", "slurmd", &["-D"], &work.join("slurmd.log"))?;
    let ready = Instant::now();
    loop {
        let states = output("sinfo", &["-h", "-o", "%T"]).unwrap_or_default();
        if states.trim() == "idle" {
            eprintln!("$ sinfo\n{}", output("sinfo", &[])?);
            break;
        }
        if ready.elapsed() > Duration::from_secs(60) {
            bail!("the node is not idle after 60 s (sinfo: {:?}); see the logs in {}", states.trim(), work.display());
        }
        std::thread::sleep(Duration::from_secs(1));
    }

    step("cargo", &["build", "--release", "--quiet", "--locked", "-p", "dem-cli", "--features", "mpi"], root)?;
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let dem = target.join("release/dem");
    let dem = dem.to_str().context("a target path in UTF-8")?;
    let sweep = work.join("sweep.ron");
    std::fs::write(&sweep, SWEEP)?;
    let sweep = sweep.to_str().context("a work path in UTF-8")?;
    let (straight, cluster) = (work.join("straight"), work.join("cluster"));
    step(dem, &["sweep", sweep, "--out", straight.to_str().context("UTF-8")?], root)?;
    let cluster_dir = cluster.to_str().context("UTF-8")?;
    let args = ["sweep", sweep, "--slurm", "--out", cluster_dir, "--shards", "2", "--time", "00:10:00", "--submit"];
    eprintln!("$ dem {}", args.join(" "));
    let submitted = output(dem, &args)?;
    let line = submitted.lines().find(|l| l.starts_with("submitted")).context("dem printed no job ids")?;
    eprintln!("{line}");
    // `submitted the sweep as job array A (2 tasks) and the merge as job M (…)`: the bare numbers are A and M.
    let ids: Vec<&str> =
        line.split_whitespace().filter(|w| !w.is_empty() && w.chars().all(|c| c.is_ascii_digit())).collect();
    let (array_job, merge_job) = match ids.as_slice() {
        [array, merge] => (array.to_string(), merge.to_string()),
        _ => bail!("cannot read the job ids from {line:?}"),
    };
    let waiting = Instant::now();
    loop {
        let queue =
            output("squeue", &["-h", "-j", &format!("{array_job},{merge_job}"), "-o", "%i %T"]).unwrap_or_default();
        if queue.trim().is_empty() {
            break;
        }
        if waiting.elapsed() > Duration::from_secs(600) {
            bail!("the jobs are still queued after 10 min:\n{queue}");
        }
        std::thread::sleep(Duration::from_secs(2));
    }
    eprintln!(
        "jobs {array_job} (array) and {merge_job} (merge) left the queue after {:.0} s",
        waiting.elapsed().as_secs_f64()
    );
    for log in ["shard-1-of-2.log", "shard-2-of-2.log", "merge.log"] {
        let text = std::fs::read_to_string(cluster.join("logs").join(log)).unwrap_or_else(|e| format!("(none: {e})"));
        eprintln!(
            "--- logs/{log}:\n{}",
            text.lines().filter(|l| !l.starts_with("case ") && !l.starts_with("  ")).collect::<Vec<_>>().join("\n")
        );
    }
    let mut failures = Vec::new();
    match (results(&cluster), results(&straight)) {
        (Ok(merged), Ok(alone)) if merged == alone => {
            eprintln!("results.csv: {} rows, identical to the unsharded run but for the wall times", merged.len() - 1)
        }
        (Ok(_), Ok(_)) => failures.push("results.csv differs from the unsharded run's".to_string()),
        (Err(e), _) | (_, Err(e)) => failures.push(format!("{e:#}")),
    }
    let mut names = vec!["cor.svg".to_string()];
    names.extend((0..9).flat_map(|k| [format!("cases/{k:03}/energy.csv"), format!("cases/{k:03}/energy.svg")]));
    for name in &names {
        if std::fs::read(cluster.join(name)).ok() != std::fs::read(straight.join(name)).ok() {
            failures.push(format!("{name} differs (or is missing)"));
        }
    }
    let alone = one_rank_run(dem, &work, root)?;
    for launcher in ["srun", "mpirun"] {
        failures.extend(mpi_job(dem, launcher, &alone, &work, root)?);
    }
    drop(daemons);
    if failures.is_empty() {
        println!("slurm-check: PASS ({:.0} s in all)", started.elapsed().as_secs_f64());
        Ok(())
    } else {
        println!("slurm-check: FAIL: {}", failures.join("; "));
        bail!("the SLURM check failed; the daemons' logs are in {}", work.display())
    }
}

/// The MPI check's shear flow and the run options of its jobs.
const MPI_SCENE: &str = "tests/mpi/shear_rods.ron";
const MPI_OPTIONS: [&str; 4] = ["--checkpoint-every", "4", "--snapshot-every", "5"];

/// The MPI check's shear flow on one rank, into `work/run-alone`.
fn one_rank_run(dem: &str, work: &Path, root: &Path) -> Result<PathBuf> {
    let scene = root.join(MPI_SCENE);
    let alone = work.join("run-alone");
    let args = ["run", scene.to_str().context("UTF-8")?, "--out", alone.to_str().context("UTF-8")?];
    step(dem, &[&args[..], &MPI_OPTIONS[..]].concat(), root)?;
    Ok(alone)
}

/// The MPI check's shear flow as one SLURM job of 2 ranks started by `launcher` (`dem run --slurm --submit`):
/// the differences between its files and the one-rank run's in `alone`.
fn mpi_job(dem: &str, launcher: &str, alone: &Path, work: &Path, root: &Path) -> Result<Vec<String>> {
    let scene = root.join(MPI_SCENE);
    let scene = scene.to_str().context("a scene path in UTF-8")?;
    let job = work.join(format!("run-{launcher}"));
    let options = MPI_OPTIONS;
    let args = [
        &["run", scene, "--slurm", "--ntasks-per-node", "2", "--launcher", launcher, "--time", "00:10:00"][..],
        &["--out", job.to_str().context("UTF-8")?, "--submit"][..],
        &options[..],
    ]
    .concat();
    eprintln!("$ dem {}", args.join(" "));
    // The job inherits this environment through sbatch: Open MPI refuses root unless told.
    let submitted = Command::new(dem)
        .args(&args)
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .output()
        .context("cannot run dem")?;
    if !submitted.status.success() {
        bail!("dem run --slurm failed: {}", String::from_utf8_lossy(&submitted.stderr).trim());
    }
    let stdout = String::from_utf8_lossy(&submitted.stdout);
    let line = stdout.lines().find(|l| l.starts_with("submitted the run")).context("dem printed no job id")?;
    eprintln!("{line}");
    // `submitted the run as job J (2 ranks); …`
    let id = line.split_whitespace().nth(5).filter(|w| w.chars().all(|c| c.is_ascii_digit()));
    let id = id.with_context(|| format!("cannot read the job id from {line:?}"))?;
    let waiting = Instant::now();
    while !output("squeue", &["-h", "-j", id, "-o", "%i %T"]).unwrap_or_default().trim().is_empty() {
        if waiting.elapsed() > Duration::from_secs(600) {
            bail!("job {id} is still queued after 10 min");
        }
        std::thread::sleep(Duration::from_secs(2));
    }
    let log = std::fs::read_to_string(job.join("logs/run.log")).unwrap_or_else(|e| format!("(none: {e})"));
    eprintln!("job {id} left the queue after {:.0} s; --- logs/run.log:\n{log}", waiting.elapsed().as_secs_f64());
    let mut failures = Vec::new();
    if !log.contains("runs on 2 MPI ranks") {
        failures.push(format!("the {launcher} job's log does not say it ran on 2 ranks"));
    }
    let mut compared = 0;
    for name in files(alone, Path::new(""))? {
        if name.starts_with("manifest") || name.ends_with(".lock") {
            continue;
        }
        let read = |folder: &Path| {
            std::fs::read_to_string(folder.join(&name)).ok().map(|text| {
                if name == "summary.txt" {
                    text.lines().filter(|l| !l.contains("wall time")).collect::<Vec<_>>().join("\n")
                } else {
                    text
                }
            })
        };
        let same = if name.ends_with(".vtp") {
            std::fs::read(alone.join(&name)).ok() == std::fs::read(job.join(&name)).ok()
        } else {
            read(alone) == read(&job)
        };
        if !same {
            failures.push(format!("run-{launcher}/{name} differs from the one-rank run's (or is missing)"));
        }
        compared += 1;
    }
    if failures.is_empty() {
        eprintln!(
            "the 2-rank job ({launcher}) wrote the one-rank run's {compared} files, byte for byte (wall times aside)"
        );
    }
    Ok(failures)
}

/// The files under `folder/below`, as paths relative to `folder`, sorted.
fn files(folder: &Path, below: &Path) -> Result<Vec<String>> {
    let mut names = Vec::new();
    let dir = folder.join(below);
    for entry in std::fs::read_dir(&dir).with_context(|| format!("cannot list {}", dir.display()))? {
        let entry = entry?;
        let relative = below.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            names.extend(files(folder, &relative)?);
        } else {
            names.push(relative.to_string_lossy().into_owned());
        }
    }
    names.sort();
    Ok(names)
}
