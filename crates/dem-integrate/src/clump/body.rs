//! Rigid clumps: a body of spheres that moves as one rigid body (the rigid-rod limit of infinitely stiff
//! bonds, at no cost in time step).
//!
//! State: centre of mass `X`, velocity `V`, principal frame `q` (principal → world), principal moments `I_k`
//! and angular momentum `L`. A step is kick `V += F/M h/2`, `L += T h/2`; drift `X += V h` with the free
//! rotor of [`crate::rotation::free_rotor_step`]; kick again. The spheres are then placed rigidly:
//! `x_s = X + q o_s`, `v_s = V + w x (q o_s)`, `w_s = w`, `w = q (I^-1 q^-1 L)`.
//!
//! This is one clump's arithmetic, the reference for [`super::lanes`]; groups that do not go through the
//! lanes interleave their scalar chains (kick, turn, angular velocity) four at a time
//! ([`crate::rotation::free_rotor_lanes`]) and keep the branch vectors `q o_s` turned for the drift's
//! placement for the gather and the placement after the kick.

use crate::rotation::free_rotor_lanes;
use crate::world::{World, velocity_in_body_image};
use dem_core::{Mat3, Quat, Vec3};
use dem_geometry::Space;
use nalgebra::{Rotation3, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// One rigid body made of spheres. Serde (all of it, the loads of the last evaluation included), so that a
/// checkpoint resumes it exactly (equal when all of that is: the memo of turned offsets is not state).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clump {
    /// Index of the body in `world.bodies`.
    pub body: usize,
    /// Total mass `M`, kg.
    pub mass: f64,
    /// Principal moments of inertia `I_1, I_2, I_3`, kg m².
    pub principal_inertia: Vec3,
    /// Principal frame: principal → world.
    pub orientation: Quat,
    /// Centre of mass `X`, m (kept in the primary cell).
    pub centre: Vec3,
    /// Velocity of the centre of mass `V`, m/s.
    pub velocity: Vec3,
    /// Angular momentum about the centre of mass, world frame, kg m²/s.
    pub angular_momentum: Vec3,
    pub(crate) offsets: Vec<Vec3>,
    pub(crate) sphere_orientations: Vec<Quat>,
    pub(crate) force: Vec3,
    pub(crate) torque: Vec3,
    #[serde(skip)]
    pub(crate) turned: Turned,
}

/// The branch vectors `q o_s` of a clump's last placement of positions, and the bits of the orientation `q`
/// they were turned by. The gather and the placement after the second half kick find the drift's
/// orientation unchanged and take them from here instead of turning every offset again: the same bits.
/// Anything else (a clump just read from a file, an orientation set from outside) turns them afresh.
#[derive(Clone, Debug, Default)]
pub(crate) struct Turned {
    orientation: Option<[u64; 4]>,
    branch_vectors: Vec<Vec3>,
}

/// A memo is not state: any two are equal, so that clumps compare by their state alone (derived).
impl PartialEq for Turned {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Clump {
    /// A clump of no spheres at rest, for tests to fill in.
    #[cfg(test)]
    pub(crate) fn default_for_tests() -> Self {
        Self {
            body: 0,
            mass: 1.0,
            principal_inertia: Vec3::repeat(1.0),
            orientation: Quat::identity(),
            centre: Vec3::zeros(),
            velocity: Vec3::zeros(),
            angular_momentum: Vec3::zeros(),
            offsets: Vec::new(),
            sphere_orientations: Vec::new(),
            force: Vec3::zeros(),
            torque: Vec3::zeros(),
            turned: Turned::default(),
        }
    }

    /// The clump of body `b`, taking its mass distribution and its spheres' present motion (velocities in
    /// the y-image of the body's first sphere, as for [`World::body_velocity`], so that a rod straddling
    /// the sliding boundary of a sheared box keeps its motion).
    pub fn from_body<S: Space>(world: &World<S>, b: usize) -> Self {
        let body = &world.bodies.list[b];
        let s = &world.spheres;
        let displacement = |x: &Vec3, y: &Vec3| world.space.displacement(x, y);
        let centre = body.centre_of_mass(s, displacement);
        let tensor = body.inertia_tensor(s, displacement);
        let eigen = SymmetricEigen::new(tensor);
        let mut axes: Mat3 = eigen.eigenvectors;
        if axes.determinant() < 0.0 {
            axes.set_column(2, &(-axes.column(2)));
        }
        let orientation = Quat::from_rotation_matrix(&Rotation3::from_matrix_unchecked(axes));
        let velocity = world.body_velocity(b);
        let mut angular_momentum = Vec3::zeros();
        let mut offsets = Vec::with_capacity(body.count);
        let mut sphere_orientations = Vec::with_capacity(body.count);
        for i in body.spheres() {
            let branch_vector = displacement(&s.position[i], &centre);
            angular_momentum += s.mass[i]
                * branch_vector.cross(&(velocity_in_body_image(&world.space, s, body, i) - velocity))
                + s.inertia[i] * s.angular_velocity[i];
            offsets.push(orientation.inverse_transform_vector(&branch_vector));
            sphere_orientations.push(orientation.inverse() * s.orientation[i]);
        }
        Self {
            body: b,
            mass: body.mass(s),
            principal_inertia: eigen.eigenvalues,
            orientation,
            centre,
            velocity,
            angular_momentum,
            offsets,
            sphere_orientations,
            force: Vec3::zeros(),
            torque: Vec3::zeros(),
            turned: Turned::default(),
        }
    }

    /// Makes the memo hold the branch vectors `q o_s` of the present orientation, turning the offsets only
    /// if it holds another's.
    pub(crate) fn turn_offsets(&mut self) {
        if self.turned.orientation != self.orientation_bits() {
            let rotation = self.orientation.to_rotation_matrix();
            self.turned.branch_vectors.clear();
            self.turned.branch_vectors.extend(self.offsets.iter().map(|offset| rotation * offset));
            self.turned.orientation = self.orientation_bits();
        }
    }

