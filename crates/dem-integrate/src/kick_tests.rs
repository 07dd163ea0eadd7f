//! The packed kick ([`crate::kick_packed`]) against the sphere-by-sphere one ([`crate::kick::kick_each`]),
//! bit for bit: every component of every state it writes, and the finiteness it reports (which can only
//! differ on a false alarm of the sum, which these values, far from overflow, never raise).

use crate::chunk::{ChunkLoads, ChunkState, Drift};
use crate::kick::{kick_chunk, kick_each};
use crate::kick_packed::{Sse2, kick_packed, two_largest};
use crate::test_stream::Stream;
use dem_core::{Quat, Vec3};
use dem_geometry::ShearedBox;
use dem_geometry::SkinProbe;

struct Chunk {
    velocities: Vec<Vec3>,
    angular_velocities: Vec<Vec3>,
    positions: Vec<Vec3>,
    orientations: Vec<Quat>,
    work: Vec<f64>,
}

fn bits(values: &[Vec3]) -> Vec<[u64; 3]> {
    values.iter().map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]).collect()
}

fn same(a: &Chunk, b: &Chunk) -> bool {
    let quaternion_bits = |c: &Chunk| -> Vec<[u64; 4]> {
        c.orientations
            .iter()
            .map(|q| q.coords.as_slice().iter().map(|x| x.to_bits()).collect::<Vec<_>>())
            .map(|v| [v[0], v[1], v[2], v[3]])
            .collect()
    };
    bits(&a.velocities) == bits(&b.velocities)
        && bits(&a.angular_velocities) == bits(&b.angular_velocities)
        && bits(&a.positions) == bits(&b.positions)
        && quaternion_bits(a) == quaternion_bits(b)
        && a.work.iter().map(|w| w.to_bits()).eq(b.work.iter().map(|w| w.to_bits()))
}

