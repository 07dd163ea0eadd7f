//! `dem sweep SWEEP.ron --slurm --out DIR`: a SLURM job array that runs the sweep's shards, one per task,
//! into `DIR`, and a merge job that writes the results into `DIR` once every task has succeeded.
//! `DIR/sweep.sbatch` and `DIR/merge.sbatch` are written (and printed); `--submit` submits them with
//! `sbatch`, the merge with `--dependency=afterok:<array job id>`. The logs go to `DIR/logs/`.

use crate::error::{BatchError, Result};
use crate::shard::{Part, Shard};
use dem_files::{FilePlan, parse, read};
use dem_output::{OutputError, OutputFolder, Reuse, write_atomically};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The resources and options of `--slurm`.
pub struct SlurmOptions {
    /// Tasks in the array (shards).
    pub shards: usize,
    /// `--time` of each task (default: three times the largest shard's estimate, and ten minutes).
    pub time: Option<String>,
    /// `--cpus-per-task` (the threads of each shard).
    pub cpus_per_task: usize,
    /// `--mem` of each task (default: the cluster's).
    pub mem: Option<String>,
    /// `--partition` (default: the cluster's).
    pub partition: Option<String>,
    /// Submit with `sbatch`.
    pub submit: bool,
}

/// Writes (and with `submit`, submits) the job scripts of the sweep in `path` into `out`.
pub fn slurm(path: &Path, out: &Path, options: &SlurmOptions) -> Result<()> {
    let (text, origin) = read(path)?;
    let file = parse(&text, &origin)?;
    if !file.is_sweep() {
        return Err(BatchError::Refused(format!("{origin} holds a single scene: run it with `dem run {origin}`")));
    }
    let plan = dem_files::plan(&file, &text, &origin)?;
    if options.shards == 0 {
        return Err(BatchError::Refused("--shards 0: a job array needs at least one task".to_string()));
    }
    let (time, mem, partition) = (options.time.as_deref(), options.mem.as_deref(), options.partition.as_deref());
    let limits = limits(time, mem, partition, || default_time(&plan, options.shards))?;
    let (output, folder) = job_folder(out, "sweep --slurm", &origin, &text, &["sweep.sbatch", "merge.sbatch"])?;
    let sweep = std::fs::canonicalize(path).map_err(OutputError::io("find", path))?;
    let dem = std::env::current_exe().map_err(BatchError::Executable)?;
    let n = options.shards;
    let resources = format!("#SBATCH --ntasks=1\n#SBATCH --cpus-per-task={}\n{limits}", options.cpus_per_task);
    let array = format!(
        "#!/bin/bash\n# `dem sweep {origin} --slurm`: array task K runs shard K/{n} of the sweep into {dir}.\n\
         #SBATCH --job-name=dem-sweep\n#SBATCH --array=1-{n}\n{resources}#SBATCH --output={dir}/logs/shard-%a-of-{n}.log\n\
         set -euo pipefail\nexport RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"\n\
         exec {dem} sweep {file} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" --out {dir}\n",
        dir = folder.display(),
        dem = quote(&dem),
        file = quote(&sweep),
    );
    let merge = format!(
        "#!/bin/bash\n# `dem sweep {origin} --slurm`: merges the shards' cases in {dir} into its results.\n\
         #SBATCH --job-name=dem-merge\n{resources}#SBATCH --output={dir}/logs/merge.log\n\
         set -euo pipefail\nexec {dem} sweep merge {file} {folder} --out {folder}\n",
        dir = folder.display(),
        dem = quote(&dem),
        file = quote(&sweep),
        folder = quote(&folder),
    );
    let write = |name: &str, script: &str| write_atomically(&out.join(name), |o| o.write_all(script.as_bytes()));
    write("sweep.sbatch", &array)?;
    write("merge.sbatch", &merge)?;
    let (array_path, merge_path) = (folder.join("sweep.sbatch"), folder.join("merge.sbatch"));
    println!("# {}\n{array}\n# {}\n{merge}", array_path.display(), merge_path.display());
    if !options.submit {
        println!(
            "submit with:\n  job=$(sbatch --parsable {})\n  sbatch --dependency=afterok:${{job%%;*}} {}\n\
             (or run `dem sweep {origin} --slurm --out {} --submit`)",
            array_path.display(),
            merge_path.display(),
            out.display()
        );
        return Ok(output.complete()?);
    }
    let array_job = sbatch(&[array_path.as_os_str()])?;
    let dependency = format!("--dependency=afterok:{array_job}");
    let merge_job = sbatch(&[dependency.as_ref(), merge_path.as_os_str()])?;
    println!(
        "submitted the sweep as job array {array_job} ({n} tasks) and the merge as job {merge_job} (after every task \
         succeeds); watch them with `squeue`, the logs are in {}/logs",
        folder.display()
    );
    Ok(output.complete()?)
}

