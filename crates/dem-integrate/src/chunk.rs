//! What a pass over the spheres reads and writes, chunk by chunk (a chunk is the piece of the spheres one task
//! of a parallel pass integrates), and the bond dampers' work over one half kick:
//!
//! ```text
//! W_d = (F_d . (v + dv/2) + T_d . (w + dw/2)) h,   dv = F h/m,  dw = T h/J
//! ```
//!
//! the dampers' loads times the mean velocities over the kick.

use dem_core::{Quat, Vec3};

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

/// The bond dampers' work `W_d` on one sphere over a half kick of `h` that changes its velocities by `dv` and
/// `dw` from `v` and `w` (the module's equation): the one formula of every kick, so that they give the same
/// bits.
#[inline(always)]
pub(crate) fn damper_work(
    damper_force: &Vec3,
    damper_torque: &Vec3,
    v: &Vec3,
    w: &Vec3,
    dv: &Vec3,
    dw: &Vec3,
    h: f64,
) -> f64 {
    let power = damper_force.dot(&(v + dv * 0.5)) + damper_torque.dot(&(w + dw * 0.5));
    power * h
}
