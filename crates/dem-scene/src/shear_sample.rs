//! One sample of a shear cell as sums over what a simulation owns (stress per rod and per sphere, the
//! fluctuation energy `sum 1/2 m_p |v'_p|^2 + E_kin^loc`, the energy ledger, the touching pairs), so that the
//! parts of a decomposed cell each sum their own and one small gather gives every rank the one-part sample,
//! bit for bit, without the whole.

use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{ExactAccumulator, ExactSum};
use dem_geometry::ShearedBox;
use dem_integrate::domain::PartSum;
use dem_integrate::{EnergySums, Simulation, rod_energy};
use dem_shear::lees_edwards::LeesEdwards;
use dem_shear::shear_averages::ShearSample;
use dem_shear::stress::{ShearFrame, StressSums, VirialSums, rod_stress_sums, sphere_virial_sums};
use serde::{Deserialize, Serialize};

/// A sample's sums over what one simulation owns (see the module header).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) struct SampleSums {
    /// The time of the sample, s (the same on every part).
    time: f64,
    stress: StressSums,
    virial: VirialSums,
    fluctuation_energy: ExactSum,
    energy: EnergySums,
    /// Touching pairs booked with their sphere `i`.
    contacts: u64,
}

impl PartSum for SampleSums {
    fn merge(&mut self, other: &Self) {
        self.stress.merge(&other.stress);
        self.virial.merge(&other.virial);
        self.fluctuation_energy.merge(&other.fluctuation_energy);
        self.energy.merge(&other.energy);
        self.contacts += other.contacts;
    }
}

impl SampleSums {
    /// The sums of what `simulation` owns.
    pub(crate) fn of<C: ContactLaw, B: BondLaw>(
        simulation: &Simulation<ShearedBox, C, B, LeesEdwards>,
        frame: &ShearFrame,
    ) -> Self {
        let world = &simulation.world;
        let owned = simulation.owned();
        let mut fluctuation_energy = ExactAccumulator::new();
        for (b, body) in world.bodies.list.iter().enumerate().filter(|(_, body)| owned[body.first]) {
            let fluctuation = frame.fluctuation(&world.body_centre(b), &world.body_velocity(b));
            fluctuation_energy.add(
                0.5 * body.mass(&world.spheres) * fluctuation.norm_squared()
                    + rod_energy(&world.spheres, body, &world.space).local_kinetic,
            );
        }
        let touching = simulation.touching().filter(|c| owned[c.i as usize]).count();
        SampleSums {
            time: world.time,
            stress: rod_stress_sums(simulation, frame),
            virial: sphere_virial_sums(simulation, frame),
            fluctuation_energy: fluctuation_energy.sum(),
            energy: simulation.energy_sums(),
            contacts: touching as u64,
        }
    }

    /// The sample these sums give, each rounded once.
    pub(crate) fn sample(&self, frame: &ShearFrame) -> ShearSample {
        let energy = self.energy.rounded();
        ShearSample {
            strain: frame.shear_rate * self.time,
            time: self.time,
            stress: self.stress.stress(frame),
            virial: self.virial.virial(frame),
            fluctuation_energy: self.fluctuation_energy.value(),
            stored_energy: energy.contact_elastic + energy.bond_potential,
            dissipated: energy.dissipated_contact + energy.dissipated_bond,
            contacts: self.contacts as usize,
        }
    }
}

/// One sample of the whole cell `simulation` (stress per rod and per sphere, energies, contacts).
pub(crate) fn sample<C: ContactLaw, B: BondLaw>(
    simulation: &Simulation<ShearedBox, C, B, LeesEdwards>,
    frame: &ShearFrame,
) -> ShearSample {
    SampleSums::of(simulation, frame).sample(frame)
}
