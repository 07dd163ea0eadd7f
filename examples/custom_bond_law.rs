//! A researcher's bond law, written outside `dem-bond` with its public toolkit and run in a
//! `dem_integrate::Simulation` through the same generic path as the built-in laws.
//!
//! The law is an axial spring with a dashpot of its own: `F_n = K_n (|d| - l_b)` along the bond axis, no
//! shear, twisting or bending resistance, and a dashpot `c v_n` whose coefficient is the law's (not the
//! material's Eqs. 9–12). It reuses [`BondCentre`] (kinematics at the bond centre), [`ElasticLoads`]
//! (breakage against the bond's strength, application at the centre, Eq. 16 energy) and
//! [`DamperLoads::applied`] (the dashpot's part, which the engine books in its energy ledger).
//!
//! Two equal spheres joined by one such bond, pulled apart by 1 % of the rest length and released,
//! vibrate axially as one damped oscillator of reduced mass `m* = m/2`:
//! `omega_0 = sqrt(K_n / m*)`, `zeta = c / (2 sqrt(m* K_n))`, period `T = 2 pi / (omega_0 sqrt(1 - zeta^2))`,
//! and successive stretches shrink by `exp(-zeta omega_0 T)`. The example prints both, measured and in
//! theory, and the energy ledger's balance.
//!
//! Run with `cargo run --example custom_bond_law` (an example of the facade package `dem`: it runs a whole
//! simulation, so it lives above the law crates, which import nothing above them).

use dem_bond::{BondCentre, BondKinematics, BondLaw, BondProperties, BondResponse, DamperLoads, ElasticLoads};
use dem_core::{Bodies, BodyKind, BondMaterial, ContactMaterial, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Bonds, Simulation, World};
use serde::{Deserialize, Serialize};

/// An axial spring with its own dashpot.
#[derive(Clone, Copy, Debug)]
struct DampedAxialSpring {
    /// Dashpot coefficient `c`, N s/m.
    dashpot: f64,
}

/// What the bond remembers: only whether it has broken.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
struct AxialState {
    broken: bool,
}

impl BondLaw for DampedAxialSpring {
    type State = AxialState;
    /// A total law along the axis: it never reads the spheres' orientations (the engine then skips them).
    const USES_ORIENTATION: bool = false;

    /// The dashpot is the law's, whatever the material's damping ratio: the engine books its work.
    fn is_damped(&self, _properties: &BondProperties) -> bool {
        self.dashpot != 0.0
    }

    fn new_state(&self, _properties: &BondProperties, _kinematics: &BondKinematics) -> AxialState {
        AxialState::default()
    }

    fn evaluate(
        &self,
        properties: &BondProperties,
        kinematics: &BondKinematics,
        state: &mut AxialState,
    ) -> BondResponse {
        if state.broken {
            return BondResponse::BROKEN;
        }
        let centre = BondCentre::new(kinematics);
        let loads = ElasticLoads {
            normal_force: properties.normal_stiffness * (centre.length - properties.rest_length),
            ..ElasticLoads::default()
        };
        if loads.failure(properties).is_some() {
            state.broken = true;
            return BondResponse::BROKEN;
        }
        // The dashpot pulls i toward j while the bond stretches (v_n > 0), and removes c v_n^2.
        let dashpot_force = centre.axis * (self.dashpot * centre.normal_velocity);
        let dampers = DamperLoads::applied(
            &centre,
            dashpot_force,
            Vec3::zeros(),
            self.dashpot * centre.normal_velocity * centre.normal_velocity,
        );
        loads.response_with_dampers(properties, &centre, dampers)
    }
}

fn main() {
    let (radius, density) = (0.5e-3, 2500.0);
    // Two touching spheres along x, one body (flexible), so that they never touch by contact.
    let (mut spheres, mut bodies) = (Spheres::with_capacity(2), Bodies::default());
    let body = bodies.push(2, BodyKind::Flexible);
    spheres.push(Vec3::new(-radius, 0.0, 0.0), radius, density, body);
    spheres.push(Vec3::new(radius, 0.0, 0.0), radius, density, body);
    let world = World::new(spheres, bodies, OpenSpace);
    // E_b = 1e8 Pa; the material's damping ratio is 0: the law brings its own dashpot.
    let material = BondMaterial::new(1e8, 0.3, 0.0).expect("a valid bond material");
    let stiffness = BondProperties::touching_equal_spheres(&material, radius, density).normal_stiffness;
    let reduced_mass = 0.5 * world.spheres.mass[0];
    let zeta = 0.05;
    let law = DampedAxialSpring { dashpot: 2.0 * zeta * (reduced_mass * stiffness).sqrt() };
    let bonds = Bonds::chain_flexible_bodies(&law, &world, &material);
    let omega_0 = (stiffness / reduced_mass).sqrt();
    let period = 2.0 * std::f64::consts::PI / (omega_0 * (1.0 - zeta * zeta).sqrt());
    let contact = ContactMaterial::new(1e8, 0.3, 0.0, 0.1).expect("a valid contact material");
    let advice = bonds.time_step_advice(&world, Some(&contact), 1.0);
    let dt = advice.recommended.min(period / 1000.0);
    let mut sim = Simulation::new(world, dem_contact::frictionless_hertz(&contact), law, bonds, dt);
    // Stretch the bond by 1 % of its rest length, symmetrically, and let go.
    let stretch = 0.01 * 2.0 * radius;
    sim.world.spheres.position[0].x -= 0.5 * stretch;
    sim.world.spheres.position[1].x += 0.5 * stretch;
    sim.prepare().expect("loads at the start");
    let initial = sim.energy().total();

    let elongation = |sim: &Simulation<OpenSpace, _, DampedAxialSpring>| {
        let s = &sim.world.spheres;
        (s.position[1] - s.position[0]).norm() - 2.0 * radius
    };
    let (mut crossings, mut peaks) = (Vec::new(), Vec::new());
    let (mut before, mut now) = (elongation(&sim), elongation(&sim));
    for n in 1..=(6.0 * period / dt) as u64 {
        sim.step().expect("a stable step");
        let next = elongation(&sim);
        if now > 0.0 && now >= before && now > next {
            peaks.push(now);
        }
        if now > 0.0 && next <= 0.0 {
            crossings.push((n as f64 - 1.0 + now / (now - next)) * dt);
        }
        (before, now) = (now, next);
    }
    let measured_period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let measured_decay = (peaks[peaks.len() - 1] / peaks[0]).powf(1.0 / (peaks.len() - 1) as f64);
    let ledger = sim.energy();
    println!(
        "custom bond law: axial spring K_n = {stiffness:.4e} N/m with its own dashpot c = {:.4e} N s/m",
        law.dashpot
    );
    println!(
        "time step {dt:.3e} s ({:.0} steps per period; advisor's stable limit {:.3e} s)",
        period / dt,
        advice.stable.limit
    );
    println!(
        "axial period:     measured {measured_period:.6e} s, theory {period:.6e} s (ratio {:.6})",
        measured_period / period
    );
    println!(
        "decay per period: measured {measured_decay:.6}, theory {:.6} (zeta = {zeta})",
        (-zeta * omega_0 * period).exp()
    );
    println!(
        "energy: kinetic + bond {:.4e} J, dissipated by the law's dashpot {:.4e} J, total drift {:.2e} of the initial {:.4e} J",
        ledger.kinetic() + ledger.bond_potential,
        ledger.dissipated_bond,
        (ledger.total() - initial) / initial,
        initial
    );
}