/// The `#SBATCH` lines of the limits every job script states: `--time` (`default` when not given), `--mem`
/// and `--partition` (the cluster's when not given), each value checked first (it goes into a job script).
pub(crate) fn limits(
    time: Option<&str>,
    mem: Option<&str>,
    partition: Option<&str>,
    default: impl FnOnce() -> String,
) -> Result<String> {
    let time = match time {
        Some(time) => checked("--time", time, |c| c.is_ascii_digit() || c == ':' || c == '-')?.to_string(),
        None => default(),
    };
    let mut lines = format!("#SBATCH --time={time}\n");
    if let Some(mem) = mem {
        lines += &format!("#SBATCH --mem={}\n", checked("--mem", mem, |c| c.is_ascii_alphanumeric())?);
    }
    if let Some(partition) = partition {
        let partition = checked("--partition", partition, |c| c.is_ascii_alphanumeric() || "_-.,".contains(c))?;
        lines += &format!("#SBATCH --partition={partition}\n");
    }
    Ok(lines)
}

/// Opens `out` as the SLURM part of `command` on `origin` (whose text is `text`), declaring `scripts` and
/// `logs/`, and creates `logs/`: the folder kept open, and its absolute path (the scripts name it).
pub(crate) fn job_folder(
    out: &Path,
    command: &str,
    origin: &str,
    text: &str,
    scripts: &[&str],
) -> Result<(OutputFolder, PathBuf)> {
    let output = OutputFolder::open(out, command, origin, text, Reuse::Share("slurm".into()), false)?;
    output.declare(&[scripts, &["logs"]].concat())?;
    let folder = std::fs::canonicalize(out).map_err(OutputError::io("find", out))?;
    std::fs::create_dir_all(folder.join("logs"))
        .map_err(OutputError::io("create", format!("{}/logs", out.display())))?;
    Ok((output, folder))
}

/// `value` of `option` if every character passes `allowed` (it goes into a job script).
pub(crate) fn checked<'a>(option: &str, value: &'a str, allowed: impl Fn(char) -> bool) -> Result<&'a str> {
    if value.is_empty() || !value.chars().all(allowed) {
        return Err(BatchError::Refused(format!(
            "{option} {value:?} is not a value SLURM takes (e.g. --time 02:00:00, --mem 4G, --partition short)"
        )));
    }
    Ok(value)
}

/// Three times the estimate of the costliest shard, and ten minutes.
fn default_time(plan: &FilePlan, shards: usize) -> String {
    let seconds = plan.seconds();
    let largest = (1..=shards)
        .map(|index| {
            let part = Part::of(Shard { index, count: shards }, plan);
            part.cases.iter().map(|&k| seconds[k]).sum::<f64>()
        })
        .fold(0.0, f64::max);
    let seconds = (3.0 * largest + 600.0).min(1.0e8).ceil() as u64;
    format!("{}:{:02}:{:02}", seconds / 3600, seconds / 60 % 60, seconds % 60)
}

/// `path` quoted for bash.
pub(crate) fn quote(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

/// Submits with `sbatch --parsable ARGS` and returns the job id.
pub(crate) fn sbatch(args: &[&std::ffi::OsStr]) -> Result<String> {
    let output = Command::new("sbatch").arg("--parsable").args(args).output().map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            BatchError::Sbatch(
                "cannot submit: `sbatch` is not on PATH (is SLURM installed here? run without --submit to only write the \
                 scripts)"
                    .to_string(),
            )
        } else {
            BatchError::Sbatch(format!("cannot run sbatch: {e}"))
        }
    })?;
    if !output.status.success() {
        return Err(BatchError::Sbatch(format!(
            "sbatch failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        )));
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    let id = stdout.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(BatchError::Sbatch(format!("sbatch printed no job id: {:?}", stdout.trim())));
    }
    Ok(id)
}
