//! One sample of a general scene ([`GeneralSample`]), made of sums over what a simulation owns: the energy
//! ledger, the gravitational potential `-sum m g . x`, each wall's force and the walls' work, and each
//! measurement (packing fraction, angle of repose, stress), so that the parts of a decomposed scene each sum
//! their own and one gather (two with an angle of repose: its moment is taken about the mean of all parts)
//! gives every rank the one-part sample, bit for bit, without the whole.

use crate::measure::{ReposeCentre, ReposeMoment, packed_volume, repose_angle, stress_values};
use crate::scene::{GeneralScene, Measurement};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{ExactAccumulator, ExactSum, Vec3};
use dem_geometry::Space;
use dem_integrate::domain::{PartSum, Stepper};
use dem_integrate::{EnergySums, Simulation, StepError, StepHook};
use dem_shear::{ShearFrame, StressSums, rod_stress_sums};
use serde::{Deserialize, Serialize};

/// One sample of a general run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeneralSample {
    /// Time, s.
    pub time: f64,
    /// Kinetic energy, J.
    pub kinetic: f64,
    /// Bond potential energy, J.
    pub bond_potential: f64,
    /// Contact elastic energy (walls included), J.
    pub contact_elastic: f64,
    /// Work dissipated so far, J.
    pub dissipated: f64,
    /// Gravitational potential energy `-sum m g . x`, J.
    pub gravity_potential: f64,
    /// Work done by moving walls so far, J.
    pub wall_work: f64,
    /// Force on each wall, N.
    pub wall_forces: Vec<Vec3>,
    /// Each measurement's columns ([`Measurement::columns`]), now.
    pub measurements: Vec<f64>,
}

impl GeneralSample {
    /// The conserved total, `E_kin + E_bond + E_contact + W_dissipated + U_gravity - W_walls`, J.
    pub fn total(&self) -> f64 {
        self.kinetic + self.bond_potential + self.contact_elastic + self.dissipated + self.gravity_potential
            - self.wall_work
    }
}

/// One measurement's sums (boxed: a few hundred bytes to a few kilobytes each).
#[derive(Clone, Debug, Serialize, Deserialize)]
enum MeasureSums {
    Packing(Box<ExactSum>),
    Repose(Box<ReposeCentre>),
    Stress(Box<StressSums>),
}

/// A sample's sums over what one simulation owns (the first gather).
#[derive(Clone, Debug, Serialize, Deserialize)]
struct GeneralSums {
    time: f64,
    energy: EnergySums,
    /// `sum m g . x`, J.
    gravity: ExactSum,
    wall_forces: Vec<[ExactSum; 3]>,
    wall_work: ExactSum,
    measured: Vec<MeasureSums>,
}

impl PartSum for GeneralSums {
    fn merge(&mut self, other: &Self) {
        self.energy.merge(&other.energy);
        self.gravity.merge(&other.gravity);
        for (mine, theirs) in self.wall_forces.iter_mut().zip(&other.wall_forces) {
            (0..3).for_each(|a| mine[a].merge(&theirs[a]));
        }
        self.wall_work.merge(&other.wall_work);
        for (mine, theirs) in self.measured.iter_mut().zip(&other.measured) {
            match (mine, theirs) {
                (MeasureSums::Packing(a), MeasureSums::Packing(b)) => a.merge(b),
                (MeasureSums::Repose(a), MeasureSums::Repose(b)) => a.merge(b),
                (MeasureSums::Stress(a), MeasureSums::Stress(b)) => a.merge(b),
                _ => unreachable!("every part sums the scene's measurements in its order"),
            }
        }
    }
}

/// The angles of repose's moments (the second gather).
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Moments(Vec<ReposeMoment>);

impl PartSum for Moments {
    fn merge(&mut self, other: &Self) {
        self.0.iter_mut().zip(&other.0).for_each(|(a, b)| a.merge(b));
    }
}

/// The frame a periodic box's stress is measured in: its volume, and the mean shear flow where the y-images
/// slide (zero at mid-height, as the rods start). Only asked of boxes periodic on every axis (validated).
pub(crate) fn stress_frame(boundaries: &crate::scene::Boundaries) -> ShearFrame {
    let volume = boundaries.periodic_lengths().iter().map(|l| l.unwrap_or(f64::NAN)).product();
    let (shear_rate, height) = boundaries.shear().unwrap_or((0.0, 0.0));
    ShearFrame { shear_rate, zero_flow_height: 0.5 * height, volume }
}

