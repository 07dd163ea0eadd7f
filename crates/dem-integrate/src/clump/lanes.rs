//! Rigid clumps [`LANES`] at a time, in SIMD lanes across clumps: the half kick `V += F/M h`, `L += T h`, the
//! free rotor, the angular velocity `w = q (I^-1 q^-1 L)`, the branch vectors `b_s = q o_s`, the gather
//! `F = sum f_s`, `T = sum (b_s x f_s + t_s)` and the placement `x_s = X + b_s`, `v_s = V + w x b_s` of
//! [`super::body`].
//!
//! Operation for operation the scalar code's, in its order, with nalgebra's products written out: `q v`
//! as `(t q_w + u x t) + v` with `t = (u x v) 2` (`u` the vector part; `q^-1 v` the same with `-u`), the
//! rotation matrix of `q` as nalgebra forms it, `R o` as `(R_r0 o_x + R_r1 o_y) + R_r2 o_z`. So lane `l`
//! gives clump `l` the bits the scalar code gives it, on SSE2 and on AVX alike (no fused multiply–add; tested
//! clump by clump, and end to end by the engine's digests). What leaves the lanes, clump by clump: a rotor
//! angle outside the series of [`lane_sin_cos`], the wrap of the centres, of spheres not inside the primary
//! cell (and of non-finite ones), and the orientations of spheres (written only when a law reads them). The
//! lanes keep no memo of branch vectors between the halves: the gather turns the offsets again, in lanes, and
//! keeps them for the placement that follows it.

use super::body::{Clump, LANES, Placed, SphereStateMut};
use crate::rotation::SPLITTING;
use dem_core::{LaneVec3, Lanes, Quat, Vec3, lane_sin_cos};
use dem_geometry::Space;
use nalgebra::Quaternion;

type L = Lanes<LANES>;
type V = LaneVec3<LANES>;

/// What a group's update needs besides the clumps and the spheres.
pub(crate) struct GroupContext<'a, S> {
    pub space: &'a S,
    /// Per axis, the primary cell's `[lower, upper)` (infinite on an open axis): a sphere inside it is left as
    /// it is by the space's wrap.
    pub lower: Vec3,
    pub upper: Vec3,
    /// The first sphere of each clump of the group, relative to the start of the view.
    pub first: [usize; LANES],
    /// Spheres per clump (the same for the whole group).
    pub count: usize,
}

/// The sphere arrays the gather reads: every sphere's force and torque.
pub(crate) type Loads<'a> = (&'a [Vec3], &'a [Vec3]);

/// The group `clumps` if it can go through the lanes: [`LANES`] clumps of one sphere count.
pub(crate) fn as_lanes(clumps: &mut [Clump]) -> Option<&mut [Clump; LANES]> {
    let group = <&mut [Clump; LANES]>::try_from(clumps).ok()?;
    let count = group[0].sphere_count();
    group.iter().all(|c| c.sphere_count() == count).then_some(group)
}

/// A unit quaternion per lane: vector part `u = (i, j, k)`, scalar part `w`.
#[derive(Clone, Copy)]
struct LaneQuat {
    u: V,
    w: L,
}

impl LaneQuat {
    #[inline(always)]
    fn of(clumps: &[Clump; LANES]) -> Self {
        Self { u: V::from_fn(|l| clumps[l].orientation.imag()), w: L::from_fn(|l| clumps[l].orientation.w) }
    }

    #[inline(always)]
    fn lane(&self, l: usize) -> Quat {
        Quat::new_unchecked(Quaternion::new(self.w.0[l], self.u.x.0[l], self.u.y.0[l], self.u.z.0[l]))
    }

    /// `q v` (nalgebra's `UnitQuaternion * Vector3`).
    #[inline(always)]
    fn transform(&self, v: &V) -> V {
        rotate(&self.u, self.w, v)
    }

    /// `q^-1 v`: the conjugate's `q v` (nalgebra's `inverse_transform_vector`).
    #[inline(always)]
    fn inverse_transform(&self, v: &V) -> V {
        let u = V { x: -self.u.x, y: -self.u.y, z: -self.u.z };
        rotate(&u, self.w, v)
    }

    /// The rows of the rotation matrix, as nalgebra's `to_rotation_matrix` forms its entries.
    #[inline(always)]
    fn rotation_rows(&self) -> [V; 3] {
        let (i, j, k, w) = (self.u.x, self.u.y, self.u.z, self.w);
        let two = L::splat(2.0);
        let (ww, ii, jj, kk) = (w * w, i * i, j * j, k * k);
        let (ij, wk, wj) = (i * j * two, w * k * two, w * j * two);
        let (ik, jk, wi) = (i * k * two, j * k * two, w * i * two);
        [
            V { x: ww + ii - jj - kk, y: ij - wk, z: wj + ik },
            V { x: wk + ij, y: ww - ii + jj - kk, z: jk - wi },
            V { x: ik - wj, y: wi + jk, z: ww - ii - jj + kk },
        ]
    }
}

