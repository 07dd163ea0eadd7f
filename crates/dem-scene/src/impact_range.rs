//! The fastest impact a contact law can take between a scene's rods: at the speed `v_max` where an undamped
//! impact of two such rods would press their spheres together by the effective radius,
//! `U(R*) = m* v_max^2 / 2` with `R* = r/2` and `m* = m_rod/2` (two alike rods, the whole rod's mass behind
//! the sphere: the deepest case), the spheres are far outside any contact law's range (Hertz assumes
//! `delta << R*`) and pass through each other. A collision would then never part (a calibration ran to its
//! `max_time` at 1e-7 s steps: minutes of `dem check`), and a shear cell's advisor would give a step for a
//! contact that does not exist. Such a speed is refused before any work.

use crate::rods::RodGeometry;
use dem_contact::ContactLaw;
use dem_integrate::impact_speed_for_overlap;

/// `Err(v_max)`, m/s, when `speed` reaches the fastest impact `law` takes between two rods `rod`.
pub fn check_impact_speed<L: ContactLaw>(law: &L, rod: &RodGeometry, speed: f64) -> Result<(), f64> {
    let effective_radius = 0.25 * rod.sphere_diameter;
    let fastest = impact_speed_for_overlap(law, effective_radius, 0.5 * rod.mass(), effective_radius);
    if speed < fastest { Ok(()) } else { Err(fastest) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_contact::hertz_mindlin;
    use dem_core::ContactMaterial;

    /// Hertz: `U(delta) = (8/15) E* sqrt(R*) delta^(5/2)`, so `v_max = sqrt(2 U(R*) / m*)` in closed form.
    #[test]
    fn the_fastest_hertz_impact_is_the_closed_form_and_bounds_the_speeds_taken() {
        let material = ContactMaterial { youngs_modulus: 1e8, poisson_ratio: 0.3, friction: 0.3, damping_ratio: 0.1 };
        let rod = RodGeometry { spheres: 6, sphere_diameter: 1e-3, density: 2500.0 };
        let law = hertz_mindlin(&material);
        let (radius, mass) = (0.25 * rod.sphere_diameter, 0.5 * rod.mass());
        let modulus = material.effective_modulus(&material);
        let energy = 8.0 / 15.0 * modulus * radius.sqrt() * radius.powf(2.5);
        let fastest = (2.0 * energy / mass).sqrt();
        // The law's energy is `0.4 F delta` with `F = (4/3) E* sqrt(R* delta) delta`: the same product in
        // another order, equal to a few ulps.
        let Err(found) = check_impact_speed(&law, &rod, 1.000001 * fastest) else { panic!("above v_max was taken") };
        assert!((found - fastest).abs() <= 1e-14 * fastest, "{found} against {fastest}");
        assert!(check_impact_speed(&law, &rod, 0.999 * fastest).is_ok());
        assert!(check_impact_speed(&law, &rod, f64::INFINITY).is_err());
    }
}
