//! The Potyondy–Cundall step ([`crate::potyondy_cundall`]) for [`LANES`] bonds at once, in SIMD lanes.
//!
//! The same midpoint rule, operation for operation and in the same order, on [`Lanes`] instead of `f64`:
//! lane `k` gives bond `k` the bits the one-bond `PotyondyCundall::evaluate` gives it (tested bond by
//! bond, `tests/lanes.rs`, and end to end by the engine's bit-identity tests). Bonds are read from and
//! written to their usual structures; only the arithmetic runs in lanes. Two things leave the lanes: a
//! spin angle of 1e-3 rad or more (the library's sine, never reached at the engine's steps) and a bond
//! with a strength (its failure test), each done for its own lane with the scalar code.
//!
//! On x86-64 the kernel is compiled twice, for SSE2 (every x86-64 CPU: four lanes in two registers) and for
//! AVX (four lanes in one register), and the AVX copy is chosen at run time where the CPU has it. Both
//! compute the same IEEE additions, multiplications, divisions and square roots (no fused multiply–add is
//! enabled, and Rust never contracts or reorders floating-point arithmetic), so the choice changes the
//! speed, never the bits.

use crate::bond_centre::ElasticLoads;
use crate::potyondy_cundall_state::PotyondyCundallState;
use crate::{BlockVec3, BondKinematics, BondProperties, BondResponse, KinematicsBlock, ResponseBlock};
use dem_core::{LaneVec3, Lanes, lane_sin_cos};

/// Bonds per kernel call.
pub const LANES: usize = 4;

type L = Lanes<LANES>;

/// The one-bond law (`PotyondyCundall::evaluate`), for the bonds the lanes leave.
pub(crate) type OneBond<'a> = dyn Fn(&BondProperties, &BondKinematics, &mut PotyondyCundallState) -> BondResponse + 'a;
type V = LaneVec3<LANES>;

/// Evaluates a block as [`BondLaw::evaluate_block`] asks: groups of [`LANES`] intact bonds in lanes, the
/// rest (skipped or broken bonds in a group, a last partial group) one by one; in the widest registers this
/// CPU has.
pub(crate) fn evaluate_block(
    one_bond: &OneBond,
    properties: &[BondProperties],
    kinematics: &KinematicsBlock,
    states: &mut [PotyondyCundallState],
    skip: &[bool],
    responses: &mut ResponseBlock,
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX (checked just above), the only requirement of the function.
            unsafe { block_avx(one_bond, properties, kinematics, states, skip, responses) };
            return;
        }
    }
    block(one_bond, properties, kinematics, states, skip, responses);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn block_avx(
    one_bond: &OneBond,
    properties: &[BondProperties],
    kinematics: &KinematicsBlock,
    states: &mut [PotyondyCundallState],
    skip: &[bool],
    responses: &mut ResponseBlock,
) {
    block(one_bond, properties, kinematics, states, skip, responses);
}

#[inline(always)]
fn block(
    one_bond: &OneBond,
    properties: &[BondProperties],
    kinematics: &KinematicsBlock,
    states: &mut [PotyondyCundallState],
    skip: &[bool],
    responses: &mut ResponseBlock,
) {
    let n = properties.len();
    let mut start = 0;
    while start < n {
        let end = (start + LANES).min(n);
        let full = end - start == LANES && (start..end).all(|k| !skip[k] && !states[k].broken);
        if full {
            kernel(&properties[start..end], kinematics, start, &mut states[start..end], responses);
        } else {
            for k in start..end {
                if !skip[k] {
                    let response = one_bond(&properties[k], &kinematics.get(k), &mut states[k]);
                    responses.set(k, &response);
                }
            }
        }
        start = end;
    }
}

/// Lanes `start..start + LANES` of a block's vector.
#[inline(always)]
fn load(source: &BlockVec3, start: usize) -> V {
    let lanes = |axis: usize| L::from_fn(|k| source[axis][start + k]);
    V { x: lanes(0), y: lanes(1), z: lanes(2) }
}

