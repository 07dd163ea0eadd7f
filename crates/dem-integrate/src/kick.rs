//! The kick and drift of one chunk of the spheres integrated alone, the kernel of the stepper's passes:
//!
//! ```text
//! v += F/m h,  w += T/J h                      (a half kick)
//! x += v dt (wrapped),  q <- exp(w dt) q       (then, in a drift)
//! ```
//!
//! A step's second half kick and the next step's first apply the same loads, so one pass can do both and the
//! drift ([`Pass::Fused`]): the chunk is kicked once, checked, then kicked and drifted while it is still in
//! cache, which reads the spheres' state from memory once per step instead of twice. Every operation is the
//! one a pass of its own does, in the same order, so the bits are the same.
//!
//! A chunk whose every sphere is integrated alone (no clump's sphere, no ghost) is kicked in packed loops
//! ([`crate::kick_packed`]); any other sphere by sphere ([`kick_each`]), with the same bits.

use crate::kick_packed::{Sse2, kick_packed};
use crate::rotation::turn;
use dem_core::{Quat, Vec3};
use dem_geometry::Space;

/// What a pass over the spheres does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Pass {
    /// A half kick (a step's second).
    Kick,
    /// A half kick and the drift (a step's first).
    KickDrift,
    /// The last step's second half kick, then this step's first and the drift.
    Fused,
}

/// The loads and inverse masses of one chunk, read only.
pub(crate) struct ChunkLoads<'a> {
    pub force: &'a [Vec3],
    pub torque: &'a [Vec3],
    pub inverse_mass: &'a [f64],
    pub inverse_inertia: &'a [f64],
    /// The bond dampers' share of the loads (empty without dampers).
    pub damper_force: &'a [Vec3],
    pub damper_torque: &'a [Vec3],
}

/// The state of one chunk, written.
pub(crate) struct ChunkState<'a> {
    pub velocities: &'a mut [Vec3],
    pub angular_velocities: &'a mut [Vec3],
    pub positions: &'a mut [Vec3],
    pub orientations: &'a mut [Quat],
}

/// The drift of a kick–drift: the step, the space to wrap in, and whether orientations are turned.
pub(crate) struct Drift<'a, S> {
    pub dt: f64,
    pub space: &'a S,
    pub turn_orientations: bool,
}

/// A half kick of `h` of every sphere of the chunk with a nonzero inverse mass, then, with `drift`, its drift.
/// With dampers, each sphere's damper work over the kick is written to `work` (0 for the others): the mean
/// velocity over the kick is `v_old + F h/(2 m)`. Returns whether every value it wrote is finite (a kick
/// moves no sphere, so only a drift checks positions).
#[inline]
pub(crate) fn kick_chunk<S: Space>(
    state: &mut ChunkState<'_>,
    loads: &ChunkLoads<'_>,
    work: &mut [f64],
    h: f64,
    drift: Option<&Drift<'_, S>>,
) -> bool {
    // Without a branch per sphere (a fold the compiler packs): this runs on every chunk of every pass.
    let inverse_masses = &loads.inverse_mass[..state.velocities.len()];
    if !inverse_masses.iter().fold(true, |alone, &inverse_mass| alone & (inverse_mass != 0.0)) {
        return kick_each(state, loads, work, h, drift);
    }
    #[cfg(target_arch = "x86_64")]
    {
        if let Some(avx) = crate::kick_packed::Avx::detect() {
            return kick_packed(&avx, state, loads, work, h, drift);
        }
    }
    kick_packed(&Sse2, state, loads, work, h, drift)
}

/// [`kick_chunk`] sphere by sphere, for any chunk (spheres with a zero inverse mass are left alone). Its test
/// of finiteness is one per sphere without branches: a sum of finite values is finite unless it overflows,
/// and such a false alarm only makes the guard look at every sphere itself.
#[inline(always)]
pub(crate) fn kick_each<S: Space>(
    state: &mut ChunkState<'_>,
    loads: &ChunkLoads<'_>,
    work: &mut [f64],
    h: f64,
    drift: Option<&Drift<'_, S>>,
) -> bool {
    let n = state.velocities.len();
    let damped = !loads.damper_force.is_empty();
    // Every slice cut to the chunk's length, so that the loop carries no bounds checks.
    let (velocities, angular_velocities) = (&mut state.velocities[..n], &mut state.angular_velocities[..n]);
    let (force, torque) = (&loads.force[..n], &loads.torque[..n]);
    let (inverse_mass, inverse_inertia) = (&loads.inverse_mass[..n], &loads.inverse_inertia[..n]);
    let work = &mut work[..n];
    let (damper_force, damper_torque) =
        if damped { (&loads.damper_force[..n], &loads.damper_torque[..n]) } else { (&[][..], &[][..]) };
    let positions = &mut state.positions[..n];
    let orientations = &mut state.orientations[..n];
    let mut all_finite = true;
    for k in 0..n {
        if inverse_mass[k] == 0.0 {
            if damped {
                work[k] = 0.0;
            }
            continue;
        }
        // The sphere's state in registers: read once, written once.
        let (mut v, mut w) = (velocities[k], angular_velocities[k]);
        let dv = force[k] * (h * inverse_mass[k]);
        let dw = torque[k] * (h * inverse_inertia[k]);
        if damped {
            let power = damper_force[k].dot(&(v + dv * 0.5)) + damper_torque[k].dot(&(w + dw * 0.5));
            work[k] = power * h;
        }
        v += dv;
        w += dw;
        let mut sum = 0.0;
        if let Some(drift) = drift {
            let mut x = positions[k] + v * drift.dt;
            drift.space.wrap(&mut x, &mut v);
            positions[k] = x;
            sum = x.x + x.y + x.z;
            if drift.turn_orientations {
                orientations[k] = turn(&orientations[k], &w, drift.dt);
            }
        }
        sum += (v.x + v.y + v.z) + (w.x + w.y + w.z);
        velocities[k] = v;
        angular_velocities[k] = w;
        all_finite &= sum.is_finite();
    }
    all_finite
}

/// What a pass did to one chunk.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ChunkOutcome {
    /// Whether every value written by the pass's (last) kick and drift is finite.
    pub finite: bool,
    /// The two largest squared displacements since the neighbour list's build (with a probe).
    pub top: (f64, f64),
    /// A fused pass stopped after the last step's kick, which was not finite: the chunk is at the end of
    /// the last step.
    pub stopped: bool,
}
