//! A bond law with a dashpot of its own (not the material's Eqs. 9–12) has its work booked in the ledger.

use crate::support::{RADIUS, bond_material, contact_material, rod_world, single_threaded};
use dem_bond::{BondCentre, BondKinematics, BondLaw, BondProperties, BondResponse, DamperLoads, ElasticLoads};
use dem_contact::frictionless_hertz;
use dem_core::{BodyKind, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Bonds, Simulation};

/// An axial spring `K_n (|d| - l_b)` with its own dashpot `c v_n`.
#[derive(Clone, Copy, Debug)]
struct AxialDashpot {
    dashpot: f64,
}

impl BondLaw for AxialDashpot {
    type State = ();
    const USES_ORIENTATION: bool = false;

    fn is_damped(&self, _properties: &BondProperties) -> bool {
        self.dashpot != 0.0
    }

    fn new_state(&self, _: &BondProperties, _: &BondKinematics) {}

    fn evaluate(&self, properties: &BondProperties, kinematics: &BondKinematics, _: &mut ()) -> BondResponse {
        let centre = BondCentre::new(kinematics);
        let loads = ElasticLoads {
            normal_force: properties.normal_stiffness * (centre.length - properties.rest_length),
            ..ElasticLoads::default()
        };
        let force = centre.axis * (self.dashpot * centre.normal_velocity);
        let power = self.dashpot * centre.normal_velocity * centre.normal_velocity;
        loads.response_with_dampers(properties, &centre, DamperLoads::applied(&centre, force, Vec3::zeros(), power))
    }
}

#[test]
fn a_laws_own_dashpot_is_booked_as_bond_dissipation() {
    // Two bonded spheres of a material without damping, stretched by 1 % and released.
    let world = rod_world(2, BodyKind::Flexible, OpenSpace);
    let material = bond_material(1e8, 0.0);
    let stiffness = BondProperties::touching_equal_spheres(&material, RADIUS, crate::support::DENSITY).normal_stiffness;
    let reduced_mass = 0.5 * world.spheres.mass[0];
    // zeta = 0.1: the vibration loses 1 - exp(-4 pi zeta) = 72 % of its energy per period.
    let law = AxialDashpot { dashpot: 0.2 * (reduced_mass * stiffness).sqrt() };
    let bonds = Bonds::chain_flexible_bodies(&law, &world, &material);
    let period = 2.0 * std::f64::consts::PI * (reduced_mass / stiffness).sqrt();
    let contact = frictionless_hertz(&contact_material(0.0));
    let mut sim = Simulation::new(world, contact, law, bonds, period / 500.0);
    sim.world.spheres.position[0].x -= 0.01 * RADIUS;
    sim.world.spheres.position[1].x += 0.01 * RADIUS;
    sim.prepare().unwrap();
    let initial = sim.energy().total();
    single_threaded(|| sim.run(5000)).unwrap();
    let ledger = sim.energy();
    // Ten periods: all but exp(-4 pi zeta 10) ~ 3.5e-6 of the energy is in the dashpot's account.
    assert!(ledger.dissipated_bond > 0.999 * initial, "{ledger:?}");
    // The kicks book the dashpot's work to second order (stepper.rs): (omega dt)^2 ~ 1.6e-4 of it at most.
    assert!((ledger.total() - initial).abs() < 1e-4 * initial, "{} against {initial}", ledger.total());
}
