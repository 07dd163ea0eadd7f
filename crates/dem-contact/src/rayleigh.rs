//! Rayleigh time step of an elastic sphere: `dt_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766)`.
//!
//! The time a Rayleigh surface wave takes to cross a sphere; with the Hertz contact time at the largest
//! expected impact speed (resolved by 30 or more steps) it bounds the contact time step (docs/physics.md §4).

/// `dt_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766)`, s.
pub fn rayleigh_time_step(radius: f64, density: f64, shear_modulus: f64, poisson_ratio: f64) -> f64 {
    std::f64::consts::PI * radius * (density / shear_modulus).sqrt() / (0.1631 * poisson_ratio + 0.8766)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_poisson_three_tenths_the_step_is_5_473_r_sqrt_rho_over_e() {
        let (radius, density, youngs_modulus, nu): (f64, f64, f64, f64) = (0.5e-3, 2500.0, 1e8, 0.3);
        let shear_modulus = youngs_modulus / (2.0 * (1.0 + nu));
        let expected = 5.473 * radius * (density / youngs_modulus).sqrt();
        // 5.473 is quoted to 4 figures.
        assert!((rayleigh_time_step(radius, density, shear_modulus, nu) / expected - 1.0).abs() < 1e-4);
    }
}
