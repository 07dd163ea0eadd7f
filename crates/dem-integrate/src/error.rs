//! Errors of the step loop: a blown-up state or a failed neighbour search stop the run with the step and
//! the cause.

use dem_geometry::GeometryError;
use thiserror::Error;

/// Why a step could not be completed. After any of these the state is not a result.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum StepError {
    /// A position or velocity became NaN or infinite.
    #[error(
        "step {step} (t = {time:e} s): sphere {sphere} of body {body} has a non-finite {quantity}: the run blew up"
    )]
    NonFinite {
        /// Step at which it was detected.
        step: u64,
        /// Simulated time, s.
        time: f64,
        /// Sphere index.
        sphere: usize,
        /// Its body.
        body: u32,
        /// `position`, `velocity` or `angular velocity`.
        quantity: &'static str,
    },
    /// The total energy (including what was dissipated) grew beyond the guard's bound.
    #[error(
        "step {step} (t = {time:e} s): total energy {energy:e} J grew beyond {bound:e} J (initial {initial:e} J): \
         the run is unstable, most likely the time step is too large"
    )]
    EnergyGrowth {
        /// Step at which it was detected.
        step: u64,
        /// Simulated time, s.
        time: f64,
        /// Total energy now, J.
        energy: f64,
        /// The bound it crossed, J.
        bound: f64,
        /// Total energy at the start, J.
        initial: f64,
    },
    /// The neighbour search failed.
    #[error("step {step}: neighbour search: {source}")]
    Geometry {
        /// Step at which it failed.
        step: u64,
        /// The cause.
        source: GeometryError,
    },
    /// Another part of a decomposed domain failed, or its messages could not be read.
    #[error("step {step}: rank {rank}: {message}")]
    Rank {
        /// Step at which it failed.
        step: u64,
        /// The rank that failed.
        rank: usize,
        /// What it reported.
        message: String,
    },
}