type Kick = fn(&mut ChunkState<'_>, &ChunkLoads<'_>, &mut [f64], f64, Option<&Drift<'_, ShearedBox>>) -> bool;

fn kick_sse2<const MASKED: bool>(
    state: &mut ChunkState<'_>,
    loads: &ChunkLoads<'_>,
    work: &mut [f64],
    h: f64,
    drift: Option<&Drift<'_, ShearedBox>>,
) -> bool {
    kick_packed::<MASKED, _, _>(&Sse2, state, loads, work, h, drift)
}

/// Every kick on a copy of one chunk of `n` spheres; returns the chunks and what each reported. With `held`,
/// one sphere in `held` (all, half, a third, or fewer so that some groups of four hold none) has a zero
/// inverse mass (a clump's sphere, a ghost), an infinite force and maybe a velocity of -0, and some lie
/// outside the cell, which every kick must leave exactly as they are; the packed kick then masks them.
fn run_all(
    seed: u64,
    n: usize,
    (damped, drift, turn): (bool, bool, bool),
    poison: Option<usize>,
    held: Option<u64>,
) -> Vec<(Chunk, bool)> {
    let mut stream = Stream(seed | 1);
    let lengths = Vec3::new(0.02, 0.03, 0.01);
    let mut space = ShearedBox::new(lengths).unwrap();
    space.set_shift(0.007);
    space.set_jump_velocity(0.3);
    let mut force = stream.vecs(n, 1e-3);
    let torque = stream.vecs(n, 1e-7);
    if let Some(k) = poison {
        force[k % n].y = f64::NAN;
    }
    let mut inverse_mass: Vec<f64> = (0..n).map(|_| 1e5 * (1.5 + stream.next())).collect();
    let mut inverse_inertia: Vec<f64> = (0..n).map(|_| 1e11 * (1.5 + stream.next())).collect();
    let is_held = |k: usize| held.is_some_and(|period| (k as u64 * 7 + seed).is_multiple_of(period));
    for k in (0..n).filter(|&k| is_held(k)) {
        (inverse_mass[k], inverse_inertia[k]) = (0.0, 0.0);
        force[k] = Vec3::repeat(f64::INFINITY);
    }
    let (damper_force, damper_torque) =
        if damped { (stream.vecs(n, 1e-4), stream.vecs(n, 1e-8)) } else { (Vec::new(), Vec::new()) };
    // Positions spread over the cell and a little beyond it, so that some drifts cross a face.
    let positions: Vec<Vec3> = (0..n)
        .map(|_| {
            let u = stream.vec(0.6) + Vec3::repeat(0.5);
            lengths.component_mul(&u)
        })
        .collect();
    let mut velocities = stream.vecs(n, 2.0);
    for k in (0..n).filter(|&k| is_held(k) && k.is_multiple_of(2)) {
        velocities[k] = Vec3::repeat(-0.0);
    }
    let chunk = Chunk {
        velocities,
        angular_velocities: stream.vecs(n, 300.0),
        positions,
        orientations: (0..n).map(|_| Quat::from_scaled_axis(stream.vec(3.0))).collect(),
        work: vec![0.0; n],
    };
    let loads = ChunkLoads {
        force: &force,
        torque: &torque,
        inverse_mass: &inverse_mass,
        inverse_inertia: &inverse_inertia,
        damper_force: &damper_force,
        damper_torque: &damper_torque,
    };
    let drift_of = Drift { dt: 1e-3, space: &space, turn_orientations: turn };
    let kicks: [Kick; 3] = [kick_each, if held.is_some() { kick_sse2::<true> } else { kick_sse2::<false> }, kick_chunk];
    kicks
        .iter()
        .map(|kick| {
            let mut copy = Chunk {
                velocities: chunk.velocities.clone(),
                angular_velocities: chunk.angular_velocities.clone(),
                positions: chunk.positions.clone(),
                orientations: chunk.orientations.clone(),
                work: chunk.work.clone(),
            };
            let mut state = ChunkState {
                velocities: &mut copy.velocities,
                angular_velocities: &mut copy.angular_velocities,
                positions: &mut copy.positions,
                orientations: &mut copy.orientations,
            };
            let finite = kick(&mut state, &loads, &mut copy.work, 1e-3, drift.then_some(&drift_of));
            (copy, finite)
        })
        .collect()
}

#[test]
fn the_packed_kick_gives_the_bits_of_the_sphere_by_sphere_kick() {
    let mut crossings = 0;
    for seed in 1..40u64 {
        // Lengths that leave every remainder of the groups of four, and more than one group.
        let n = 1 + (seed as usize * 7) % 37;
        let passes = [(false, false, false), (true, false, false), (false, true, false), (true, true, true)];
        for ((damped, drift, turn), held) in
            passes.into_iter().flat_map(|pass| [None, Some(1), Some(2), Some(3), Some(11)].map(|held| (pass, held)))
        {
            let outcomes = run_all(seed, n, (damped, drift, turn), None, held);
            let (reference, finite) = &outcomes[0];
            assert!(finite, "seed {seed}: finite values reported as not finite");
            for (k, (chunk, finite)) in outcomes.iter().enumerate().skip(1) {
                assert!(same(reference, chunk), "seed {seed}, n {n}, held {held:?}, kick {k}: different bits");
                assert!(finite, "seed {seed}, kick {k}: finite values reported as not finite");
            }
            if drift {
                let lengths = Vec3::new(0.02, 0.03, 0.01);
                crossings += run_all(seed, n, (damped, false, false), None, None)[0]
                    .0
                    .positions
                    .iter()
                    .filter(|x| (0..3).any(|c| x[c] < 0.0 || x[c] >= lengths[c]))
                    .count();
            }
        }
    }
    // The drifts wrapped spheres (spheres placed outside the cell are brought back by the wrap).
    assert!(crossings > 100, "only {crossings} spheres outside the cell: the wrap was barely exercised");
}

#[test]
fn a_value_that_is_not_finite_is_reported_by_every_kick() {
    for seed in 1..20u64 {
        let n = 1 + (seed as usize * 5) % 29;
        for drift in [false, true] {
            let outcomes = run_all(seed, n, (true, drift, drift), Some(seed as usize), None);
            for (k, (_, finite)) in outcomes.iter().enumerate() {
                assert!(!finite, "seed {seed}, n {n}, kick {k}: a NaN force reported as finite");
            }
            let velocity_y = |chunk: &Chunk| chunk.velocities.iter().map(|v| v.y.is_nan()).collect::<Vec<_>>();
            assert!(outcomes.iter().all(|(chunk, _)| velocity_y(chunk) == velocity_y(&outcomes[0].0)));
        }
    }
}

/// The two largest displacements picked with groups passed over give what inserting each one gives: with and
/// without a mask of own spheres, with NaNs, ties and values that grow along the chunk (so that many groups
/// are not passed over).
#[test]
fn the_two_largest_passed_over_in_groups_are_the_two_largest() {
    for seed in 1..200u64 {
        let mut stream = Stream(seed | 1);
        let n = (seed as usize * 13) % 97;
        let start = (seed as usize * 3) % 17;
        let squared: Vec<f64> = (0..n)
            .map(|k| match (k as u64 + seed) % 23 {
                0 if seed % 5 == 0 => f64::NAN,
                1 => 0.25,
                _ if seed % 3 == 0 => k as f64 * 1e-3 * (1.5 + stream.next()),
                _ => (1.0 + stream.next()) * 1e-2,
            })
            .collect();
        let owned: Vec<bool> = (0..start + n).map(|k| !(k as u64 * 5 + seed).is_multiple_of(7)).collect();
        for mask in [None, Some(&owned[..])] {
            let initial = if seed % 2 == 0 { (0.0, 0.0) } else { (0.3, 0.2) };
            let expected = (start..start + n)
                .zip(&squared)
                .filter(|(k, _)| mask.is_none_or(|owned| owned[*k]))
                .fold(initial, |top, (_, squared)| SkinProbe::insert(top, *squared));
            let found = two_largest(initial, start, &squared, mask);
            assert_eq!(
                (found.0.to_bits(), found.1.to_bits()),
                (expected.0.to_bits(), expected.1.to_bits()),
                "seed {seed}, n {n}, mask {}",
                mask.is_some()
            );
        }
    }
}
