//! Steady-state statistics: the mean of a correlated time series and its standard error by block
//! averaging (Flyvbjerg & Petersen 1989): the series is cut into contiguous blocks longer than its
//! correlation time, and the error is the spread of the block means over `sqrt(blocks)`.

use serde::{Deserialize, Serialize};

/// A steady-state mean and its standard error from block averaging.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Mean over the averaging window.
    pub mean: f64,
    /// Standard error of the mean: standard deviation of the block means over `sqrt(blocks)`.
    pub error: f64,
}

impl Estimate {
    /// Block average of `values` in `blocks` contiguous blocks (the first `len % blocks` values dropped).
    pub fn block_average(values: &[f64], blocks: usize) -> Self {
        let size = values.len() / blocks.max(1);
        if size == 0 {
            return Self { mean: f64::NAN, error: f64::NAN };
        }
        let used = &values[values.len() - size * blocks..];
        let means: Vec<f64> = used.chunks(size).map(|b| b.iter().sum::<f64>() / size as f64).collect();
        let mean = means.iter().sum::<f64>() / blocks as f64;
        let variance = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (blocks as f64 - 1.0).max(1.0);
        Self { mean, error: (variance / blocks as f64).sqrt() }
    }
}
