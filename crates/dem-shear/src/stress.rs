//! The stress tensor of a shear cell (docs/physics.md §6), compressive stresses positive.
//!
//! Per rod: `P = (1/V)[sum_rods m_p v'_p (x) v'_p + sum_contacts r_pq (x) F_pq]`, with the fluctuation
//! velocity `v'_p = v_p - gamma_dot (y_p - y_0) e_x` of the rod's centre of mass, `r_pq = X_p - X_q` the
//! minimum-image vector between the centres of mass of the touching rods and `F_pq` the force on `p`.
//! `r_pq` is computed as `d_ij + (X_p - x_i) - (X_q - x_j)` from the contact's own minimum-image sphere
//! vector `d_ij = x_i - x_j` and minimum-image sphere–centre vectors, so it is right even when a rod
//! straddles the sliding boundary.
//!
//! Per sphere (the virial): `P = (1/V)[sum_s m_s v'_s (x) v'_s + sum_contacts d_ij (x) F_ij +
//! sum_bonds d_ij (x) F_ij]`, `v'_s = v_s - gamma_dot (y_s - y_0) e_x`. Bond forces are re-evaluated at the
//! present state (a copy of each bond's state, time step zero, so no increment is added). For rigid rods
//! the virial lacks the clumps' internal constraint forces, which the engine never computes: use the
//! per-rod form there.
//!
//! In steady shear only `xx, yy, zz` and `xy = yx` are non-zero on average; `tau = -P_xy > 0` for
//! `gamma_dot > 0`.

use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{Mat3, Vec3};
use dem_geometry::{ShearedBox, Space};
use dem_integrate::bonds::bond_kinematics;
use dem_integrate::{Simulation, StepHook};
use serde::{Deserialize, Serialize};

/// The mean flow a stress is measured against.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShearFrame {
    /// Shear rate `gamma_dot`, 1/s.
    pub shear_rate: f64,
    /// Height `y_0` where the mean flow is zero, m.
    pub zero_flow_height: f64,
    /// Volume `V` of the cell, m³.
    pub volume: f64,
}

impl ShearFrame {
    /// The frame of a sheared box whose mean flow is zero at mid-height, `u_x = gamma_dot (y - L_y/2)`.
    pub fn of_box(space: &ShearedBox, shear_rate: f64) -> Self {
        let lengths = space.lengths();
        Self { shear_rate, zero_flow_height: 0.5 * lengths.y, volume: lengths.x * lengths.y * lengths.z }
    }

    /// The mean flow `gamma_dot (y - y_0) e_x` at `position`, m/s.
    pub fn mean_flow(&self, position: &Vec3) -> Vec3 {
        Vec3::x() * (self.shear_rate * (position.y - self.zero_flow_height))
    }

    /// The fluctuation velocity `v - gamma_dot (y - y_0) e_x` of a point at `position` moving with
    /// `velocity`, m/s.
    pub fn fluctuation(&self, position: &Vec3, velocity: &Vec3) -> Vec3 {
        velocity - self.mean_flow(position)
    }
}

/// A stress tensor split into its kinetic (streaming) and collisional (contact) parts, Pa.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StressTensor {
    /// `(1/V) sum m v' (x) v'`, Pa.
    pub kinetic: Mat3,
    /// `(1/V) sum r (x) F`, Pa.
    pub collisional: Mat3,
}

impl StressTensor {
    /// Kinetic plus collisional, Pa.
    pub fn total(&self) -> Mat3 {
        self.kinetic + self.collisional
    }
}

/// The per-sphere virial, Pa.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SphereVirial {
    /// `(1/V) sum_s m_s v'_s (x) v'_s`, Pa.
    pub kinetic: Mat3,
    /// `(1/V) sum_contacts d_ij (x) F_ij`, Pa.
    pub contact: Mat3,
    /// `(1/V) sum_bonds d_ij (x) F_ij`, Pa.
    pub bond: Mat3,
}

impl SphereVirial {
    /// All three parts, Pa.
    pub fn total(&self) -> Mat3 {
        self.kinetic + self.contact + self.bond
    }
}

/// The per-rod stress of the simulation's present state (contacts of its last force evaluation).
pub fn rod_stress<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>>(
    simulation: &Simulation<S, C, B, H>,
    frame: &ShearFrame,
) -> StressTensor {
    let world = &simulation.world;
    let s = &world.spheres;
    let centres: Vec<Vec3> = (0..world.bodies.len()).map(|b| world.body_centre(b)).collect();
    let mut kinetic = Mat3::zeros();
    for (b, body) in world.bodies.list.iter().enumerate() {
        let fluctuation = frame.fluctuation(&centres[b], &world.body_velocity(b));
        kinetic += fluctuation * fluctuation.transpose() * body.mass(s);
    }
    let mut collisional = Mat3::zeros();
    for contact in simulation.touching() {
        let (i, j) = (contact.i as usize, contact.j as usize);
        let (p, q) = (s.body[i] as usize, s.body[j] as usize);
        let branch = contact.displacement + world.space.displacement(&centres[p], &s.position[i])
            - world.space.displacement(&centres[q], &s.position[j]);
        collisional += branch * contact.force.transpose();
    }
    StressTensor { kinetic: kinetic / frame.volume, collisional: collisional / frame.volume }
}

/// The per-sphere virial of the simulation's present state: sphere fluctuations, the contacts of the last
/// force evaluation, and the bonds re-evaluated (on copies of their states) at the present state.
pub fn sphere_virial<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>>(
    simulation: &Simulation<S, C, B, H>,
    frame: &ShearFrame,
) -> SphereVirial {
    let world = &simulation.world;
    let s = &world.spheres;
    let mut kinetic = Mat3::zeros();
    for k in 0..s.len() {
        let fluctuation = frame.fluctuation(&s.position[k], &s.velocity[k]);
        kinetic += fluctuation * fluctuation.transpose() * s.mass[k];
    }
    let contact = simulation.touching().fold(Mat3::zeros(), |sum, c| sum + c.displacement * c.force.transpose());
    let bonds = &simulation.bonds;
    let mut bond = Mat3::zeros();
    for (b, &(i, j)) in bonds.pairs.iter().enumerate() {
        if bonds.broken[b] {
            continue;
        }
        // Time step zero: the stored loads are returned without an increment (dampers see the present
        // velocities).
        let kinematics = bond_kinematics(world, i as usize, j as usize, 0.0);
        let response = simulation.bond_law.evaluate(&bonds.properties[b], &kinematics, &mut bonds.states[b].clone());
        if !response.broken {
            // The law's `d = x_j - x_i`; the virial's branch vector is `x_i - x_j`.
            bond -= kinematics.displacement * response.force_on_i.transpose();
        }
    }
    SphereVirial { kinetic: kinetic / frame.volume, contact: contact / frame.volume, bond: bond / frame.volume }
}
