//! Walls push back: the loads the walls receive are the opposite of those they give the spheres (forces
//! and moments), and a wall moving at constant velocity is a fixed wall seen from a moving frame.

use crate::support::{DENSITY, RADIUS, Random, one_sphere, simulation, single_threaded};
use dem_contact::hertz_mindlin;
use dem_core::{Bodies, BodyKind, ContactMaterial, Quat, Spheres, Vec3};
use dem_geometry::{OpenSpace, TriangleMesh, Wall, WallMotion, WallPose};
use dem_integrate::{Bonds, Guard, WallSet, World};

fn rough() -> ContactMaterial {
    ContactMaterial::new(1e8, 0.3, 0.5, 0.2).unwrap()
}

/// A unit square of two triangles in the plane z = 0, 2 cm wide.
fn square() -> TriangleMesh {
    let h = 1e-2;
    TriangleMesh {
        vertices: vec![Vec3::new(-h, -h, 0.0), Vec3::new(h, -h, 0.0), Vec3::new(h, h, 0.0), Vec3::new(-h, h, 0.0)],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    }
}

/// Every kind of wall, some moving, around the origin of a 1 cm scene.
fn all_walls() -> Vec<Wall> {
    let turned = Quat::from_scaled_axis(Vec3::new(0.2, -0.1, 0.4));
    vec![
        Wall::plane(Vec3::new(0.0, 0.0, -2e-3), Vec3::new(0.1, 0.0, 1.0)).unwrap(),
        Wall::cuboid(Vec3::new(2e-3, 0.0, 0.0), Vec3::new(1e-3, 2e-3, 1e-3), turned)
            .unwrap()
            .with_motion(WallMotion::Translating { velocity: Vec3::new(-0.1, 0.05, 0.0) }),
        Wall::cylinder(Vec3::new(-2e-3, 1e-3, 0.0), Vec3::new(0.0, 1.0, 1.0), 6e-4, 2e-3).unwrap(),
        Wall::drum(Vec3::zeros(), Vec3::z(), 4e-3, 3e-3)
            .unwrap()
            .with_motion(WallMotion::Rotating { centre: Vec3::zeros(), angular_velocity: Vec3::new(0.0, 0.0, 30.0) }),
        Wall::mesh(
            &square(),
            WallPose {
                position: Vec3::new(0.0, 0.0, 2e-3),
                orientation: Quat::from_scaled_axis(Vec3::new(0.05, 0.1, 0.0)),
            },
        )
        .unwrap(),
    ]
}

#[test]
fn the_walls_receive_the_opposite_of_the_loads_they_give() {
    // 300 free spheres scattered through the drum at random, moving and spinning.
    let mut random = Random::new(11);
    let (mut spheres, mut bodies) = (Spheres::with_capacity(300), Bodies::default());
    for _ in 0..300 {
        let body = bodies.push(1, BodyKind::Flexible);
        let mut x = random.vector() * 4e-3;
        x.z *= 0.6;
        let s = spheres.push(x, RADIUS * (0.6 + 0.4 * random.uniform()), DENSITY, body);
        spheres.velocity[s] = random.vector() * 0.3;
        spheres.angular_velocity[s] = random.vector() * 300.0;
    }
    let world = World::new(spheres, bodies, OpenSpace);
    let law = hertz_mindlin(&rough());
    let mut walls = WallSet::new();
    for wall in all_walls() {
        walls.push(wall, law);
    }
    let mut sim = simulation(world, law, Bonds::new(), 1e-7).with_walls(walls).with_guard(Guard::driven());
    for _ in 0..20 {
        single_threaded(|| sim.step()).unwrap();
        // Sphere-sphere contacts cancel in pairs; what remains of the spheres' loads is the walls'.
        let s = &sim.world.spheres;
        let (mut force, mut moment, mut scale) = (Vec3::zeros(), Vec3::zeros(), 0.0);
        for k in 0..s.len() {
            force += s.force[k];
            moment += s.position[k].cross(&s.force[k]) + s.torque[k];
            scale += s.force[k].norm();
        }
        let (mut wall_force, mut wall_moment, mut touching) = (Vec3::zeros(), Vec3::zeros(), 0);
        for (wall, load) in sim.walls() {
            wall_force += load.force;
            wall_moment += wall.pose().position.cross(&load.force) + load.torque;
            touching += load.touching;
        }
        assert!(touching > 20, "only {touching} sphere-wall contacts");
        // Sums of ~600 terms of size up to `scale`, each rounded to 1e-16 relative (measured 1e-16 of the
        // total); moments with arms of 5e-3 m.
        assert!((force + wall_force).norm() <= 1e-14 * scale, "{force:?} against {wall_force:?}");
        assert!((moment + wall_moment).norm() <= 1e-14 * scale * 5e-3, "{moment:?} against {wall_moment:?}");
    }
}

#[test]
fn a_wall_moving_at_constant_velocity_is_a_fixed_wall_seen_from_a_moving_frame() {
    // A spinning sphere thrown obliquely onto a rough floor; the same seen from a frame moving at -u.
    let u = Vec3::new(0.4, -0.3, 0.2);
    let (x0, v0, w0) =
        (Vec3::new(1e-4, 2e-4, RADIUS + 2e-6), Vec3::new(0.2, 0.1, -0.5), Vec3::new(300.0, -100.0, 50.0));
    let law = hertz_mindlin(&rough());
    let run = |frame_velocity: Vec3| {
        let mut world = one_sphere(x0, v0 + frame_velocity, OpenSpace);
        world.spheres.angular_velocity[0] = w0;
        let floor = Wall::plane(Vec3::zeros(), Vec3::z())
            .unwrap()
            .with_motion(WallMotion::Translating { velocity: frame_velocity });
        let mut sim = simulation(world, law, Bonds::new(), 2e-7).with_walls(WallSet::new().with(floor, law));
        let mut touched = 0;
        for _ in 0..800 {
            single_threaded(|| sim.step()).unwrap();
            touched += sim.walls().next().unwrap().1.touching;
        }
        let s = &sim.world.spheres;
        (
            s.position[0] - frame_velocity * sim.world.time,
            s.velocity[0] - frame_velocity,
            s.angular_velocity[0],
            touched,
        )
    };
    let (x_fixed, v_fixed, w_fixed, touched) = run(Vec3::zeros());
    let (x_moving, v_moving, w_moving, _) = run(u);
    assert!(touched > 100 && touched < 800, "the sphere bounces: {touched} steps in contact");
    // Only rounding differs: positions of 5e-4 m carried with an offset u t of 6e-5 m (ulp 1e-19 m, a
    // few per step over 800 steps: 1e-16 m) and velocities of 1 m/s with an offset of 0.5 m/s (ulp
    // 1e-16 m/s per step, 800 steps: 1e-13 m/s; measured 4e-14), spins likewise through the friction.
    assert!((x_moving - x_fixed).norm() < 1e-16, "{x_moving:?} against {x_fixed:?}");
    assert!((v_moving - v_fixed).norm() < 1e-13, "{v_moving:?} against {v_fixed:?}");
    assert!((w_moving - w_fixed).norm() < 1e-13 * w_fixed.norm(), "{w_moving:?} against {w_fixed:?}");
}