/// `(t w + u x t) + v` with `t = (u x v) 2`.
#[inline(always)]
fn rotate(u: &V, w: L, v: &V) -> V {
    let t = u.cross(v).scale(L::splat(2.0));
    t.scale(w) + u.cross(&t) + *v
}

/// `R o` from the rows of `R`: `(R_r0 o_x + R_r1 o_y) + R_r2 o_z`, nalgebra's order.
#[inline(always)]
fn apply(rows: &[V; 3], o: &V) -> V {
    let row = |r: &V| r.x * o.x + r.y * o.y + r.z * o.z;
    V { x: row(&rows[0]), y: row(&rows[1]), z: row(&rows[2]) }
}

/// `v + (f / m) h` per component (a half kick of `v` by the load `f` on mass `m`; `m = 1` for a momentum).
#[inline(always)]
fn kicked(v: V, f: &V, m: Option<L>, h: L) -> V {
    let rate = |c: L| match m {
        Some(m) => c / m * h,
        None => c * h,
    };
    V { x: v.x + rate(f.x), y: v.y + rate(f.y), z: v.z + rate(f.z) }
}

/// [`crate::rotation::free_rotor_lanes`] in lanes: the five sub-rotations about principal axes of
/// [`SPLITTING`], each with its axis known at compile time (so that the quaternion and the momentum stay in
/// registers: a loop over the axes indexed them in memory).
#[inline(always)]
fn free_rotor(q: &mut LaneQuat, momentum: &mut [L; 3], inertia: &[L; 3], h: f64) {
    let h = L::splat(h);
    let rate = [h / inertia[0], h / inertia[1], h / inertia[2]];
    let mut u = [q.u.x, q.u.y, q.u.z];
    let mut w = q.w;
    let [(0, f0), (1, f1), (2, f2), (1, f3), (0, f4)] = SPLITTING else {
        unreachable!("the splitting turns about axes 0, 1, 2, 1, 0")
    };
    sub_rotation::<0>(f0, &rate, momentum, &mut u, &mut w);
    sub_rotation::<1>(f1, &rate, momentum, &mut u, &mut w);
    sub_rotation::<2>(f2, &rate, momentum, &mut u, &mut w);
    sub_rotation::<1>(f3, &rate, momentum, &mut u, &mut w);
    sub_rotation::<0>(f4, &rate, momentum, &mut u, &mut w);
    // nalgebra's renormalize_fast: q (3 - |q|^2) / 2, with |q|^2 summed as its 4-vector dot product does,
    // (i i + k k) + (j j + w w).
    let squared_norm = (u[0] * u[0] + u[2] * u[2]) + (u[1] * u[1] + w * w);
    let factor = L::splat(0.5) * (L::splat(3.0) - squared_norm);
    *q = LaneQuat { u: V { x: u[0] * factor, y: u[1] * factor, z: u[2] * factor }, w: w * factor };
}

/// The rotation about principal axis `AXIS` by `fraction` of the step, as in
/// [`crate::rotation::free_rotor_lanes`].
#[inline(always)]
fn sub_rotation<const AXIS: usize>(fraction: f64, rate: &[L; 3], momentum: &mut [L; 3], u: &mut [L; 3], w: &mut L) {
    let (a, b) = ((AXIS + 1) % 3, (AXIS + 2) % 3);
    let angle = L::splat(fraction) * rate[AXIS] * momentum[AXIS];
    let (s, c) = lane_sin_cos(L::splat(0.5) * angle);
    let (cos, sin) = (c * c - s * s, L::splat(2.0) * s * c);
    let (m_a, m_b) = (momentum[a], momentum[b]);
    momentum[a] = cos * m_a + sin * m_b;
    momentum[b] = cos * m_b - sin * m_a;
    let (w0, v) = (*w, *u);
    *w = c * w0 - s * v[AXIS];
    u[AXIS] = c * v[AXIS] + s * w0;
    u[a] = c * v[a] + s * v[b];
    u[b] = c * v[b] - s * v[a];
}

/// The angular velocity `q (I^-1 (q^-1 L))` of each lane.
#[inline(always)]
fn angular_velocity(q: &LaneQuat, momentum: &V, inertia: &V) -> V {
    let body = q.inverse_transform(momentum);
    q.transform(&V { x: body.x / inertia.x, y: body.y / inertia.y, z: body.z / inertia.z })
}

