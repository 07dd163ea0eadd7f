//! The cases of a sweep, run in parallel and each kept on disk the moment it finishes
//! (`OUT/cases/NNN.ron`, atomically): an interrupted sweep (SIGINT, kill, a crash elsewhere) loses no
//! finished case, a sweep run again into its folder skips them, and one failing case is reported with its
//! label and error while the others go on. A shard runs some of the cases, under their indices in the whole
//! list, so shards may share a folder and their cases be merged.

use crate::error::{BatchError, Result};
use dem_output::{OutputError, message, write_atomically};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A finished case, as kept in `OUT/cases/NNN.ron`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseRecord<T> {
    /// What the case is (its axis values).
    pub label: String,
    /// Wall time it took, s.
    pub wall_seconds: f64,
    /// Its result.
    pub result: T,
}

/// The outcome of every case, in case order: its result and wall time, or its error.
pub struct Outcomes<T> {
    /// Per case.
    pub cases: Vec<(String, Result<(T, f64)>)>,
}

impl<T> Outcomes<T> {
    /// The finished cases, with their labels.
    pub fn finished(&self) -> impl Iterator<Item = (&str, &T, f64)> {
        self.cases.iter().filter_map(|(label, r)| r.as_ref().ok().map(|(t, wall)| (label.as_str(), t, *wall)))
    }

    /// `Err` naming every failed case (after the results of the others have been written).
    pub fn failures(&self) -> Result<()> {
        let failed: Vec<String> = self
            .cases
            .iter()
            .filter_map(|(label, r)| r.as_ref().err().map(|e| format!("  {label}: {}", message(e))))
            .collect();
        if failed.is_empty() {
            return Ok(());
        }
        Err(BatchError::Failed { failed, cases: self.cases.len() })
    }
}

/// How a sweep's results came about, for the end of its summary.
pub enum Provenance {
    /// Run here, since `start`.
    Run(Instant),
    /// Merged from the cases kept in this many folders.
    Merged(usize),
}

impl Provenance {
    /// `cases: X of Y finished, …` and the wall time (of this run, or the cases' sum), to `digits` decimals.
    pub fn summary<T>(&self, outcomes: &Outcomes<T>, digits: usize) -> String {
        let (finished, all) = (outcomes.finished().count(), outcomes.cases.len());
        match self {
            Provenance::Run(start) => format!(
                "cases: {finished} of {all} finished, on {} threads\nwall time: {:.digits$} s\n",
                rayon::current_num_threads(),
                start.elapsed().as_secs_f64()
            ),
            Provenance::Merged(folders) => format!(
                "cases: {finished} of {all} finished, merged from {folders} folder{}\nwall time: {:.digits$} s (the cases' sum)\n",
                if *folders == 1 { "" } else { "s" },
                outcomes.finished().map(|(_, _, wall)| wall).sum::<f64>()
            ),
        }
    }
}

/// The file that keeps case `k` (0-based, in the whole list) under `out`.
pub fn case_path(out: &Path, k: usize) -> PathBuf {
    out.join("cases").join(format!("{k:03}.ron"))
}

/// Case `k` as kept under `out`: `None` if it is not there, an error if its file is damaged.
pub fn read_case<T: DeserializeOwned>(out: &Path, k: usize) -> Result<Option<CaseRecord<T>>> {
    let path = case_path(out, k);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(OutputError::io("read", &path)(e).into()),
    };
    let record =
        ron::from_str(&text).map_err(|source| BatchError::Damaged { path: path.clone(), source: Box::new(source) })?;
    Ok(Some(record))
}

/// Runs the cases `selected` (indices into `cases`, each a label and an input) with `run`, side by side
/// (or `one_at_a_time`), keeping each finished case in `out/cases/`; a case already kept there under the
/// same label is read back instead of run again. The outcomes are in the order of `selected`. `run` may
/// report a long case's progress through its second argument (shown beside the bar over cases).
pub fn run_cases<I: Sync, T: Serialize + DeserializeOwned + Send>(
    out: &Path,
    cases: &[(String, I)],
    selected: &[usize],
    one_at_a_time: bool,
    run: impl Fn(&I, &(dyn Fn(String) + Sync)) -> Result<T> + Sync,
) -> Outcomes<T> {
    let kept = |k: usize, label: &str| -> Option<(T, f64)> {
        let record = read_case::<T>(out, k).ok()??;
        (record.label == label).then_some((record.result, record.wall_seconds))
    };
    let progress = ProgressBar::new(selected.len() as u64);
    progress.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases, ETA {eta}  {msg}").expect("a valid template"),
    );
    let plain_log = progress.is_hidden();
    let one = |&k: &usize| {
        let (label, input) = &cases[k];
        if let Some(done) = kept(k, label) {
            progress.inc(1);
            if plain_log {
                eprintln!("case {}/{} kept from an earlier run: {label}", k + 1, cases.len());
            }
            return (label.clone(), Ok(done));
        }
        let start = Instant::now();
        let report = |message: String| progress.set_message(message);
        let outcome = run(input, &report).and_then(|result| {
            let wall_seconds = start.elapsed().as_secs_f64();
            let record = CaseRecord { label: label.clone(), wall_seconds, result };
            let text = ron::ser::to_string(&record).map_err(BatchError::Encode)?;
            write_atomically(&case_path(out, k), |o| o.write_all(text.as_bytes()))?;
            Ok((record.result, wall_seconds))
        });
        progress.inc(1);
        if plain_log {
            match &outcome {
                Ok((_, wall)) => eprintln!("case {}/{} done in {wall:.1} s: {label}", k + 1, cases.len()),
                Err(e) => eprintln!("case {}/{} FAILED: {label}: {}", k + 1, cases.len(), message(e)),
            }
        }
        (label.clone(), outcome)
    };
    let outcomes =
        if one_at_a_time { selected.iter().map(one).collect() } else { selected.par_iter().map(one).collect() };
    progress.finish_and_clear();
    Outcomes { cases: outcomes }
}
