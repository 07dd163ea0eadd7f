//! Steady-state statistics: the mean of a correlated time series and its standard error by blocking
//! (Flyvbjerg & Petersen 1989, [`crate::blocking`]) at the plateau found from the data, with the effective
//! number of independent samples `n_eff = s^2 / err^2` (`s^2` the variance of one sample): `n` for white
//! noise, `n / (2 tau_int)` for a series of integrated autocorrelation time `tau_int`.

use crate::blocking::blocking;
use serde::{Deserialize, Serialize};

/// What the error bars are: the estimator, said in every summary that shows them.
pub const ESTIMATOR: &str = "errors are 1 sigma of the mean by Flyvbjerg-Petersen blocking of every sample \
    (plateau by Jonsson's test at 99 %, extrapolated in 1/block length); n_eff = sample variance / error^2";

/// A steady-state mean, its standard error and how many independent samples it rests on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Mean over the averaging window.
    pub mean: f64,
    /// Standard error of the mean (1 sigma).
    pub error: f64,
    /// Effective number of independent samples, `s^2 / err^2` (infinite for an exact value).
    #[serde(default = "infinite")]
    pub effective_samples: f64,
    /// Whether the error has converged: the blocking found its plateau with two coarser levels after it.
    /// When not, the series is too short for its correlation time and the error is likely too small.
    #[serde(default = "yes")]
    pub converged: bool,
}

fn infinite() -> f64 {
    f64::INFINITY
}

fn yes() -> bool {
    true
}

impl Default for Estimate {
    fn default() -> Self {
        Self::exact(0.0)
    }
}

impl Estimate {
    /// A value known without statistical error (a last value, a count).
    pub fn exact(mean: f64) -> Self {
        Self { mean, error: 0.0, effective_samples: f64::INFINITY, converged: true }
    }

    /// The mean of `values` and its blocking error at the plateau ([`crate::blocking::Blocking::plateau_error`]);
    /// the blocking stops at `min_blocks` blocks. NaN for fewer than two values.
    pub fn of_series(values: &[f64], min_blocks: usize) -> Self {
        let n = values.len();
        if n < 2 {
            return Self { mean: f64::NAN, error: f64::NAN, effective_samples: 0.0, converged: false };
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let sample_variance = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n as f64 - 1.0);
        let analysis = blocking(values, min_blocks);
        let Some(last) = analysis.levels.last() else {
            // Fewer values than `min_blocks`: the plain standard error, which cannot be checked.
            let error = (sample_variance / n as f64).sqrt();
            return Self { mean, error, effective_samples: n as f64, converged: false };
        };
        let (error, converged) = analysis.plateau_error().unwrap_or((last.error, false));
        let effective_samples = if error > 0.0 { sample_variance / error.powi(2) } else { n as f64 };
        Self { mean, error, effective_samples, converged }
    }

    /// The estimate times `factor` (a change of units); `n_eff` and convergence are the same.
    pub fn scaled(self, factor: f64) -> Self {
        Self { mean: self.mean * factor, error: self.error * factor.abs(), ..self }
    }

    /// `mean ± error (n_eff N)`, with `not converged` when it is not.
    pub fn describe(&self, digits: usize) -> String {
        let flag = if self.converged { "" } else { ", NOT CONVERGED" };
        if self.effective_samples.is_finite() {
            let (m, e, n) = (self.mean, self.error, self.effective_samples);
            format!("{m:.digits$} ± {e:.digits$} (n_eff {n:.0}{flag})")
        } else {
            format!("{:.digits$}", self.mean)
        }
    }
}
