//! The grid and the Verlet list against brute force, in all three spaces.

use dem_core::Vec3;
use dem_geometry::{AxisBox, OpenSpace, PeriodicBox, ShearedBox, SlidingImages, Space, VerletList, brute_force_pairs};
use proptest::prelude::*;

/// Box edges (m) for spheres of radius ≤ 1: at least 2 × (2 + skin) so the minimum image is unique.
fn lengths() -> impl Strategy<Value = Vec3> {
    (5.0..14.0, 5.0..14.0, 5.0..14.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A coordinate in `[0, L)`: uniform, or hugging an edge (where wrapping and shifted cells matter).
fn coordinate(length: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => 0.0..length,
        1 => (0.0..1e-3).prop_map(move |e| e * length),
        1 => (0.0..1e-3).prop_map(move |e| length * (1.0 - e)),
        1 => Just(0.0),
    ]
}

fn spheres(lengths: Vec3, max_count: usize) -> impl Strategy<Value = (Vec<Vec3>, Vec<f64>)> {
    let position =
        (coordinate(lengths.x), coordinate(lengths.y), coordinate(lengths.z)).prop_map(|(x, y, z)| Vec3::new(x, y, z));
    prop::collection::vec((position, 0.3..1.0), 2..max_count).prop_map(|v| v.into_iter().unzip())
}

fn sheared(lengths: Vec3, shift: f64) -> ShearedBox {
    let mut space = ShearedBox::new(lengths).unwrap();
    space.set_shift(shift * lengths.x);
    space.set_jump_velocity(1.0);
    space
}

fn sorted(mut pairs: Vec<(u32, u32)>) -> Vec<(u32, u32)> {
    pairs.sort_unstable();
    pairs
}

fn list_pairs<S: Space>(space: &S, positions: &[Vec3], radii: &[f64], skin: f64) -> Vec<(u32, u32)> {
    let mut list = VerletList::new(skin);
    list.build(space, positions, radii, |i, j| (i + j) % 7 != 3).unwrap();
    list.pairs().to_vec()
}

/// The shortest of the explicit images `b + k (s, L_y, 0) + m (L_x, 0, 0) + n (0, 0, L_z)`, |k|,|m|,|n| ≤ 2:
/// an independent check of `Space::minimum_image`.
fn shortest_explicit_image(space: &ShearedBox, a: &Vec3, b: &Vec3) -> Vec3 {
    let l = space.lengths();
    let mut best = a - b;
    for k in -2..=2 {
        for m in -2..=2 {
            for n in -2..=2 {
                let image = b + Vec3::new(
                    f64::from(k) * space.image_shift() + f64::from(m) * l.x,
                    f64::from(k) * l.y,
                    f64::from(n) * l.z,
                );
                if (a - image).norm() < best.norm() {
                    best = a - image;
                }
            }
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_grid_finds_exactly_the_brute_force_pairs_in_a_periodic_box(
        (l, (x, r)) in lengths().prop_flat_map(|l| (Just(l), spheres(l, 120))),
        skin in 0.0..0.5,
    ) {
        let space = PeriodicBox::new(l).unwrap();
        let expected = brute_force_pairs(&space, &x, &r, skin, |i, j| (i + j) % 7 != 3);
        prop_assert_eq!(list_pairs(&space, &x, &r, skin), expected);
    }

    #[test]
    fn the_grid_finds_exactly_the_brute_force_pairs_in_a_sheared_box(
        (l, (x, r)) in lengths().prop_flat_map(|l| (Just(l), spheres(l, 120))),
        skin in 0.0..0.5,
        shift in 0.0..1.0,
    ) {
        let space = sheared(l, shift);
        let expected = brute_force_pairs(&space, &x, &r, skin, |i, j| (i + j) % 7 != 3);
        prop_assert_eq!(list_pairs(&space, &x, &r, skin), expected);
    }

    #[test]
    fn the_grid_finds_exactly_the_brute_force_pairs_in_open_space(
        (x, r) in spheres(Vec3::new(12.0, 3.0, 40.0), 120),
        skin in 0.0..0.5,
    ) {
        let expected = brute_force_pairs(&OpenSpace, &x, &r, skin, |i, j| (i + j) % 7 != 3);
        prop_assert_eq!(list_pairs(&OpenSpace, &x, &r, skin), expected);
    }

    #[test]
    fn the_sheared_minimum_image_is_the_shortest_explicit_image(
        l in lengths(), shift in 0.0..1.0,
        a in (0.0..1.0, 0.0..1.0, 0.0..1.0), b in (0.0..1.0, 0.0..1.0, 0.0..1.0),
    ) {
        let space = sheared(l, shift);
        let a = Vec3::new(a.0 * l.x, a.1 * l.y, a.2 * l.z);
        let b = Vec3::new(b.0 * l.x, b.1 * l.y, b.2 * l.z);
        let image = space.minimum_image(&a, &b);
        let shortest = shortest_explicit_image(&space, &a, &b);
        // The Lees–Edwards rule `k = round(d_y / L_y)` is exact for every pair closer than half the
        // smallest edge, which the neighbour search guarantees for every interacting pair; farther pairs
        // may get a longer image, which nothing uses.
        if shortest.norm() < 0.5 * l.min() {
            prop_assert!((image.displacement - shortest).norm() < 1e-12 * l.norm());
        }
    }

    #[test]
    fn wrapping_is_idempotent_and_keeps_minimum_image_displacements(
        l in lengths(), shift in 0.0..1.0,
        a in (-3.0..3.0, -3.0..3.0, -3.0..3.0), b in (0.0..1.0, 0.0..1.0, 0.0..1.0),
    ) {
        let space = sheared(l, shift);
        let periodic = PeriodicBox::new(l).unwrap();
        let a = Vec3::new(a.0 * l.x, a.1 * l.y, a.2 * l.z);
        let b = Vec3::new(b.0 * l.x, b.1 * l.y, b.2 * l.z);
        for space in [&space as &dyn Space, &periodic] {
            let (mut x, mut v) = (a, Vec3::new(0.5, 0.0, 0.0));
            space.wrap(&mut x, &mut v);
            for axis in 0..3 {
                prop_assert!(x[axis] >= 0.0 && x[axis] < l[axis]);
            }
            let (x_once, v_once) = (x, v);
            space.wrap(&mut x, &mut v);
            prop_assert_eq!((x, v), (x_once, v_once));
            let before = space.minimum_image(&a, &b);
            let after = space.minimum_image(&x, &b);
            // Shifting by whole periods costs a few ulps of the box length.
            prop_assert!((before.displacement - after.displacement).norm() < 1e-12 * l.norm());
            // The velocity changed by exactly the jump of the image the sphere came from.
            let relative_before = Vec3::new(0.5, 0.0, 0.0) - space.velocity_jump(before.image);
            let relative_after = v - space.velocity_jump(after.image);
            prop_assert!((relative_before - relative_after).norm() < 1e-12);
        }
    }
}

proptest! {
    /// A chunk wrapped at once (`wrap_all`, which skips groups of spheres inside the cell) gives the bits of
    /// wrapping each sphere, in every space: spheres inside, just outside, far outside, on an edge, or not
    /// finite, in groups of four and the rest.
    #[test]
    fn wrapping_a_chunk_is_wrapping_each_sphere(
        l in lengths(), shift in 0.0..1.0,
        spheres in prop::collection::vec(
            (prop_oneof![
                4 => (0.0..1.0, 0.0..1.0, 0.0..1.0),
                2 => (-0.2..1.2, -0.2..1.2, -0.2..1.2),
                1 => (-5.0..5.0, -5.0..5.0, -5.0..5.0),
                1 => Just((1.0, 0.0, 0.999_999_999_999_999_9)),
                1 => Just((f64::NAN, 0.5, 0.5)),
                1 => Just((0.5, f64::INFINITY, 0.5)),
            ], -1.0..1.0, any::<bool>()),
            0..23,
        ),
    ) {
        let sliding = sheared(l, shift);
        let periodic = PeriodicBox::new(l).unwrap();
        let mut mixed = AxisBox::new([Some(l.x), Some(l.y), None], true).unwrap();
        mixed.set_shift(shift * l.x);
        mixed.set_jump_velocity(1.5);
        let open_y = AxisBox::new([Some(l.x), None, Some(l.z)], false).unwrap();
        let positions: Vec<Vec3> =
            spheres.iter().map(|((x, y, z), _, _)| Vec3::new(x * l.x, y * l.y, z * l.z)).collect();
        let velocities: Vec<Vec3> = spheres.iter().map(|(_, v, _)| Vec3::new(*v, 0.1, -0.2)).collect();
        let wraps: Vec<bool> = spheres.iter().map(|(_, _, wraps)| *wraps).collect();
        let bits = |values: &[Vec3]| -> Vec<[u64; 3]> {
            values.iter().map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]).collect()
        };
        for space in [&sliding as &dyn Space, &periodic, &mixed, &open_y, &OpenSpace] {
            let (mut x_each, mut v_each) = (positions.clone(), velocities.clone());
            for (x, v) in x_each.iter_mut().zip(v_each.iter_mut()) {
                space.wrap(x, v);
            }
            let (mut x_all, mut v_all) = (positions.clone(), velocities.clone());
            space.wrap_all(&mut x_all, &mut v_all);
            prop_assert_eq!(bits(&x_all), bits(&x_each));
            prop_assert_eq!(bits(&v_all), bits(&v_each));
        }
        wrapping_where_is_wrapping_those(&sliding, &positions, &velocities, &wraps)?;
        wrapping_where_is_wrapping_those(&periodic, &positions, &velocities, &wraps)?;
        wrapping_where_is_wrapping_those(&mixed, &positions, &velocities, &wraps)?;
        wrapping_where_is_wrapping_those(&open_y, &positions, &velocities, &wraps)?;
        wrapping_where_is_wrapping_those(&OpenSpace, &positions, &velocities, &wraps)?;
    }
}

/// `wrap_all_where` gives the bits of wrapping each sphere marked in `wraps`, and leaves every other exactly
/// as it was, even outside the cell in a group that is wrapped.
fn wrapping_where_is_wrapping_those<S: Space>(
    space: &S,
    positions: &[Vec3],
    velocities: &[Vec3],
    wraps: &[bool],
) -> Result<(), TestCaseError> {
    let bits = |values: &[Vec3]| -> Vec<[u64; 3]> {
        values.iter().map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]).collect()
    };
    let (mut x_each, mut v_each) = (positions.to_vec(), velocities.to_vec());
    for ((x, v), _) in x_each.iter_mut().zip(v_each.iter_mut()).zip(wraps).filter(|(_, wraps)| **wraps) {
        space.wrap(x, v);
    }
    let (mut x_where, mut v_where) = (positions.to_vec(), velocities.to_vec());
    space.wrap_all_where(&mut x_where, &mut v_where, |k| wraps[k]);
    prop_assert_eq!(bits(&x_where), bits(&x_each));
    prop_assert_eq!(bits(&v_where), bits(&v_each));
    Ok(())
}

