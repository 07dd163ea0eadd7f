//! Is the averaging window steady? The means of its first and second halves, each with its own blocking
//! error, differ by `z = |m_2 - m_1| / sqrt(e_1^2 + e_2^2)` standard deviations; a steady series gives
//! `|z| > 2` in 4.6 % of windows, a start-up still decaying in the first half gives it far more often.
//! And the start that maximises the effective sample count (Chodera, JCTC 12, 1799 (2016)): cutting a
//! transient raises `n_eff` (less variance, less correlation), cutting steady samples lowers it.

use crate::statistics::Estimate;
use serde::{Deserialize, Serialize};

/// Halves of a window differing by more than this many of their combined standard errors are reported.
pub const DRIFT_SIGMAS: f64 = 2.0;

/// The first and second halves of an averaging window compared.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Halves {
    /// Mean of the first half, with its blocking error.
    pub first: Estimate,
    /// Mean of the second half.
    pub second: Estimate,
}

impl Halves {
    /// The halves of `values` (the middle value, of an odd count, in neither); blocking stops at `min_blocks`.
    pub fn of_series(values: &[f64], min_blocks: usize) -> Self {
        let half = values.len() / 2;
        Self {
            first: Estimate::of_series(&values[..half], min_blocks),
            second: Estimate::of_series(&values[values.len() - half..], min_blocks),
        }
    }

    /// `(m_2 - m_1) / sqrt(e_1^2 + e_2^2)`: 0 for two equal exact halves.
    pub fn difference_in_sigmas(&self) -> f64 {
        let difference = self.second.mean - self.first.mean;
        let error = self.first.error.hypot(self.second.error);
        if difference == 0.0 { 0.0 } else { difference / error }
    }

    /// The halves differ by more than [`DRIFT_SIGMAS`]: the window is not steady (or its errors too small).
    pub fn drifts(&self) -> bool {
        self.difference_in_sigmas().abs() > DRIFT_SIGMAS
    }
}

/// Of the starts at `0, 1/8, …, 4/8` of `values`, the index (into `values`) that maximises the effective
/// sample count of the rest, and that count.
pub fn start_of_most_samples(values: &[f64], min_blocks: usize) -> (usize, f64) {
    (0..=4)
        .map(|eighth| {
            let start = eighth * values.len() / 8;
            (start, Estimate::of_series(&values[start..], min_blocks).effective_samples)
        })
        .fold((0, f64::NEG_INFINITY), |best, next| if next.1 > best.1 { next } else { best })
}

#[cfg(test)]
mod tests {
    use super::*;

    use rand::{RngExt, SeedableRng};

    /// White noise, uniform in [-0.5, 0.5) (variance 1/12), of a fixed seed.
    fn noise(n: usize) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        (0..n).map(|_| rng.random::<f64>() - 0.5).collect()
    }

    #[test]
    fn a_decaying_start_up_makes_the_halves_differ_and_is_cut() {
        // A start-up 3 x the noise's amplitude decaying over 100 of 2000 samples.
        let values: Vec<f64> =
            noise(2000).iter().enumerate().map(|(k, x)| x + 3.0 * (-(k as f64) / 100.0).exp()).collect();
        let halves = Halves::of_series(&values, 16);
        assert!(halves.drifts(), "z = {}", halves.difference_in_sigmas());
        let (start, _) = start_of_most_samples(&values, 16);
        assert!(start >= 250, "the start-up (e-fold 100 samples) is cut: start {start}");
    }

    #[test]
    fn a_steady_series_has_equal_halves_and_keeps_its_start() {
        let halves = Halves::of_series(&noise(2000), 16);
        assert!(!halves.drifts(), "z = {}", halves.difference_in_sigmas());
        assert_eq!(start_of_most_samples(&noise(2000), 16).0, 0);
    }
}
