//! What the parts of a decomposed domain tell each other about a step, and the error it adds up to: after
//! every drift a report of [`REPORT_VALUES`] numbers from each part (gathered with the ghosts' exchange);
//! when one of them says it has something to tell, every part's [`Status`] of the step before. The error is
//! the one a single part would have stopped with:
//!
//! ```text
//! a part's failure (lowest rank) > a non-finite position (neighbour search, lowest global sphere)
//!   > a non-finite sphere (the guard, lowest global sphere) > E_total > factor E_initial (the guard)
//! ```

use crate::energy::EnergySums;
use crate::error::StepError;
use crate::guard::Guard;
use dem_geometry::GeometryError;
use serde::{Deserialize, Serialize};

/// What each part reports after a step's loads.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(super) struct Status {
    /// The first non-finite own sphere (global index) and which quantity: 0 position, 1 velocity, 2 spin.
    pub non_finite: Option<(u32, u8)>,
    /// The first sphere (global index) of a non-finite position the neighbour search found.
    pub non_finite_position: Option<u32>,
    /// Any other error, as its message.
    pub failed: Option<String>,
    /// On the guard's steps: the part's ledger and kinetic sums.
    pub energy: Option<EnergySums>,
}

impl Status {
    /// Nothing to tell: no error, no energies to check.
    pub fn is_clean(&self) -> bool {
        self.non_finite.is_none()
            && self.non_finite_position.is_none()
            && self.failed.is_none()
            && self.energy.is_none()
    }
}

/// Values in the report every part gathers to all after a step's drift, with the ghosts' exchange: bounds on
/// the two largest squared displacements of its own spheres since the last refresh, apart from the mean
/// shear, m² (`RefreshWatch`: the sum of their roots bounds the part's two largest, the first its
/// largest), then flags: [`DRIFT_FINITE`], [`TELLING`].
pub(super) const REPORT_VALUES: usize = 3;
/// Every sphere and clump the part's drift moved is finite.
pub(super) const DRIFT_FINITE: u8 = 1;
/// The part's status of the last step has something to tell ([`Status::is_clean`] does not hold): every part
/// then gathers every status.
pub(super) const TELLING: u8 = 2;

/// The error of step `step` (at `time`) the parts' `statuses` (in rank order) report, if any (module header);
/// `body_of` maps a global sphere to its body, `initial_total` is the whole's energy at the start.
pub(super) fn step_error(
    statuses: &[Status],
    step: u64,
    time: f64,
    body_of: &[u32],
    guard: &Guard,
    initial_total: Option<f64>,
) -> Result<(), StepError> {
    if let Some((rank, message)) = statuses.iter().enumerate().find_map(|(r, s)| s.failed.clone().map(|m| (r, m))) {
        return Err(StepError::Rank { step, rank, message });
    }
    if let Some(sphere) = statuses.iter().filter_map(|s| s.non_finite_position).min() {
        let source = GeometryError::NonFinitePosition { sphere: sphere as usize };
        return Err(StepError::Geometry { step, source });
    }
    if let Some((sphere, quantity)) = statuses.iter().filter_map(|s| s.non_finite).min() {
        let body = body_of[sphere as usize];
        let quantity = ["position", "velocity", "angular velocity"][quantity as usize];
        return Err(StepError::NonFinite { step, time, sphere: sphere as usize, body, quantity });
    }
    if statuses.iter().any(|s| s.energy.is_some()) {
        let mut sums = EnergySums::default();
        statuses.iter().filter_map(|s| s.energy.as_ref()).for_each(|e| sums.merge(e));
        let energy = sums.rounded().total();
        let (factor, initial) = (guard.energy_growth_factor.unwrap_or(f64::INFINITY), initial_total.unwrap_or(0.0));
        let bound = factor * initial;
        if energy.is_nan() || energy > bound {
            return Err(StepError::EnergyGrowth { step, time, energy, bound, initial });
        }
    }
    Ok(())
}
