//! The kick of a chunk in packed loops over the components of its 3-vectors:
//!
//! ```text
//! v_c += F_c (h / m),  w_c += T_c (h / J)      four spheres' twelve components at a time
//! x_c += v_c dt                                 (with a drift; then the wrap and the turn per sphere)
//! W_d = (F_d . (v + dv/2) + T_d . (w + dw/2)) h  the bond dampers' work, four spheres at a time
//! ```
//!
//! in the widest registers the CPU has (AVX, else SSE2), found at run time. Every component gets the
//! operations the sphere-by-sphere kick ([`crate::kick::kick_each`]) gives it, in the same order, and AVX and
//! SSE2 compute the same IEEE-754 products and sums (no fused multiply–add), so the bits are the same on every
//! x86-64 CPU. Only the test of finiteness differs: it looks at each value's exponent, exact, where the
//! sphere-by-sphere kick tests a sum that can raise a false alarm. Spheres not integrated alone (a clump's, a
//! part's ghosts) keep their values by a select per component ([`kick_packed`] with `MASKED`).

use crate::chunk::{ChunkLoads, ChunkState, Drift, damper_work};
use crate::rotation::turn;
use bytemuck::{cast_slice, cast_slice_mut};
use dem_core::Vec3;
use dem_geometry::{SkinProbe, Space};

