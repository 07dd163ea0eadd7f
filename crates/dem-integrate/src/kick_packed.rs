//! The kick of a chunk whose every sphere is integrated alone, in packed loops over the components of its
//! 3-vectors:
//!
//! ```text
//! v_c += F_c (h / m),  w_c += T_c (h / J)      four spheres' twelve components at a time
//! x_c += v_c dt                                 (with a drift; then the wrap and the turn per sphere)
//! ```
//!
//! in the widest registers the CPU has (AVX, else SSE2), found at run time. Every component gets the
//! operations the sphere-by-sphere kick ([`crate::kick::kick_each`]) gives it, in the same order, and AVX and
//! SSE2 compute the same IEEE-754 products and sums (no fused multiply–add), so the bits are the same on every
//! x86-64 CPU. Only the test of finiteness differs: it looks at each value's exponent, exact, where the
//! sphere-by-sphere kick tests a sum that can raise a false alarm.

use crate::chunk::{ChunkLoads, ChunkState, Drift, damper_work};
use crate::rotation::turn;
use bytemuck::{cast_slice, cast_slice_mut};
use dem_core::{Quat, Vec3};
use dem_geometry::{SkinProbe, Space};

/// [`crate::kick::kick_chunk`] of a chunk whose every inverse mass is nonzero, in passes over the components:
/// `v += F (h/m)` and `w += T (h/J)` four spheres at a time, then with a drift `x += v dt`, the wrap
/// ([`Space::wrap_all`]: only groups with a sphere outside the cell are wrapped one by one) and the turn
/// sphere by sphere, then the test of every value written (exact: no false alarm). The dampers' work is
/// booked first, from the velocities before the kick, as [`crate::kick::kick_each`] books it.
#[inline(always)]
pub(crate) fn kick_packed<R: Registers, S: Space>(
    registers: &R,
    state: &mut ChunkState<'_>,
    loads: &ChunkLoads<'_>,
    work: &mut [f64],
    h: f64,
    drift: Option<&Drift<'_, S>>,
) -> bool {
    advance(registers, state, loads, work, h, drift);
    all_written_finite(registers, state, drift.is_some())
}

/// The most spheres with a zero inverse mass (a clump's, a ghost) that [`kick_holding`] holds aside in a
/// chunk; a chunk with more is kicked sphere by sphere.
pub(crate) const HELD_MOST: usize = 128;

/// [`kick_packed`] of a chunk in which up to [`HELD_MOST`] spheres have a zero inverse mass: their state
/// (position, velocity, angular velocity, orientation) is held aside, the packed loops run over the whole
/// chunk, and the held state is put back (their dampers' work set to 0), so that they are left exactly as
/// [`crate::kick::kick_each`] leaves them, whatever the loops computed for them. The test of finiteness then
/// covers them too: their values are a clump's placement or a ghost's owner's, which were tested there.
/// Panics on a chunk with more than [`HELD_MOST`] of them ([`crate::kick::kick_chunk`] never passes one).
#[inline(always)]
pub(crate) fn kick_holding<R: Registers, S: Space>(
    registers: &R,
    state: &mut ChunkState<'_>,
    loads: &ChunkLoads<'_>,
    work: &mut [f64],
    h: f64,
    drift: Option<&Drift<'_, S>>,
) -> bool {
    let n = state.velocities.len();
    // The held are few and lie anywhere among the others: groups of eight without one are passed over after
    // one packed test; within a group, every index is written and kept by counting it only if its inverse
    // mass is zero (no branch per sphere). One slot more, for the writes after the last held.
    const GROUP: usize = 8;
    let mut index = [0usize; HELD_MOST + 1];
    let mut count = 0;
    for (g, group) in loads.inverse_mass[..n].chunks(GROUP).enumerate() {
        if group.iter().fold(false, |any, &inverse_mass| any | (inverse_mass == 0.0)) {
            for (j, inverse_mass) in group.iter().enumerate() {
                index[count] = g * GROUP + j;
                count += usize::from(*inverse_mass == 0.0);
            }
        }
    }
    let index = &index[..count];
    let mut held = [(Vec3::zeros(), Vec3::zeros(), Vec3::zeros(), Quat::identity()); HELD_MOST];
    for (held, &k) in held.iter_mut().zip(index) {
        *held = (state.positions[k], state.velocities[k], state.angular_velocities[k], state.orientations[k]);
    }
    advance(registers, state, loads, work, h, drift);
    let damped = !loads.damper_force.is_empty();
    for (held, &k) in held.iter().zip(index) {
        (state.positions[k], state.velocities[k], state.angular_velocities[k], state.orientations[k]) = *held;
        if damped {
            work[k] = 0.0;
        }
    }
    all_written_finite(registers, state, drift.is_some())
}

