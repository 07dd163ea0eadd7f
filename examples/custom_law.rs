//! A researcher's new contact laws, defined outside the crate and run through the same generic paths as
//! the built-in laws:
//!
//! 1. a power-law normal spring `F_n = k delta^p` (p = 1 is Hooke, p = 3/2 Hertz-like), composed with the
//!    paper's damping in a [`ContactModel`], run on a two-sphere impact and calibrated to a restitution of
//!    0.9;
//! 2. a whole [`ContactLaw`] written from scratch: a linear spring `k delta` with a dashpot of constant
//!    coefficient `c` and a history-free, capped viscous friction `F_t = -min(gamma |v_t|, mu F_n) t`,
//!    run in a `dem_integrate::Simulation`, between two spheres and between a sphere and a wall. Its
//!    normal restitution is the linear spring–dashpot's `exp(-pi zeta / sqrt(1 - zeta^2))` with
//!    `zeta = c / (2 sqrt(m* k))`: `m* = m/2` for two equal spheres, `m* = m` on a wall, so the same law
//!    restitutes differently in the two, and the example prints both against theory.
//!
//! Run with `cargo run --example custom_law` (an example of the facade package `dem`: it runs a whole
//! simulation, so it lives above the law crates, which import nothing above them).

use dem_contact::{
    ContactGeometry, ContactLaw, ContactModel, ContactResponse, NoTangential, NormalLaw, NormalResponse,
    TwoSphereCollision, ViscousDamping, calibrate_damping, collide_two_spheres, linear_restitution,
};
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::{OpenSpace, Wall};
use dem_integrate::{Bonds, Simulation, WallSet, World};

/// Power-law normal spring `F_n = k delta^p`, `K_n = p k delta^(p-1)`, `U_n = k delta^(p+1) / (p + 1)`.
#[derive(Clone, Copy, Debug)]
struct PowerLaw {
    /// Prefactor `k`, N/m^p.
    prefactor: f64,
    /// Exponent `p >= 1`.
    exponent: f64,
}

impl NormalLaw for PowerLaw {
    fn evaluate(&self, overlap: f64, _effective_radius: f64) -> NormalResponse {
        let force = self.prefactor * overlap.powf(self.exponent);
        NormalResponse {
            force,
            stiffness: self.exponent * force / overlap,
            elastic_energy: force * overlap / (self.exponent + 1.0),
        }
    }
}

/// A whole contact law: linear spring, constant dashpot, capped viscous friction; no history.
#[derive(Clone, Copy, Debug)]
struct LinearViscous {
    /// Spring stiffness `k`, N/m.
    stiffness: f64,
    /// Normal dashpot `c`, N s/m.
    dashpot: f64,
    /// Tangential viscosity `gamma`, N s/m.
    viscosity: f64,
    /// Friction coefficient `mu` capping the tangential force.
    friction: f64,
}

impl ContactLaw for LinearViscous {
    type History = ();
    const KEEPS_HISTORY: bool = false;

    fn evaluate(&self, geometry: &ContactGeometry, _history: &mut ()) -> ContactResponse {
        let v_n = geometry.normal_velocity();
        let elastic = self.stiffness * geometry.overlap;
        let normal = elastic - self.dashpot * v_n;
        let v_t = geometry.tangential_velocity();
        let speed = v_t.norm();
        let tangential = (self.viscosity * speed).min(self.friction * elastic.max(0.0));
        let friction = if speed > 0.0 { -v_t * (tangential / speed) } else { Vec3::zeros() };
        // Dashpot and viscous friction are both velocity forces: the engine books their work over the kicks.
        let dissipative_force = -geometry.normal * (self.dashpot * v_n) + friction;
        ContactResponse {
            force: geometry.normal * normal + friction,
            couple: Vec3::zeros(),
            elastic_energy: 0.5 * elastic * geometry.overlap,
            dissipation_power: self.dashpot * v_n * v_n + tangential * speed,
            dissipative_force,
        }
    }

    fn normal_stiffness(&self, _overlap: f64, _effective_radius: f64) -> f64 {
        self.stiffness
    }
}

