//! Rigid clumps: a body of spheres that moves as one rigid body (the rigid-rod limit of infinitely stiff
//! bonds, at no cost in time step).
//!
//! State: centre of mass `X`, velocity `V`, principal frame `q` (principal → world), principal moments `I_k`
//! and angular momentum `L`. A step is kick `V += F/M h/2`, `L += T h/2`; drift `X += V h` with the free
//! rotor of [`crate::rotation::free_rotor_step`]; kick again. The spheres are then placed rigidly:
//! `x_s = X + q o_s`, `v_s = V + w x (q o_s)`, `w_s = w`, `w = q (I^-1 q^-1 L)`.
//!
//! One clump ([`Clump`], `body.rs`), four in SIMD lanes (`lanes.rs`), and here all of a scene's, updated in
//! parallel runs: groups of four equal clumps through the lanes, the others clump by clump.

mod body;
mod lanes;

pub use body::Clump;
use body::{LANES, Placed, SphereStateMut, turn_clumps};

use crate::tasks::{Task, Tasks};
use crate::world::World;
use dem_core::{BodyKind, Vec3};
use dem_geometry::Space;
use lanes::{GroupContext, Registers, as_lanes};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Which half of a step [`Clumps::update`] does.
#[derive(Clone, Copy)]
enum HalfStep {
    First { h: f64, dt: f64, orientations: bool },
    Second { h: f64 },
    Place,
}

/// Clumps per parallel task.
const CLUMP_GRAIN: usize = 64;

/// The rigid bodies of a scene (equal when their clumps are: the task runs are derived).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clumps {
    /// One clump per rigid body.
    pub list: Vec<Clump>,
    /// Runs of clumps over disjoint sphere ranges, for parallel placement; rebuilt when the list changes.
    #[serde(skip)]
    tasks: Tasks,
    /// Whether each run's placed spheres were finite (one slot per run).
    #[serde(skip)]
    task_slots: Vec<bool>,
}

impl PartialEq for Clumps {
    fn eq(&self, other: &Self) -> bool {
        self.list == other.list
    }
}

impl Clumps {
    /// Clumps already made (their spheres already placed), e.g. a part's of a decomposed domain.
    pub(crate) fn with_list(list: Vec<Clump>) -> Self {
        Self { list, ..Self::default() }
    }

    /// A clump for every body marked [`BodyKind::Rigid`] with more than one sphere (a rigid body of one
    /// sphere is a sphere, integrated as one), and its spheres placed rigidly on it.
    pub fn from_world<S: Space>(world: &mut World<S>) -> Self {
        let list: Vec<Clump> = (0..world.bodies.len())
            .filter(|&b| is_clump(&world.bodies.list[b]))
            .map(|b| Clump::from_body(world, b))
            .collect();
        let mut clumps = Self { list, ..Self::default() };
        clumps.place_all(world);
        clumps
    }

    fn refresh_tasks<S>(&mut self, world: &World<S>) {
        if !self.tasks.cover(self.list.len()) {
            let spans: Vec<(usize, usize)> = self
                .list
                .iter()
                .map(|c| {
                    let body = &world.bodies.list[c.body];
                    (body.first, body.first + body.count.max(1) - 1)
                })
                .collect();
            self.tasks = Tasks::new(&spans, CLUMP_GRAIN);
            self.task_slots = vec![true; self.tasks.len()];
        }
    }

    /// The first half of a step, one parallel pass over the clumps: a half kick `h` with the loads of the
    /// last gather, the drift `dt` (free rotor), and the placement of every sphere (their orientations only
    /// with `orientations`: when a law reads them). Returns whether every placed sphere is finite.
    pub(crate) fn first_half<S: Space>(&mut self, world: &mut World<S>, h: f64, dt: f64, orientations: bool) -> bool {
        self.update(world, HalfStep::First { h, dt, orientations })
    }

    /// The second half: the loads gathered from the spheres, a half kick `h`, and the spheres' velocities and
    /// angular velocities placed (positions and orientations do not change in a kick).
    pub(crate) fn second_half<S: Space>(&mut self, world: &mut World<S>, h: f64) -> bool {
        self.update(world, HalfStep::Second { h })
    }

    /// Places every clump's spheres, all of their state (at the start).
    fn place_all<S: Space>(&mut self, world: &mut World<S>) -> bool {
        self.update(world, HalfStep::Place)
    }

