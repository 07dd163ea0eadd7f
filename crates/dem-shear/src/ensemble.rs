//! Replicas of one run (the same scene from independent seeds) combined: the ensemble mean
//! `m = (1/R) sum m_r`, its standard error `s / sqrt(R)` from the replicas' spread
//! `s^2 = sum (m_r - m)^2 / (R - 1)`, and how well each run's own error predicted that spread,
//! `chi^2 = sum (m_r - m)^2 / e_r^2` over `R - 1` degrees of freedom: near 1 when the per-run errors hold,
//! well above it when they are too small.

use crate::blocking::chi_square_quantile_99;
use crate::statistics::Estimate;
use serde::{Deserialize, Serialize};

/// An output over replicas.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ensemble {
    /// Replicas combined, `R`.
    pub replicas: usize,
    /// Their mean, `m`.
    pub mean: f64,
    /// Its standard error, `s / sqrt(R)`.
    pub error: f64,
    /// The standard deviation of one replica's mean about `m`, `s`.
    pub spread: f64,
    /// `chi^2 / (R - 1)` of the replicas about `m` against their own errors.
    pub chi_square_per_dof: f64,
}

impl Ensemble {
    /// The ensemble of `replicas` (at least two for an error; one gives its own estimate back, with
    /// `chi^2/dof` NaN).
    pub fn of(replicas: &[Estimate]) -> Self {
        let r = replicas.len();
        let mean = replicas.iter().map(|e| e.mean).sum::<f64>() / r as f64;
        if r < 2 {
            let error = replicas.first().map_or(f64::NAN, |e| e.error);
            return Self { replicas: r, mean, error, spread: f64::NAN, chi_square_per_dof: f64::NAN };
        }
        let dof = r as f64 - 1.0;
        let spread = (replicas.iter().map(|e| (e.mean - mean).powi(2)).sum::<f64>() / dof).sqrt();
        let chi_square = replicas.iter().map(|e| ((e.mean - mean) / e.error).powi(2)).sum::<f64>();
        Self { replicas: r, mean, error: spread / (r as f64).sqrt(), spread, chi_square_per_dof: chi_square / dof }
    }

    /// The replicas scatter more than their own errors allow: `chi^2` above its 99 % quantile for `R - 1`
    /// degrees of freedom (one run's error bar is then too small to trust).
    pub fn errors_too_small(&self) -> bool {
        self.replicas >= 2
            && self.chi_square_per_dof * (self.replicas - 1) as f64 > chi_square_quantile_99(self.replicas - 1)
    }

    /// The ensemble as an estimate: its mean and standard error, `R` independent samples.
    pub fn estimate(&self) -> Estimate {
        Estimate { mean: self.mean, error: self.error, effective_samples: self.replicas as f64, converged: true }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn estimate(mean: f64, error: f64) -> Estimate {
        Estimate { mean, error, effective_samples: 10.0, converged: true }
    }

    #[test]
    fn three_replicas_give_their_mean_spread_and_chi_square() {
        let e = Ensemble::of(&[estimate(1.0, 0.5), estimate(2.0, 0.5), estimate(3.0, 0.5)]);
        // Mean 2, s^2 = (1 + 0 + 1)/2 = 1, error 1/sqrt(3), chi^2 = (4 + 0 + 4)/2 = 8 over 2 dof.
        assert_eq!((e.mean, e.spread, e.chi_square_per_dof), (2.0, 1.0, 4.0));
        assert!((e.error - 1.0 / 3f64.sqrt()).abs() < 1e-15);
        // 8 against the 99 % point of chi-square(2), 9.21: not yet too small; errors of 0.4 give 12.5.
        assert!(!e.errors_too_small());
        assert!(Ensemble::of(&[estimate(1.0, 0.4), estimate(2.0, 0.4), estimate(3.0, 0.4)]).errors_too_small());
    }
}
