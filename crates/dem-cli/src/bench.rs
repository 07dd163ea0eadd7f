//! `dem bench`: throughput in sphere-steps per second on named scenes, one line each.
//!
//! Scenes: the two-rod collision (12 spheres), and a "rod gas" of 1000 rods of 6 spheres at solid
//! fraction 0.1 in a periodic box with random velocities, flexible (bonds and contacts) and rigid (clumps).

use anyhow::Result;
use dem_bond::PotyondyCundall;
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, BondMaterial, ContactMaterial, Spheres, Vec3};
use dem_geometry::{PeriodicBox, Space};
use dem_integrate::{Bonds, Simulation, World};
use dem_shear::{RodGeometry, push_rod};
use rand::{RngExt, SeedableRng};
use std::time::Instant;

const ROD: RodGeometry = RodGeometry { spheres: 6, sphere_diameter: 1e-3, density: 2500.0 };

/// 1000 rods along x on a lattice sized for solid fraction 0.1, random velocities up to 0.5 m/s.
fn rod_gas(kind: BodyKind) -> World<PeriodicBox> {
    let per_side: usize = 10;
    let spacing_x = 1.1 * ROD.length();
    let spacing_yz = (ROD.volume() / 0.1 / spacing_x).sqrt();
    let lengths = Vec3::new(spacing_x, spacing_yz, spacing_yz) * per_side as f64;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    let mut spheres = Spheres::with_capacity(per_side.pow(3) * ROD.spheres);
    let mut bodies = Bodies::default();
    for i in 0..per_side {
        for j in 0..per_side {
            for k in 0..per_side {
                let centre = Vec3::new(
                    (i as f64 + 0.5) * spacing_x,
                    (j as f64 + 0.5) * spacing_yz,
                    (k as f64 + 0.5) * spacing_yz,
                );
                let velocity =
                    Vec3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5);
                push_rod(&mut spheres, &mut bodies, &ROD, kind, centre, Vec3::x(), velocity);
            }
        }
    }
    World::new(spheres, bodies, PeriodicBox::new(lengths).expect("a valid box"))
}

fn measure<S: Space>(name: &str, world: World<S>, steps: u64) -> Result<()> {
    let contact = ContactMaterial::new(1e8, 0.3, 0.0, 0.0107)?;
    let bond = BondMaterial::new(1e8, 0.3, 0.3)?;
    let law = PotyondyCundall;
    let bonds = Bonds::chain_flexible_bodies(&law, &world, &bond);
    let advice = bonds.time_step_advice(&world, Some(&contact), 1.0);
    let spheres = world.spheres.len();
    let mut simulation = Simulation::new(world, frictionless_hertz(&contact), law, bonds, advice.recommended);
    simulation.prepare()?;
    let start = Instant::now();
    simulation.run(steps)?;
    let seconds = start.elapsed().as_secs_f64();
    let rate = spheres as f64 * steps as f64 / seconds;
    println!(
        "{name}: {spheres} spheres, {steps} steps in {seconds:.3} s, {:.3e} sphere-steps/s, {} touching, {} list builds, {} threads",
        rate,
        simulation.contacts().touching_count(),
        simulation.contacts().list().builds(),
        rayon::current_num_threads()
    );
    Ok(())
}

/// Runs every benchmark scene for `steps` steps.
pub fn bench(steps: u64) -> Result<()> {
    let collision = dem_shear::CollisionScene {
        rod: ROD,
        model: dem_shear::RodModel::Flexible(BondMaterial::new(1e8, 0.3, 0.3)?),
        bond_law: Default::default(),
        contact: ContactMaterial::new(1e8, 0.3, 0.0, 0.0107)?,
        calibrate_rigid_cor: None,
        impact_speed: 1.0,
        gap: 0.0,
        time_step: Default::default(),
        allow_unstable_time_step: false,
        separation_distance: 1.0,
        max_time: 1.0,
        sample_interval: 1.0,
    };
    measure("two-rod collision (flexible)", dem_shear::build_collision(&collision), steps * 10)?;
    measure("rod gas, 1000 flexible rods", rod_gas(BodyKind::Flexible), steps)?;
    measure("rod gas, 1000 rigid rods", rod_gas(BodyKind::Rigid), steps)?;
    Ok(())
}
