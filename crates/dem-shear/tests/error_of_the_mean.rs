//! The blocking error of the mean against series whose variance of the mean is known: AR(1) series
//! `x_t = phi x_t-1 + sqrt(1 - phi^2) e_t` (unit variance, stationary start), for which
//! `n Var(mean) = (1 + phi)/(1 - phi) - 2 phi (1 - phi^n) / (n (1 - phi)^2)`, and white noise (`phi = 0`).

use dem_shear::Estimate;
use dem_shear::blocking::blocking;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A standard normal deviate (Box–Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = 1.0 - rng.random::<f64>();
    let v: f64 = rng.random::<f64>();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

fn ar1(phi: f64, n: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut x = normal(rng);
    let kick = (1.0 - phi * phi).sqrt();
    (0..n)
        .map(|_| {
            let now = x;
            x = phi * x + kick * normal(rng);
            now
        })
        .collect()
}

/// The exact variance of the mean of `n` consecutive values of the unit-variance AR(1) series.
fn variance_of_the_mean(phi: f64, n: usize) -> f64 {
    let m = n as f64;
    ((1.0 + phi) / (1.0 - phi) - 2.0 * phi * (1.0 - phi.powi(n as i32)) / (m * (1.0 - phi).powi(2))) / m
}

const LENGTH: usize = 8192;
const SERIES: usize = 800;
const MIN_BLOCKS: usize = 16;

/// The 1 sigma interval `mean ± error` covers the true mean 0 in 68.3 % of the series, at correlation
/// times from none to ~19 samples (`tau_int = (1 + phi)/(1 - phi)` = 1, 3, 9, 19).
#[test]
fn the_one_sigma_interval_covers_the_true_mean_of_correlated_series() {
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    for phi in [0.0, 0.5, 0.8, 0.9] {
        let estimates: Vec<Estimate> =
            (0..SERIES).map(|_| Estimate::of_series(&ar1(phi, LENGTH, &mut rng), MIN_BLOCKS)).collect();
        let covered = estimates.iter().filter(|e| e.mean.abs() <= e.error).count() as f64 / SERIES as f64;
        // The count is binomial: 3 sigma of it is 3 sqrt(0.683 0.317 / 800) = 0.049. Below that the estimator
        // falls short of 0.683 because its error is itself estimated from tens of blocks (a Student-t
        // interval: P(|t| < 1) = 0.667 at 16 blocks, 0.675 at 32): 0.025 allowed for it.
        let p = 0.6827;
        let binomial = 3.0 * (p * (1.0 - p) / SERIES as f64).sqrt();
        assert!(
            covered > p - binomial - 0.025 && covered < p + binomial,
            "phi = {phi}: the 1 sigma interval covered the mean in {covered} of the series"
        );
        let converged = estimates.iter().filter(|e| e.converged).count();
        // 8192 samples are > 400 correlation times: the blocking must find its plateau in nearly every series
        // (Jonsson's test rejects a true plateau in 1 % of them at each level it tries).
        assert!(converged as f64 >= 0.95 * SERIES as f64, "phi = {phi}: {converged} of {SERIES} converged");
        // err^2 against the exact variance of the mean, to 3 standard errors of its average over the series
        // (from their scatter) plus 0.02 for the O(1/b^2) the extrapolation leaves ((tau_int / b)^2 at
        // blocks of b >= 8 tau_int).
        let exact = variance_of_the_mean(phi, LENGTH);
        let ratios: Vec<f64> = estimates.iter().map(|e| e.error.powi(2) / exact).collect();
        let (ratio, spread) = mean_and_standard_deviation(&ratios);
        let tolerance = 3.0 * spread / (SERIES as f64).sqrt() + 0.02;
        assert!((ratio - 1.0).abs() < tolerance, "phi = {phi}: <err^2> / Var(mean) = {ratio} ± {tolerance}");
        // n_eff = s^2 / err^2, s^2 -> 1: the average of 1/n_eff is Var(mean), to the same tolerance.
        let inverse: Vec<f64> = estimates.iter().map(|e| 1.0 / (e.effective_samples * exact)).collect();
        let (inverse, spread) = mean_and_standard_deviation(&inverse);
        let tolerance = 3.0 * spread / (SERIES as f64).sqrt() + 0.02;
        assert!((inverse - 1.0).abs() < tolerance, "phi = {phi}: <1/n_eff> / Var(mean) = {inverse} ± {tolerance}");
    }
}

fn mean_and_standard_deviation(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    (mean, (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt())
}

/// White noise: the blocking error is the plain standard error `s / sqrt(n)`, to within the blocking
/// estimate's own uncertainty. The extrapolated `err^2 = 2 err_{j+1}^2 - err_j^2` scatters by at most
/// `2 u_{j+1} + u_j` (its parts are positively correlated), `u_k = err_k^2 sqrt(2 / (n_k - 1))`; half that,
/// relatively, in `err`: 3 sigma of it allowed.
#[test]
fn white_noise_gives_the_plain_standard_error() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut at_level_zero = 0;
    for _ in 0..200 {
        let values = ar1(0.0, 2048, &mut rng);
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let plain = (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt();
        let estimate = Estimate::of_series(&values, MIN_BLOCKS);
        let analysis = blocking(&values, MIN_BLOCKS);
        let plateau = analysis.plateau.expect("white noise has a plateau");
        at_level_zero += usize::from(plateau == 0);
        let relative = |k: usize| (2.0 / (analysis.levels[k].blocks as f64 - 1.0)).sqrt();
        let uncertainty = 0.5 * (2.0 * relative(plateau + 1) + relative(plateau)) * plain;
        assert!(
            (estimate.error - plain).abs() <= 3.0 * uncertainty,
            "blocking {} against the standard error {plain}",
            estimate.error
        );
        assert!(estimate.converged);
    }
    // Jonsson's test at 99 % keeps level 0 of white noise in 99 % of the series: 200 series leave out
    // 2 on average, 7 at 3 sigma of the Poisson count.
    assert!(at_level_zero >= 200 - 7, "level 0 in {at_level_zero} of 200");
}

/// A series shorter than its correlation time cannot reach its plateau: the estimate says so.
#[test]
fn a_series_shorter_than_its_correlation_time_is_not_converged() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    // phi = 0.999: tau_int ~ 2000 samples, in a series of 256.
    let flagged = (0..50).filter(|_| !Estimate::of_series(&ar1(0.999, 256, &mut rng), 8).converged).count();
    // A plateau two levels above 8 blocks means blocks of <= 8 samples uncorrelated at lag one, which a
    // series of tau_int = 2000 gives only by chance: 45 of 50 asked.
    assert!(flagged >= 45, "only {flagged} of 50 too-short series flagged");
}