/// Stores `value` into lanes `start..start + LANES` of a block's vector.
#[inline(always)]
fn store(target: &mut BlockVec3, start: usize, value: &V) {
    for (axis, lanes) in [value.x, value.y, value.z].into_iter().enumerate() {
        target[axis][start..start + LANES].copy_from_slice(&lanes.0);
    }
}

/// `v cos + k x v + k (k . v) / (1 + cos)`: the smallest rotation taking `from` onto `to` (`k = from x to`).
#[inline(always)]
fn tumble(v: V, k: &V, cos: L, inverse_one_plus_cos: L) -> V {
    v.scale(cos) + k.cross(&v) + k.scale(k.dot(&v) * inverse_one_plus_cos)
}

/// `v cos + axis x v sin`: `v` (perpendicular to `axis`) spun about it.
#[inline(always)]
fn spin(v: V, axis: &V, cos: L, sin: L) -> V {
    v.scale(cos) + axis.cross(&v).scale(sin)
}

/// `v - (v . axis) axis`.
#[inline(always)]
fn perpendicular(v: V, axis: &V) -> V {
    v - axis.scale(v.dot(axis))
}

/// Bonds `start..start + LANES` of the block (`properties` and `states` are theirs alone).
#[inline(always)]
fn kernel(
    properties: &[BondProperties],
    kinematics: &KinematicsBlock,
    start: usize,
    states: &mut [PotyondyCundallState],
    responses: &mut ResponseBlock,
) {
    let (properties, states) = (&properties[..LANES], &mut states[..LANES]);
    let constant = |f: fn(&BondProperties) -> f64| L::from_fn(|k| f(&properties[k]));
    let d = load(&kinematics.displacement, start);
    let velocity_i = load(&kinematics.velocity_i, start);
    let velocity_j = load(&kinematics.velocity_j, start);
    let angular_velocity_i = load(&kinematics.angular_velocity_i, start);
    let angular_velocity_j = load(&kinematics.angular_velocity_j, start);
    let dt = L::splat(kinematics.time_step);

    // The bond centre (`BondCentre::new`).
    let length = d.norm();
    let n = d.scale(L::splat(1.0) / length);
    let half_displacement = d.scale(L::splat(0.5));
    let spin_sum = angular_velocity_i + angular_velocity_j;
    let centre_velocity = (velocity_j - velocity_i) - spin_sum.cross(&half_displacement);
    let normal_velocity = centre_velocity.dot(&n);
    let relative_spin = angular_velocity_j - angular_velocity_i;
    let twist_rate = relative_spin.dot(&n);
    let shear_velocity = centre_velocity - n.scale(normal_velocity);
    let bending_rate = relative_spin - n.scale(twist_rate);

    // 1. First half of the turn.
    let previous_axis = V::from_fn(|k| states[k].axis);
    let mid_axis = (previous_axis + n).normalize();
    let half_tumble = previous_axis.cross(&mid_axis);
    let half_tumble_cos = previous_axis.dot(&mid_axis);
    let inverse = L::splat(1.0) / (L::splat(1.0) + half_tumble_cos);
    let half_spin_angle = dt * L::splat(0.25) * spin_sum.dot(&mid_axis);
    let (sin, cos) = lane_sin_cos(half_spin_angle);
    let shear_before = V::from_fn(|k| states[k].shear_force);
    let bending_before = V::from_fn(|k| states[k].bending_moment);
    let mut shear_force = spin(tumble(shear_before, &half_tumble, half_tumble_cos, inverse), &mid_axis, cos, sin);
    let mut bending_moment = spin(tumble(bending_before, &half_tumble, half_tumble_cos, inverse), &mid_axis, cos, sin);

    // 2. Increments in the mid-step frame.
    let previous_displacement = V::from_fn(|k| states[k].displacement);
    let mid_half_displacement = (previous_displacement + d).scale(L::splat(0.25));
    let relative_velocity = (velocity_j - velocity_i) - spin_sum.cross(&mid_half_displacement);
    shear_force = shear_force + perpendicular(relative_velocity, &mid_axis).scale(constant(|p| p.shear_stiffness) * dt);
    bending_moment =
        bending_moment + perpendicular(relative_spin, &mid_axis).scale(constant(|p| p.bending_stiffness) * dt);
    let twist_before = L::from_fn(|k| states[k].twist_moment);
    let twist_moment = twist_before + constant(|p| p.twist_stiffness) * relative_spin.dot(&mid_axis) * dt;

    // 3. Second half of the turn; 4. in the cross-section plane; Eq. 1 kept total.
    shear_force = perpendicular(spin(tumble(shear_force, &half_tumble, half_tumble_cos, inverse), &n, cos, sin), &n);
    bending_moment =
        perpendicular(spin(tumble(bending_moment, &half_tumble, half_tumble_cos, inverse), &n, cos, sin), &n);
    let normal_stiffness = constant(|p| p.normal_stiffness);
    let normal_force = normal_stiffness * (length - constant(|p| p.rest_length));

    // 5. Dampers (`DamperLoads::new`) and the loads at the centre (`ElasticLoads::response_with_dampers`).
    let (normal_damping, shear_damping) = (constant(|p| p.normal_damping), constant(|p| p.shear_damping));
    let (twist_damping, bending_damping) = (constant(|p| p.twist_damping), constant(|p| p.bending_damping));
    let damper_force = n.scale(normal_damping * normal_velocity) + shear_velocity.scale(shear_damping);
    let damper_couple = n.scale(twist_damping * twist_rate) + bending_rate.scale(bending_damping);
    let dissipation_power = normal_damping * normal_velocity * normal_velocity
        + shear_damping * shear_velocity.norm_squared()
        + twist_damping * twist_rate * twist_rate
        + bending_damping * bending_rate.norm_squared();
    let damper_moment_of_force = half_displacement.cross(&damper_force);
    let damper_moment_on_i = damper_moment_of_force + damper_couple;
    let damper_moment_on_j = damper_moment_of_force - damper_couple;
    let elastic_force = n.scale(normal_force) + shear_force;
    let elastic_couple = n.scale(twist_moment) + bending_moment;
    let elastic_moment_of_force = half_displacement.cross(&elastic_force);
    let force_on_i = elastic_force + damper_force;
    let moment_on_i = elastic_moment_of_force + elastic_couple + damper_moment_on_i;
    let moment_on_j = elastic_moment_of_force - elastic_couple + damper_moment_on_j;
    let potential_energy = L::splat(0.5)
        * (normal_force * normal_force / normal_stiffness
            + shear_force.norm_squared() / constant(|p| p.shear_stiffness)
            + twist_moment * twist_moment / constant(|p| p.twist_stiffness)
            + bending_moment.norm_squared() / constant(|p| p.bending_stiffness));

    store(&mut responses.force_on_i, start, &force_on_i);
    store(&mut responses.moment_on_i, start, &moment_on_i);
    store(&mut responses.moment_on_j, start, &moment_on_j);
    responses.potential_energy[start..start + LANES].copy_from_slice(&potential_energy.0);
    store(&mut responses.damper_force_on_i, start, &damper_force);
    store(&mut responses.damper_moment_on_i, start, &damper_moment_on_i);
    store(&mut responses.damper_moment_on_j, start, &damper_moment_on_j);
    responses.dissipation_power[start..start + LANES].copy_from_slice(&dissipation_power.0);
    responses.broken[start..start + LANES].fill(false);
    for k in 0..LANES {
        states[k] = PotyondyCundallState {
            displacement: d.lane(k),
            axis: n.lane(k),
            shear_force: shear_force.lane(k),
            twist_moment: twist_moment.0[k],
            bending_moment: bending_moment.lane(k),
            broken: false,
        };
        if properties[k].strength.is_some() {
            let loads = ElasticLoads {
                normal_force: normal_force.0[k],
                shear_force: shear_force.lane(k),
                twist_moment: twist_moment.0[k],
                bending_moment: bending_moment.lane(k),
            };
            if loads.failure(&properties[k]).is_some() {
                states[k].broken = true;
                responses.set(start + k, &BondResponse::BROKEN);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BOND_BLOCK, BondLaw, PotyondyCundall};
    use dem_core::{BondMaterial, Quat, Vec3};

    /// A block of bonds in varied states: stretched, bent, spinning (one lane past the sine's series).
    fn block_of_bonds() -> (Vec<BondProperties>, KinematicsBlock, Vec<PotyondyCundallState>) {
        let material = BondMaterial::new(1e8, 0.3, 0.3).unwrap();
        let properties = vec![BondProperties::touching_equal_spheres(&material, 0.5e-3, 2500.0); BOND_BLOCK];
        let mut block = KinematicsBlock::default();
        let mut states = Vec::new();
        for (k, bond) in properties.iter().enumerate() {
            let f = 1.0 + 0.01 * k as f64;
            let spin = if k == 5 { 1e5 } else { 10.0 * f };
            let kinematics = BondKinematics {
                displacement: Vec3::new(1.0e-3 * f, 1.0e-6 * k as f64, -2.0e-6 / f),
                velocity_i: Vec3::new(0.1, 0.2 * f, -0.1),
                velocity_j: Vec3::new(0.11 / f, 0.19, -0.12 * f),
                angular_velocity_i: Vec3::new(spin, -5.0, 3.0 * f),
                angular_velocity_j: Vec3::new(11.0, -4.0 * f, 2.5),
                orientation_i: Quat::identity(),
                orientation_j: Quat::identity(),
                time_step: 1e-7,
            };
            block.set(k, &kinematics);
            let mut state = PotyondyCundall.new_state(bond, &kinematics);
            state.shear_force = Vec3::new(1e-3, -2e-3 * f, 5e-4);
            state.bending_moment = Vec3::new(-1e-7 * f, 3e-7, 2e-7);
            state.twist_moment = 1e-7 / f;
            state.axis = (state.axis + Vec3::new(0.0, 1e-3, -1e-3 * f)).normalize();
            states.push(state);
        }
        (properties, block, states)
    }

    #[test]
    fn the_avx_and_the_sse2_kernels_give_the_same_bits() {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            let (properties, block, states) = block_of_bonds();
            let skip = [false; BOND_BLOCK];
            let (mut portable_states, mut avx_states) = (states.clone(), states);
            let (mut portable, mut avx) = (ResponseBlock::default(), ResponseBlock::default());
            let one = |p: &BondProperties, k: &BondKinematics, s: &mut PotyondyCundallState| {
                PotyondyCundall.evaluate(p, k, s)
            };
            self::block(&one, &properties, &block, &mut portable_states, &skip, &mut portable);
            // SAFETY: the CPU has AVX (checked above).
            unsafe { block_avx(&one, &properties, &block, &mut avx_states, &skip, &mut avx) };
            let bits = |r: &ResponseBlock| format!("{r:?}");
            assert_eq!(bits(&portable), bits(&avx));
            assert_eq!(format!("{portable_states:?}"), format!("{avx_states:?}"));
            // And both are the one-by-one law's.
            let mut alone = ResponseBlock::default();
            let (_, _, mut states) = block_of_bonds();
            for (k, (bond, state)) in properties.iter().zip(&mut states).enumerate() {
                alone.set(k, &PotyondyCundall.evaluate(bond, &block.get(k), state));
            }
            assert_eq!(bits(&portable), bits(&alone));
        }
    }
}
