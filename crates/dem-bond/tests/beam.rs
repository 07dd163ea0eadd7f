//! A bonded chain behaves as a beam (docs/physics.md §7): cantilever deflection, free–free bending frequency,
//! axial wave speed, and energy conservation of a free vibrating rod. Both laws, integrated by
//! [`dem_bond::verlet_chain`]. Reference rod: `r_s = 0.5 mm`, `rho = 2500 kg/m^3`, `E_b = 1e8 Pa`,
//! `xi = 0.3`, `l_b = 2 r_s`.

use dem_bond::verlet_chain::Chain;
use dem_bond::{BondLaw, PotyondyCundall, TotalRotation};
use dem_core::{BondMaterial, Vec3};
use std::f64::consts::PI;

const RADIUS: f64 = 0.5e-3;
const DENSITY: f64 = 2500.0;
const YOUNGS_MODULUS: f64 = 1e8;
const POISSON_RATIO: f64 = 0.3;

fn rod<L: BondLaw>(law: L, count: usize) -> Chain<L> {
    let material = BondMaterial::new(YOUNGS_MODULUS, POISSON_RATIO, 0.0).unwrap();
    Chain::straight(law, &material, count, RADIUS, DENSITY, Vec3::x())
}

/// `sqrt(m_s/K_n)`, the time unit of the chain.
fn time_unit<L: BondLaw>(chain: &Chain<L>) -> f64 {
    (chain.mass[0] / chain.bonds[0].properties.normal_stiffness).sqrt()
}

/// `sqrt(E I / (mu L^4))` for a chain of `count` spheres, `L = count l_b`, `mu = m_s / l_b`.
fn bending_frequency_scale<L: BondLaw>(chain: &Chain<L>, length: f64) -> f64 {
    let p = &chain.bonds[0].properties;
    let line_density = chain.mass[0] / p.rest_length;
    (YOUNGS_MODULUS * p.moment_of_area / (line_density * length.powi(4))).sqrt()
}

/// Tip deflection of a cantilever of 21 spheres (20 bonds, `L = 20 l_b`) under a small transverse tip load,
/// relaxed to rest with background damping `2 omega_1` (`omega_1` of the continuous cantilever): the modes
/// above the first decay like `exp(-omega_1 t)`, the first, slightly overdamped, a little slower; 32 time
/// constants leave about 1e-9 of the transient (16 left 3e-5).
fn cantilever_tip_deflection<L: BondLaw>(law: L) -> (f64, f64) {
    let mut chain = rod(law, 21);
    let p = chain.bonds[0].properties;
    let length = 20.0 * p.rest_length;
    let load = 1e-8 * p.normal_stiffness * p.rest_length;
    chain.fixed[0] = true;
    chain.external_force[20] = Vec3::new(0.0, load, 0.0);
    let omega_1 = 1.875f64.powi(2) * bending_frequency_scale(&chain, length);
    chain.background_damping = 2.0 * omega_1;
    let dt = 0.2 * time_unit(&chain);
    let steps = (32.0 / (omega_1 * dt)) as usize;
    for _ in 0..steps {
        chain.step(dt);
    }
    let shear_modulus = YOUNGS_MODULUS / (2.0 * (1.0 + POISSON_RATIO));
    let bending = load * length.powi(3) / (3.0 * YOUNGS_MODULUS * p.moment_of_area);
    let shear = load * length / (shear_modulus * p.area);
    // The chain's own closed form: rotations are exact at the spheres, deflections are their trapezoidal
    // sum, short of the integral by F L l_b^2 / (12 E I) (0.06 % at 20 bonds).
    let discrete_correction = load * length * p.rest_length.powi(2) / (12.0 * YOUNGS_MODULUS * p.moment_of_area);
    (chain.position[20].y / (bending + shear), chain.position[20].y / (bending + shear - discrete_correction))
}