/// The first half of a step for a group: half kick `h`, drift `dt` (centres wrapped clump by clump), free
/// rotor, and the spheres placed (positions, velocities, angular velocities; orientations as `placed` says).
/// Returns whether everything placed is finite.
#[inline(always)]
pub(crate) fn first_half<S: Space>(
    clumps: &mut [Clump; LANES],
    context: &GroupContext<'_, S>,
    spheres: SphereStateMut<'_>,
    (h, dt): (f64, f64),
    placed: Placed,
) -> bool {
    let mass = L::from_fn(|l| clumps[l].mass);
    let force = V::from_fn(|l| clumps[l].force);
    let torque = V::from_fn(|l| clumps[l].torque);
    let velocity = kicked(V::from_fn(|l| clumps[l].velocity), &force, Some(mass), L::splat(h));
    let momentum = kicked(V::from_fn(|l| clumps[l].angular_momentum), &torque, None, L::splat(h));
    let centre = V::from_fn(|l| clumps[l].centre) + velocity.scale(L::splat(dt));
    for (l, clump) in clumps.iter_mut().enumerate() {
        (clump.centre, clump.velocity) = (centre.lane(l), velocity.lane(l));
        context.space.wrap(&mut clump.centre, &mut clump.velocity);
    }
    let mut q = LaneQuat::of(clumps);
    let inertia = V::from_fn(|l| clumps[l].principal_inertia);
    let body = q.inverse_transform(&momentum);
    let mut body = [body.x, body.y, body.z];
    free_rotor(&mut q, &mut body, &[inertia.x, inertia.y, inertia.z], dt);
    let momentum = q.transform(&V { x: body[0], y: body[1], z: body[2] });
    for (l, clump) in clumps.iter_mut().enumerate() {
        clump.orientation = q.lane(l);
        clump.angular_momentum = momentum.lane(l);
    }
    let w = angular_velocity(&q, &momentum, &inertia);
    place(clumps, context, spheres, placed, (&q.rotation_rows(), None), &w)
}

