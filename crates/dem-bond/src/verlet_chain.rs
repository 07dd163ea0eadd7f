//! A small velocity-Verlet integrator over one chain of bonded spheres, for the crate's tests and benches
//! (the engine's integrator lives in `dem-integrate`).
//!
//! One step of length `dt`, spheres free unless `fixed`:
//!
//! 1. half kick `v += F dt/(2 m)`, `w += M dt/(2 J)` with the loads of the last evaluation;
//! 2. drift `x += v dt`, `q = exp(w dt) q` (world-frame angular velocity, isotropic spheres: no gyroscopic
//!    term);
//! 3. the bonds are evaluated at the new positions with the half-step velocities, so an incremental law's
//!    `K v dt` is exactly the drift of step 2 and its dampers use the lagged velocity;
//! 4. half kick with the new loads.
//!
//! Optional background damping `-gamma m v`, `-gamma J w` (rate `gamma`, 1/s) relaxes a chain to a static
//! state: with `gamma = 2 omega_1` every mode decays like `exp(-omega_1 t)`.

use crate::{BondKinematics, BondLaw, BondProperties};
use dem_core::{BondMaterial, Quat, Vec3, sphere_inertia, sphere_mass};

/// A bond of the chain: its spheres, constants and state.
#[derive(Clone, Debug)]
pub struct ChainBond<S> {
    /// First sphere.
    pub i: usize,
    /// Second sphere.
    pub j: usize,
    /// Constants.
    pub properties: BondProperties,
    /// State of the law.
    pub state: S,
}

/// Spheres joined by bonds of one law, with their loads.
#[derive(Clone, Debug)]
pub struct Chain<L: BondLaw> {
    /// The bond law.
    pub law: L,
    /// Centres `x`, m.
    pub position: Vec<Vec3>,
    /// Velocities `v`, m/s.
    pub velocity: Vec<Vec3>,
    /// Angular velocities `w` (world frame), rad/s.
    pub angular_velocity: Vec<Vec3>,
    /// Orientations `q`.
    pub orientation: Vec<Quat>,
    /// Masses `m`, kg.
    pub mass: Vec<f64>,
    /// Moments of inertia `J`, kg m².
    pub inertia: Vec<f64>,
    /// Spheres held still (a clamp).
    pub fixed: Vec<bool>,
    /// Constant external forces, N.
    pub external_force: Vec<Vec3>,
    /// Background damping rate `gamma`, 1/s.
    pub background_damping: f64,
    /// The bonds.
    pub bonds: Vec<ChainBond<L::State>>,
    /// Loads of the last evaluation, N and N m.
    pub force: Vec<Vec3>,
    /// Moments of the last evaluation, N m.
    pub torque: Vec<Vec3>,
    /// Stored energy of all bonds at the last evaluation, J.
    pub potential_energy: f64,
    /// Power removed by the bond dampers at the last evaluation, W.
    pub dissipation_power: f64,
    primed: bool,
}

impl<L: BondLaw> Chain<L> {
    /// `count` touching spheres of `radius` and `density` along the unit `direction` from the origin, at
    /// rest, each joined to the next by a bond of `material` (`l_b = 2 r`).
    pub fn straight(law: L, material: &BondMaterial, count: usize, radius: f64, density: f64, direction: Vec3) -> Self {
        let mass = sphere_mass(density, radius);
        let mut chain = Self {
            law,
            position: (0..count).map(|k| direction * (2.0 * radius * k as f64)).collect(),
            velocity: vec![Vec3::zeros(); count],
            angular_velocity: vec![Vec3::zeros(); count],
            orientation: vec![Quat::identity(); count],
            mass: vec![mass; count],
            inertia: vec![sphere_inertia(mass, radius); count],
            fixed: vec![false; count],
            external_force: vec![Vec3::zeros(); count],
            background_damping: 0.0,
            bonds: Vec::with_capacity(count.saturating_sub(1)),
            force: vec![Vec3::zeros(); count],
            torque: vec![Vec3::zeros(); count],
            potential_energy: 0.0,
            dissipation_power: 0.0,
            primed: false,
        };
        let properties = BondProperties::touching_equal_spheres(material, radius, density);
        for k in 1..count {
            chain.add_bond(k - 1, k, properties);
        }
        chain
    }

