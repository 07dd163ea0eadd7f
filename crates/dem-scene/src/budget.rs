//! The cost of a run, estimated before anything is allocated or stepped: spheres, steps, memory and wall
//! time, and the refusal of a run that cannot fit or would not finish within the scene's
//! `max_estimated_hours`.
//!
//! ```text
//! memory  ~ BYTES_PER_SPHERE N                                  (measured: 592 B per sphere at 200k)
//! seconds ~ steps (SECONDS_PER_STEP + N SECONDS_PER_SPHERE_STEP)   (measured on 2 cores, bonded rods)
//! ```
//!
//! The figures are this engine's own, measured with `dem bench` on the project's 2-core machine
//! (README, Benchmarks); a faster machine finishes sooner, which only makes the refusal conservative.

use dem_integrate::{LimitSource, TimeStepAdvice};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Peak memory per sphere of a bonded rod suspension, bytes (measured 592 B at 200k spheres).
pub const BYTES_PER_SPHERE: f64 = 600.0;

/// Wall time per sphere-step on 2 cores, s (measured 1.2–1.4e7 sphere-steps/s on bonded rods).
pub const SECONDS_PER_SPHERE_STEP: f64 = 1.0 / 1.0e7;

/// Fixed wall time per step whatever the size (a two-rod collision: about 5 µs per step), s.
pub const SECONDS_PER_STEP: f64 = 5.0e-6;

/// The default of `max_estimated_hours`: a run estimated longer is refused unless the scene raises it.
pub const DEFAULT_MAX_HOURS: f64 = 24.0;

/// The serde default of `max_estimated_hours`.
pub fn default_max_hours() -> f64 {
    DEFAULT_MAX_HOURS
}

/// What a run will cost, estimated up front.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// Spheres in the scene.
    pub spheres: f64,
    /// Steps to run (an upper bound where the run may stop early).
    pub steps: f64,
    /// Peak memory, bytes.
    pub memory_bytes: f64,
    /// Wall time on 2 cores, s.
    pub seconds: f64,
}

impl Cost {
    /// The cost of `steps` steps of `spheres` spheres.
    pub fn of(spheres: f64, steps: f64) -> Self {
        let seconds = steps * (SECONDS_PER_STEP + spheres * SECONDS_PER_SPHERE_STEP);
        Self { spheres, steps, memory_bytes: spheres * BYTES_PER_SPHERE, seconds }
    }

    /// Two costs run one after the other (memory: the larger).
    pub fn then(self, other: Cost) -> Self {
        Self {
            spheres: self.spheres.max(other.spheres),
            steps: self.steps + other.steps,
            memory_bytes: self.memory_bytes.max(other.memory_bytes),
            seconds: self.seconds + other.seconds,
        }
    }

    /// `replicas` runs of this cost side by side, as a scene's replicas run (in parallel, sharing the cores):
    /// their steps and wall times add up, and so, at worst, does their memory.
    pub fn replicated(self, replicas: usize) -> Self {
        let r = replicas as f64;
        Self {
            spheres: self.spheres,
            steps: self.steps * r,
            memory_bytes: self.memory_bytes * r,
            seconds: self.seconds * r,
        }
    }

    /// `Err` if the memory exceeds `memory_limit_bytes`.
    pub fn check_memory(&self, memory_limit_bytes: f64) -> Result<(), BudgetError> {
        if self.memory_bytes.is_nan() || self.memory_bytes > memory_limit_bytes {
            return Err(BudgetError::Memory {
                spheres: self.spheres,
                needed_bytes: self.memory_bytes,
                limit_bytes: memory_limit_bytes,
            });
        }
        Ok(())
    }

    /// `Err` if the wall time exceeds `max_hours`.
    pub fn check_time(&self, max_hours: f64) -> Result<(), BudgetError> {
        let hours = self.seconds / 3600.0;
        if hours.is_nan() || hours > max_hours {
            return Err(BudgetError::Time { steps: self.steps, spheres: self.spheres, hours, max_hours });
        }
        Ok(())
    }
}

impl std::fmt::Display for Cost {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.0} spheres, {:.3e} steps, ~{} of memory, ~{} on 2 cores",
            self.spheres,
            self.steps,
            bytes(self.memory_bytes),
            duration(self.seconds)
        )
    }
}

/// What a scene will compute, before its first step: bodies, bonds, the time step and what sets it, and
/// the cost.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunPlan {
    /// The laws, in words (contact law; bond law or rigid clumps).
    pub laws: String,
    /// The estimated cost.
    pub cost: Cost,
    /// Bodies (rods).
    pub bodies: usize,
    /// Bonds.
    pub bonds: usize,
    /// The time step used, s.
    pub time_step: f64,
    /// The advisor's stable limit, s.
    pub stable_limit: f64,
    /// What sets the limit.
    pub set_by: LimitSource,
    /// Contact duration at the expected impact speed, s.
    pub contact_time: Option<f64>,
    /// Runs of the scene from independent seeds that `cost` counts (`replicas: N`; 1 for one run).
    #[serde(default = "crate::replicas::one_replica")]
    pub replicas: usize,
}

