//! The bonds of a scene: which spheres each joins, its constants, its law's state, and the per-step
//! evaluation (parallel per bond, summed per sphere in bond order).

use crate::timestep::{TimeStepAdvice, TimeStepInputs, advise_time_step};
use crate::world::World;
use dem_bond::{BondKinematics, BondLaw, BondProperties, BondResponse};
use dem_core::{BodyKind, BondMaterial, ContactMaterial, Vec3};
use dem_geometry::Space;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// One bond's last evaluation: the law's response, and the power of its dampers' force on the velocity
/// jump `J` of the image the bond spans (Lees–Edwards; zero elsewhere).
#[derive(Clone, Copy, Debug)]
struct BondLoad {
    response: BondResponse,
    damper_jump_power: f64,
}

/// What one evaluation of all bonds adds up to.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct BondTotals {
    /// Bond potential energy (Eq. 16), J.
    pub potential_energy: f64,
    /// Power of the dampers of bonds that touch a sphere of a rigid clump (booked as `P dt`), W.
    pub clump_damper_power: f64,
}

/// The bond dampers' loads per sphere, for the ledger's booking of their work in each kick.
#[derive(Clone, Debug, Default)]
pub(crate) struct DamperLoadsPerSphere {
    /// Damping force on each sphere, N.
    pub force: Vec<Vec3>,
    /// Damping moment on each sphere, N m.
    pub torque: Vec<Vec3>,
    /// `sum F_d . J` over the bonds: the dampers' power that the spheres' own velocities do not show, W.
    pub jump_power: f64,
}

/// The bonds' part of a [`crate::Checkpoint`]: the bonds, and their dampers' loads of the last evaluation
/// (the next kick books their work).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondsCheckpoint<S> {
    /// Sphere pairs `(i, j)` joined by each bond.
    pub pairs: Vec<(u32, u32)>,
    /// Constants of each bond.
    pub properties: Vec<BondProperties>,
    /// The law's state of each bond.
    pub states: Vec<S>,
    /// Whether each bond has broken.
    pub broken: Vec<bool>,
    /// Damping force on each sphere in the last evaluation, N (empty without dampers).
    pub damper_force: Vec<Vec3>,
    /// Damping moment on each sphere in the last evaluation, N m (empty without dampers).
    pub damper_torque: Vec<Vec3>,
    /// `sum F_d . J` of the last evaluation, W.
    pub damper_jump_power: f64,
}

/// All bonds, with the state of law `B`.
#[derive(Clone, Debug)]
pub struct Bonds<B: BondLaw> {
    /// Sphere pairs `(i, j)` joined by each bond.
    pub pairs: Vec<(u32, u32)>,
    /// Constants of each bond.
    pub properties: Vec<BondProperties>,
    /// The law's state of each bond.
    pub states: Vec<B::State>,
    /// Whether each bond has broken (a broken bond carries nothing).
    pub broken: Vec<bool>,
    loads: Vec<BondLoad>,
    dampers: DamperLoadsPerSphere,
    damped: bool,
    /// `(min, max)` sphere pair and bond index, sorted: the bonded-pair lookup.
    sorted_pairs: Vec<((u32, u32), usize)>,
}

impl<B: BondLaw> Default for Bonds<B> {
    fn default() -> Self {
        Self {
            pairs: Vec::new(),
            properties: Vec::new(),
            states: Vec::new(),
            broken: Vec::new(),
            loads: Vec::new(),
            dampers: DamperLoadsPerSphere::default(),
            damped: false,
            sorted_pairs: Vec::new(),
        }
    }
}

