//! The walls' stability limits come from each wall's own law: closed forms for Hooke and Hertz.

use crate::support::{RADIUS, contact_material, one_sphere};
use approx::assert_relative_eq;
use dem_contact::{ContactModel, Hertz, Hooke, NoTangential, ViscousDamping, hertz_mindlin, hertz_peak_overlap};
use dem_core::{ContactMaterial, Vec3};
use dem_geometry::{OpenSpace, Wall};
use dem_integrate::timestep::oscillator_limit;
use dem_integrate::{Bonds, LimitSource, WallSet, peak_overlap, probe_law};

#[test]
fn a_hooke_wall_is_limited_by_its_spring_on_the_sphere_alone() {
    let world = one_sphere(Vec3::zeros(), Vec3::zeros(), OpenSpace);
    let m = world.spheres.mass[0];
    let (k, zeta) = (5e4, 0.2);
    let law = ContactModel {
        normal: Hooke { stiffness: k },
        damping: ViscousDamping { damping_ratio: zeta },
        tangential: NoTangential,
    };
    let walls = WallSet::new().with(Wall::plane(Vec3::zeros(), Vec3::z()).unwrap(), law);
    let [limits] = walls.time_step_limits(&world, 1.0)[..] else { panic!("one wall") };
    // omega^2 = k/m (infinite wall mass), zeta = eta/(2 sqrt(k m)) with eta = zeta sqrt(4 m k): the
    // probe's finite differences are exact for a linear dashpot up to rounding.
    assert_relative_eq!(limits.normal.limit, oscillator_limit(k / m, zeta), max_relative = 1e-12);
    assert_eq!(limits.normal.source, LimitSource::Wall { wall: 0, impact_speed: 1.0 });
    assert!(limits.tangential.is_none(), "no friction, no tangential spring");
    // Hooke's contact lasts pi/omega (undamped), whatever the speed; the midpoint rule of the integral of
    // a smooth integrand (2 delta_max / (v sqrt(2 - u^2))) with 1000 points errs by ~1e-7.
    assert_relative_eq!(limits.contact_time, std::f64::consts::PI * (m / k).sqrt(), max_relative = 1e-6);
    // Peak overlap v sqrt(m/k), found by bisection on the law's energy to 1e-14.
    assert_relative_eq!(peak_overlap(&law, RADIUS, m, 1.0), (m / k).sqrt(), max_relative = 1e-13);
}

#[test]
fn a_hertz_mindlin_wall_is_probed_to_its_closed_forms() {
    let material = ContactMaterial::new(1e8, 0.3, 0.5, 0.1).unwrap();
    let law = hertz_mindlin(&material);
    let m = one_sphere(Vec3::zeros(), Vec3::zeros(), OpenSpace).spheres.mass[0];
    let e = material.effective_modulus(&material);
    let overlap = peak_overlap(&law, RADIUS, m, 2.0);
    assert_relative_eq!(overlap, hertz_peak_overlap(m, RADIUS, e, 2.0), max_relative = 1e-13);
    // The wall contact lasts Hertz's 2.943 delta_max / v with m* = m and R* = r; the integrand is smooth
    // (it has a (1 - u)^(5/2) point at u = 1): the midpoint rule of 1000 points errs by ~1e-7 (6e-8).
    let duration = dem_integrate::contact_time(&law, RADIUS, m, 2.0);
    assert_relative_eq!(duration, dem_contact::hertz_contact_time(m, RADIUS, e, 2.0), max_relative = 1e-6);
    let probe = probe_law(&law, overlap, RADIUS, m, 1e-6);
    let a = (RADIUS * overlap).sqrt();
    let (kn, kt) = (2.0 * e * a, 8.0 * material.effective_shear_modulus(&material) * a);
    // Linear in the probe's slip and step: exact up to the rounding of the differences, ~1e-12.
    assert_relative_eq!(probe.normal_stiffness, kn, max_relative = 1e-14);
    assert_relative_eq!(probe.normal_damping, 0.1 * (4.0 * m * kn).sqrt(), max_relative = 1e-10);
    assert_relative_eq!(probe.tangential_stiffness, kt, max_relative = 1e-8);
    assert_relative_eq!(probe.tangential_damping, 0.1 * (4.0 * m * kt).sqrt(), max_relative = 1e-8);
}

#[test]
fn a_stiff_wall_sets_the_step_and_a_wall_of_the_spheres_material_does_not() {
    let world = one_sphere(Vec3::zeros(), Vec3::zeros(), OpenSpace);
    let material = contact_material(0.1);
    let bonds: Bonds<dem_bond::PotyondyCundall> = Bonds::new();
    let spheres_only = bonds.time_step_advice(&world, Some(&material), 1.0);
    let hertz = |e: f64| {
        let wall_material = ContactMaterial::new(e, 0.3, 0.0, 0.1).unwrap();
        ContactModel {
            normal: Hertz::between(&material, &wall_material),
            damping: ViscousDamping { damping_ratio: 0.1 },
            tangential: NoTangential,
        }
    };
    let floor = Wall::plane(Vec3::zeros(), Vec3::z()).unwrap();
    // Same material: the sphere on a flat wall has omega^2 lower by 2^0.4 than two spheres, and its contact
    // lasts 2^0.2 longer.
    let soft = WallSet::new().with(floor.clone(), hertz(1e8)).time_step_limits(&world, 1.0);
    assert_eq!(spheres_only.clone().including(&soft), spheres_only);
    // A steel wall (E = 2e11 Pa): E* doubles, and the wall contact sets the step.
    let steel = WallSet::new().with(floor, hertz(2e11)).time_step_limits(&world, 1.0);
    let advice = spheres_only.clone().including(&steel);
    assert_eq!(advice.stable.source, LimitSource::Wall { wall: 0, impact_speed: 1.0 });
    assert!(advice.stable.limit < spheres_only.stable.limit);
    assert!(advice.recommended <= 0.5 * advice.stable.limit);
}