impl RunPlan {
    /// The plan with its laws described.
    pub fn with_laws(
        self,
        contact: &crate::ContactLawChoice,
        model: &crate::RodModel,
        bond_law: crate::BondLawChoice,
    ) -> Self {
        let rods = match model {
            crate::RodModel::Rigid => "rigid rods (clumps, no bonds)".to_string(),
            crate::RodModel::Flexible(bond) => format!(
                "{bond_law:?} bonds (E_b = {:e} Pa, xi = {}, beta_b = {})",
                bond.youngs_modulus, bond.poisson_ratio, bond.damping_ratio
            ),
        };
        Self { laws: format!("contact: {contact}; {rods}"), ..self }
    }

    /// The plan of a run of `bodies` bodies and `bonds` bonds stepped at `time_step`.
    pub fn new(cost: Cost, time_step: f64, advice: &TimeStepAdvice, bodies: usize, bonds: usize) -> Self {
        Self {
            laws: String::new(),
            cost,
            bodies,
            bonds,
            time_step,
            stable_limit: advice.stable.limit,
            set_by: advice.stable.source,
            contact_time: advice.contact_time,
            replicas: 1,
        }
    }

    /// The cost in words, with the replicas it counts (`…, ~2.0 min on 2 cores for 5 replicas (~24.0 s each)`).
    pub fn cost_text(&self) -> String {
        if self.replicas > 1 {
            let each = duration(self.cost.seconds / self.replicas as f64);
            format!("{} for {} replicas (~{each} each)", self.cost, self.replicas)
        } else {
            self.cost.to_string()
        }
    }

    /// The plan of `replicas` runs of this one from independent seeds: the cost of all of them.
    pub fn replicated(self, replicas: usize) -> Self {
        Self { cost: self.cost.replicated(replicas), replicas: self.replicas * replicas, ..self }
    }
}

impl std::fmt::Display for RunPlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if !self.laws.is_empty() {
            writeln!(f, "laws: {}", self.laws)?;
        }
        writeln!(f, "bodies: {}, bonds: {}", self.bodies, self.bonds)?;
        writeln!(
            f,
            "time step: {:.4e} s (stable limit {:.4e} s, set by {})",
            self.time_step, self.stable_limit, self.set_by
        )?;
        if let Some(t_c) = self.contact_time {
            writeln!(f, "contact duration: {t_c:.4e} s ({:.0} steps)", t_c / self.time_step)?;
        }
        write!(f, "estimated cost: {}", self.cost_text())
    }
}

/// A byte count for a person (`12.3 MiB`).
pub fn bytes(b: f64) -> String {
    let units = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut value = b;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < units.len() {
        value /= 1024.0;
        unit += 1;
    }
    if unit == 0 { format!("{value:.0} B") } else { format!("{value:.1} {}", units[unit]) }
}

/// A duration for a person (`3.2 s`, `4.1 min`, `2.0 h`, `3.1e5 h`).
pub fn duration(seconds: f64) -> String {
    if seconds < 60.0 {
        format!("{seconds:.1} s")
    } else if seconds < 3600.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 3.6e7 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1e} h", seconds / 3600.0)
    }
}

/// A run that cannot fit or would not finish.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum BudgetError {
    /// More memory than the machine has.
    #[error(
        "{spheres:.3e} spheres would need ~{} of memory, above the {} available; make the scene smaller \
         (fewer spheres: a smaller box or solid fraction, shorter rods)",
        bytes(*needed_bytes), bytes(*limit_bytes)
    )]
    Memory {
        /// Spheres asked for.
        spheres: f64,
        /// Estimated peak memory, bytes.
        needed_bytes: f64,
        /// Memory available, bytes.
        limit_bytes: f64,
    },
    /// Longer than the scene allows.
    #[error(
        "the run would take ~{} ({steps:.3e} steps of {spheres:.0} spheres), above `max_estimated_hours` = \
         {max_hours} h; shorten it (run length, time step, size) or raise `max_estimated_hours` to run it anyway",
        duration(hours * 3600.0)
    )]
    Time {
        /// Steps.
        steps: f64,
        /// Spheres.
        spheres: f64,
        /// Estimated wall time, h.
        hours: f64,
        /// The scene's limit, h.
        max_hours: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cost_is_refused_above_its_limits_and_accepted_below() {
        let cost = Cost::of(1.2e4, 1.0e5);
        // 1e5 steps x (5e-6 + 1.2e4 / 1e7) s = 120.5 s.
        assert!((cost.seconds - 120.5).abs() < 1e-9);
        assert!(cost.check_time(1.0).is_ok());
        assert!(cost.check_time(0.01).is_err());
        assert!(cost.check_memory(1e9).is_ok());
        assert!(cost.check_memory(1e6).is_err());
        let huge = Cost::of(f64::INFINITY, 1.0);
        assert!(huge.check_memory(1e12).is_err() && huge.check_time(1e9).is_err());
        let nan = Cost::of(f64::NAN, 1.0);
        assert!(nan.check_memory(1e12).is_err() && nan.check_time(1e9).is_err());
    }

    #[test]
    fn figures_read_as_a_person_would_write_them() {
        assert_eq!(bytes(512.0), "512 B");
        assert_eq!(bytes(3.0 * 1024.0 * 1024.0), "3.0 MiB");
        assert_eq!(duration(30.0), "30.0 s");
        assert_eq!(duration(7200.0), "2.0 h");
    }
}
