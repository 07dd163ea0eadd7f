//! The advisor's contact limits against measured stable steps: a rigid rod pressed at its end (the clump
//! mobility `1/M + lambda_max(S_k^T I^-1 S_k)`), and a sticking friction contact (the tangential spring).
//!
//! Each scene is a linear-ish oscillator: a body squeezed between two spheres held still (by a hook, so
//! that they are infinitely heavy) with the same Hertz overlap `delta_0` on both sides, so the preload
//! cancels and a small perturbation oscillates about a fixed state with stiffness `2 K(delta_0)`. The
//! largest step that stays bounded is found by bisection.

use crate::support::{DENSITY, RADIUS, push_rod, single_threaded};
use dem_contact::{ContactLaw, frictionless_hertz, hertz_mindlin};
use dem_core::{Bodies, BodyKind, ContactMaterial, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Bonds, Guard, Simulation, StepHook, World, contact_mobility};

/// Overlap of each held sphere with the squeezed one, m (0.4 % of the radius).
const OVERLAP: f64 = 2e-6;
const DIAMETER: f64 = 2.0 * RADIUS;

/// Holds spheres still at their places.
struct Hold(Vec<(usize, Vec3)>);

impl StepHook<OpenSpace> for Hold {
    fn before_forces(&mut self, world: &mut World<OpenSpace>) {
        for &(k, position) in &self.0 {
            world.spheres.position[k] = position;
            world.spheres.velocity[k] = Vec3::zeros();
            world.spheres.angular_velocity[k] = Vec3::zeros();
        }
    }
}

/// Appends two held spheres on either side of `centre` along `direction`, each overlapping a sphere there
/// by `OVERLAP`; returns the hook that holds them.
fn squeeze(spheres: &mut Spheres, bodies: &mut Bodies, centre: Vec3, direction: Vec3) -> Hold {
    let mut held = Vec::new();
    for side in [1.0, -1.0] {
        let position = centre + direction * side * (DIAMETER - OVERLAP);
        let body = bodies.push(1, BodyKind::Flexible);
        held.push((spheres.push(position, RADIUS, DENSITY, body), position));
    }
    Hold(held)
}

/// Hertz tangent stiffness `2 E* sqrt(R* delta)` of one held contact, N/m.
fn hertz_stiffness(material: &ContactMaterial) -> f64 {
    2.0 * material.effective_modulus(material) * (0.5 * RADIUS * OVERLAP).sqrt()
}

/// Runs `steps` steps of `dt`; true while `size` of the world stays below `bound`. Every clump is kept
/// from moving along x (its centre's x and velocity reset after each step).
fn bounded<C: ContactLaw>(
    world: World<OpenSpace>,
    law: C,
    hold: Hold,
    dt: f64,
    steps: u64,
    size: impl Fn(&World<OpenSpace>) -> f64,
    bound: f64,
) -> bool {
    // The held spheres are kicked and reset every step, so the energy ledger is not this scene's energy:
    // no energy guard; boundedness is judged from the motion.
    let guard = Guard { energy_growth_factor: None, energy_check_interval: 50 };
    let mut sim =
        Simulation::with_hook(world, law, dem_bond::PotyondyCundall, Bonds::new(), dt, hold).with_guard(guard);
    let slides: Vec<f64> = sim.clumps.list.iter().map(|c| c.centre.x).collect();
    for _ in 0..steps {
        if sim.step().is_err() {
            return false;
        }
        // A NaN size is not bounded either.
        if size(&sim.world).partial_cmp(&bound) != Some(std::cmp::Ordering::Less) {
            return false;
        }
        for (clump, &x) in sim.clumps.list.iter_mut().zip(&slides) {
            clump.centre.x = x;
            clump.velocity.x = 0.0;
        }
    }
    true
}

/// The limit in `[low, high]` where `stable` stops holding, by bisection to 0.05 %: the largest step
/// found stable and the smallest found unstable.
fn stable_step_bracket(mut low: f64, mut high: f64, stable: impl Fn(f64) -> bool) -> (f64, f64) {
    assert!(stable(low) && !stable(high), "the bracket [{low:e}, {high:e}] does not hold the limit");
    while high - low > 5e-4 * low {
        let middle = 0.5 * (low + high);
        if stable(middle) { low = middle } else { high = middle }
    }
    (low, high)
}

/// A 6-sphere rigid rod along x whose end sphere (at `2.5 d`) is squeezed across the rod (along y) and
/// displaced by `1e-3 OVERLAP`: the rod turns and shifts about the contact, the worst direction of the
/// clump's mobility. Returns the world, the hook and the end sphere. (Squeezed so, the rod is pressed out
/// along its axis, a seed between two fingers, growing ten-fold every ~100 steps from round-off: `bounded`
/// guides every clump along x, as a massless slide would. Held spheres pushing on the rod's two ends
/// instead make it buckle about the squeezed end.)
fn squeezed_rod() -> (World<OpenSpace>, Hold, usize) {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(8), Bodies::default());
    push_rod(&mut spheres, &mut bodies, 6, Vec3::y() * 1e-3 * OVERLAP, Vec3::x(), Vec3::zeros(), BodyKind::Rigid);
    let hold = squeeze(&mut spheres, &mut bodies, Vec3::x() * 2.5 * DIAMETER, Vec3::y());
    (World::new(spheres, bodies, OpenSpace), hold, 5)
}

