//! A rotating drum: friction sets a sphere resting at its bottom rolling on the moving wall, the walls'
//! work is booked, and many spheres in a drum evolve bit-identically on any number of threads.

use crate::support::{DENSITY, RADIUS, one_sphere, simulation};
use dem_contact::hertz_mindlin;
use dem_core::{Bodies, BodyKind, ContactMaterial, Spheres, Vec3};
use dem_geometry::{OpenSpace, Wall, WallMotion};
use dem_integrate::{Bonds, Guard, WallSet, World};

const G: f64 = 9.81;

fn rough() -> ContactMaterial {
    ContactMaterial::new(1e8, 0.3, 0.5, 0.3).unwrap()
}

/// A drum of `radius` about z through the origin, `2 half_length` long, turning at `rate` rad/s, closed by
/// two planes.
fn drum(rate: f64, radius: f64, half_length: f64) -> Vec<Wall> {
    let turning = WallMotion::Rotating { centre: Vec3::zeros(), angular_velocity: Vec3::z() * rate };
    vec![
        Wall::drum(Vec3::zeros(), Vec3::z(), radius, half_length).unwrap().with_motion(turning),
        Wall::plane(Vec3::new(0.0, 0.0, -half_length), Vec3::z()).unwrap().with_motion(turning),
        Wall::plane(Vec3::new(0.0, 0.0, half_length), -Vec3::z()).unwrap().with_motion(turning),
    ]
}

#[test]
fn a_turning_drum_sets_a_resting_sphere_rolling_and_its_work_is_booked() {
    let (rate, drum_radius) = (5.0, 1e-2);
    let start = Vec3::new(0.0, -(drum_radius - RADIUS), 0.0);
    let mut world = one_sphere(start, Vec3::zeros(), OpenSpace);
    world.gravity = Some(Vec3::new(0.0, -G, 0.0));
    let law = hertz_mindlin(&rough());
    let mut walls = WallSet::new();
    for wall in drum(rate, drum_radius, 3e-3) {
        walls.push(wall, law);
    }
    let mut sim = simulation(world, law, Bonds::new(), 5e-6).with_walls(walls).with_guard(Guard::driven());
    sim.prepare().unwrap();
    let initial = sim.energy().total();
    // The wall slides under the sphere until friction has it rolling, after 3.5 mu g t = Omega R (3 ms).
    crate::support::single_threaded(|| sim.run(2_000)).unwrap();
    let (rolling, work_before, height) = (sim.energy().total(), sim.wall_work(), sim.world.spheres.position[0].y);
    let slip_imbalance = rolling - initial - work_before + sim.world.spheres.mass[0] * G * (height - start.y);
    crate::support::single_threaded(|| sim.run(58_000)).unwrap();
    let s = &sim.world.spheres;
    let (x, v, w, m) = (s.position[0], s.velocity[0], s.angular_velocity[0], s.mass[0]);
    // The wall under the sphere moves along +x; friction drags the sphere's lowest point along and spins
    // it about +z.
    assert!(w.z > 0.1 * rate * drum_radius / RADIUS, "spin {w:?}");
    // Rolling without slip on the moving wall: the sphere's material point at the contact moves with the
    // wall. The sticking spring's micro-slip leaves well under 1e-3 of the wall's speed.
    let (wall, _) = sim.walls().next().unwrap();
    let contact = wall.contact(&x, RADIUS).unwrap();
    let slip = v + w.cross(&(contact.contact_point - x)) - wall.surface_velocity(&contact.contact_point);
    assert!(slip.norm() < 1e-3 * rate * drum_radius, "slip {slip:?}");
    // Energy: what the ledger holds changes by the walls' work plus the work of gravity, -m g (y - y_0).
    // Contact dissipation and the walls' work are both booked as P dt, first order in dt: while the wall
    // slides under the sphere (for t_s = Omega R / (3.5 mu g), half its work dissipated) the books are
    // off by about dt / t_s of the work (measured 0.5 of that), and over the 0.29 s of rolling that follow
    // by 1e-3 of the work done then (measured 4e-5).
    let sliding_time = rate * drum_radius / (3.5 * rough().friction * G);
    let bound = sim.time_step() / sliding_time * work_before;
    assert!(slip_imbalance.abs() < bound, "sliding: imbalance {slip_imbalance:e} J of {work_before:e} J");
    let work = sim.wall_work() - work_before;
    let gravity_work = -m * G * (x.y - height);
    let imbalance = sim.energy().total() - rolling - work - gravity_work;
    assert!(work.abs() > 1e-10, "the wall works on the rolling sphere: {work:e} J");
    assert!(imbalance.abs() < 1e-3 * work.abs(), "imbalance {imbalance:e} J of {work:e} J");
}

/// Spheres on a lattice in the drum (1.02 mm apart; the outer layers pressed 1e-5 m into the end plates
/// and the outermost spheres into the drum), shaken, run for 300 steps on `threads` threads.
fn run_drum(threads: usize) -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec3>, Vec<Vec3>) {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(1200), Bodies::default());
    let pitch = 1.02e-3;
    let mut random = crate::support::Random::new(5);
    for i in -9..=9 {
        for j in -9..=9 {
            for k in -2..=2 {
                let x = Vec3::new(i as f64, j as f64, k as f64) * pitch;
                if x.x.hypot(x.y) < 9.4e-3 {
                    let body = bodies.push(1, BodyKind::Flexible);
                    let s = spheres.push(x, RADIUS, DENSITY, body);
                    spheres.velocity[s] = random.vector() * 0.2;
                }
            }
        }
    }
    assert!(spheres.len() > 1000, "{} spheres: more than one chunk of the wall pass", spheres.len());
    let mut world = World::new(spheres, bodies, OpenSpace);
    world.gravity = Some(Vec3::new(0.0, -G, 0.0));
    let law = hertz_mindlin(&rough());
    let mut walls = WallSet::new();
    for wall in drum(20.0, 9.69e-3, 2.53e-3) {
        walls.push(wall, law);
    }
    let mut sim = simulation(world, law, Bonds::new(), 2e-6).with_walls(walls).with_guard(Guard::driven());
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| sim.run(300)).unwrap();
    let loads = sim.walls().map(|(_, load)| load.force).collect();
    assert!(sim.walls().all(|(_, load)| load.touching > 0), "every wall holds the packing");
    let s = sim.world.spheres;
    (s.position, s.velocity, s.angular_velocity, loads)
}

#[test]
fn spheres_in_a_turning_drum_evolve_bit_identically_on_1_and_2_threads() {
    // Bit for bit: no tolerance at all.
    assert!(run_drum(1) == run_drum(2));
}