/// The kinematics of bond `(i, j)`: `d = x_j - x_i` (minimum image) and `v_j` seen from `i`'s image.
pub fn bond_kinematics<S: Space>(world: &World<S>, i: usize, j: usize, time_step: f64) -> BondKinematics {
    let s = &world.spheres;
    let image = world.space.minimum_image(&s.position[j], &s.position[i]);
    BondKinematics {
        displacement: image.displacement,
        velocity_i: s.velocity[i],
        velocity_j: s.velocity[j] - world.space.velocity_jump(image.image),
        angular_velocity_i: s.angular_velocity[i],
        angular_velocity_j: s.angular_velocity[j],
        orientation_i: s.orientation[i],
        orientation_j: s.orientation[j],
        time_step,
    }
}

impl<B: BondLaw> Bonds<B> {
    /// No bonds.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of bonds (broken ones included).
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// True when there are no bonds.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Joins spheres `i` and `j` with an unstressed bond of `material`; its rest length is their present
    /// distance.
    pub fn add<S: Space>(&mut self, law: &B, world: &World<S>, i: usize, j: usize, material: &BondMaterial) {
        let s = &world.spheres;
        let kinematics = bond_kinematics(world, i, j, 0.0);
        let properties = BondProperties::new(
            material,
            s.radius[i],
            s.radius[j],
            kinematics.displacement.norm(),
            s.mass[i],
            s.mass[j],
            s.inertia[i],
            s.inertia[j],
        );
        self.states.push(law.new_state(&properties, &kinematics));
        self.properties.push(properties);
        self.pairs.push((i as u32, j as u32));
        self.broken.push(false);
        self.loads.push(BondLoad { response: BondResponse::BROKEN, damper_jump_power: 0.0 });
        self.damped |= properties.is_damped();
        let pair = (i.min(j) as u32, i.max(j) as u32);
        let at = self.sorted_pairs.partition_point(|p| p.0 < pair);
        self.sorted_pairs.insert(at, (pair, self.pairs.len() - 1));
    }

    /// Bonds every pair of consecutive spheres of every flexible body (a rod is a chain).
    pub fn chain_flexible_bodies<S: Space>(law: &B, world: &World<S>, material: &BondMaterial) -> Self {
        let mut bonds = Self::new();
        for body in world.bodies.list.iter().filter(|b| b.kind == BodyKind::Flexible) {
            for i in body.first..body.first + body.count.saturating_sub(1) {
                bonds.add(law, world, i, i + 1, material);
            }
        }
        bonds
    }

    /// The time-step advisor's answer for `world` with these bonds, contacts of `contact` (if any) and
    /// impacts up to `impact_speed`.
    pub fn time_step_advice<S: Space>(
        &self,
        world: &World<S>,
        contact: Option<&ContactMaterial>,
        impact_speed: f64,
    ) -> TimeStepAdvice {
        advise_time_step(&TimeStepInputs {
            spheres: &world.spheres,
            bodies: &world.bodies,
            bond_pairs: &self.pairs,
            bond_properties: &self.properties,
            contact,
            impact_speed,
            displacement: &|a, b| world.space.displacement(a, b),
        })
    }

    /// What a checkpoint keeps of the bonds.
    pub(crate) fn checkpoint(&self) -> BondsCheckpoint<B::State> {
        BondsCheckpoint {
            pairs: self.pairs.clone(),
            properties: self.properties.clone(),
            states: self.states.clone(),
            broken: self.broken.clone(),
            damper_force: self.dampers.force.clone(),
            damper_torque: self.dampers.torque.clone(),
            damper_jump_power: self.dampers.jump_power,
        }
    }

    /// The bonds of a checkpoint (its vectors must have one entry per bond; [`crate::Checkpoint`] checks).
    pub(crate) fn resume(checkpoint: BondsCheckpoint<B::State>) -> Self {
        let n = checkpoint.pairs.len();
        let mut sorted_pairs: Vec<((u32, u32), usize)> =
            checkpoint.pairs.iter().enumerate().map(|(b, &(i, j))| ((i.min(j), i.max(j)), b)).collect();
        sorted_pairs.sort_unstable();
        Self {
            damped: checkpoint.properties.iter().any(BondProperties::is_damped),
            pairs: checkpoint.pairs,
            properties: checkpoint.properties,
            states: checkpoint.states,
            broken: checkpoint.broken,
            loads: vec![BondLoad { response: BondResponse::BROKEN, damper_jump_power: 0.0 }; n],
            dampers: DamperLoadsPerSphere {
                force: checkpoint.damper_force,
                torque: checkpoint.damper_torque,
                jump_power: checkpoint.damper_jump_power,
            },
            sorted_pairs,
        }
    }

