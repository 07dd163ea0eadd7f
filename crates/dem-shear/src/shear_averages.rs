//! What a shear cell measures: stress samples, their steady-state averages (normalised by
//! `rho_p d_v^2 gamma_dot^2`, with blocking errors of every sample, [`crate::statistics`]) and the work balance of docs/physics.md §6, `work = dissipated + change of
//! energy`, with the exact Lees–Edwards power `-(P^kin_xy + P^col_yx) gamma_dot V`.

use crate::stationarity::{Halves, start_of_most_samples};
use crate::statistics::Estimate;
use crate::stress::{ShearFrame, SphereVirial, StressTensor};
use serde::{Deserialize, Serialize};

/// One stress sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShearSample {
    /// Strain `gamma_dot t`.
    pub strain: f64,
    /// Time, s.
    pub time: f64,
    /// Per-rod stress, Pa.
    pub stress: StressTensor,
    /// Per-sphere virial, Pa (without the internal constraint forces of rigid rods).
    pub virial: SphereVirial,
    /// Kinetic energy relative to the mean flow, `sum 1/2 m_p |v'_p|^2 + E_kin^loc`, J.
    pub fluctuation_energy: f64,
    /// Contact elastic plus bond potential energy, J.
    pub stored_energy: f64,
    /// Work dissipated by contact and bond dampers since the start, J.
    pub dissipated: f64,
    /// Touching sphere pairs.
    pub contacts: usize,
}

impl ShearSample {
    /// The first part of the sample that is not finite, if any.
    pub fn non_finite(&self) -> Option<&'static str> {
        let finite = |m: &dem_core::Mat3| m.iter().all(|v| v.is_finite());
        let parts = [
            ("kinetic stress", finite(&self.stress.kinetic)),
            ("collisional stress", finite(&self.stress.collisional)),
            (
                "per-sphere virial",
                finite(&self.virial.kinetic) && finite(&self.virial.contact) && finite(&self.virial.bond),
            ),
            ("fluctuation energy", self.fluctuation_energy.is_finite()),
            ("stored energy", self.stored_energy.is_finite()),
            ("dissipated work", self.dissipated.is_finite()),
        ];
        parts.iter().find(|(_, ok)| !ok).map(|(name, _)| *name)
    }
}

/// Steady-state stresses, each divided by `rho_p d_v^2 gamma_dot^2`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ShearAverages {
    /// `tau* = -P_xy / (rho_p d_v^2 gamma_dot^2)`.
    pub shear_stress: Estimate,
    /// Kinetic part of `tau*`.
    pub shear_stress_kinetic: Estimate,
    /// Collisional part of `tau*`.
    pub shear_stress_collisional: Estimate,
    /// `-P_yx`, normalised (equals `tau*` on average: the symmetry check).
    pub shear_stress_yx: Estimate,
    /// `-P_xy` of the per-sphere virial, normalised (flexible rods: equals `tau*` on average).
    pub virial_shear_stress: Estimate,
    /// `P_xx, P_yy, P_zz`, normalised.
    pub normal_stress: [Estimate; 3],
    /// Kinetic parts of the normal stresses.
    pub normal_stress_kinetic: [Estimate; 3],
    /// Collisional parts of the normal stresses.
    pub normal_stress_collisional: [Estimate; 3],
    /// The pressure `(P_xx + P_yy + P_zz) / 3`, normalised, its error from its own series (the three are
    /// correlated).
    #[serde(default)]
    pub pressure: Estimate,
}

/// Whether the averaging window of `tau*` is steady ([`crate::stationarity`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Steadiness {
    /// `tau*` over the first and the second half of the window.
    pub shear_stress: Halves,
    /// Its kinetic part over the halves (the slowest to settle: the granular temperature).
    pub shear_stress_kinetic: Halves,
    /// The strain, of the starts at 0, 1/8, …, 1/2 of the window, from which `tau*` has the most effective
    /// samples (a transient still in the window moves it later).
    pub most_samples_start_strain: f64,
}

