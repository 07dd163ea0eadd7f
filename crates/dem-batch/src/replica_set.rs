//! What every run of replicas shares, whatever the scene: the replicas run in parallel, each into
//! `OUT/replicas/NN/`; the table `OUT/replicas.csv` (a row per replica: its seed, then per output its mean,
//! error and `n_eff`); and the ensemble part of `summary.txt`: per output `mean ± s / sqrt(R)`, the spread `s`
//! and, where the replicas have error bars, `chi^2/dof` of their scatter against them, with a warning above
//! its 99 % point ([`dem_shear::Ensemble`]).

use crate::error::Result;
use dem_output::write_atomically;
use dem_shear::{Ensemble, Estimate};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The folder of replica `r`'s own outputs.
pub fn replica_folder(out: &Path, r: usize) -> PathBuf {
    out.join("replicas").join(format!("{r:02}"))
}

/// Runs `run(r, folder)` for the replicas `0..count` in parallel, each folder created first; `run` returns
/// the replica's seed and result. `report` hears of each replica that finishes. In replica order.
pub(crate) fn run_each<T: Send>(
    count: usize,
    out: &Path,
    report: &(dyn Fn(String) + Sync),
    run: impl Fn(usize, &Path) -> Result<(u64, T)> + Sync,
) -> Result<Vec<(u64, T)>> {
    (0..count)
        .into_par_iter()
        .map(|r| {
            let folder = replica_folder(out, r);
            std::fs::create_dir_all(&folder).map_err(dem_output::OutputError::io("create", &folder))?;
            let began = Instant::now();
            let (seed, result) = run(r, &folder)?;
            report(format!("replica {r:02} (seed {seed}) finished in {:.1} s", began.elapsed().as_secs_f64()));
            Ok((seed, result))
        })
        .collect()
}

/// Writes `OUT/replicas.csv`: per replica its seed and, per output of `columns`, the estimate's mean, error
/// and effective sample count (`rows[r].1[k]` is output `k` of replica `r`).
pub(crate) fn write_table(out: &Path, columns: &[String], rows: &[(u64, Vec<Estimate>)]) -> Result<()> {
    // Written by hand: a seed is a 64-bit integer, which a float column would round.
    let mut csv = String::from("replica,seed");
    for column in columns {
        csv += &format!(",{column},{column}_error,{column}_n_eff");
    }
    csv.push('\n');
    for (r, (seed, estimates)) in rows.iter().enumerate() {
        csv += &format!("{r},{seed}");
        for e in estimates {
            csv += &format!(",{:e},{:e},{:e}", e.mean, e.error, e.effective_samples);
        }
        csv.push('\n');
    }
    Ok(write_atomically(&out.join("replicas.csv"), |o| o.write_all(csv.as_bytes()))?)
}

/// The summary's first line: how the replicas were seeded and where each one's files are.
pub(crate) fn summary_head(count: usize) -> String {
    format!(
        "replicas: {count} runs of the scene from independent seeds (replica 0: the scene's seed; replica r: the \
         r-th SplitMix64 output from it), each in replicas/NN/\n"
    )
}

/// `chi^2/dof` with the band a correct error bar gives it, `1 ± sqrt(2 / dof)`.
fn chi_square_text(e: &Ensemble) -> String {
    let dof = e.replicas as f64 - 1.0;
    format!("chi2/dof {:.2} (1 ± {:.2} expected)", e.chi_square_per_dof, (2.0 / dof).sqrt())
}

/// One output's ensemble as the summary states it: its label, the ensemble, and whether the replicas have
/// error bars for `chi^2` to compare their scatter with.
pub(crate) struct EnsembleLine<'a> {
    pub label: &'a str,
    pub ensemble: &'a Ensemble,
    pub has_error_bars: bool,
}

/// The ensemble part of the summary (`which`: the outputs' kind, e.g. "for block averages"), its warnings,
/// the estimator's description and the wall time.
pub(crate) fn summary_ensembles(count: usize, which: &str, lines: &[EnsembleLine], wall: f64) -> String {
    let mut text = format!(
        "ensemble of {count} (mean ± its standard error; spread: one replica's standard deviation; chi2/dof: the \
         replicas' scatter against their own error bars{which}):\n"
    );
    for line in lines {
        let e = line.ensemble;
        let chi = if line.has_error_bars { format!(", {}", chi_square_text(e)) } else { String::new() };
        text += &format!("  {} = {:.4} ± {:.4}, spread {:.4}{chi}\n", line.label, e.mean, e.error, e.spread);
    }
    for line in lines.iter().filter(|line| line.has_error_bars && line.ensemble.errors_too_small()) {
        let label = line.label;
        text += &format!(
            "warning: the replicas of {label} scatter more than their own error bars allow ({}, above the 99 % \
             point of chi-square): one run's error bar of {label} cannot be trusted; quote the ensemble's\n",
            chi_square_text(line.ensemble)
        );
    }
    text += &format!("{}\n", dem_shear::statistics::ESTIMATOR);
    text += &format!("wall time: {wall:.1} s\n");
    text
}
