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
//! Each sphere's work is written, then summed over the spheres of each owned body in sphere order, and the
//! body totals added exactly. A body's spheres are contiguous and in the same order in every part of a
//! decomposed domain, so the sum has the same bits for any split between threads or ranks, at one exact
//! addition per body instead of per sphere.

use crate::contacts::ContactDampers;
use dem_core::{Body, BodyKind, ExactAccumulator, ExactSum, Spheres};
use rayon::prelude::*;

/// Bodies per task of the per-body sum of the dampers' work.
const BODY_GRAIN: usize = 256;

/// Spheres per task of the per-sphere work.
const SPHERE_GRAIN: usize = 1024;

/// Each sphere's damper work, J, and the exact sums of chunks of bodies (scratch, so a step allocates
/// nothing).
#[derive(Clone, Debug, Default)]
pub(crate) struct DamperWork {
    pub(crate) per_sphere: Vec<f64>,
    per_chunk: Vec<ExactSum>,
}

impl DamperWork {
    /// The exact sum over the owned bodies (those of kind `kind`, or all for `None`) of their spheres'
    /// work, in sphere order.
    pub(crate) fn total(&mut self, bodies: &[Body], owned: &[bool], kind: Option<BodyKind>) -> ExactSum {
        let per_sphere = &self.per_sphere;
        bodies
            .par_chunks(BODY_GRAIN)
            .map(|bodies| {
                let mut sum = ExactAccumulator::new();
                for body in bodies.iter().filter(|b| kind.is_none_or(|k| b.kind == k) && owned[b.first]) {
                    sum.add(per_sphere[body.spheres()].iter().fold(0.0, |total, w| total + w));
                }
                sum.sum()
            })
            .collect_into_vec(&mut self.per_chunk);
        let mut total = ExactSum::new();
        self.per_chunk.iter().for_each(|chunk| total.merge(chunk));
        total
    }
}

/// The contact dampers' work on the spheres over `span` at their velocities now, `sum (F_d . v + T_d . w)
/// span` over the owned bodies' spheres, J (negative: the dampers take energy out).
pub(crate) fn book_contact_dampers(
    work: &mut DamperWork,
    dampers: &ContactDampers,
    spheres: &Spheres,
    bodies: &[Body],
    owned: &[bool],
    span: f64,
) -> ExactSum {
    work.per_sphere.resize(spheres.len(), 0.0);
    work.per_sphere.par_chunks_mut(SPHERE_GRAIN).enumerate().for_each(|(chunk, out)| {
        let start = chunk * SPHERE_GRAIN;
        for (offset, w) in out.iter_mut().enumerate() {
            let k = start + offset;
            *w = (dampers.force[k].dot(&spheres.velocity[k]) + dampers.torque[k].dot(&spheres.angular_velocity[k]))
                * span;
        }
    });
    work.total(bodies, owned, None)
}