impl Steadiness {
    /// The samples of `window` (normalised by `stress_scale`), blocking down to `min_blocks` blocks.
    pub fn of(window: &[ShearSample], stress_scale: f64, min_blocks: usize) -> Self {
        let series =
            |f: &dyn Fn(&ShearSample) -> f64| -> Vec<f64> { window.iter().map(|s| f(s) / stress_scale).collect() };
        let tau = series(&|s| -s.stress.total()[(0, 1)]);
        let kinetic = series(&|s| -s.stress.kinetic[(0, 1)]);
        let (start, _) = start_of_most_samples(&tau, min_blocks);
        Self {
            shear_stress: Halves::of_series(&tau, min_blocks),
            shear_stress_kinetic: Halves::of_series(&kinetic, min_blocks),
            most_samples_start_strain: window.get(start).map_or(f64::NAN, |s| s.strain),
        }
    }
}

/// The work balance over the averaging window (docs/physics.md §6): `work = change of energy + dissipated`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WorkBalance {
    /// Window length, s.
    pub duration: f64,
    /// Work done by the shear, `-(P^kin_xy + P^col_yx) gamma_dot V duration` (the exact power of a
    /// Lees–Edwards cell; its mean is `tau gamma_dot V duration`), with its blocking error, J.
    pub work: Estimate,
    /// Work dissipated by contact and bond dampers in the window (energy ledger), J.
    pub dissipated: f64,
    /// Change of fluctuation plus stored energy over the window, J.
    pub energy_change: f64,
}

/// The steady-state averages of the samples of `window`, divided by `stress_scale`; the blocking of each
/// series stops at `min_blocks` blocks.
pub fn averages(window: &[ShearSample], stress_scale: f64, min_blocks: usize) -> ShearAverages {
    let estimate = |f: &dyn Fn(&ShearSample) -> f64| {
        let values: Vec<f64> = window.iter().map(|s| f(s) / stress_scale).collect();
        Estimate::of_series(&values, min_blocks)
    };
    let diagonal = |part: fn(&StressTensor) -> dem_core::Mat3| {
        [0, 1, 2].map(|k| estimate(&|s: &ShearSample| part(&s.stress)[(k, k)]))
    };
    ShearAverages {
        shear_stress: estimate(&|s| -s.stress.total()[(0, 1)]),
        shear_stress_kinetic: estimate(&|s| -s.stress.kinetic[(0, 1)]),
        shear_stress_collisional: estimate(&|s| -s.stress.collisional[(0, 1)]),
        shear_stress_yx: estimate(&|s| -s.stress.total()[(1, 0)]),
        virial_shear_stress: estimate(&|s| -s.virial.total()[(0, 1)]),
        normal_stress: diagonal(StressTensor::total),
        normal_stress_kinetic: diagonal(|t| t.kinetic),
        normal_stress_collisional: diagonal(|t| t.collisional),
        pressure: estimate(&|s| s.stress.total().trace() / 3.0),
    }
}

/// The work balance over `window`; the power's blocking stops at `min_blocks` blocks.
pub fn work_balance(window: &[ShearSample], frame: &ShearFrame, min_blocks: usize) -> WorkBalance {
    let (Some(first), Some(last)) = (window.first(), window.last()) else {
        return WorkBalance::default();
    };
    let duration = last.time - first.time;
    let power: Vec<f64> = window
        .iter()
        .map(|s| -(s.stress.kinetic[(0, 1)] + s.stress.collisional[(1, 0)]) * frame.shear_rate * frame.volume)
        .collect();
    WorkBalance {
        duration,
        work: Estimate::of_series(&power, min_blocks).scaled(duration),
        dissipated: last.dissipated - first.dissipated,
        energy_change: (last.fluctuation_energy + last.stored_energy)
            - (first.fluctuation_energy + first.stored_energy),
    }
}