    /// Joins spheres `i` and `j` by a fresh, unstressed bond made from their current kinematics.
    pub fn add_bond(&mut self, i: usize, j: usize, properties: BondProperties) {
        let state = self.law.new_state(&properties, &self.kinematics(i, j, 0.0));
        self.bonds.push(ChainBond { i, j, properties, state });
    }

    /// What bond `(i, j)` sees, with the current velocities acting over `time_step`.
    pub fn kinematics(&self, i: usize, j: usize, time_step: f64) -> BondKinematics {
        BondKinematics {
            displacement: self.position[j] - self.position[i],
            velocity_i: self.velocity[i],
            velocity_j: self.velocity[j],
            angular_velocity_i: self.angular_velocity[i],
            angular_velocity_j: self.angular_velocity[j],
            orientation_i: self.orientation[i],
            orientation_j: self.orientation[j],
            time_step,
        }
    }

    /// Evaluates every load at the current state; the bonds advance over `time_step`.
    fn evaluate_loads(&mut self, time_step: f64) {
        self.potential_energy = 0.0;
        self.dissipation_power = 0.0;
        for s in 0..self.position.len() {
            self.force[s] = self.external_force[s] - self.velocity[s] * (self.background_damping * self.mass[s]);
            self.torque[s] = -self.angular_velocity[s] * (self.background_damping * self.inertia[s]);
        }
        for b in 0..self.bonds.len() {
            let (i, j) = (self.bonds[b].i, self.bonds[b].j);
            let kinematics = self.kinematics(i, j, time_step);
            let bond = &mut self.bonds[b];
            let response = self.law.evaluate(&bond.properties, &kinematics, &mut bond.state);
            self.force[i] += response.force_on_i;
            self.force[j] -= response.force_on_i;
            self.torque[i] += response.moment_on_i;
            self.torque[j] += response.moment_on_j;
            self.potential_energy += response.potential_energy;
            self.dissipation_power += response.dampers.dissipation_power;
        }
    }

    fn kick(&mut self, half_step: f64) {
        for s in (0..self.position.len()).filter(|&s| !self.fixed[s]) {
            self.velocity[s] += self.force[s] * (half_step / self.mass[s]);
            self.angular_velocity[s] += self.torque[s] * (half_step / self.inertia[s]);
        }
    }

    /// Advances the chain by one velocity-Verlet step of `dt`.
    pub fn step(&mut self, dt: f64) {
        if !self.primed {
            // Loads of the initial state; a zero time step leaves the bond states as they are.
            self.evaluate_loads(0.0);
            self.primed = true;
        }
        self.kick(0.5 * dt);
        for s in (0..self.position.len()).filter(|&s| !self.fixed[s]) {
            self.position[s] += self.velocity[s] * dt;
            self.orientation[s] = Quat::from_scaled_axis(self.angular_velocity[s] * dt) * self.orientation[s];
        }
        self.evaluate_loads(dt);
        self.kick(0.5 * dt);
    }

    /// Translational and rotational kinetic energy, `sum 1/2 m v^2 + 1/2 J w^2`, J.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.position.len())
            .map(|s| {
                0.5 * self.mass[s] * self.velocity[s].norm_squared()
                    + 0.5 * self.inertia[s] * self.angular_velocity[s].norm_squared()
            })
            .sum()
    }

    /// Kinetic plus stored energy, J (the stored energy is that of the last evaluation).
    pub fn total_energy(&self) -> f64 {
        self.kinetic_energy() + self.potential_energy
    }
}
