//! What a run shows of its state at a sample, for snapshots and other observers ([`Sample`]): the intact
//! bonds, and on request the fields for analysis ([`Fields`]), computed only when asked.
//!
//! - `contacts`: per sphere, the spheres it touched in the last force evaluation (walls not counted: a wall
//!   contact is a hook's, which keeps no per-sphere record).
//! - `bond_force`, `bond_tension`: per intact bond `(i, j)`, the force on `i` and its part along the bond
//!   axis, `T = F_i . n` with `n = (x_j - x_i)/|x_j - x_i|` (positive in tension). The law is evaluated at the
//!   present state on a copy of the bond's state with time step zero, so no increment is added (dampers see
//!   the present velocities), as the shear cell's virial does.
//! - `body_stress`: per body, the mean stress inside it from the contacts on its surface (Love–Weber),
//!   `P_b = -(1/V_b) sum_c (x_c - X_b) (x) f_c`, compressive positive like the cell's stress, with `x_c` the
//!   contact point (on the line of centres, `r_i - delta/2` from `x_i`), `X_b` the body's centre of mass,
//!   `f_c` the contact force on the body and `V_b` its spheres' volume. Bonds and a clump's constraints are
//!   internal and cancel in the mean; walls are not included (as for `contacts`).

use crate::hooks::StepHook;
use crate::stepper::Simulation;
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{Mat3, Vec3};
use dem_geometry::Space;
use std::borrow::Cow;

/// Per-sphere, per-bond and per-body fields of a state (see the module header).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Fields {
    /// Spheres each sphere touches.
    pub contacts: Vec<u32>,
    /// Force on the first sphere of each intact bond, N (in the order of [`Sample::bond_pairs`]).
    pub bond_force: Vec<Vec3>,
    /// Its component along the bond axis, N (positive in tension).
    pub bond_tension: Vec<f64>,
    /// Mean stress inside each body from its contacts, Pa (compressive positive).
    pub body_stress: Vec<Mat3>,
}

/// What an observer may ask of the state at a sample.
pub trait Sample {
    /// The sphere pairs of the intact bonds.
    fn bond_pairs(&self) -> Cow<'_, [(u32, u32)]>;
    /// The fields of the state, computed now (a pass over the contacts and the bonds).
    fn fields(&self) -> Fields;
}

/// A sample whose bonds and fields are given, not computed from a simulation (a state read from elsewhere,
/// written as snapshots; tests).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GivenSample {
    /// The sphere pairs of the intact bonds.
    pub bonds: Vec<(u32, u32)>,
    /// The fields, in the order of `bonds`.
    pub fields: Fields,
}

impl Sample for GivenSample {
    fn bond_pairs(&self) -> Cow<'_, [(u32, u32)]> {
        Cow::Borrowed(&self.bonds)
    }

    fn fields(&self) -> Fields {
        self.fields.clone()
    }
}

impl<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>> Sample for Simulation<S, C, B, H> {
    fn bond_pairs(&self) -> Cow<'_, [(u32, u32)]> {
        self.bonds.intact_pairs()
    }

    fn fields(&self) -> Fields {
        let world = &self.world;
        let s = &world.spheres;
        let mut contacts = vec![0u32; s.len()];
        let centres: Vec<Vec3> = (0..world.bodies.len()).map(|b| world.body_centre(b)).collect();
        let mut moment = vec![Mat3::zeros(); world.bodies.len()];
        for contact in self.touching() {
            let (i, j) = (contact.i as usize, contact.j as usize);
            contacts[i] += 1;
            contacts[j] += 1;
            let distance = contact.displacement.norm();
            let overlap = s.radius[i] + s.radius[j] - distance;
            // From x_i toward x_j (the displacement is x_i - x_j), r_i - delta/2 along the line of centres.
            let from_i = -contact.displacement * ((s.radius[i] - 0.5 * overlap) / distance);
            let from_j = contact.displacement + from_i;
            let (p, q) = (s.body[i] as usize, s.body[j] as usize);
            let arm_p = from_i - world.space.displacement(&centres[p], &s.position[i]);
            let arm_q = from_j - world.space.displacement(&centres[q], &s.position[j]);
            moment[p] += arm_p * contact.force.transpose();
            moment[q] -= arm_q * contact.force.transpose();
        }
        let body_stress = world
            .bodies
            .list
            .iter()
            .zip(moment)
            .map(|(body, moment)| {
                let volume: f64 = body.spheres().map(|k| 4.0 / 3.0 * std::f64::consts::PI * s.radius[k].powi(3)).sum();
                -moment / volume
            })
            .collect();
        let bonds = &self.bonds;
        let (mut bond_force, mut bond_tension) = (Vec::new(), Vec::new());
        for (b, &(i, j)) in bonds.pairs.iter().enumerate() {
            if bonds.broken[b] {
                continue;
            }
            let kinematics = crate::bonds::bond_kinematics(world, i as usize, j as usize, 0.0);
            let response = self.bond_law.evaluate(&bonds.properties[b], &kinematics, &mut bonds.states[b].clone());
            let force = if response.broken { Vec3::zeros() } else { response.force_on_i };
            bond_force.push(force);
            bond_tension.push(force.dot(&kinematics.displacement) / kinematics.displacement.norm());
        }
        Fields { contacts, bond_force, bond_tension, body_stress }
    }
}
