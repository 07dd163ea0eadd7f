//! The kick and drift of one chunk of the spheres integrated alone, the kernel of the stepper's passes:
//!
//! ```text
//! v += F/m h,  w += T/J h                      (a half kick)
//! x += v dt (wrapped),  q <- exp(w dt) q       (then, in a drift)
//! ```
//!
//! A step's second half kick and the next step's first apply the same loads, so one pass can do both and the
//! drift ([`crate::chunk::Pass::Fused`]): the chunk is kicked once, checked, then kicked and drifted while it is still in
//! cache, which reads the spheres' state from memory once per step instead of twice. Every operation is the
//! one a pass of its own does, in the same order, so the bits are the same.
//!
//! A chunk is kicked in packed loops ([`crate::kick_packed`]) when at least half its spheres are integrated
//! alone (the others, a clump's spheres or a part's ghosts, keep their values by a select); any other sphere
//! by sphere ([`kick_each`]), with the same bits.

use crate::chunk::{ChunkLoads, ChunkState, Drift, damper_work};
use crate::kick_packed::{Registers, Sse2, kick_packed};
use crate::rotation::turn;
use dem_geometry::Space;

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
    let held = inverse_masses.iter().fold(0, |held, &inverse_mass| held + usize::from(inverse_mass == 0.0));
    if 2 * held > inverse_masses.len() {
        // Mostly a rigid scene's clumps: few spheres to kick, and the packed loops would compute them all.
        return kick_each(state, loads, work, h, drift);
    }
    #[cfg(target_arch = "x86_64")]
    {
        if let Some(avx) = crate::kick_packed::Avx::detect() {
            return kick_in(&avx, held, state, loads, work, h, drift);
        }
    }
    kick_in(&Sse2, held, state, loads, work, h, drift)
}

/// The packed kick in `registers` of a chunk with `held` spheres not integrated alone ([`kick_packed`], masked
/// unless there are none).
#[inline(always)]
fn kick_in<R: Registers, S: Space>(
    registers: &R,
    held: usize,
    state: &mut ChunkState<'_>,
    loads: &ChunkLoads<'_>,
    work: &mut [f64],
    h: f64,
    drift: Option<&Drift<'_, S>>,
) -> bool {
    if held == 0 {
        kick_packed::<false, R, S>(registers, state, loads, work, h, drift)
    } else {
        kick_packed::<true, R, S>(registers, state, loads, work, h, drift)
    }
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
            work[k] = damper_work(&damper_force[k], &damper_torque[k], &v, &w, &dv, &dw, h);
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