    fn update<S: Space>(&mut self, world: &mut World<S>, half: HalfStep) -> bool {
        if self.list.is_empty() {
            return true;
        }
        self.refresh_tasks(world);
        let World { spheres, bodies, space, .. } = world;
        let (space, bodies) = (&*space, &*bodies);
        let (force, torque) = (&spheres.force, &spheres.torque);
        let view = (
            (&mut spheres.position[..], &mut spheres.velocity[..]),
            (&mut spheres.angular_velocity[..], &mut spheres.orientation[..]),
        );
        let registers = Registers::detect();
        let lengths = space.periodic_lengths();
        let lower = Vec3::from_fn(|c, _| if lengths[c].is_some() { 0.0 } else { f64::NEG_INFINITY });
        let upper = Vec3::from_fn(|c, _| lengths[c].unwrap_or(f64::INFINITY));
        let work = |task: &Task, view: SphereStateMut<'_>, clumps: &mut [Clump], finite: &mut bool| {
            let mut view = view;
            *finite = true;
            for group in clumps.chunks_mut(LANES) {
                let first = |clump: &Clump| bodies.list[clump.body].first;
                let context = |lanes: &[Clump; LANES]| {
                    let global: [usize; LANES] = std::array::from_fn(|l| first(&lanes[l]));
                    let first = global.map(|s| s - task.first_sphere);
                    (GroupContext { space, lower, upper, first, count: lanes[0].sphere_count() }, global)
                };
                let in_lanes = match (half, as_lanes(group)) {
                    (HalfStep::First { h, dt, orientations }, Some(lanes)) => {
                        let (context, _) = context(lanes);
                        let placed = Placed { positions: true, orientations };
                        Some(registers.first_half(lanes, &context, reborrow(&mut view), (h, dt), placed))
                    }
                    (HalfStep::Second { h }, Some(lanes)) => {
                        let (context, global) = context(lanes);
                        let loads = ((&force[..], &torque[..]), global);
                        Some(registers.second_half(lanes, &context, reborrow(&mut view), loads, h))
                    }
                    // The placement at the start, and a group of fewer or unequal clumps, go clump by clump.
                    (HalfStep::Place, _) | (_, None) => None,
                };
                if let Some(lanes_finite) = in_lanes {
                    *finite &= lanes_finite;
                    continue;
                }
                let placed = match half {
                    HalfStep::First { h, dt, orientations } => {
                        for clump in group.iter_mut() {
                            clump.kick(h);
                            clump.drift_centre(space, dt);
                        }
                        turn_clumps(group, dt);
                        Placed { positions: true, orientations }
                    }
                    HalfStep::Second { h } => {
                        for clump in group.iter_mut() {
                            clump.gather(first(clump), force, torque);
                            clump.kick(h);
                        }
                        Placed { positions: false, orientations: false }
                    }
                    HalfStep::Place => Placed { positions: true, orientations: true },
                };
                let mut angular_velocities = [Vec3::zeros(); LANES];
                for (w, clump) in angular_velocities.iter_mut().zip(group.iter()) {
                    *w = clump.angular_velocity();
                }
                for (clump, w) in group.iter_mut().zip(angular_velocities) {
                    let first = first(clump) - task.first_sphere;
                    *finite &= clump.place(space, first, reborrow(&mut view), placed, w);
                }
            }
        };
        self.tasks.run(view, &mut self.list[..], &mut self.task_slots, &work);
        self.task_slots.iter().all(|&f| f)
    }

    /// Sums the loads on each clump's spheres (before the first step; the steps gather in
    /// [`Clumps::second_half`]).
    pub(crate) fn gather<S: Sync>(&mut self, world: &World<S>) {
        let bodies = &world.bodies;
        let (force, torque) = (&world.spheres.force, &world.spheres.torque);
        self.list
            .par_iter_mut()
            .with_min_len(CLUMP_GRAIN)
            .for_each(|c| c.gather(bodies.list[c.body].first, force, torque));
    }

    /// Kinetic energy of all clumps, J.
    pub fn kinetic_energy(&self) -> f64 {
        self.list.iter().map(Clump::kinetic_energy).sum()
    }
}

/// Whether the stepper integrates `body` as a clump: rigid, and of more than one sphere.
pub fn is_clump(body: &dem_core::Body) -> bool {
    body.kind == BodyKind::Rigid && body.count > 1
}

fn reborrow<'a>(view: &'a mut SphereStateMut<'_>) -> SphereStateMut<'a> {
    let ((x, v), (w, q)) = view;
    ((&mut **x, &mut **v), (&mut **w, &mut **q))
}
