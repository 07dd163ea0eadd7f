//! Newton's third law for a bond, and its independence of the order `(i, j)` or `(j, i)`. Each law alone.

use crate::common::{CASES, Pair, Velocities, bonded_pair, deforming_velocities};
use dem_bond::{BondLaw, BondResponse, PotyondyCundall, TotalRotation};
use proptest::prelude::*;

const STEPS: usize = 200;

/// Drives the pair with `velocities` (per unit time, `dt = 1`) for `STEPS` steps and calls `check` with
/// the pair and the response after every step.
fn drive<L: BondLaw>(
    law: &L,
    mut pair: Pair,
    velocities: Velocities,
    mut check: impl FnMut(&Pair, &BondResponse) -> Result<(), TestCaseError>,
) -> Result<(), TestCaseError> {
    let props = pair.properties;
    let mut state = law.new_state(&props, &pair.kinematics(&Velocities::zero(), 1.0));
    for _ in 0..STEPS {
        pair.drift(&velocities, 1.0);
        let response = law.evaluate(&props, &pair.kinematics(&velocities, 1.0), &mut state);
        check(&pair, &response)?;
    }
    Ok(())
}

/// The pair's total moment about the origin, `x_i x F_i + x_j x (-F_i) + M_i + M_j = M_i + M_j - d x F_i`,
/// vanishes: the moments balance once the couple of the two forces is counted. Relative to the size of
/// the terms, a few `eps` of round-off; 1e-12 leaves a wide margin and would catch any missing term.
fn moments_balance<L: BondLaw>(law: L, pair: Pair, velocities: Velocities) -> Result<(), TestCaseError> {
    drive(&law, pair, velocities, |pair, response| {
        let d = pair.position_j - pair.position_i;
        let couple_of_forces = d.cross(&response.force_on_i);
        let net = response.moment_on_i + response.moment_on_j - couple_of_forces;
        let size = response.moment_on_i.norm() + response.moment_on_j.norm() + couple_of_forces.norm();
        prop_assert!(net.norm() <= 1e-12 * size, "net moment {:e} of {:e}", net.norm(), size);
        // The force is not zero, or the balance would hold trivially.
        prop_assert!(response.force_on_i.norm() > 0.0);
        Ok(())
    })
}

/// The same bond evaluated as `(j, i)` from its own fresh state gives, bit for bit, the force on `j`
/// (`-F_i`), the moments exchanged, and the same energy and dissipation, at every step.
fn order_does_not_matter<L: BondLaw>(law: L, mut pair: Pair, velocities: Velocities) -> Result<(), TestCaseError> {
    let props = pair.properties;
    let start = pair.kinematics(&Velocities::zero(), 1.0);
    let mut state_ij = law.new_state(&props, &start);
    let mut state_ji = law.new_state(&props, &start.swapped());
    for _ in 0..STEPS {
        pair.drift(&velocities, 1.0);
        let kinematics = pair.kinematics(&velocities, 1.0);
        let ij = law.evaluate(&props, &kinematics, &mut state_ij);
        let ji = law.evaluate(&props, &kinematics.swapped(), &mut state_ji);
        prop_assert_eq!(ji.force_on_i, -ij.force_on_i);
        prop_assert_eq!(ji.moment_on_i, ij.moment_on_j);
        prop_assert_eq!(ji.moment_on_j, ij.moment_on_i);
        prop_assert_eq!(ji.potential_energy, ij.potential_energy);
        prop_assert_eq!(ji.dampers.dissipation_power, ij.dampers.dissipation_power);
        prop_assert_eq!(ji.broken, ij.broken);
    }
    Ok(())
}

/// Strategy: a damped pair and a deforming motion of 1e-4 strain per step, turning up to 0.01 rad per step.
fn pair_and_motion() -> impl Strategy<Value = (Pair, Velocities)> {
    bonded_pair(true).prop_flat_map(|pair| {
        let length = pair.properties.rest_length;
        (Just(pair), deforming_velocities(length, 1e-4, 0.01))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    #[test]
    fn moments_balance_including_the_couple_of_the_forces_incremental((pair, v) in pair_and_motion()) {
        moments_balance(PotyondyCundall, pair, v)?;
    }

    #[test]
    fn moments_balance_including_the_couple_of_the_forces_total((pair, v) in pair_and_motion()) {
        moments_balance(TotalRotation, pair, v)?;
    }

    #[test]
    fn evaluating_as_j_i_gives_the_same_loads_bit_for_bit_incremental((pair, v) in pair_and_motion()) {
        order_does_not_matter(PotyondyCundall, pair, v)?;
    }

    #[test]
    fn evaluating_as_j_i_gives_the_same_loads_bit_for_bit_total((pair, v) in pair_and_motion()) {
        order_does_not_matter(TotalRotation, pair, v)?;
    }
}