/// Moves spheres along random straight paths in a sheared box whose shift advances, and checks at every
/// step that every touching pair is in the Verlet list.
fn verlet_list_misses_nothing(seed: u64, steps: usize) -> Result<usize, TestCaseError> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let l = Vec3::new(9.0, 8.0, 7.0);
    let mut space = sheared(l, 0.0);
    let shear_velocity = 2.0;
    space.set_jump_velocity(shear_velocity);
    let n = 150;
    let mut x: Vec<Vec3> = (0..n)
        .map(|_| Vec3::new(rng.random::<f64>() * l.x, rng.random::<f64>() * l.y, rng.random::<f64>() * l.z))
        .collect();
    let mut v: Vec<Vec3> =
        (0..n).map(|_| Vec3::new(rng.random(), rng.random(), rng.random()) * 2.0 - Vec3::repeat(1.0)).collect();
    let r: Vec<f64> = (0..n).map(|_| 0.3 + 0.4 * rng.random::<f64>()).collect();
    let mut list = VerletList::new(0.4);
    let dt = 0.01;
    for step in 0..steps {
        space.set_shift(shear_velocity * dt * step as f64);
        for i in 0..n {
            let velocity = v[i];
            x[i] += velocity * dt;
            space.wrap(&mut x[i], &mut v[i]);
        }
        list.update(&space, &x, &r, |_, _| true).unwrap();
        let touching = brute_force_pairs(&space, &x, &r, 0.0, |_, _| true);
        let listed = list.pairs();
        for pair in touching {
            prop_assert!(listed.binary_search(&pair).is_ok(), "step {step}: pair {pair:?} touches but is not listed");
        }
    }
    Ok(list.builds())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn the_verlet_list_misses_no_contact_along_random_trajectories(seed in any::<u64>()) {
        let builds = verlet_list_misses_nothing(seed, 300)?;
        // The rule must actually have been exercised: the list was rebuilt, but not every step.
        prop_assert!(builds > 1 && builds < 300, "{builds} builds");
    }
}

