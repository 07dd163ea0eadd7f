//! A two-sphere collision driver: the small generic path through which tests, calibration and researchers
//! run any [`ContactLaw`] on one impact.
//!
//! Sphere `i` starts touching `j` (zero overlap) with `i` at `+x` of `j`, in the centre-of-mass frame, with
//! relative velocity `(-v_n, v_t, 0)`. Both spheres translate and rotate (solid spheres, `J = 2/5 m r^2`);
//! the bodies are the spheres themselves, so the contact's `m*` is `m_i m_j / (m_i + m_j)`.
//! Integration is velocity Verlet; the force at `x_(k+1)` sees the predicted velocity `v_k + a_k dt`.
//! The contact ends when the overlap returns to zero, located by linear interpolation between steps.

use crate::geometry::ContactGeometry;
use crate::law::ContactLaw;
use dem_core::Vec3;
use thiserror::Error;

/// One head-on or oblique impact of two free spheres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoSphereCollision {
    /// Radius of sphere `i`, m.
    pub radius_i: f64,
    /// Radius of sphere `j`, m.
    pub radius_j: f64,
    /// Mass of sphere `i`, kg.
    pub mass_i: f64,
    /// Mass of sphere `j`, kg.
    pub mass_j: f64,
    /// Approach speed along the line of centres, `v_n > 0`, m/s.
    pub normal_speed: f64,
    /// Initial tangential relative speed of the centres, m/s.
    pub tangential_speed: f64,
    /// Time step, s.
    pub time_step: f64,
    /// Steps after which the spheres count as stuck.
    pub max_steps: usize,
}

/// What one impact did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionOutcome {
    /// Normal coefficient of restitution, `-v_n,after / v_n,before` along the line of centres at separation.
    pub restitution: f64,
    /// Duration of the contact (overlap > 0), s.
    pub contact_time: f64,
    /// Largest overlap reached, m.
    pub peak_overlap: f64,
    /// Largest elastic energy stored in the contact, J.
    pub peak_elastic_energy: f64,
    /// Energy the law reported as dissipated, `sum P dt`, J.
    pub dissipated_energy: f64,
    /// Kinetic energy (translation and rotation) before the impact, J.
    pub initial_kinetic_energy: f64,
    /// Kinetic energy after separation, J.
    pub final_kinetic_energy: f64,
    /// Relative velocity of the centres after separation, m/s.
    pub final_relative_velocity: Vec3,
    /// Angular velocities of `i` and `j` after separation, rad/s.
    pub final_angular_velocities: [Vec3; 2],
    /// Steps taken.
    pub steps: usize,
}

/// Why an impact could not be run to separation.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum CollisionError {
    /// A setup value is not positive and finite.
    #[error("`{field}` is {value}, but it must be a finite number > 0")]
    InvalidSetup {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The spheres were still in contact after `max_steps`.
    #[error("the spheres were still touching after {steps} steps ({time:e} s); raise `max_steps` or check the law")]
    NoSeparation {
        /// Steps taken.
        steps: usize,
        /// Time simulated, s.
        time: f64,
    },
}

struct Sphere {
    position: Vec3,
    velocity: Vec3,
    angular_velocity: Vec3,
    mass: f64,
    inertia: f64,
}

impl Sphere {
    fn kinetic_energy(&self) -> f64 {
        0.5 * self.mass * self.velocity.norm_squared() + 0.5 * self.inertia * self.angular_velocity.norm_squared()
    }
}