#[test]
fn rigid_rod_pressed_at_its_end_is_stable_up_to_the_advisors_clump_mobility() {
    let material = ContactMaterial::new(1e8, 0.3, 0.0, 0.0).unwrap();
    let (world, _, end) = squeezed_rod();
    let mobility = contact_mobility(&world.bodies.list[0], &world.spheres, &|a, b| a - b).normal;
    let mass = world.spheres.mass[0];
    // The held spheres do not move: the oscillator is the two contacts on the rod's end alone.
    let advised = 2.0 / (2.0 * hertz_stiffness(&material) * mobility).sqrt();
    let run = |dt: f64| {
        let (world, hold, _) = squeezed_rod();
        // Stable: velocity Verlet keeps the oscillation within its start (the end starts at rest, 1e-3
        // OVERLAP off centre) up to the scheme's factor 1/sqrt(1 - (omega dt/2)^2), < 10 below 0.995 of
        // the limit; unstable, it grows by e^2 or more per 100 steps there, far beyond 10 in 3000 steps.
        let size = move |w: &World<OpenSpace>| w.spheres.position[end].y.abs();
        bounded(world, frictionless_hertz(&material), hold, dt, 3000, size, 1e-2 * OVERLAP)
    };
    let (stable, unstable) = single_threaded(|| stable_step_bracket(0.5 * advised, 2.0 * advised, run));
    println!(
        "rod end mobility {:.4}/m_s (a free sphere: 1/m_s); advised {advised:.4e} s, measured limit in \
         [{stable:.4e}, {unstable:.4e}] s, measured/advised {:.4}-{:.4}",
        mobility * mass,
        stable / advised,
        unstable / advised
    );
    // The mobility is exact for this contact (normal across the rod at its end, 1/M + r^2/I_perp =
    // 0.512/m_s), so the advised limit for it is the true one: no step the advisor allows is unstable
    // (it is below the smallest step measured unstable), and it is not far below the largest measured
    // stable: 1 % covers the bisection's 0.05 % and the Hertz spring's change over the amplitude (1 % of
    // the overlap at most, 0.5 % in K). In a scene the advisor is more careful than this: it takes both
    // sides of a contact as mobile and the stiffness at the peak overlap of an impact. The former surface
    // mass 1/M + reach^2/I_min (15/m_s) gave a limit 5.4 times too short here.
    assert!(advised < unstable, "unstable at {unstable:e} s, below the advised {advised:e} s");
    assert!(advised > 0.99 * stable, "stable up to {stable:e} s, far above the advised {advised:e} s");
    // And the number itself: the rod's end is about twice as heavy as a free sphere.
    assert!((mobility * mass - 0.5120).abs() < 1e-4, "mobility {} / m_s", mobility * mass);
}

/// A free sphere squeezed between two held ones with sticking friction (mu = 1), turning at a small rate
/// about x: its contact points move along z and work the two Mindlin springs.
fn squeezed_sphere(spin: f64) -> (World<OpenSpace>, Hold) {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(3), Bodies::default());
    let body = bodies.push(1, BodyKind::Flexible);
    let free = spheres.push(Vec3::zeros(), RADIUS, DENSITY, body);
    spheres.angular_velocity[free] = Vec3::x() * spin;
    let hold = squeeze(&mut spheres, &mut bodies, Vec3::zeros(), Vec3::y());
    (World::new(spheres, bodies, OpenSpace), hold)
}

#[test]
fn sticking_friction_sets_a_shorter_limit_than_the_normal_contact() {
    let material = ContactMaterial::new(1e8, 0.3, 1.0, 0.0).unwrap();
    let (world, _) = squeezed_sphere(0.0);
    let (mass, inertia) = (world.spheres.mass[0], world.spheres.inertia[0]);
    let normal_stiffness = hertz_stiffness(&material);
    // Mindlin K_t = 8 G* a = (4 G*/E*) K_n, 0.82 K_n at nu = 0.3.
    let tangential_stiffness =
        4.0 * material.effective_shear_modulus(&material) / material.effective_modulus(&material) * normal_stiffness;
    let normal_limit = 2.0 / (2.0 * normal_stiffness / mass).sqrt();
    // The sphere rolling between the two held ones: both contact points move by R theta, omega^2 =
    // 2 K_t R^2/J; a single contact's point has the mobility 1/m + R^2/J (the advisor's) instead.
    let rolling_limit = 2.0 / (2.0 * tangential_stiffness * RADIUS * RADIUS / inertia).sqrt();
    let spin = 1e-9 / RADIUS;
    let run = |dt: f64| {
        let (world, hold) = squeezed_sphere(spin);
        // The spin starts at its largest and a stable run keeps it so (to the scheme's factor); the
        // spring stays far below the Coulomb cap (1e-9 m of slip against a cap of ~0.5 mu delta_0).
        let size = |w: &World<OpenSpace>| w.spheres.angular_velocity[0].norm();
        bounded(world, hertz_mindlin(&material), hold, dt, 3000, size, 10.0 * spin)
    };
    let (measured, _) = single_threaded(|| stable_step_bracket(0.5 * rolling_limit, 1.2 * normal_limit, run));
    println!(
        "sticking contact: normal limit {normal_limit:.4e} s, rolling limit {rolling_limit:.4e} s, measured \
         {measured:.4e} s ({:.4} of the rolling limit)",
        measured / rolling_limit
    );
    // The tangential spring, not the normal one, sets the limit: 1/1.44 of the normal one here (and
    // 1/1.70 for a single contact between two free spheres). 1 % as in the rod test.
    assert!(measured < 0.75 * normal_limit, "friction did not shorten the limit: {measured:e} s");
    assert!((measured / rolling_limit - 1.0).abs() < 1e-2, "measured {measured:e} s");
}
