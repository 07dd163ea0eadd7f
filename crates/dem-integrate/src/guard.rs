//! The blow-up guard: a non-finite state, or total energy (dissipated work included) growing beyond a
//! bound, stops the run with the step and the cause.
//!
//! An explicit scheme past its stable step amplifies the highest mode by a factor above one every step:
//! the total energy then grows exponentially, long before positions overflow. In a closed system the
//! total is conserved to the integrator's error at a stable step, but close to the limit the energy that
//! velocity Verlet *measures* swings by up to `1/(1 - (omega dt / 2)^2)` of the mode's energy without any
//! growth (`dem stability` flagged stable runs at 0.8 of the limit with a bound of 2). The default bound of
//! ten times the initial energy tolerates that up to `omega dt / 2 = 0.95`, and an unstable mode, growing
//! geometrically, still crosses it within a few dozen steps. Scenes that are driven (a shear cell does
//! work on the rods) have no such bound and rely on the non-finite check.

use serde::{Deserialize, Serialize};

/// When to stop a run as blown up.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Guard {
    /// Stop when the total energy exceeds this multiple of its initial value (`None`: no energy check).
    pub energy_growth_factor: Option<f64>,
    /// Check the energy every this many steps (the non-finite check runs every step).
    pub energy_check_interval: u64,
}

impl Default for Guard {
    fn default() -> Self {
        Self { energy_growth_factor: Some(10.0), energy_check_interval: 50 }
    }
}

impl Guard {
    /// A guard for driven scenes: only the non-finite check.
    pub fn driven() -> Self {
        Self { energy_growth_factor: None, energy_check_interval: u64::MAX }
    }
}