/// The second half of a step for a group: the loads gathered from the spheres (`loads`, indexed as the
/// whole sphere arrays: the clumps' own spheres start at `first_global`), the half kick `h`, and the spheres'
/// velocities and angular velocities placed. Returns whether everything placed is finite.
#[inline(always)]
pub(crate) fn second_half<S: Space>(
    clumps: &mut [Clump; LANES],
    context: &GroupContext<'_, S>,
    spheres: SphereStateMut<'_>,
    (loads, first_global): (Loads<'_>, [usize; LANES]),
    h: f64,
) -> bool {
    let q = LaneQuat::of(clumps);
    let rows = q.rotation_rows();
    let (forces, torques) = loads;
    let zero = V::from_fn(|_| Vec3::zeros());
    let (mut force, mut torque) = (zero, zero);
    // The branch vectors, kept for the placement below (same orientation) where a group's clumps are small.
    let mut branch_vectors = [zero; KEPT];
    let offsets = offsets_of(clumps, context.count);
    for k in 0..context.count {
        let f = V::from_fn(|l| forces[first_global[l] + k]);
        let t = V::from_fn(|l| torques[first_global[l] + k]);
        let b = apply(&rows, &V::from_fn(|l| offsets[l][k]));
        if let Some(kept) = branch_vectors.get_mut(k) {
            *kept = b;
        }
        force = force + f;
        torque = torque + (b.cross(&f) + t);
    }
    let mass = L::from_fn(|l| clumps[l].mass);
    let velocity = kicked(V::from_fn(|l| clumps[l].velocity), &force, Some(mass), L::splat(h));
    let momentum = kicked(V::from_fn(|l| clumps[l].angular_momentum), &torque, None, L::splat(h));
    for (l, clump) in clumps.iter_mut().enumerate() {
        (clump.force, clump.torque) = (force.lane(l), torque.lane(l));
        (clump.velocity, clump.angular_momentum) = (velocity.lane(l), momentum.lane(l));
    }
    let w = angular_velocity(&q, &momentum, &V::from_fn(|l| clumps[l].principal_inertia));
    let kept = branch_vectors.get(..context.count);
    place(clumps, context, spheres, Placed { positions: false, orientations: false }, (&rows, kept), &w)
}

/// Spheres per clump up to which [`second_half`] keeps the branch vectors of its gather for its placement.
const KEPT: usize = 8;

/// Each clump's offsets, `count` of them (so that indexing below `count` needs no test).
#[inline(always)]
fn offsets_of(clumps: &[Clump; LANES], count: usize) -> [&[Vec3]; LANES] {
    std::array::from_fn(|l| &clumps[l].offsets[..count])
}

/// Places the spheres of a group rigidly on its clumps (rotation matrices `rows` of their orientations `q`,
/// angular velocities `w`; the branch vectors `q o_s` where given, else turned here), sphere `k` of every clump
/// at once: as [`Clump::place`] does for each clump.
#[inline(always)]
fn place<S: Space>(
    clumps: &[Clump; LANES],
    context: &GroupContext<'_, S>,
    spheres: SphereStateMut<'_>,
    placed: Placed,
    (rows, branch_vectors): (&[V; 3], Option<&[V]>),
    w: &V,
) -> bool {
    let offsets = offsets_of(clumps, context.count);
    let ((position, velocity), (angular_velocity, orientation)) = spheres;
    let centre = V::from_fn(|l| clumps[l].centre);
    let linear_velocity = V::from_fn(|l| clumps[l].velocity);
    let (lower, upper) = (V::from_fn(|_| context.lower), V::from_fn(|_| context.upper));
    // Finite in one test without branches: a sum of finite values is finite unless it overflows.
    let mut sum = w.x + w.y + w.z;
    for k in 0..context.count {
        let b = match branch_vectors {
            Some(kept) => kept[k],
            None => apply(rows, &V::from_fn(|l| offsets[l][k])),
        };
        let mut x = centre + b;
        let mut v = linear_velocity + w.cross(&b);
        let inside = |l: usize| {
            (x.x.0[l] >= lower.x.0[l])
                & (x.x.0[l] < upper.x.0[l])
                & (x.y.0[l] >= lower.y.0[l])
                & (x.y.0[l] < upper.y.0[l])
                & (x.z.0[l] >= lower.z.0[l])
                & (x.z.0[l] < upper.z.0[l])
        };
        if !(0..LANES).fold(true, |all, l| all & inside(l)) {
            let (mut xs, mut vs) = ([Vec3::zeros(); LANES], [Vec3::zeros(); LANES]);
            for l in 0..LANES {
                (xs[l], vs[l]) = (x.lane(l), v.lane(l));
                context.space.wrap(&mut xs[l], &mut vs[l]);
            }
            (x, v) = (V::from_fn(|l| xs[l]), V::from_fn(|l| vs[l]));
        }
        sum += (x.x + x.y + x.z) + (v.x + v.y + v.z);
        for (l, clump) in clumps.iter().enumerate() {
            let s = context.first[l] + k;
            velocity[s] = v.lane(l);
            angular_velocity[s] = w.lane(l);
            if placed.positions {
                position[s] = x.lane(l);
            }
            if placed.orientations {
                orientation[s] = clump.orientation * clump.sphere_orientations[k];
            }
        }
    }
    sum.all(f64::is_finite)
}

/// The registers the lanes run in: AVX where the CPU has it (four lanes in one register), else SSE2 (two
/// registers). The same IEEE operations either way, so the choice changes the speed, never the bits.
#[derive(Clone, Copy)]
pub(crate) struct Registers {
    avx: bool,
}

impl Registers {
    /// The widest this CPU has.
    pub(crate) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            Self { avx: std::arch::is_x86_feature_detected!("avx") }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Self { avx: false }
        }
    }

    /// [`first_half`] in these registers.
    pub(crate) fn first_half<S: Space>(
        self,
        clumps: &mut [Clump; LANES],
        context: &GroupContext<'_, S>,
        spheres: SphereStateMut<'_>,
        steps: (f64, f64),
        placed: Placed,
    ) -> bool {
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: `avx` is set only on a CPU with AVX, the only requirement of the function.
            return unsafe { avx::first_half(clumps, context, spheres, steps, placed) };
        }
        first_half(clumps, context, spheres, steps, placed)
    }

    /// [`second_half`] in these registers.
    pub(crate) fn second_half<S: Space>(
        self,
        clumps: &mut [Clump; LANES],
        context: &GroupContext<'_, S>,
        spheres: SphereStateMut<'_>,
        loads: (Loads<'_>, [usize; LANES]),
        h: f64,
    ) -> bool {
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: as in `first_half`.
            return unsafe { avx::second_half(clumps, context, spheres, loads, h) };
        }
        second_half(clumps, context, spheres, loads, h)
    }
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{Clump, GroupContext, LANES, Loads, Placed, SphereStateMut};
    use dem_geometry::Space;

    #[target_feature(enable = "avx")]
    pub(super) fn first_half<S: Space>(
        clumps: &mut [Clump; LANES],
        context: &GroupContext<'_, S>,
        spheres: SphereStateMut<'_>,
        steps: (f64, f64),
        placed: Placed,
    ) -> bool {
        super::first_half(clumps, context, spheres, steps, placed)
    }

    #[target_feature(enable = "avx")]
    pub(super) fn second_half<S: Space>(
        clumps: &mut [Clump; LANES],
        context: &GroupContext<'_, S>,
        spheres: SphereStateMut<'_>,
        loads: (Loads<'_>, [usize; LANES]),
        h: f64,
    ) -> bool {
        super::second_half(clumps, context, spheres, loads, h)
    }
}

#[cfg(test)]
#[path = "lanes_tests.rs"]
mod tests;