/// The normal restitution of two spheres meeting head-on at `speed` through `law`, run in a simulation.
fn two_sphere_restitution(law: LinearViscous, radius: f64, speed: f64, time_step: f64) -> f64 {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(2), Bodies::default());
    for (x, v) in [(-radius - 1e-7, speed / 2.0), (radius + 1e-7, -speed / 2.0)] {
        let body = bodies.push(1, BodyKind::Flexible);
        let s = spheres.push(Vec3::new(x, 0.0, 0.0), radius, 2500.0, body);
        spheres.velocity[s] = Vec3::new(v, 0.0, 0.0);
    }
    let world = World::new(spheres, bodies, OpenSpace);
    let mut sim = Simulation::new(world, law, dem_bond::PotyondyCundall, Bonds::new(), time_step);
    run_until_apart(|| {
        sim.step().expect("a stable step");
        sim.touching().next().is_some()
    });
    let v = &sim.world.spheres.velocity;
    (v[1].x - v[0].x) / speed
}

/// The normal restitution of a sphere thrown at a floor at `speed` through `law` as a wall law.
fn wall_restitution(law: LinearViscous, radius: f64, speed: f64, time_step: f64) -> f64 {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(1), Bodies::default());
    let body = bodies.push(1, BodyKind::Flexible);
    let s = spheres.push(Vec3::new(0.0, 0.0, radius + 1e-7), radius, 2500.0, body);
    spheres.velocity[s] = Vec3::new(0.2 * speed, 0.0, -speed);
    let floor = Wall::plane(Vec3::zeros(), Vec3::z()).expect("a plane");
    let world = World::new(spheres, bodies, OpenSpace);
    let mut sim = Simulation::new(world, law, dem_bond::PotyondyCundall, Bonds::new(), time_step)
        .with_walls(WallSet::new().with(floor, law));
    run_until_apart(|| {
        sim.step().expect("a stable step");
        sim.walls().any(|(_, load)| load.touching > 0)
    });
    sim.world.spheres.velocity[0].z / speed
}

/// Steps until a contact has been made and released.
fn run_until_apart(mut step_touching: impl FnMut() -> bool) {
    let mut touched = false;
    for _ in 0..10_000_000 {
        let touching = step_touching();
        touched |= touching;
        if touched && !touching {
            return;
        }
    }
    panic!("the contact never ended");
}

fn main() {
    let radius = 0.5e-3;
    let mass = dem_core::sphere_mass(2500.0, radius);
    let law = |damping_ratio| ContactModel {
        normal: PowerLaw { prefactor: 5.0e5, exponent: 1.4 },
        damping: ViscousDamping { damping_ratio },
        tangential: NoTangential,
    };
    const { assert!(!<ContactModel<PowerLaw, ViscousDamping> as ContactLaw>::KEEPS_HISTORY) };
    let impact = TwoSphereCollision {
        radius_i: radius,
        radius_j: radius,
        mass_i: mass,
        mass_j: mass,
        normal_speed: 1.0,
        tangential_speed: 0.0,
        time_step: 2e-7,
        max_steps: 1_000_000,
    };
    let undamped = collide_two_spheres(&law(0.0), &impact).expect("the spheres separate");
    println!(
        "undamped: contact time {:.4e} s over {} steps, peak overlap {:.4e} m, restitution {:.5}",
        undamped.contact_time, undamped.steps, undamped.peak_overlap, undamped.restitution
    );
    let calibration = calibrate_damping(0.9, (0.0, 0.5), 1e-7, |beta| {
        collide_two_spheres(&law(beta), &impact).map(|outcome| outcome.restitution)
    })
    .expect("the bracket holds the target");
    println!(
        "restitution 0.9 needs beta = {:.5} (COR {:.6}, {} collisions)",
        calibration.damping_ratio, calibration.restitution, calibration.evaluations
    );

    // 2. The whole law, in a simulation: between two spheres (m* = m/2) and on a wall (m* = m).
    let law = LinearViscous { stiffness: 2e3, dashpot: 4e-3, viscosity: 0.05, friction: 0.3 };
    let pair_mass = 0.5 * mass;
    let time_step = std::f64::consts::PI * (pair_mass / law.stiffness).sqrt() / 2000.0;
    for (what, effective_mass, measured) in [
        ("two spheres", pair_mass, two_sphere_restitution(law, radius, 1.0, time_step)),
        ("sphere on a wall", mass, wall_restitution(law, radius, 1.0, time_step)),
    ] {
        let zeta = law.dashpot / (2.0 * (effective_mass * law.stiffness).sqrt());
        println!(
            "linear-viscous law, {what}: restitution {measured:.5}, theory {:.5} (zeta = {zeta:.4})",
            linear_restitution(zeta)
        );
    }
}