/// Runs `law` on the impact `setup` until the spheres separate.
pub fn collide_two_spheres<C: ContactLaw>(
    law: &C,
    setup: &TwoSphereCollision,
) -> Result<CollisionOutcome, CollisionError> {
    for (field, value) in [
        ("radius_i", setup.radius_i),
        ("radius_j", setup.radius_j),
        ("mass_i", setup.mass_i),
        ("mass_j", setup.mass_j),
        ("normal_speed", setup.normal_speed),
        ("time_step", setup.time_step),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(CollisionError::InvalidSetup { field, value });
        }
    }
    let total_mass = setup.mass_i + setup.mass_j;
    let effective_mass = setup.mass_i * setup.mass_j / total_mass;
    let relative_velocity = Vec3::new(-setup.normal_speed, setup.tangential_speed, 0.0);
    let sphere = |position, share: f64, mass, radius: f64| Sphere {
        position,
        velocity: relative_velocity * share,
        angular_velocity: Vec3::zeros(),
        mass,
        inertia: dem_core::sphere_inertia(mass, radius),
    };
    let mut spheres = [
        sphere(
            Vec3::new(setup.radius_i + setup.radius_j, 0.0, 0.0),
            setup.mass_j / total_mass,
            setup.mass_i,
            setup.radius_i,
        ),
        sphere(Vec3::zeros(), -setup.mass_i / total_mass, setup.mass_j, setup.radius_j),
    ];
    let initial_kinetic_energy = spheres.iter().map(Sphere::kinetic_energy).sum();
    let dt = setup.time_step;
    let mut history = C::History::default();
    let (mut accelerations, mut angular_accelerations) = ([Vec3::zeros(); 2], [Vec3::zeros(); 2]);
    let (mut peak_overlap, mut peak_elastic_energy, mut dissipated_energy) = (0.0_f64, 0.0_f64, 0.0);
    let mut previous_overlap = 0.0;
    for step in 1..=setup.max_steps {
        let mut predicted = [(Vec3::zeros(), Vec3::zeros()); 2];
        for (k, s) in spheres.iter_mut().enumerate() {
            s.velocity += accelerations[k] * (0.5 * dt);
            s.angular_velocity += angular_accelerations[k] * (0.5 * dt);
            s.position += s.velocity * dt;
            predicted[k] = (
                s.velocity + accelerations[k] * (0.5 * dt),
                s.angular_velocity + angular_accelerations[k] * (0.5 * dt),
            );
        }
        let [i, j] = &spheres;
        let d = i.position - j.position;
        let overlap = setup.radius_i + setup.radius_j - d.norm();
        let geometry = ContactGeometry::new(
            d,
            setup.radius_i,
            setup.radius_j,
            effective_mass,
            predicted[0].0,
            predicted[0].1,
            predicted[1].0,
            predicted[1].1,
            dt,
        );
        let Some(geometry) = geometry else {
            let contact_time = (step - 1) as f64 * dt + dt * previous_overlap / (previous_overlap - overlap);
            let final_relative_velocity = spheres[0].velocity - spheres[1].velocity;
            return Ok(CollisionOutcome {
                restitution: final_relative_velocity.dot(&d.normalize()) / setup.normal_speed,
                contact_time,
                peak_overlap,
                peak_elastic_energy,
                dissipated_energy,
                initial_kinetic_energy,
                final_kinetic_energy: spheres.iter().map(Sphere::kinetic_energy).sum(),
                final_relative_velocity,
                final_angular_velocities: [spheres[0].angular_velocity, spheres[1].angular_velocity],
                steps: step,
            });
        };
        let response = law.evaluate(&geometry, &mut history);
        let torques = [response.torque_i(&geometry), response.torque_j(&geometry)];
        let forces = [response.force, -response.force];
        for (k, s) in spheres.iter_mut().enumerate() {
            accelerations[k] = forces[k] / s.mass;
            angular_accelerations[k] = torques[k] / s.inertia;
            s.velocity += accelerations[k] * (0.5 * dt);
            s.angular_velocity += angular_accelerations[k] * (0.5 * dt);
        }
        peak_overlap = peak_overlap.max(overlap);
        peak_elastic_energy = peak_elastic_energy.max(response.elastic_energy);
        dissipated_energy += response.dissipation_power * dt;
        previous_overlap = overlap;
    }
    Err(CollisionError::NoSeparation { steps: setup.max_steps, time: setup.max_steps as f64 * dt })
}