impl GeneralSums {
    fn of<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>>(
        scene: &GeneralScene,
        simulation: &Simulation<S, C, B, H>,
    ) -> Self {
        let (world, owned) = (&simulation.world, simulation.owned());
        let s = &world.spheres;
        let mut gravity = ExactAccumulator::new();
        for k in (0..s.len()).filter(|&k| owned[k]) {
            gravity.add(s.mass[k] * scene.gravity.dot(&s.position[k]));
        }
        let (loads, work) = simulation.wall_sums();
        let measured = (scene.measurements.iter())
            .map(|m| match m {
                Measurement::PackingFraction { min, max } => {
                    MeasureSums::Packing(Box::new(packed_volume(s, owned, min, max)))
                }
                Measurement::AngleOfRepose { axis, .. } => {
                    MeasureSums::Repose(Box::new(ReposeCentre::of(s, owned, axis)))
                }
                Measurement::Stress { .. } => {
                    MeasureSums::Stress(Box::new(rod_stress_sums(simulation, &stress_frame(&scene.boundaries))))
                }
            })
            .collect();
        GeneralSums {
            time: world.time,
            energy: simulation.energy_sums(),
            gravity: gravity.sum(),
            wall_forces: loads.map(|load| load.force.clone()).collect(),
            wall_work: work.clone(),
            measured,
        }
    }
}

/// The sample of the whole scene now, summed part by part on a decomposed domain (collective there).
pub(crate) fn general_sample<S, C, B, H>(
    scene: &GeneralScene,
    stepper: &mut impl Stepper<S, C, B, H>,
) -> Result<GeneralSample, StepError>
where
    S: Space,
    C: ContactLaw,
    B: BondLaw,
    H: StepHook<S>,
{
    let sums = stepper.sum(|simulation| GeneralSums::of(scene, simulation))?;
    let centres: Vec<&ReposeCentre> =
        (sums.measured.iter()).filter_map(|m| if let MeasureSums::Repose(c) = m { Some(&**c) } else { None }).collect();
    let moments = if centres.is_empty() {
        Vec::new()
    } else {
        let axes: Vec<&Vec3> = (scene.measurements.iter())
            .filter_map(|m| if let Measurement::AngleOfRepose { axis, .. } = m { Some(axis) } else { None })
            .collect();
        let of = |simulation: &Simulation<S, C, B, H>| {
            let (s, owned) = (&simulation.world.spheres, simulation.owned());
            Moments(axes.iter().zip(&centres).map(|(axis, centre)| ReposeMoment::of(s, owned, axis, centre)).collect())
        };
        stepper.sum(of)?.0
    };
    let energy = sums.energy.rounded();
    let mut moments = moments.iter();
    let mut measurements = Vec::with_capacity(scene.measurements.iter().map(|m| m.columns().len()).sum());
    for (m, sum) in scene.measurements.iter().zip(&sums.measured) {
        match (m, sum) {
            (Measurement::PackingFraction { min, max }, MeasureSums::Packing(volume)) => {
                measurements.push(volume.value() / (max - min).product());
            }
            (Measurement::AngleOfRepose { .. }, MeasureSums::Repose(centre)) => {
                let moment = moments.next().expect("one moment per angle of repose").moment();
                measurements.push(repose_angle(&moment, centre.count, &scene.gravity));
            }
            (Measurement::Stress { .. }, MeasureSums::Stress(stress)) => {
                measurements.extend(stress_values(&stress.stress(&stress_frame(&scene.boundaries))));
            }
            _ => unreachable!("the sums follow the scene's measurements"),
        }
    }
    let vector = |f: &[ExactSum; 3]| Vec3::new(f[0].value(), f[1].value(), f[2].value());
    Ok(GeneralSample {
        time: sums.time,
        kinetic: energy.kinetic(),
        bond_potential: energy.bond_potential,
        contact_elastic: energy.contact_elastic,
        dissipated: energy.dissipated_contact + energy.dissipated_bond,
        gravity_potential: -sums.gravity.value(),
        wall_work: sums.wall_work.value(),
        wall_forces: sums.wall_forces.iter().map(vector).collect(),
        measurements,
    })
}