/// The packed loops of [`kick_packed`] over a whole chunk, without the test of finiteness.
#[inline(always)]
fn advance<R: Registers, S: Space>(
    registers: &R,
    state: &mut ChunkState<'_>,
    loads: &ChunkLoads<'_>,
    work: &mut [f64],
    h: f64,
    drift: Option<&Drift<'_, S>>,
) {
    let n = state.velocities.len();
    let (velocities, angular_velocities) = (&mut state.velocities[..n], &mut state.angular_velocities[..n]);
    let (force, torque) = (&loads.force[..n], &loads.torque[..n]);
    let (inverse_mass, inverse_inertia) = (&loads.inverse_mass[..n], &loads.inverse_inertia[..n]);
    if !loads.damper_force.is_empty() {
        let (damper_force, damper_torque) = (&loads.damper_force[..n], &loads.damper_torque[..n]);
        for (k, work) in work[..n].iter_mut().enumerate() {
            let dv = force[k] * (h * inverse_mass[k]);
            let dw = torque[k] * (h * inverse_inertia[k]);
            *work =
                damper_work(&damper_force[k], &damper_torque[k], &velocities[k], &angular_velocities[k], &dv, &dw, h);
        }
    }
    registers.kick(cast_slice_mut(velocities), cast_slice(force), inverse_mass, h);
    registers.kick(cast_slice_mut(angular_velocities), cast_slice(torque), inverse_inertia, h);
    let Some(drift) = drift else {
        return;
    };
    let positions = &mut state.positions[..n];
    registers.drift(cast_slice_mut(positions), cast_slice(velocities), drift.dt);
    drift.space.wrap_all(positions, velocities);
    if drift.turn_orientations {
        for (q, w) in state.orientations[..n].iter_mut().zip(angular_velocities.iter()) {
            *q = turn(q, w, drift.dt);
        }
    }
}

/// Whether the chunk's velocities and angular velocities, and with a drift its positions, are all finite.
#[inline(always)]
fn all_written_finite<R: Registers>(registers: &R, state: &ChunkState<'_>, drifted: bool) -> bool {
    (!drifted || registers.all_finite(cast_slice(state.positions)))
        && registers.all_finite(cast_slice(state.velocities))
        && registers.all_finite(cast_slice(state.angular_velocities))
}

/// The packed loops of [`kick_packed`] in the registers of one instruction set: each a function of its own
/// over slices, which the compiler knows do not overlap, so that it packs them.
pub(crate) trait Registers {
    /// `u_k += l_k (h a_k)` ([`kick_components`]).
    fn kick(&self, values: &mut [f64], loads: &[f64], inverse: &[f64], h: f64);
    /// `x += v dt`, component by component.
    fn drift(&self, positions: &mut [f64], velocities: &[f64], dt: f64);
    /// Whether every value is finite ([`all_finite`]).
    fn all_finite(&self, values: &[f64]) -> bool;
    /// [`SkinProbe::displacements_squared`].
    fn skin<S: Space>(&self, probe: &SkinProbe<'_>, space: &S, first: usize, positions: &[Vec3], squared: &mut [f64]);
}

/// Two doubles per register, what every x86-64 CPU has.
pub(crate) struct Sse2;

impl Registers for Sse2 {
    #[inline(never)]
    fn kick(&self, values: &mut [f64], loads: &[f64], inverse: &[f64], h: f64) {
        kick_components(values, loads, inverse, h);
    }

    #[inline(never)]
    fn drift(&self, positions: &mut [f64], velocities: &[f64], dt: f64) {
        drift_components(positions, velocities, dt);
    }

    #[inline(never)]
    fn all_finite(&self, values: &[f64]) -> bool {
        all_finite(values)
    }

    #[inline(never)]
    fn skin<S: Space>(&self, probe: &SkinProbe<'_>, space: &S, first: usize, positions: &[Vec3], squared: &mut [f64]) {
        probe.displacements_squared(space, first, positions, squared);
    }
}

/// Four doubles per register, on a CPU found to have AVX (the only way to make one).
#[cfg(target_arch = "x86_64")]
pub(crate) struct Avx(());

#[cfg(target_arch = "x86_64")]
impl Avx {
    /// `Some` on a CPU with AVX.
    #[inline]
    pub(crate) fn detect() -> Option<Self> {
        std::arch::is_x86_feature_detected!("avx").then_some(Avx(()))
    }
}

#[cfg(target_arch = "x86_64")]
impl Registers for Avx {
    fn kick(&self, values: &mut [f64], loads: &[f64], inverse: &[f64], h: f64) {
        // SAFETY: an `Avx` exists only on a CPU with AVX, the only requirement of the function.
        unsafe { avx::kick(values, loads, inverse, h) }
    }

    fn drift(&self, positions: &mut [f64], velocities: &[f64], dt: f64) {
        // SAFETY: as for `kick`.
        unsafe { avx::drift(positions, velocities, dt) }
    }