#[test]
fn cantilever_tip_deflection_is_euler_bernoulli_plus_shear() {
    for (name, (to_beam, to_chain)) in [
        ("incremental", cantilever_tip_deflection(PotyondyCundall)),
        ("total", cantilever_tip_deflection(TotalRotation)),
    ] {
        // Within 1 % of the beam (the bound) ...
        assert!((to_beam - 1.0).abs() < 1e-2, "{name}: tip deflection / (F L^3/3EI + F L/GA) = {to_beam}");
        // ... and of the discrete chain's closed form to the relaxation residual (about 1e-9) and the
        // geometric non-linearity, of relative order alpha^2 with alpha = F L^2/(E I) = 6.4e-5: 1e-7.
        assert!((to_chain - 1.0).abs() < 1e-7, "{name}: tip deflection / discrete closed form = {to_chain}");
    }
}

/// Free–free mode 1 of a continuous beam, `phi = cosh bx + cos bx - s (sinh bx + sin bx)`, and its slope.
fn free_free_mode(x: f64, length: f64) -> (f64, f64) {
    let beta = 4.730_040_744_862_704 / length;
    let bl = beta * length;
    let s = (bl.cosh() - bl.cos()) / (bl.sinh() - bl.sin());
    let bx = beta * x;
    let phi = bx.cosh() + bx.cos() - s * (bx.sinh() + bx.sin());
    let slope = beta * (bx.sinh() - bx.sin() - s * (bx.cosh() + bx.cos()));
    (phi, slope)
}

/// Sets the chain moving in mode 1 of the free–free beam (`L = N l_b`, spheres at the middle of their
/// segments) with transverse speed `speed`, and removes the net momentum.
fn start_in_bending_mode<L: BondLaw>(chain: &mut Chain<L>, speed: f64) -> Vec<f64> {
    let count = chain.position.len();
    let l = chain.bonds[0].properties.rest_length;
    let length = count as f64 * l;
    let shape: Vec<(f64, f64)> = (0..count).map(|k| free_free_mode((k as f64 + 0.5) * l, length)).collect();
    let mean = shape.iter().map(|s| s.0).sum::<f64>() / count as f64;
    for (k, (phi, slope)) in shape.iter().enumerate() {
        chain.velocity[k] += Vec3::new(0.0, speed * (phi - mean), 0.0);
        chain.angular_velocity[k] += Vec3::new(0.0, 0.0, speed * slope);
    }
    shape.iter().map(|s| s.0 - mean).collect()
}

/// First bending frequency of a free–free chain of `count` spheres, from the first 10 zero crossings of
/// the modal coordinate `q = sum y_k phi_k`, divided by `4.730^2 sqrt(E I / (mu L^4))`.
fn free_free_frequency_ratio<L: BondLaw>(law: L, count: usize) -> f64 {
    let mut chain = rod(law, count);
    let length = count as f64 * chain.bonds[0].properties.rest_length;
    let reference = 4.730_040_744_862_704f64.powi(2) * bending_frequency_scale(&chain, length);
    let speed = 1e-6 * chain.bonds[0].properties.rest_length * reference;
    let shape = start_in_bending_mode(&mut chain, speed);
    let dt = 0.2 * time_unit(&chain);
    let modal = |chain: &Chain<L>| (0..count).map(|k| chain.position[k].y * shape[k]).sum::<f64>();
    let (mut crossings, mut t, mut previous) = (0, 0.0, 0.0);
    chain.step(dt);
    t += dt;
    let mut q_previous = modal(&chain);
    while crossings < 10 {
        chain.step(dt);
        t += dt;
        let q = modal(&chain);
        if q_previous.signum() != q.signum() {
            crossings += 1;
            previous = t - dt * q.abs() / (q.abs() + q_previous.abs());
        }
        q_previous = q;
    }
    let omega = 10.0 * PI / previous;
    omega / reference
}

#[test]
fn free_free_bending_frequency_matches_the_discrete_chain() {
    // docs/physics.md §7: the discrete chain's ratio to the continuous beam is 0.986 (N = 10), 0.9965 (N = 20).
    for (count, expected) in [(10, 0.986), (20, 0.9965)] {
        for (name, ratio) in [
            ("incremental", free_free_frequency_ratio(PotyondyCundall, count)),
            ("total", free_free_frequency_ratio(TotalRotation, count)),
        ] {
            // The issue asks for 1 %; the references are quoted to 3-4 digits (+-5e-4), and the chain is
            // closer than that (measured 0.98619, 0.99649), so 1e-3 is asserted.
            assert!((ratio / expected - 1.0).abs() < 1e-3, "{name}, N = {count}: ratio {ratio}, expected {expected}");
        }
    }
}

