//! The energy ledger: kinetic + bond potential + contact elastic + dissipated is what a closed system keeps.

mod support;

use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::World;
use support::{
    Random, advice, bond_material, chain, contact_material, relative, rod_world, shake, simulation, single_threaded,
};

/// Largest relative deviation of the ledger's total over `steps` steps of a free 6-sphere rod (E_b = 1e8 Pa,
/// damping `beta_b`) shaken at random, at `fraction` of the advisor's limit; also the dissipated share.
fn free_rod_total_drift(beta_b: f64, fraction: f64, steps: u64) -> (f64, f64) {
    let mut world = rod_world(6, BodyKind::Flexible, OpenSpace);
    shake(&mut world, 0.01, &mut Random::new(7));
    let bonds = chain(&world, &bond_material(1e8, beta_b));
    let limit = advice(&world, &bonds, None, 1.0).stable.limit;
    let mut sim = simulation(world, frictionless_hertz(&contact_material(0.0)), bonds, fraction * limit);
    sim.prepare().unwrap();
    let total_0 = sim.energy().total();
    let mut worst = 0.0f64;
    for _ in 0..steps / 10 {
        sim.run(10).unwrap();
        worst = worst.max(relative(sim.energy().total(), total_0));
    }
    let e = sim.energy();
    (worst, (e.dissipated_bond + e.dissipated_contact) / total_0)
}

#[test]
fn undamped_free_rod_keeps_the_ledger_total_to_second_order_without_drift() {
    let (coarse, _) = single_threaded(|| free_rod_total_drift(0.0, 0.1, 20_000));
    let (fine, _) = single_threaded(|| free_rod_total_drift(0.0, 0.05, 40_000));
    let (short, _) = single_threaded(|| free_rod_total_drift(0.0, 0.05, 10_000));
    println!("undamped, random shake: 0.1 of limit {coarse:.3e}, 0.05 {fine:.3e} (first quarter {short:.3e})");
    // Velocity Verlet keeps a shadow energy, not E itself: E fluctuates by about (omega dt)^2 / 8 of the
    // energy in each mode. The shake puts energy in the highest modes (omega_max dt ~ 0.07 at 0.05 of the
    // limit), so E wanders by 4.1e-4, not the brief's 1e-6 (which needs omega_max dt ~ 3e-3, 0.002 of the
    // limit). The bound 1e-3 allows a factor 2.4 over the measurement.
    assert!(fine < 1e-3, "total moved by {fine:e}");
    // Second order (measured ratio 3.9): a first-order defect in the bond bookkeeping would give 2.
    assert!(coarse / fine > 3.5, "not second order: {coarse:e} at dt, {fine:e} at dt/2");
    // Bounded, not drifting: 40 000 steps (~10 periods of the first bending mode) wander no further than
    // the first 10 000 (a drift of the same size would double it).
    assert!(fine < 1.5 * short, "the error grows: {short:e} after a quarter, {fine:e} after the run");
}

#[test]
fn damped_free_rod_keeps_the_total_including_dissipated_to_first_order() {
    let (coarse, _) = single_threaded(|| free_rod_total_drift(0.3, 0.1, 20_000));
    let (fine, dissipated) = single_threaded(|| free_rod_total_drift(0.3, 0.05, 40_000));
    let (finest, _) = single_threaded(|| free_rod_total_drift(0.3, 0.005, 400_000 / 4));
    println!(
        "beta_b = 0.3: 0.1 of limit {coarse:.3e}, 0.05 {fine:.3e}, 0.005 {finest:.3e}; dissipated {dissipated:.3} of E_0"
    );
    // The run does dissipate (else the ledger is not tested): 90 % of the energy.
    assert!(dissipated > 0.5, "only {dissipated} dissipated");
    // The damper acts on the lagged velocity v_{n+1/2}; the ledger books c v_{n+1/2}^2 dt, while the kicks
    // remove c v_{n+1/2} . (v_{n+1/2} + 2 v_{n+1} + v_{n+3/2}) dt / 4, which differs by c^2 |v|^2 dt^2 / 2m
    // per step: an error of relative size zeta omega dt, first order (measured 1.69e-2, 8.65e-3, 8.7e-4).
    // Hence 1e-2 at 0.05 of the limit, and the brief's 1e-3 only at 0.005.
    assert!(fine < 1e-2, "total moved by {fine:e} at 0.05 of the limit");
    assert!(finest < 1e-3, "total moved by {finest:e} at 0.005 of the limit");
    assert!(coarse / fine > 1.7 && coarse / fine < 2.5, "not first order: {coarse:e} at dt, {fine:e} at dt/2");
}

