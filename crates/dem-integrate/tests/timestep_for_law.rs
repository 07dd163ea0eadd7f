//! The advisor asks the chosen contact law: the paper's Hertz law gives the material-based limits, and a
//! Hooke law gets a Hooke step.

use crate::support::{bond_material, chain, one_sphere, rod_world};
use approx::assert_relative_eq;
use dem_bond::PotyondyCundall;
use dem_contact::{ContactModel, Hooke, NoTangential, ViscousDamping, frictionless_hertz, hertz_mindlin};
use dem_core::{BodyKind, ContactMaterial, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::timestep::oscillator_limit;
use dem_integrate::{Bonds, LimitSource};

#[test]
fn the_papers_hertz_law_asked_gives_the_material_based_advice() {
    // Two rods of 6 spheres, one flexible (bonded), one rigid (a clump), so that bonds, sphere and clump
    // mobilities all take part.
    let mut world = rod_world(6, BodyKind::Flexible, OpenSpace);
    crate::support::push_rod(
        &mut world.spheres,
        &mut world.bodies,
        6,
        Vec3::new(0.0, 2e-3, 0.0),
        Vec3::y(),
        Vec3::zeros(),
        BodyKind::Rigid,
    );
    let bonds = chain(&world, &bond_material(1e6, 0.3));
    for material in
        [ContactMaterial::new(1e8, 0.3, 0.0, 0.2).unwrap(), ContactMaterial::new(1e8, 0.3, 0.5, 0.2).unwrap()]
    {
        let from_material = bonds.time_step_advice(&world, Some(&material), 1.0);
        let from_law = if material.friction > 0.0 {
            bonds.time_step_advice_for_law(&world, Some(&hertz_mindlin(&material)), 1.0)
        } else {
            bonds.time_step_advice_for_law(&world, Some(&frictionless_hertz(&material)), 1.0)
        };
        assert_eq!(from_law.stable.source, from_material.stable.source);
        // Peak overlap by bisection to 1e-14, stiffness and dashpots probed by exact differences of a
        // linear law: the limits agree to rounding, 1e-10.
        assert_relative_eq!(from_law.stable.limit, from_material.stable.limit, max_relative = 1e-10);
        // The contact time by a 1000-point midpoint rule: 1e-7 (docs/physics.md's constant is exact).
        assert_relative_eq!(from_law.contact_time.unwrap(), from_material.contact_time.unwrap(), max_relative = 1e-6);
        assert_relative_eq!(from_law.recommended, from_material.recommended, max_relative = 1e-6);
    }
}

#[test]
fn a_hooke_law_gets_a_hooke_time_step() {
    let world = one_sphere(Vec3::zeros(), Vec3::zeros(), OpenSpace);
    let m = world.spheres.mass[0];
    let (k, beta) = (1e3, 0.3);
    let law = ContactModel {
        normal: Hooke { stiffness: k },
        damping: ViscousDamping { damping_ratio: beta },
        tangential: NoTangential,
    };
    let advice = Bonds::<PotyondyCundall>::new().time_step_advice_for_law(&world, Some(&law), 2.0);
    // Two free spheres of mass m: m_eff = m/2, omega^2 = 2 k/m; eta = beta sqrt(4 (m/2) k) makes beta the
    // damping ratio. The probe's differences of a linear law are exact to rounding.
    assert_eq!(advice.stable.source, LimitSource::Contact { impact_speed: 2.0 });
    assert_relative_eq!(advice.stable.limit, oscillator_limit(2.0 * k / m, beta), max_relative = 1e-12);
    // Undamped contact time pi sqrt(m*/k), whatever the speed (midpoint rule: 1e-7).
    let contact_time = std::f64::consts::PI * (0.5 * m / k).sqrt();
    assert_relative_eq!(advice.contact_time.unwrap(), contact_time, max_relative = 1e-6);
    // The material-based advisor would have given Hertz's step, which for this k is far from Hooke's.
    let hertz =
        Bonds::<PotyondyCundall>::new().time_step_advice(&world, Some(&crate::support::contact_material(beta)), 2.0);
    assert!((hertz.stable.limit / advice.stable.limit - 1.0).abs() > 0.1);
}