/// Speed of the kinetic-energy centroid of a right-going Gaussian pulse (width 10 l_b) along a 400-sphere
/// chain, over 150 l_b, divided by `c = l_b sqrt(K_n / m_s)`.
fn axial_wave_speed_ratio<L: BondLaw>(law: L) -> f64 {
    let count = 400;
    let mut chain = rod(law, count);
    let l = chain.bonds[0].properties.rest_length;
    let c = l / time_unit(&chain);
    let (centre, width, amplitude) = (100.0 * l, 10.0 * l, 1e-6 * l);
    for k in 0..count {
        let x = chain.position[k].x;
        let u = amplitude * (-(x - centre).powi(2) / (2.0 * width * width)).exp();
        chain.position[k].x += u;
        // Right-going: v = -c du/dx.
        chain.velocity[k].x = c * (x - centre) / (width * width) * u;
    }
    let centroid = |chain: &Chain<L>| {
        let energy: Vec<f64> = chain.velocity.iter().map(|v| v.x * v.x).collect();
        let total: f64 = energy.iter().sum();
        (0..count).map(|k| chain.position[k].x * energy[k]).sum::<f64>() / total
    };
    let dt = 0.2 * time_unit(&chain);
    let steps = (150.0 * l / c / dt).round() as usize;
    chain.step(dt);
    let start = centroid(&chain);
    for _ in 0..steps {
        chain.step(dt);
    }
    (centroid(&chain) - start) / (steps as f64 * dt) / c
}

#[test]
fn axial_waves_travel_at_l_b_sqrt_k_n_over_m_s() {
    // The discrete chain's group velocity is c cos(k l_b/2); for a pulse 10 l_b wide the mean correction
    // is about 1/(8 * 10^2) = 0.1 %, inside the 1 % asked.
    for (name, ratio) in
        [("incremental", axial_wave_speed_ratio(PotyondyCundall)), ("total", axial_wave_speed_ratio(TotalRotation))]
    {
        assert!((ratio - 1.0).abs() < 1e-2, "{name}: wave speed / c = {ratio}");
    }
}

/// Largest relative drift of the total energy of a free, undamped 10-sphere rod vibrating in its first
/// bending mode while tumbling and spinning (rigid rotation of 2 rad over the run about an oblique axis),
/// over 1e5 steps of `0.2 sqrt(m_s/K_n)`.
fn energy_drift<L: BondLaw>(law: L) -> f64 {
    let count = 10;
    let mut chain = rod(law, count);
    let l = chain.bonds[0].properties.rest_length;
    let length = count as f64 * l;
    let omega_1 = 4.730_040_744_862_704f64.powi(2) * bending_frequency_scale(&chain, length);
    start_in_bending_mode(&mut chain, 1e-2 * l * omega_1);
    let dt = 0.2 * time_unit(&chain);
    let steps = 100_000;
    let spin = Vec3::new(0.3, 0.5, 0.8).normalize() * (2.0 / (steps as f64 * dt));
    let middle = Vec3::new(0.5 * (count - 1) as f64 * l, 0.0, 0.0);
    for k in 0..count {
        let arm = chain.position[k] - middle;
        chain.velocity[k] += spin.cross(&arm);
        chain.angular_velocity[k] += spin;
    }
    chain.step(dt);
    let initial = chain.total_energy();
    let mut drift = 0.0f64;
    for _ in 1..steps {
        chain.step(dt);
        drift = drift.max((chain.total_energy() - initial).abs() / initial);
    }
    drift
}

#[test]
fn a_free_vibrating_rod_keeps_its_energy() {
    // Velocity Verlet's energy error for mode 1 is about (omega_1 dt)^2/8 = 1.6e-5 of the vibration
    // energy; the bound 1e-4 would catch any systematic gain or loss from the laws.
    for (name, drift) in [("incremental", energy_drift(PotyondyCundall)), ("total", energy_drift(TotalRotation))] {
        assert!(drift < 1e-4, "{name}: relative energy drift {drift:e}");
    }
}
