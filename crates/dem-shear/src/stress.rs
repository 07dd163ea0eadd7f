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
//! Each sum is exact ([`ExactSum`]), so that the stress of a domain decomposed over ranks, summed part by
//! part, has the bits of the whole's.
//!
//! In steady shear only `xx, yy, zz` and `xy = yx` are non-zero on average; `tau = -P_xy > 0` for
//! `gamma_dot > 0`.

use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{ExactAccumulator, ExactSum, Mat3, Vec3};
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

/// A 3×3 tensor as nine exact sums, entry `(r, c)` at `3 r + c`: a stress summed over what each part of a
/// decomposed domain owns, whose parts merge into the whole's bits.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TensorSum {
    entries: [ExactSum; 9],
}

impl TensorSum {
    /// Adds another part's sum.
    pub fn merge(&mut self, other: &TensorSum) {
        self.entries.iter_mut().zip(&other.entries).for_each(|(a, b)| a.merge(b));
    }

    /// The sum, each entry rounded once, over `volume`.
    pub fn over(&self, volume: f64) -> Mat3 {
        Mat3::from_fn(|r, c| self.entries[3 * r + c].value() / volume)
    }
}

/// The running form of a [`TensorSum`] for one pass (a register addition per term).
#[derive(Default)]
struct TensorAccumulator {
    entries: [ExactAccumulator; 9],
}

impl TensorAccumulator {
    /// Adds `a (x) b`.
    fn add_outer(&mut self, a: &Vec3, b: &Vec3) {
        for (k, entry) in self.entries.iter_mut().enumerate() {
            entry.add(a[k / 3] * b[k % 3]);
        }
    }

    /// Adds `(a (x) a) m`.
    fn add_weighted_square(&mut self, a: &Vec3, m: f64) {
        for (k, entry) in self.entries.iter_mut().enumerate() {
            entry.add(a[k / 3] * a[k % 3] * m);
        }
    }

    fn sum(self) -> TensorSum {
        TensorSum { entries: self.entries.map(ExactAccumulator::sum) }
    }
}

/// The per-rod stress's sums over what a simulation owns (all of it, or one part's share), before the
/// volume: `sum m v' (x) v'` and `sum r (x) F`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StressSums {
    pub kinetic: TensorSum,
    pub collisional: TensorSum,
}

impl StressSums {
    /// Adds another part's sums.
    pub fn merge(&mut self, other: &StressSums) {
        self.kinetic.merge(&other.kinetic);
        self.collisional.merge(&other.collisional);
    }

    /// The stress of the frame's volume, Pa.
    pub fn stress(&self, frame: &ShearFrame) -> StressTensor {
        StressTensor { kinetic: self.kinetic.over(frame.volume), collisional: self.collisional.over(frame.volume) }
    }
}

/// The per-sphere virial's sums over what a simulation owns, before the volume.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VirialSums {
    pub kinetic: TensorSum,
    pub contact: TensorSum,
    pub bond: TensorSum,
}

impl VirialSums {
    /// Adds another part's sums.
    pub fn merge(&mut self, other: &VirialSums) {
        self.kinetic.merge(&other.kinetic);
        self.contact.merge(&other.contact);
        self.bond.merge(&other.bond);
    }

    /// The virial of the frame's volume, Pa.
    pub fn virial(&self, frame: &ShearFrame) -> SphereVirial {
        SphereVirial {
            kinetic: self.kinetic.over(frame.volume),
            contact: self.contact.over(frame.volume),
            bond: self.bond.over(frame.volume),
        }
    }
}

/// The per-rod stress of the simulation's present state (contacts of its last force evaluation).
pub fn rod_stress<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>>(
    simulation: &Simulation<S, C, B, H>,
    frame: &ShearFrame,
) -> StressTensor {
    rod_stress_sums(simulation, frame).stress(frame)
}