    fn all_finite(&self, values: &[f64]) -> bool {
        // SAFETY: as for `kick`.
        unsafe { avx::all_finite(values) }
    }

    fn skin<S: Space>(&self, probe: &SkinProbe<'_>, space: &S, first: usize, positions: &[Vec3], squared: &mut [f64]) {
        // SAFETY: as for `kick`.
        unsafe { avx::skin(probe, space, first, positions, squared) }
    }
}

/// The packed loops compiled for AVX: the same operations on four doubles per register.
#[cfg(target_arch = "x86_64")]
mod avx {
    #[target_feature(enable = "avx")]
    #[inline(never)]
    pub(super) fn kick(values: &mut [f64], loads: &[f64], inverse: &[f64], h: f64) {
        super::kick_components(values, loads, inverse, h);
    }

    #[target_feature(enable = "avx")]
    #[inline(never)]
    pub(super) fn drift(positions: &mut [f64], velocities: &[f64], dt: f64) {
        super::drift_components(positions, velocities, dt);
    }

    #[target_feature(enable = "avx")]
    #[inline(never)]
    pub(super) fn all_finite(values: &[f64]) -> bool {
        super::all_finite(values)
    }

    #[target_feature(enable = "avx")]
    #[inline(never)]
    pub(super) fn skin<S: dem_geometry::Space>(
        probe: &dem_geometry::SkinProbe<'_>,
        space: &S,
        first: usize,
        positions: &[dem_core::Vec3],
        squared: &mut [f64],
    ) {
        probe.displacements_squared(space, first, positions, squared);
    }
}

/// The two largest squared displacements since the neighbour list's build among spheres
/// `first..first + positions.len()`, now at `positions`, and only those marked in `owned` if it is given:
/// the displacements in packed loops ([`SkinProbe::displacements_squared`], in the widest registers the CPU
/// has), then the two largest picked ([`SkinProbe::insert`]).
pub(crate) fn skin_top<S: Space>(
    probe: &SkinProbe<'_>,
    space: &S,
    first: usize,
    positions: &[Vec3],
    owned: Option<&[bool]>,
) -> (f64, f64) {
    const BLOCK: usize = 1024;
    let mut squared = [0.0; BLOCK];
    let mut top = (0.0, 0.0);
    for (block, positions) in positions.chunks(BLOCK).enumerate() {
        let (start, squared) = (first + block * BLOCK, &mut squared[..positions.len()]);
        #[cfg(target_arch = "x86_64")]
        let packed = Avx::detect().map(|avx| avx.skin(probe, space, start, positions, squared)).is_some();
        #[cfg(not(target_arch = "x86_64"))]
        let packed = false;
        if !packed {
            Sse2.skin(probe, space, start, positions, squared);
        }
        for (k, squared) in (start..).zip(squared.iter()) {
            if owned.is_none_or(|owned| owned[k]) {
                top = SkinProbe::insert(top, *squared);
            }
        }
    }
    top
}

/// `x += v dt` for 3-vectors laid out as components: `x + v dt` is what a 3-vector computes, component by
/// component.
#[inline(always)]
fn drift_components(positions: &mut [f64], velocities: &[f64], dt: f64) {
    for (x, v) in positions.iter_mut().zip(velocities) {
        *x += v * dt;
    }
}

/// `u_k += l_k (h a_k)` for the 3-vectors `u` and `l` laid out as components, `a` one factor per vector (an
/// inverse mass or inertia): `l_k (h a_k)` is the product a 3-vector times a scalar computes, component by
/// component, and so is the sum. Four vectors (twelve components) per turn of the loop.
#[inline(always)]
fn kick_components(values: &mut [f64], loads: &[f64], inverse: &[f64], h: f64) {
    let groups = inverse.len() / 4;
    let (packed, rest) = values.split_at_mut(12 * groups);
    let (packed_loads, rest_loads) = loads.split_at(12 * groups);
    for ((values, loads), inverse) in
        packed.chunks_exact_mut(12).zip(packed_loads.chunks_exact(12)).zip(inverse.chunks_exact(4))
    {
        let scale: [f64; 4] = std::array::from_fn(|j| h * inverse[j]);
        for c in 0..12 {
            values[c] += loads[c] * scale[c / 3];
        }
    }
    for ((values, loads), inverse) in
        rest.chunks_exact_mut(3).zip(rest_loads.chunks_exact(3)).zip(&inverse[4 * groups..])
    {
        let scale = h * inverse;
        for c in 0..3 {
            values[c] += loads[c] * scale;
        }
    }
}

/// Whether every value is finite: its exponent bits are not all ones (a fold without a branch, which the
/// compiler packs).
#[inline(always)]
fn all_finite(values: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    values.iter().fold(true, |finite, value| finite & (value.to_bits() & EXPONENT != EXPONENT))
}