#[test]
fn the_list_is_the_same_for_any_number_of_threads() {
    let l = Vec3::new(30.0, 30.0, 30.0);
    let space = sheared(l, 0.37);
    let x: Vec<Vec3> = (0..4000)
        .map(|i| {
            let f = i as f64;
            Vec3::new((f * 0.618_034).fract() * l.x, (f * 0.414_214).fract() * l.y, (f * 0.732_051).fract() * l.z)
        })
        .collect();
    let r = vec![0.5; x.len()];
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| list_pairs(&space, &x, &r, 0.2))
    };
    let one = run(1);
    assert!(!one.is_empty());
    assert_eq!(one, run(2));
    assert_eq!(one, run(5));
    assert_eq!(sorted(one.clone()), one);
}

#[test]
fn a_box_smaller_than_twice_the_range_is_refused() {
    let space = PeriodicBox::new(Vec3::new(3.0, 10.0, 10.0)).unwrap();
    let x = vec![Vec3::repeat(1.0), Vec3::repeat(2.0)];
    let error = VerletList::new(0.0).build(&space, &x, &[1.0, 1.0], |_, _| true).unwrap_err();
    assert!(error.to_string().contains("along x"), "{error}");
}

/// Spheres streaming with a simple shear `u_x = gamma_dot (y - L_y/2)` plus small fluctuations, in a
/// Lees–Edwards box whose images slide at `gamma_dot L_y`: returns the number of list builds after checking
/// at every step that every touching pair is listed.
fn sheared_flow_builds(seed: u64, steps: usize) -> Result<usize, TestCaseError> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let l = Vec3::new(20.0, 20.0, 20.0);
    let shear_rate = 0.5;
    let mut space = sheared(l, 0.0);
    space.set_jump_velocity(shear_rate * l.y);
    let n = 400;
    let mut x: Vec<Vec3> = (0..n)
        .map(|_| Vec3::new(rng.random::<f64>() * l.x, rng.random::<f64>() * l.y, rng.random::<f64>() * l.z))
        .collect();
    let mut v: Vec<Vec3> = x
        .iter()
        .map(|p| {
            let fluctuation = Vec3::new(rng.random(), rng.random(), rng.random()) * 0.1 - Vec3::repeat(0.05);
            Vec3::new(shear_rate * (p.y - 0.5 * l.y), 0.0, 0.0) + fluctuation
        })
        .collect();
    let r = vec![0.5; n];
    let mut list = VerletList::new(0.2);
    let dt = 0.01;
    for step in 1..=steps {
        // The images of the new time first, so that re-entering spheres are placed by them (as the stepper does).
        space.set_shift(shear_rate * l.y * dt * step as f64);
        for i in 0..n {
            x[i] += v[i] * dt;
            space.wrap(&mut x[i], &mut v[i]);
        }
        list.update(&space, &x, &r, |_, _| true).unwrap();
        let touching = brute_force_pairs(&space, &x, &r, 0.0, |_, _| true);
        for pair in touching {
            prop_assert!(
                list.pairs().binary_search(&pair).is_ok(),
                "step {step}: pair {pair:?} touches but is not listed"
            );
        }
    }
    Ok(list.builds())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// The skin rule charges only the motion apart from the mean shear: in a sheared suspension it misses no
    /// contact, and rebuilds rarely although the top and bottom stream at ±5 m/s against a skin of 0.2 m.
    /// Per step the fluctuations (|v'| <= 0.05 sqrt 3) use at most 2 × 0.087 × 0.01 = 1.73e-3 of the skin and
    /// the shear's stretch `(1 - σ(ε)) r_c <= ε/2 × 1.2` with `ε = 0.005` per step another 3e-3, so one build
    /// lasts at least 0.2 / 4.73e-3 = 42 steps: at most 10 rebuilds in 400 steps, plus the first build.
    /// Charging the mean flow (0.05 per step at the walls) or the slide of the images (0.1 per step) would
    /// rebuild every step or two.
    #[test]
    fn a_sheared_suspension_rebuilds_only_for_its_fluctuations(seed in any::<u64>()) {
        let builds = sheared_flow_builds(seed, 400)?;
        prop_assert!(builds <= 11, "{builds} builds in 400 steps");
    }
}

#[test]
fn a_sphere_blown_far_away_is_searched_without_overflow() {
    // A blown-up sphere at 1e300 m next to two touching ones: the cell index of its range box saturates at
    // i64::MAX, and `first + 3` overflowed (a panic in debug builds, a wrap in release) before the guard
    // could report the blow-up. The pairs must be the brute-force ones.
    let positions = vec![Vec3::zeros(), Vec3::new(1.5e-3, 0.0, 0.0), Vec3::new(1e300, 1e300, 1e300)];
    let radii = vec![1e-3; 3];
    // In a periodic box (the shear cell's case) the far sphere's range box lies ~1e302 cells away.
    let space = PeriodicBox::new(Vec3::new(0.02, 0.02, 0.02)).unwrap();
    assert_eq!(
        sorted(list_pairs(&space, &positions, &radii, 1e-4)),
        sorted(brute_force_pairs(&space, &positions, &radii, 1e-4, |i, j| (i + j) % 7 != 3))
    );
}
