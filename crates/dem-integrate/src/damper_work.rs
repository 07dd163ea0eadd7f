//! The dampers' work on the spheres over the kicks that apply their loads, booked per body.
//!
//! A kick `v_new = v_old + F h/m` under a load whose dashpot share is `F_d` has the dashpot do
//! `W = F_d . (v_old + v_new)/2 h` on the sphere (and `T_d . (w_old + w_new)/2 h`), exactly what the kinetic
//! energy changes by on its account. A step's second kick and the next step's first apply the same loads,
//! so together they do `F_d . v dt + T_d . w dt`, `v`, `w` the velocities between them: the contact dampers'
//! work is booked so, once per step. For a rigid clump the same sum over its spheres is `F_d . V + T_d . w`
//! (its spheres move as `v_s = V + w x b_s`, `w_s = w`), the work of the clump's kicks (its angular velocity
//! `I^-1 L` between them). The bond dampers' work is booked kick by kick (in the stepper).
//!
//! The bond dampers' work: each sphere's is written, then summed over the spheres of each owned body in
//! sphere order, and the body totals added exactly. A body's spheres are contiguous and in the same order in
//! every part of a decomposed domain, so the sum has the same bits for any split between threads or ranks,
//! at one exact addition per body instead of per sphere. The contacts' loads are sparse (the spheres that
//! touch something) and their work is added exactly term by term.

use dem_core::{Body, BodyKind, ExactAccumulator, ExactSum, Spheres, Vec3};
use rayon::prelude::*;

/// The dissipative load on one sphere in the last evaluation (the sum over its touching pairs, or over one
/// wall set's contacts).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DissipativeLoad {
    /// The sphere.
    pub sphere: u32,
    /// Force, N.
    pub force: Vec3,
    /// Moment about the sphere's centre, N m.
    pub torque: Vec3,
}

/// The contacts' dissipative loads of the last evaluation, kept sparse (only the spheres that touch
/// something), for the booking of their work over the kicks: per chunk of the contact pass, and per wall
/// set and chunk of its pass. Inactive (and empty) when no law has dissipative forces.
#[derive(Clone, Debug, Default)]
pub(crate) struct ContactDampers {
    /// Per chunk of spheres, the loads from pairs.
    pub pairs: Vec<Vec<DissipativeLoad>>,
    /// Per wall set, per chunk of spheres, the loads from its walls.
    pub walls: Vec<Vec<Vec<DissipativeLoad>>>,
    pub(crate) active: bool,
}

impl ContactDampers {
    /// Whether there are dissipative loads to book.
    pub fn is_active(&self) -> bool {
        self.active
    }
}

/// A half kick `h` still to be applied to the spheres of nonzero inverse mass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PendingKick<'a> {
    pub h: f64,
    pub inverse_mass: &'a [f64],
    pub inverse_inertia: &'a [f64],
}

/// Bodies per task of the per-body sum of the dampers' work.
const BODY_GRAIN: usize = 256;

/// Each sphere's damper work, J, and the exact sums of chunks of bodies (scratch, so a step allocates
/// nothing).
#[derive(Clone, Debug, Default)]
pub(crate) struct DamperWork {
    /// Each sphere's work over a pass's kick (its last, with the drift).
    per_sphere: Vec<f64>,
    /// Each sphere's work over a fused pass's first kick, the last step's second.
    synced: Vec<f64>,
    per_chunk: Vec<ExactSum>,
}

impl DamperWork {
    /// The two per-sphere arrays, sized for `n` spheres (once: the passes zip them with the spheres' state).
    pub(crate) fn scratch(&mut self, n: usize) -> (&mut [f64], &mut [f64]) {
        for work in [&mut self.per_sphere, &mut self.synced] {
            if work.len() != n {
                work.resize(n, 0.0);
            }
        }
        (&mut self.per_sphere, &mut self.synced)
    }

    /// The exact sum over the owned bodies (those of kind `kind`, or all for `None`) of their spheres'
    /// work over the pass's last kick, each body's in sphere order, and with `fused` also over the fused
    /// pass's first kick (each kick's body total added on its own, so the bits are those of two passes).
    pub(crate) fn total(&mut self, fused: bool, bodies: &[Body], owned: &[bool], kind: Option<BodyKind>) -> ExactSum {
        let (per_sphere, synced) = (&self.per_sphere, &self.synced);
        let body_total = |work: &[f64]| work.iter().fold(0.0, |total, w| total + w);
        bodies
            .par_chunks(BODY_GRAIN)
            .map(|bodies| {
                let mut sum = ExactAccumulator::new();
                for body in bodies.iter().filter(|b| kind.is_none_or(|k| b.kind == k) && owned[b.first]) {
                    sum.add(body_total(&per_sphere[body.spheres()]));
                    if fused {
                        sum.add(body_total(&synced[body.spheres()]));
                    }
                }
                sum.sum()
            })
            .collect_into_vec(&mut self.per_chunk);
        let mut total = ExactSum::new();
        self.per_chunk.iter().for_each(|chunk| total.merge(chunk));
        total
    }
}

/// The contacts' dissipative loads' work on the spheres over `span` at their velocities now, `sum (F_d . v +
/// T_d . w) span` over the owned spheres that touch something, J (negative: the loads take energy out). An
/// exact sum of one term per load, so its bits do not depend on how the loads are split between lists,
/// threads or ranks.
///
/// With `pending`, the spheres' second half kick is still to come: each sphere's velocities are taken as the
/// kick will make them, `v + F (h/m)` and `w + T (h/J)` (the same operations, so the same bits).
pub(crate) fn book_contact_dampers(
    dampers: &ContactDampers,
    spheres: &Spheres,
    owned: &[bool],
    span: f64,
    pending: Option<PendingKick<'_>>,
) -> ExactSum {
    let velocities = |k: usize| {
        let (v, w) = (spheres.velocity[k], spheres.angular_velocity[k]);
        match &pending {
            Some(kick) if kick.inverse_mass[k] != 0.0 => (
                v + spheres.force[k] * (kick.h * kick.inverse_mass[k]),
                w + spheres.torque[k] * (kick.h * kick.inverse_inertia[k]),
            ),
            _ => (v, w),
        }
    };
    let list_work = |list: &Vec<DissipativeLoad>| {
        let mut sum = ExactAccumulator::new();
        for load in list.iter().filter(|load| owned[load.sphere as usize]) {
            let (v, w) = velocities(load.sphere as usize);
            sum.add((load.force.dot(&v) + load.torque.dot(&w)) * span);
        }
        sum.sum()
    };
    let merged = |mut total: ExactSum, part: ExactSum| {
        total.merge(&part);
        total
    };
    let pairs = dampers.pairs.par_iter().map(list_work).reduce(ExactSum::new, merged);
    dampers.walls.iter().flatten().map(list_work).fold(pairs, merged)
}