/// The per-rod stress's exact sums over the bodies the simulation owns and their contacts. A contact's
/// `r_pq (x) F` is booked as three terms, each by the owner of what it needs: `d_ij (x) F` with the pair
/// (sphere `i`'s owner, as the energies book it), `(X_p - x_i) (x) F` with rod `p` and `-(X_q - x_j) (x) F`
/// with rod `q` (a body is owned whole, and an own sphere's part holds every pair it touches), so that no
/// part needs the centre of a rod it does not own.
pub fn rod_stress_sums<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>>(
    simulation: &Simulation<S, C, B, H>,
    frame: &ShearFrame,
) -> StressSums {
    let world = &simulation.world;
    let (s, owned) = (&world.spheres, simulation.owned());
    let own_body = |body: &dem_core::Body| owned[body.first];
    let centres: Vec<Vec3> = (world.bodies.list.iter().enumerate())
        .map(|(b, body)| if own_body(body) { world.body_centre(b) } else { Vec3::zeros() })
        .collect();
    let mut kinetic = TensorAccumulator::default();
    for (b, body) in world.bodies.list.iter().enumerate().filter(|(_, body)| own_body(body)) {
        let fluctuation = frame.fluctuation(&centres[b], &world.body_velocity(b));
        kinetic.add_weighted_square(&fluctuation, body.mass(s));
    }
    let mut collisional = TensorAccumulator::default();
    for contact in simulation.touching() {
        let (i, j) = (contact.i as usize, contact.j as usize);
        if owned[i] {
            let p = s.body[i] as usize;
            collisional.add_outer(&contact.displacement, &contact.force);
            collisional.add_outer(&world.space.displacement(&centres[p], &s.position[i]), &contact.force);
        }
        if owned[j] {
            let q = s.body[j] as usize;
            collisional.add_outer(&-world.space.displacement(&centres[q], &s.position[j]), &contact.force);
        }
    }
    StressSums { kinetic: kinetic.sum(), collisional: collisional.sum() }
}

/// The per-sphere virial of the simulation's present state: sphere fluctuations, the contacts of the last
/// force evaluation, and the bonds re-evaluated (on copies of their states) at the present state.
pub fn sphere_virial<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>>(
    simulation: &Simulation<S, C, B, H>,
    frame: &ShearFrame,
) -> SphereVirial {
    sphere_virial_sums(simulation, frame).virial(frame)
}

/// The per-sphere virial's exact sums over the spheres the simulation owns, the pairs booked with them
/// (sphere `i`'s owner) and the bonds of its rods.
pub fn sphere_virial_sums<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>>(
    simulation: &Simulation<S, C, B, H>,
    frame: &ShearFrame,
) -> VirialSums {
    let world = &simulation.world;
    let (s, owned) = (&world.spheres, simulation.owned());
    let mut kinetic = TensorAccumulator::default();
    for k in (0..s.len()).filter(|&k| owned[k]) {
        kinetic.add_weighted_square(&frame.fluctuation(&s.position[k], &s.velocity[k]), s.mass[k]);
    }
    let mut contact = TensorAccumulator::default();
    for c in simulation.touching().filter(|c| owned[c.i as usize]) {
        contact.add_outer(&c.displacement, &c.force);
    }
    let bonds = &simulation.bonds;
    let mut bond = TensorAccumulator::default();
    for (b, &(i, j)) in bonds.pairs.iter().enumerate() {
        if bonds.broken[b] || !owned[i as usize] {
            continue;
        }
        // Time step zero: the stored loads are returned without an increment (dampers see the present
        // velocities).
        let kinematics = bond_kinematics(world, i as usize, j as usize, 0.0);
        let response = simulation.bond_law.evaluate(&bonds.properties[b], &kinematics, &mut bonds.states[b].clone());
        if !response.broken {
            // The law's `d = x_j - x_i`; the virial's branch vector is `x_i - x_j`.
            bond.add_outer(&-kinematics.displacement, &response.force_on_i);
        }
    }
    VirialSums { kinetic: kinetic.sum(), contact: contact.sum(), bond: bond.sum() }
}
