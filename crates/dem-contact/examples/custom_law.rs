//! A researcher's new contact law, defined outside the crate and run through the same generic path as the
//! built-in laws: a power-law normal spring `F_n = k delta^p` (p = 1 is Hooke, p = 3/2 Hertz-like),
//! composed with the paper's damping, run on a two-sphere impact and calibrated to a restitution of 0.9.
//!
//! Run with `cargo run -p dem-contact --example custom_law`.

use dem_contact::{
    ContactLaw, ContactModel, NoTangential, NormalLaw, NormalResponse, TwoSphereCollision, ViscousDamping,
    calibrate_damping, collide_two_spheres,
};

/// Power-law normal spring `F_n = k delta^p`, `K_n = p k delta^(p-1)`, `U_n = k delta^(p+1) / (p + 1)`.
#[derive(Clone, Copy, Debug)]
struct PowerLaw {
    /// Prefactor `k`, N/m^p.
    prefactor: f64,
    /// Exponent `p >= 1`.
    exponent: f64,
}

impl NormalLaw for PowerLaw {
    fn evaluate(&self, overlap: f64, _effective_radius: f64) -> NormalResponse {
        let force = self.prefactor * overlap.powf(self.exponent);
        NormalResponse {
            force,
            stiffness: self.exponent * force / overlap,
            elastic_energy: force * overlap / (self.exponent + 1.0),
        }
    }
}

fn main() {
    let radius = 0.5e-3;
    let mass = dem_core::sphere_mass(2500.0, radius);
    let law = |damping_ratio| ContactModel {
        normal: PowerLaw { prefactor: 5.0e5, exponent: 1.4 },
        damping: ViscousDamping { damping_ratio },
        tangential: NoTangential,
    };
    const { assert!(!<ContactModel<PowerLaw, ViscousDamping> as ContactLaw>::KEEPS_HISTORY) };
    let impact = TwoSphereCollision {
        radius_i: radius,
        radius_j: radius,
        mass_i: mass,
        mass_j: mass,
        normal_speed: 1.0,
        tangential_speed: 0.0,
        time_step: 2e-7,
        max_steps: 1_000_000,
    };
    let undamped = collide_two_spheres(&law(0.0), &impact).expect("the spheres separate");
    println!(
        "undamped: contact time {:.4e} s over {} steps, peak overlap {:.4e} m, restitution {:.5}",
        undamped.contact_time, undamped.steps, undamped.peak_overlap, undamped.restitution
    );
    let calibration = calibrate_damping(0.9, (0.0, 0.5), 1e-7, |beta| {
        collide_two_spheres(&law(beta), &impact).map(|outcome| outcome.restitution)
    })
    .expect("the bracket holds the target");
    println!(
        "restitution 0.9 needs beta = {:.5} (COR {:.6}, {} collisions)",
        calibration.damping_ratio, calibration.restitution, calibration.evaluations
    );
}
