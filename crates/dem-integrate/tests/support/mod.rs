//! Shared scenes: straight rods of touching spheres (d = 1 mm, rho = 2500 kg/m³), the paper's materials,
//! the advisor's inputs for a simulation, and a small deterministic random source.

#![allow(dead_code, reason = "each test file uses a different part of the shared support")]

use dem_bond::{BondLaw, PotyondyCundall};
use dem_contact::ContactLaw;
use dem_core::{Bodies, BodyKind, BondMaterial, ContactMaterial, Spheres, Vec3};
use dem_geometry::Space;
use dem_integrate::{Bonds, Simulation, TimeStepAdvice, World};

/// Sphere radius, m (d = 1 mm).
pub const RADIUS: f64 = 5e-4;
/// Sphere density, kg/m³.
pub const DENSITY: f64 = 2500.0;

/// Appends a straight rod of `n` touching spheres centred at `centre` along unit `axis`, moving with
/// `velocity`; returns the body index.
pub fn push_rod(
    spheres: &mut Spheres,
    bodies: &mut Bodies,
    n: usize,
    centre: Vec3,
    axis: Vec3,
    velocity: Vec3,
    kind: BodyKind,
) -> u32 {
    let body = bodies.push(n, kind);
    let axis = axis.normalize();
    for k in 0..n {
        let offset = (k as f64 - 0.5 * (n as f64 - 1.0)) * 2.0 * RADIUS;
        let s = spheres.push(centre + axis * offset, RADIUS, DENSITY, body);
        spheres.velocity[s] = velocity;
    }
    body
}

/// One straight rod of `n` spheres along x, at rest, centred at the origin.
pub fn rod_world<S: Space>(n: usize, kind: BodyKind, space: S) -> World<S> {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(n), Bodies::default());
    push_rod(&mut spheres, &mut bodies, n, Vec3::zeros(), Vec3::x(), Vec3::zeros(), kind);
    World::new(spheres, bodies, space)
}

/// Bond material with `xi = 0.3`.
pub fn bond_material(youngs_modulus: f64, damping_ratio: f64) -> BondMaterial {
    BondMaterial::new(youngs_modulus, 0.3, damping_ratio).unwrap()
}

/// The reference contact material: `E = 1e8 Pa`, `nu = 0.3`, frictionless, damping ratio `beta_c`.
pub fn contact_material(damping_ratio: f64) -> ContactMaterial {
    ContactMaterial::new(1e8, 0.3, 0.0, damping_ratio).unwrap()
}

/// The advisor's answer for a world and its bonds.
pub fn advice<S: Space, B: BondLaw>(
    world: &World<S>,
    bonds: &Bonds<B>,
    contact: Option<&ContactMaterial>,
    impact_speed: f64,
) -> TimeStepAdvice {
    bonds.time_step_advice(world, contact, impact_speed)
}

/// Chains every flexible body of `world` with Potyondy–Cundall bonds of `material`.
pub fn chain(world: &World<impl Space>, material: &BondMaterial) -> Bonds<PotyondyCundall> {
    Bonds::chain_flexible_bodies(&PotyondyCundall, world, material)
}

/// A simulation of `world` with Potyondy–Cundall bonds.
pub fn simulation<S: Space, C: ContactLaw>(
    world: World<S>,
    contact_law: C,
    bonds: Bonds<PotyondyCundall>,
    time_step: f64,
) -> Simulation<S, C, PotyondyCundall> {
    Simulation::new(world, contact_law, PotyondyCundall, bonds, time_step)
}

/// Relative deviation `|a - b| / |b|`.
pub fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A small deterministic random source (SplitMix64), so that the scenes do not depend on a crate.
pub struct Random(u64);

impl Random {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[-1, 1)` per component.
    pub fn vector(&mut self) -> Vec3 {
        Vec3::new(2.0 * self.uniform() - 1.0, 2.0 * self.uniform() - 1.0, 2.0 * self.uniform() - 1.0)
    }
}

/// Gives every sphere of `world` a random velocity of up to `speed` per component and a random angular
/// velocity of up to `speed / RADIUS`, then removes each body's net momentum.
pub fn shake<S: Space>(world: &mut World<S>, speed: f64, random: &mut Random) {
    let s = &mut world.spheres;
    for k in 0..s.len() {
        s.velocity[k] = random.vector() * speed;
        s.angular_velocity[k] = random.vector() * (speed / RADIUS);
    }
    for body in &world.bodies.list {
        let mean = body.velocity(s);
        for k in body.spheres() {
            s.velocity[k] -= mean;
        }
    }
}

/// Runs `f` on a rayon pool of one thread: the small scenes here are dominated by the cost of waking
/// workers, and the result does not depend on the number of threads (see `determinism.rs`).
pub fn single_threaded<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(f)
}

/// One free sphere of the shared radius and density at `position`, moving at `velocity`, in `space`.
pub fn one_sphere<S: Space>(position: Vec3, velocity: Vec3, space: S) -> World<S> {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(1), Bodies::default());
    let body = bodies.push(1, BodyKind::Flexible);
    let s = spheres.push(position, RADIUS, DENSITY, body);
    spheres.velocity[s] = velocity;
    World::new(spheres, bodies, space)
}