    fn orientation_bits(&self) -> Option<[u64; 4]> {
        Some(self.orientation.coords.map(f64::to_bits).into())
    }

    /// Number of spheres the clump places.
    pub fn sphere_count(&self) -> usize {
        self.offsets.len()
    }

    /// Angular velocity `w = q (I^-1 q^-1 L)`, rad/s.
    pub fn angular_velocity(&self) -> Vec3 {
        let body_momentum = self.orientation.inverse_transform_vector(&self.angular_momentum);
        self.orientation.transform_vector(&body_momentum.component_div(&self.principal_inertia))
    }

    /// Kinetic energy `1/2 M V^2 + 1/2 w . L`, J.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.mass * self.velocity.norm_squared() + 0.5 * self.angular_velocity().dot(&self.angular_momentum)
    }

    /// Sums the loads on the clump's spheres (`force`, `torque`: every sphere's; the clump's start at
    /// `first`) into a force and a torque about the centre of mass.
    pub(crate) fn gather(&mut self, first: usize, force: &[Vec3], torque: &[Vec3]) {
        let (mut total_force, mut total_torque) = (Vec3::zeros(), Vec3::zeros());
        self.turn_offsets();
        for (k, branch_vector) in self.turned.branch_vectors.iter().enumerate() {
            total_force += force[first + k];
            total_torque += branch_vector.cross(&force[first + k]) + torque[first + k];
        }
        (self.force, self.torque) = (total_force, total_torque);
    }

    pub(crate) fn kick(&mut self, h: f64) {
        self.velocity += self.force / self.mass * h;
        self.angular_momentum += self.torque * h;
    }

    /// The centre's part of the drift, `X += V dt`, wrapped into the cell (the turn is [`turn_clumps`]).
    pub(crate) fn drift_centre<S: Space>(&mut self, space: &S, dt: f64) {
        self.centre += self.velocity * dt;
        space.wrap(&mut self.centre, &mut self.velocity);
    }

    /// Places the spheres rigidly on the clump: velocities and angular velocities always, positions when
    /// `placed.positions` and orientations when `placed.orientations` (a kick changes only velocities, so
    /// after one the position is still computed, to know the image each sphere's velocity is seen in, but not
    /// written; orientations are written only when something reads them). `spheres` is a view of the sphere
    /// arrays whose index 0 is sphere `first`; `w` is the clump's angular velocity. Returns whether
    /// everything placed is finite.
    pub(crate) fn place<S: Space>(
        &mut self,
        space: &S,
        first: usize,
        spheres: SphereStateMut<'_>,
        placed: Placed,
        w: Vec3,
    ) -> bool {
        let ((position, velocity), (angular_velocity, orientation)) = spheres;
        let (centre, linear_velocity, clump_orientation) = (self.centre, self.velocity, self.orientation);
        // Finite in one test without branches: a sum of finite values is finite unless it overflows (a false
        // alarm only makes the stepper look at every sphere itself).
        let mut sum = w.x + w.y + w.z;
        self.turn_offsets();
        let sphere_orientations = &self.sphere_orientations;
        for (k, branch_vector) in self.turned.branch_vectors.iter().enumerate() {
            let mut x = centre + branch_vector;
            let mut v = linear_velocity + w.cross(branch_vector);
            space.wrap(&mut x, &mut v);
            sum += (x.x + x.y + x.z) + (v.x + v.y + v.z);
            velocity[first + k] = v;
            angular_velocity[first + k] = w;
            if placed.positions {
                position[first + k] = x;
            }
            if placed.orientations {
                orientation[first + k] = clump_orientation * sphere_orientations[k];
            }
        }
        sum.is_finite()
    }
}

/// The rotation about the principal axes in a step, for a group of clumps: the free rotor of each
/// ([`free_rotor_lanes`]), [`LANES`] clumps interleaved (a shorter group one by one). The bits are those of
/// one clump at a time.
pub(crate) fn turn_clumps(group: &mut [Clump], dt: f64) {
    match <&mut [Clump; LANES]>::try_from(&mut *group) {
        Ok(lanes) => turn_lanes(lanes, dt),
        Err(_) => group.iter_mut().for_each(|clump| turn_lanes(std::array::from_mut(clump), dt)),
    }
}

fn turn_lanes<const N: usize>(clumps: &mut [Clump; N], dt: f64) {
    let mut orientations = clumps.each_ref().map(|c| c.orientation);
    let mut momenta = clumps.each_ref().map(|c| c.orientation.inverse_transform_vector(&c.angular_momentum));
    let inertia = clumps.each_ref().map(|c| c.principal_inertia);
    free_rotor_lanes(&mut orientations, &mut momenta, &inertia, dt);
    for ((clump, orientation), momentum) in clumps.iter_mut().zip(orientations).zip(momenta) {
        clump.orientation = orientation;
        clump.angular_momentum = orientation.transform_vector(&momentum);
    }
}

/// What [`Clump::place`] writes besides the spheres' velocities.
#[derive(Clone, Copy)]
pub(crate) struct Placed {
    pub(crate) positions: bool,
    pub(crate) orientations: bool,
}

/// The sphere arrays a clump writes when it places its spheres: `((x, v), (w, q))`.
pub(crate) type SphereStateMut<'a> = ((&'a mut [Vec3], &'a mut [Vec3]), (&'a mut [Vec3], &'a mut [Quat]));

/// Clumps per group: interleaved in [`turn_clumps`], in SIMD lanes in [`super::lanes`].
pub(crate) const LANES: usize = 4;