    /// True when an intact bond joins spheres `i` and `j`.
    pub fn joins(&self, i: usize, j: usize) -> bool {
        let pair = (i.min(j) as u32, i.max(j) as u32);
        let at = self.sorted_pairs.partition_point(|p| p.0 < pair);
        self.sorted_pairs[at..].iter().take_while(|p| p.0 == pair).any(|&(_, bond)| !self.broken[bond])
    }

    /// True when some bond has a damper.
    pub fn damped(&self) -> bool {
        self.damped
    }

    /// The dampers' loads per sphere of the last evaluation (meaningful when [`Bonds::damped`]).
    pub(crate) fn damper_loads(&self) -> &DamperLoadsPerSphere {
        &self.dampers
    }

    /// Evaluates every intact bond and adds its loads to the spheres, in bond order; with dampers, also
    /// collects their part per sphere.
    pub(crate) fn apply<S: Space>(&mut self, law: &B, world: &mut World<S>, time_step: f64) -> BondTotals {
        {
            let world = &*world;
            self.loads
                .par_iter_mut()
                .zip(self.states.par_iter_mut())
                .zip(self.properties.par_iter())
                .zip(self.pairs.par_iter().zip(self.broken.par_iter()))
                .with_min_len(256)
                .for_each(|(((load, state), properties), (&(i, j), &broken))| {
                    if broken {
                        *load = BondLoad { response: BondResponse::BROKEN, damper_jump_power: 0.0 };
                        return;
                    }
                    let kinematics = bond_kinematics(world, i as usize, j as usize, time_step);
                    let response = law.evaluate(properties, &kinematics, state);
                    let jump = world.spheres.velocity[j as usize] - kinematics.velocity_j;
                    *load = BondLoad { response, damper_jump_power: response.dampers.force_on_i.dot(&jump) };
                });
        }
        let mut totals = BondTotals::default();
        let spheres = &mut world.spheres;
        if self.damped {
            self.dampers.force.clear();
            self.dampers.force.resize(spheres.len(), Vec3::zeros());
            self.dampers.torque.clear();
            self.dampers.torque.resize(spheres.len(), Vec3::zeros());
            self.dampers.jump_power = 0.0;
        }
        let in_clump = |s: usize| world.bodies.list[spheres.body[s] as usize].kind == BodyKind::Rigid;
        for (b, load) in self.loads.iter().enumerate() {
            let response = &load.response;
            if response.broken {
                self.broken[b] = true;
                continue;
            }
            let (i, j) = (self.pairs[b].0 as usize, self.pairs[b].1 as usize);
            spheres.force[i] += response.force_on_i;
            spheres.force[j] -= response.force_on_i;
            spheres.torque[i] += response.moment_on_i;
            spheres.torque[j] += response.moment_on_j;
            totals.potential_energy += response.potential_energy;
            if !self.damped {
                continue;
            }
            if in_clump(i) || in_clump(j) {
                totals.clump_damper_power += response.dampers.dissipation_power;
                continue;
            }
            let dampers = &response.dampers;
            self.dampers.force[i] += dampers.force_on_i;
            self.dampers.force[j] -= dampers.force_on_i;
            self.dampers.torque[i] += dampers.moment_on_i;
            self.dampers.torque[j] += dampers.moment_on_j;
            self.dampers.jump_power += load.damper_jump_power;
        }
        totals
    }
}
