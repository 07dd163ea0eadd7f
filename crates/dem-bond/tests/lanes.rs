//! The block evaluation of the Potyondy–Cundall law (four bonds in SIMD lanes) gives every bond the bits that
//! one-by-one evaluation gives it: over many steps of random deformations, with skipped bonds, bonds that
//! break (a strength some loads exceed), spin angles beyond the series of the sine (the library's fallback in
//! one lane), damped and undamped, and blocks whose length is not a multiple of the lane count.

use crate::common::{Pair, Velocities, bonded_pair, unit_vector};
use dem_bond::{
    BOND_BLOCK, BondKinematics, BondLaw, BondResponse, BondStrength, KinematicsBlock, PotyondyCundall,
    PotyondyCundallState, ResponseBlock,
};
use proptest::prelude::*;

const STEPS: usize = 40;

/// Velocities of one bond's spheres: translations up to 0.05 (the caller scales them by `l_b`, per step), spins up to 0.01 rad per step,
/// and, in some bonds, a spin of 0.5 rad per step (a half-spin angle far past the series' 1e-3 rad).
fn velocities(fast_spin: bool) -> impl Strategy<Value = Velocities> {
    (unit_vector(), unit_vector(), unit_vector(), unit_vector(), 0.0..0.05f64, 0.0..0.01f64).prop_map(
        move |(a, b, c, e, speed, turn)| {
            let spin = if fast_spin { 0.5 } else { turn };
            Velocities {
                velocity_i: a * speed,
                velocity_j: b * speed,
                angular_velocity_i: c * spin,
                angular_velocity_j: e * turn,
            }
        },
    )
}

#[derive(Clone, Debug)]
struct Bond {
    pair: Pair,
    velocities: Velocities,
    skipped_at: Option<usize>,
}

fn bond() -> impl Strategy<Value = Bond> {
    (bonded_pair(true), any::<bool>(), prop::bool::weighted(0.1), prop::option::weighted(0.1, 0..STEPS), 0.0..1.0f64)
        .prop_flat_map(|(pair, undamped, fast_spin, skipped_at, strength)| {
            velocities(fast_spin).prop_map(move |velocities| {
                let (mut pair, mut velocities) = (pair.clone(), velocities);
                velocities.velocity_i *= pair.properties.rest_length;
                velocities.velocity_j *= pair.properties.rest_length;
                if undamped {
                    pair.properties.normal_damping = 0.0;
                    pair.properties.shear_damping = 0.0;
                    pair.properties.twist_damping = 0.0;
                    pair.properties.bending_damping = 0.0;
                }
                if strength < 0.3 {
                    // A strength that some of these deformations reach within the run.
                    let stress = pair.properties.normal_stiffness * pair.properties.rest_length / pair.properties.area;
                    let limit = stress * 0.02 * (1.0 + strength);
                    pair.properties = pair.properties.with_strength(BondStrength {
                        tensile: limit,
                        compressive: limit,
                        shear: limit,
                    });
                }
                Bond { pair, velocities, skipped_at }
            })
        })
}

fn bits(response: &BondResponse) -> Vec<u64> {
    let d = &response.dampers;
    [response.force_on_i, response.moment_on_i, response.moment_on_j, d.force_on_i, d.moment_on_i, d.moment_on_j]
        .iter()
        .flat_map(|v| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
        .chain([response.potential_energy.to_bits(), d.dissipation_power.to_bits(), u64::from(response.broken)])
        .collect()
}

fn state_bits(state: &PotyondyCundallState) -> Vec<u64> {
    [state.displacement, state.axis, state.shear_force, state.bending_moment]
        .iter()
        .flat_map(|v| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
        .chain([state.twist_moment.to_bits(), u64::from(state.broken)])
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_block_gives_every_bond_the_bits_of_one_by_one(bonds in prop::collection::vec(bond(), 1..=BOND_BLOCK)) {
        let law = PotyondyCundall;
        let dt = 1.0;
        let mut pairs: Vec<Pair> = bonds.iter().map(|b| b.pair.clone()).collect();
        let properties: Vec<_> = pairs.iter().map(|p| p.properties).collect();
        let kinematics_of = |pairs: &[Pair], time_step: f64| -> Vec<BondKinematics> {
            pairs.iter().zip(&bonds).map(|(p, b)| p.kinematics(&b.velocities, time_step)).collect()
        };
        let start = kinematics_of(&pairs, 0.0);
        let mut alone: Vec<_> = properties.iter().zip(&start).map(|(p, k)| law.new_state(p, k)).collect();
        let mut blocked = alone.clone();
        let mut skip = vec![false; bonds.len()];
        let (mut block, mut responses) = (KinematicsBlock::default(), ResponseBlock::default());
        let mut lanes_seen = 0;
        for step in 0..STEPS {
            for (p, b) in pairs.iter_mut().zip(&bonds) {
                p.drift(&b.velocities, dt);
            }
            let kinematics = kinematics_of(&pairs, dt);
            for (k, b) in bonds.iter().enumerate() {
                skip[k] = b.skipped_at == Some(step) || alone[k].broken;
            }
            for (k, kinematics) in kinematics.iter().enumerate() {
                block.set(k, kinematics);
            }
            law.evaluate_block(&properties, &block, &mut blocked, &skip, &mut responses);
            for k in 0..bonds.len() {
                if skip[k] {
                    continue;
                }
                lanes_seen += 1;
                let expected = law.evaluate(&properties[k], &kinematics[k], &mut alone[k]);
                prop_assert_eq!(bits(&responses.get(k)), bits(&expected), "bond {} at step {}", k, step);
                prop_assert_eq!(state_bits(&blocked[k]), state_bits(&alone[k]), "state of bond {}", k);
            }
        }
        prop_assert!(lanes_seen > 0);
    }
}