/// [`crate::kick::kick_chunk`] in passes over the components: `v += F (h/m)` and `w += T (h/J)` four spheres
/// at a time, then with a drift `x += v dt`, the wrap ([`Space::wrap_all`]: only groups with a sphere outside
/// the cell are wrapped one by one) and the turn sphere by sphere, then the test of every value written
/// (exact: no false alarm). The dampers' work is booked first, from the velocities before the kick, as
/// [`crate::kick::kick_each`] books it.
///
/// `MASKED`, for a chunk in which some spheres have a zero inverse mass (a clump's, a ghost): those are left
/// exactly as [`crate::kick::kick_each`] leaves them, whatever their loads. The loops compute every sphere's
/// new values and keep the old ones of those (a select per component, no branch), the wrap and the turn pass
/// over them, and their dampers' work is 0. The test of finiteness covers them too: their values are a
/// clump's placement or a ghost's owner's, which were tested there. Without `MASKED` every inverse mass must
/// be nonzero.
#[inline(always)]
pub(crate) fn kick_packed<const MASKED: bool, R: Registers, S: Space>(
    registers: &R,
    state: &mut ChunkState<'_>,
    loads: &ChunkLoads<'_>,
    work: &mut [f64],
    h: f64,
    drift: Option<&Drift<'_, S>>,
) -> bool {
    let n = state.velocities.len();
    let (velocities, angular_velocities) = (&mut state.velocities[..n], &mut state.angular_velocities[..n]);
    let (force, torque) = (&loads.force[..n], &loads.torque[..n]);
    let (inverse_mass, inverse_inertia) = (&loads.inverse_mass[..n], &loads.inverse_inertia[..n]);
    if !loads.damper_force.is_empty() {
        let motion = DamperMotion {
            damper_force: &loads.damper_force[..n],
            damper_torque: &loads.damper_torque[..n],
            velocity: velocities,
            angular_velocity: angular_velocities,
            force,
            torque,
            inverse_mass,
            inverse_inertia,
        };
        registers.damper_work::<MASKED>(&mut work[..n], &motion, h);
    }
    registers.kick::<MASKED>(cast_slice_mut(velocities), cast_slice(force), inverse_mass, inverse_mass, h);
    registers.kick::<MASKED>(cast_slice_mut(angular_velocities), cast_slice(torque), inverse_inertia, inverse_mass, h);
    if let Some(drift) = drift {
        let positions = &mut state.positions[..n];
        registers.drift::<MASKED>(cast_slice_mut(positions), cast_slice(velocities), inverse_mass, drift.dt);
        if MASKED {
            drift.space.wrap_all_where(positions, velocities, |k| inverse_mass[k] != 0.0);
        } else {
            drift.space.wrap_all(positions, velocities);
        }
        if drift.turn_orientations {
            for ((q, w), inverse_mass) in
                state.orientations[..n].iter_mut().zip(angular_velocities.iter()).zip(inverse_mass)
            {
                if !MASKED || *inverse_mass != 0.0 {
                    *q = turn(q, w, drift.dt);
                }
            }
        }
    }
    all_written_finite(registers, state, drift.is_some())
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
    /// `u_k += l_k (h a_k)` ([`kick_components`]; `MASKED`: of the vectors `k` with `m_k != 0` only).
    fn kick<const MASKED: bool>(&self, values: &mut [f64], loads: &[f64], inverse: &[f64], m: &[f64], h: f64);
    /// `x_k += v_k dt`, component by component ([`drift_components`]; `MASKED`: with `m_k != 0` only).
    fn drift<const MASKED: bool>(&self, positions: &mut [f64], velocities: &[f64], m: &[f64], dt: f64);
    /// The dampers' work over the kick, [`damper_work_each`]'s bits (`MASKED`: 0 where `m_k = 0`).
    fn damper_work<const MASKED: bool>(&self, work: &mut [f64], motion: &DamperMotion<'_>, h: f64);
    /// Whether every value is finite ([`all_finite`]).
    fn all_finite(&self, values: &[f64]) -> bool;
    /// [`SkinProbe::displacements_squared`].
    fn skin<S: Space>(&self, probe: &SkinProbe<'_>, space: &S, first: usize, positions: &[Vec3], squared: &mut [f64]);
}

/// Two doubles per register, what every x86-64 CPU has.
pub(crate) struct Sse2;

impl Registers for Sse2 {
    #[inline(never)]
    fn kick<const MASKED: bool>(&self, values: &mut [f64], loads: &[f64], inverse: &[f64], m: &[f64], h: f64) {
        kick_components::<MASKED>(values, loads, inverse, m, h);
    }

    #[inline(never)]
    fn drift<const MASKED: bool>(&self, positions: &mut [f64], velocities: &[f64], m: &[f64], dt: f64) {
        drift_components::<MASKED>(positions, velocities, m, dt);
    }

    #[inline(never)]
    fn damper_work<const MASKED: bool>(&self, work: &mut [f64], motion: &DamperMotion<'_>, h: f64) {
        damper_work_each::<MASKED>(work, motion, h);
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
    fn kick<const MASKED: bool>(&self, values: &mut [f64], loads: &[f64], inverse: &[f64], m: &[f64], h: f64) {
        // SAFETY: an `Avx` exists only on a CPU with AVX, the only requirement of the function.
        unsafe { avx::kick::<MASKED>(values, loads, inverse, m, h) }
    }

    fn drift<const MASKED: bool>(&self, positions: &mut [f64], velocities: &[f64], m: &[f64], dt: f64) {
        // SAFETY: as for `kick`.
        unsafe { avx::drift::<MASKED>(positions, velocities, m, dt) }
    }

    fn damper_work<const MASKED: bool>(&self, work: &mut [f64], motion: &DamperMotion<'_>, h: f64) {
        // SAFETY: as for `kick`.
        unsafe { avx::damper_work::<MASKED>(work, motion, h) }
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
    use std::arch::x86_64::{
        __m256d, _CMP_EQ_OQ, _CMP_NEQ_UQ, _mm_movedup_pd, _mm_unpackhi_pd, _mm256_add_pd, _mm256_blend_pd,
        _mm256_blendv_pd, _mm256_castpd128_pd256, _mm256_castpd256_pd128, _mm256_cmp_pd, _mm256_extractf128_pd,
        _mm256_insertf128_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_permute2f128_pd, _mm256_set1_pd,
        _mm256_setzero_pd, _mm256_shuffle_pd, _mm256_storeu_pd,
    };

    #[target_feature(enable = "avx")]
    #[inline(never)]
    pub(super) fn kick<const MASKED: bool>(values: &mut [f64], loads: &[f64], inverse: &[f64], m: &[f64], h: f64) {
        if MASKED {
            kick_masked(values, loads, inverse, m, h);
        } else {
            super::kick_components::<false>(values, loads, inverse, m, h);
        }
    }

    #[target_feature(enable = "avx")]
    #[inline(never)]
    pub(super) fn drift<const MASKED: bool>(positions: &mut [f64], velocities: &[f64], m: &[f64], dt: f64) {
        if MASKED {
            drift_masked(positions, velocities, m, dt);
        } else {
            super::drift_components::<false>(positions, velocities, m, dt);
        }
    }

    /// The three registers of four spheres' twelve components `[x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3]`
    /// holding each sphere's value of `[a0 a1 a2 a3]`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn spread(a: __m256d) -> [__m256d; 3] {
        let (low, high) = (_mm256_castpd256_pd128(a), _mm256_extractf128_pd::<1>(a));
        let join = |l, h| _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(l), h);
        [
            join(_mm_movedup_pd(low), low),
            join(_mm_unpackhi_pd(low, low), _mm_movedup_pd(high)),
            join(high, _mm_unpackhi_pd(high, high)),
        ]
    }

    /// `value`, through an empty `asm` block that the compiler cannot see into. A blend of a value loaded from
    /// an address, stored back there, would be compiled to a masked store (`vmaskmovpd`), which is several
    /// times slower than a blend and a store on AMD's CPUs (this machine's included); the block costs no
    /// instruction.
    #[target_feature(enable = "avx")]
    #[inline]
    fn opaque(mut value: __m256d) -> __m256d {
        // SAFETY: the block is empty: it reads and writes nothing but the register it is given.
        unsafe { std::arch::asm!("/* {0} */", inout(ymm_reg) value, options(pure, nomem, nostack, preserves_flags)) };
        value
    }

    /// [`super::kick_components`]`::<true>` in AVX registers: the same products and sums, four spheres at a
    /// time, each component's new value kept where `m != 0` (`!=` as Rust's: true for a NaN).
    #[target_feature(enable = "avx")]
    #[inline]
    fn kick_masked(values: &mut [f64], loads: &[f64], inverse: &[f64], m: &[f64], h: f64) {
        let groups = inverse.len() / 4;
        assert!(values.len() >= 12 * groups && loads.len() >= 12 * groups && m.len() >= 4 * groups);
        let (h4, zero) = (_mm256_set1_pd(h), _mm256_setzero_pd());
        for g in 0..groups {
            // SAFETY: the asserts above keep every load and store inside the slices.
            unsafe {
                let scale = spread(_mm256_mul_pd(h4, _mm256_loadu_pd(inverse.as_ptr().add(4 * g))));
                let moved = spread(_mm256_cmp_pd::<_CMP_NEQ_UQ>(_mm256_loadu_pd(m.as_ptr().add(4 * g)), zero));
                add_scaled_where_moved(values.as_mut_ptr().add(12 * g), loads.as_ptr().add(12 * g), scale, moved);
            }
        }
        let rest = 4 * groups..inverse.len();
        super::kick_components::<true>(
            &mut values[12 * groups..],
            &loads[12 * groups..],
            &inverse[rest.clone()],
            &m[rest],
            h,
        );
    }

    /// Four spheres' twelve components at `values`: `u + l s` where `moved`, `u` (its bits) elsewhere, in the
    /// registers [`spread`] lays out (the kick's `s = h/m` per sphere, the drift's `dt`). The blended value
    /// goes through [`opaque`] to its store.
    ///
    /// # Safety
    /// Twelve doubles must be readable and writable at `values` and readable at `loads` (the callers check
    /// their slices' lengths once for all groups, so that the loop has no test per group).
    #[target_feature(enable = "avx")]
    #[inline]
    unsafe fn add_scaled_where_moved(values: *mut f64, loads: *const f64, scale: [__m256d; 3], moved: [__m256d; 3]) {
        for r in 0..3 {
            // SAFETY: the caller's promise covers the four values from `4 r`.
            unsafe {
                let old = _mm256_loadu_pd(values.add(4 * r));
                let new = _mm256_add_pd(old, _mm256_mul_pd(_mm256_loadu_pd(loads.add(4 * r)), scale[r]));
                _mm256_storeu_pd(values.add(4 * r), opaque(_mm256_blendv_pd(old, new, moved[r])));
            }
        }
    }

    /// [`super::drift_components`]`::<true>` in AVX registers, four spheres at a time.
    #[target_feature(enable = "avx")]
    #[inline]
    fn drift_masked(positions: &mut [f64], velocities: &[f64], m: &[f64], dt: f64) {
        let groups = m.len() / 4;
        assert!(positions.len() >= 12 * groups && velocities.len() >= 12 * groups);
        let (dt4, zero) = (_mm256_set1_pd(dt), _mm256_setzero_pd());
        for g in 0..groups {
            // SAFETY: the assert above keeps every load and store inside the slices.
            unsafe {
                let moved = spread(_mm256_cmp_pd::<_CMP_NEQ_UQ>(_mm256_loadu_pd(m.as_ptr().add(4 * g)), zero));
                add_scaled_where_moved(
                    positions.as_mut_ptr().add(12 * g),
                    velocities.as_ptr().add(12 * g),
                    [dt4; 3],
                    moved,
                );
            }
        }
        super::drift_components::<true>(
            &mut positions[12 * groups..],
            &velocities[12 * groups..],
            &m[4 * groups..],
            dt,
        );
    }

    #[target_feature(enable = "avx")]
    #[inline(never)]
    pub(super) fn damper_work<const MASKED: bool>(work: &mut [f64], motion: &super::DamperMotion<'_>, h: f64) {
        let n = work.len();
        let m = motion;
        fn components(v: &[dem_core::Vec3], n: usize) -> &[f64] {
            bytemuck::cast_slice(&v[..n])
        }
        let (v, w) = (components(m.velocity, n), components(m.angular_velocity, n));
        let (f, t) = (components(m.force, n), components(m.torque, n));
        let (fd, td) = (components(m.damper_force, n), components(m.damper_torque, n));
        let (inverse_mass, inverse_inertia) = (&m.inverse_mass[..n], &m.inverse_inertia[..n]);
        let groups = n / 4;
        let (h4, half, zero) = (_mm256_set1_pd(h), _mm256_set1_pd(0.5), _mm256_setzero_pd());
        for g in 0..groups {
            // SAFETY: every slice holds 12 components per sphere of the `n` (4 per group) read here.
            unsafe {
                let load = |values: &[f64], r: usize| _mm256_loadu_pd(values.as_ptr().add(12 * g + 4 * r));
                let scale_v = spread(_mm256_mul_pd(h4, _mm256_loadu_pd(inverse_mass.as_ptr().add(4 * g))));
                let scale_w = spread(_mm256_mul_pd(h4, _mm256_loadu_pd(inverse_inertia.as_ptr().add(4 * g))));
                // F_d (v + (F (h/m)) 0.5) and T_d (w + (T (h/J)) 0.5), component by component.
                let term = |damper: &[f64], velocity: &[f64], load_of: &[f64], scale: &[__m256d; 3], r: usize| {
                    let dv = _mm256_mul_pd(load(load_of, r), scale[r]);
                    _mm256_mul_pd(load(damper, r), _mm256_add_pd(load(velocity, r), _mm256_mul_pd(dv, half)))
                };
                let a = [0, 1, 2].map(|r| term(fd, v, f, &scale_v, r));
                let b = [0, 1, 2].map(|r| term(td, w, t, &scale_w, r));
                // Each sphere's dot products, (x + y) + z, four spheres side by side.
                let dot = |p: [__m256d; 3]| {
                    let [x, y, z] = transpose(p);
                    _mm256_add_pd(_mm256_add_pd(x, y), z)
                };
                let mut booked = _mm256_mul_pd(_mm256_add_pd(dot(a), dot(b)), h4);
                if MASKED {
                    let held = _mm256_cmp_pd::<_CMP_EQ_OQ>(_mm256_loadu_pd(inverse_mass.as_ptr().add(4 * g)), zero);
                    booked = _mm256_blendv_pd(booked, zero, held);
                }
                _mm256_storeu_pd(work.as_mut_ptr().add(4 * g), booked);
            }
        }
        let rest = 4 * groups;
        let rest_motion = m.tail(rest);
        super::damper_work_each::<MASKED>(&mut work[rest..], &rest_motion, h);
    }

    /// Four spheres' components `[x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3]` as `[x0..x3], [y0..y3], [z0..z3]`.
    #[target_feature(enable = "avx")]
    #[inline]
    fn transpose([a0, a1, a2]: [__m256d; 3]) -> [__m256d; 3] {
        let m0 = _mm256_blend_pd::<0b1100>(a0, a1); // x0 y0 x2 y2
        let m1 = _mm256_permute2f128_pd::<0x21>(a0, a2); // z0 x1 z2 x3
        let m2 = _mm256_blend_pd::<0b1100>(a1, a2); // y1 z1 y3 z3
        [_mm256_blend_pd::<0b1010>(m0, m1), _mm256_shuffle_pd::<0b0101>(m0, m2), _mm256_blend_pd::<0b1010>(m1, m2)]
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
/// has), then the two largest picked ([`SkinProbe::insert`]) among the groups with one above the second
/// largest so far.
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
        top = two_largest(top, start, squared, owned);
    }
    top
}

/// `top` after [`SkinProbe::insert`] of every `squared[i]` (of sphere `start + i`) marked in `owned`, if it is
/// given. Nearly every displacement is at or below the second largest so far, which no insertion of it
/// changes: groups of eight of those are passed over after one packed test (a NaN is never below it).
#[inline(always)]
pub(crate) fn two_largest(mut top: (f64, f64), start: usize, squared: &[f64], owned: Option<&[bool]>) -> (f64, f64) {
    const GROUP: usize = 8;
    for (group, squared) in squared.chunks(GROUP).enumerate() {
        let second = top.1;
        if squared.iter().fold(true, |below, &squared| below & (squared <= second)) {
            continue;
        }
        for (k, squared) in (start + group * GROUP..).zip(squared.iter()) {
            if owned.is_none_or(|owned| owned[k]) {
                top = SkinProbe::insert(top, *squared);
            }
        }
    }
    top
}

/// `x += v dt` for 3-vectors laid out as components: `x + v dt` is what a 3-vector computes, component by
/// component. `MASKED`: vector `k` only if `m_k != 0` (the others keep their bits: a select, no branch), four
/// vectors at a time.
#[inline(always)]
fn drift_components<const MASKED: bool>(positions: &mut [f64], velocities: &[f64], m: &[f64], dt: f64) {
    if !MASKED {
        for (x, v) in positions.iter_mut().zip(velocities) {
            *x += v * dt;
        }
        return;
    }
    let groups = m.len() / 4;
    let (packed, rest) = positions.split_at_mut(12 * groups);
    let (packed_velocities, rest_velocities) = velocities.split_at(12 * groups);
    for ((positions, velocities), m) in
        packed.chunks_exact_mut(12).zip(packed_velocities.chunks_exact(12)).zip(m.chunks_exact(4))
    {
        for c in 0..12 {
            let moved = positions[c] + velocities[c] * dt;
            positions[c] = if m[c / 3] != 0.0 { moved } else { positions[c] };
        }
    }
    for ((positions, velocities), m) in
        rest.chunks_exact_mut(3).zip(rest_velocities.chunks_exact(3)).zip(&m[4 * groups..])
    {
        for c in 0..3 {
            let moved = positions[c] + velocities[c] * dt;
            positions[c] = if *m != 0.0 { moved } else { positions[c] };
        }
    }
}

/// `u_k += l_k (h a_k)` for the 3-vectors `u` and `l` laid out as components, `a` one factor per vector (an
/// inverse mass or inertia): `l_k (h a_k)` is the product a 3-vector times a scalar computes, component by
/// component, and so is the sum. Four vectors (twelve components) per turn of the loop. `MASKED`: vector `k`
/// only if `m_k != 0`; the others keep their bits (a select per component, no branch).
#[inline(always)]
fn kick_components<const MASKED: bool>(values: &mut [f64], loads: &[f64], inverse: &[f64], m: &[f64], h: f64) {
    let groups = inverse.len() / 4;
    let (packed, rest) = values.split_at_mut(12 * groups);
    let (packed_loads, rest_loads) = loads.split_at(12 * groups);
    let m = if MASKED { m } else { inverse };
    for (((values, loads), inverse), m) in packed
        .chunks_exact_mut(12)
        .zip(packed_loads.chunks_exact(12))
        .zip(inverse.chunks_exact(4))
        .zip(m.chunks_exact(4))
    {
        let scale: [f64; 4] = std::array::from_fn(|j| h * inverse[j]);
        for c in 0..12 {
            let kicked = values[c] + loads[c] * scale[c / 3];
            values[c] = if !MASKED || m[c / 3] != 0.0 { kicked } else { values[c] };
        }
    }
    for (((values, loads), inverse), m) in
        rest.chunks_exact_mut(3).zip(rest_loads.chunks_exact(3)).zip(&inverse[4 * groups..]).zip(&m[4 * groups..])
    {
        let scale = h * inverse;
        for c in 0..3 {
            let kicked = values[c] + loads[c] * scale;
            values[c] = if !MASKED || *m != 0.0 { kicked } else { values[c] };
        }
    }
}

/// What the dampers' work over a kick reads.
pub(crate) struct DamperMotion<'a> {
    damper_force: &'a [Vec3],
    damper_torque: &'a [Vec3],
    velocity: &'a [Vec3],
    angular_velocity: &'a [Vec3],
    force: &'a [Vec3],
    torque: &'a [Vec3],
    inverse_mass: &'a [f64],
    inverse_inertia: &'a [f64],
}

impl DamperMotion<'_> {
    /// The same, of the spheres from `first` on.
    fn tail(&self, first: usize) -> DamperMotion<'_> {
        DamperMotion {
            damper_force: &self.damper_force[first..],
            damper_torque: &self.damper_torque[first..],
            velocity: &self.velocity[first..],
            angular_velocity: &self.angular_velocity[first..],
            force: &self.force[first..],
            torque: &self.torque[first..],
            inverse_mass: &self.inverse_mass[first..],
            inverse_inertia: &self.inverse_inertia[first..],
        }
    }
}

/// [`damper_work`] of every sphere, one at a time. `MASKED`: 0 for a sphere with `m_k = 0` (a select,
/// whatever was computed for it).
#[inline(always)]
fn damper_work_each<const MASKED: bool>(work: &mut [f64], motion: &DamperMotion<'_>, h: f64) {
    let m = motion;
    for (k, work) in work.iter_mut().enumerate() {
        let dv = m.force[k] * (h * m.inverse_mass[k]);
        let dw = m.torque[k] * (h * m.inverse_inertia[k]);
        let booked =
            damper_work(&m.damper_force[k], &m.damper_torque[k], &m.velocity[k], &m.angular_velocity[k], &dv, &dw, h);
        *work = if MASKED && m.inverse_mass[k] == 0.0 { 0.0 } else { booked };
    }
}

/// Whether every value is finite: its exponent bits are not all ones (a fold without a branch, which the
/// compiler packs).
#[inline(always)]
fn all_finite(values: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    values.iter().fold(true, |finite, value| finite & (value.to_bits() & EXPONENT != EXPONENT))
}
