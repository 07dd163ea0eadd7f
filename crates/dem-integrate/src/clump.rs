//! Rigid clumps: a body of spheres that moves as one rigid body (the rigid-rod limit of infinitely stiff
//! bonds, at no cost in time step).
//!
//! State: centre of mass `X`, velocity `V`, principal frame `q` (principal → world), principal moments `I_k`
//! and angular momentum `L`. A step is kick `V += F/M h/2`, `L += T h/2`; drift `X += V h` with the free
//! rotor of [`crate::rotation::free_rotor_step`]; kick again. The spheres are then placed rigidly:
//! `x_s = X + q o_s`, `v_s = V + w x (q o_s)`, `w_s = w`, `w = q (I^-1 q^-1 L)`.

use crate::rotation::free_rotor_step;
use crate::world::{World, velocity_in_body_image};
use dem_core::{BodyKind, Mat3, Quat, Vec3};
use dem_geometry::Space;
use nalgebra::{Rotation3, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// One rigid body made of spheres. Serde (all of it, the loads of the last evaluation included), so that a
/// checkpoint resumes it exactly.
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
    offsets: Vec<Vec3>,
    sphere_orientations: Vec<Quat>,
    force: Vec3,
    torque: Vec3,
}

impl Clump {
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
        }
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

    /// Sums the loads on the clump's spheres into a force and a torque about the centre of mass.
    fn gather<S>(&mut self, world: &World<S>) {
        let s = &world.spheres;
        let first = world.bodies.list[self.body].first;
        self.force = Vec3::zeros();
        self.torque = Vec3::zeros();
        for (k, offset) in self.offsets.iter().enumerate() {
            let branch_vector = self.orientation.transform_vector(offset);
            self.force += s.force[first + k];
            self.torque += branch_vector.cross(&s.force[first + k]) + s.torque[first + k];
        }
    }

    fn kick(&mut self, h: f64) {
        self.velocity += self.force / self.mass * h;
        self.angular_momentum += self.torque * h;
    }

    fn drift<S: Space>(&mut self, space: &S, dt: f64) {
        self.centre += self.velocity * dt;
        space.wrap(&mut self.centre, &mut self.velocity);
        let mut body_momentum = self.orientation.inverse_transform_vector(&self.angular_momentum);
        free_rotor_step(&mut self.orientation, &mut body_momentum, &self.principal_inertia, dt);
        self.angular_momentum = self.orientation.transform_vector(&body_momentum);
    }

    /// Places the spheres rigidly on the clump: positions, velocities, angular velocities, orientations.
    fn place<S: Space>(&self, world: &mut World<S>) {
        let first = world.bodies.list[self.body].first;
        let w = self.angular_velocity();
        let s = &mut world.spheres;
        for (k, offset) in self.offsets.iter().enumerate() {
            let branch_vector = self.orientation.transform_vector(offset);
            let mut position = self.centre + branch_vector;
            let mut velocity = self.velocity + w.cross(&branch_vector);
            world.space.wrap(&mut position, &mut velocity);
            s.position[first + k] = position;
            s.velocity[first + k] = velocity;
            s.angular_velocity[first + k] = w;
            s.orientation[first + k] = self.orientation * self.sphere_orientations[k];
        }
    }
}

/// The rigid bodies of a scene.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clumps {
    /// One clump per rigid body.
    pub list: Vec<Clump>,
}

impl Clumps {
    /// A clump for every body marked [`BodyKind::Rigid`], and its spheres placed rigidly on it.
    pub fn from_world<S: Space>(world: &mut World<S>) -> Self {
        let list: Vec<Clump> = (0..world.bodies.len())
            .filter(|&b| world.bodies.list[b].kind == BodyKind::Rigid)
            .map(|b| Clump::from_body(world, b))
            .collect();
        for clump in &list {
            clump.place(world);
        }
        Self { list }
    }

    /// A half kick with the loads of the last [`Clumps::gather`]; the spheres' velocities follow at the next
    /// [`Clumps::place`] or [`Clumps::drift`].
    pub(crate) fn kick(&mut self, h: f64) {
        self.list.iter_mut().for_each(|c| c.kick(h));
    }

    /// Drift, and placement of the spheres.
    pub(crate) fn drift<S: Space>(&mut self, world: &mut World<S>, dt: f64) {
        for clump in &mut self.list {
            clump.drift(&world.space, dt);
            clump.place(world);
        }
    }

    /// Places every clump's spheres (after a kick changed the velocities).
    pub(crate) fn place<S: Space>(&self, world: &mut World<S>) {
        self.list.iter().for_each(|c| c.place(world));
    }

    /// Sums the loads on each clump's spheres.
    pub(crate) fn gather<S>(&mut self, world: &World<S>) {
        self.list.iter_mut().for_each(|c| c.gather(world));
    }

    /// Kinetic energy of all clumps, J.
    pub fn kinetic_energy(&self) -> f64 {
        self.list.iter().map(Clump::kinetic_energy).sum()
    }
}