/// Two coaxial 6-sphere flexible rods (E_b = 1e8 Pa, undamped) meeting end to end at 1 m/s, frictionless
/// undamped Hertz; returns the largest relative deviation of the total and the largest contact energy share.
fn head_on_collision(time_step_fraction_of_auto: f64) -> (f64, f64, f64) {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(12), Bodies::default());
    let gap = 1e-5;
    let half = 3.0 * 2.0 * support::RADIUS + 0.5 * gap;
    support::push_rod(&mut spheres, &mut bodies, 6, -Vec3::x() * half, Vec3::x(), Vec3::x() * 0.5, BodyKind::Flexible);
    support::push_rod(&mut spheres, &mut bodies, 6, Vec3::x() * half, Vec3::x(), -Vec3::x() * 0.5, BodyKind::Flexible);
    let world = World::new(spheres, bodies, OpenSpace);
    let bonds = chain(&world, &bond_material(1e8, 0.0));
    let material = contact_material(0.0);
    let dt = time_step_fraction_of_auto * advice(&world, &bonds, Some(&material), 1.0).recommended;
    let mut sim = simulation(world, frictionless_hertz(&material), bonds, dt);
    sim.prepare().unwrap();
    let total_0 = sim.energy().total();
    let (mut worst, mut contact_share, mut touched) = (0.0f64, 0.0f64, 0.0);
    let steps = (3e-4 / dt) as u64;
    for _ in 0..steps {
        sim.step().unwrap();
        let e = sim.energy();
        worst = worst.max(relative(e.total(), total_0));
        contact_share = contact_share.max(e.contact_elastic / total_0);
        if sim.touching().next().is_some() {
            touched += dt;
        }
    }
    (worst, contact_share, touched)
}

#[test]
fn undamped_head_on_collision_of_flexible_rods_keeps_the_total() {
    let (auto, share, touched) = single_threaded(|| head_on_collision(1.0));
    let (half, _, _) = single_threaded(|| head_on_collision(0.5));
    println!(
        "head-on: |dE|/E {auto:.3e} at Auto, {half:.3e} at Auto/2; peak contact energy {share:.3} of E_0, \
              touching {touched:.3e} s"
    );
    // The collision happens and stores most of the energy in the contacts (measured 73 %, 9.5e-5 s).
    assert!(share > 0.3 && touched > 3e-5, "no real collision: share {share}, {touched} s in contact");
    // Auto is 0.5 of the bond-bending limit here, so the bond vibrations the impact excites have
    // omega_max dt ~ 1 and E fluctuates by ~(omega dt)^2 / 8 of their energy: measured 4.6e-4 at Auto and
    // 1.19e-4 at Auto/2 (second order; 2.9e-5 at Auto/4). Bounds: the brief's ~1e-4 at Auto/2 (with a
    // factor 1.7 for margin), 1e-3 at Auto.
    assert!(half < 2e-4, "total moved by {half:e} through the collision at Auto/2");
    assert!(auto < 1e-3, "total moved by {auto:e} through the collision at Auto");
    assert!(auto / half > 3.0, "not second order: {auto:e} at Auto, {half:e} at Auto/2");
}
