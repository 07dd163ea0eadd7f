//! The clumps' lanes ([`super`]) against the clump-by-clump code of [`crate::clump::body`], bit for bit: every
//! field of every clump (its memo of branch vectors aside: not state) and every sphere state they write, for both
//! halves of a step, in SSE2 and (where the CPU has it) AVX registers.

use super::{GroupContext, LANES, Loads, first_half, second_half};
use crate::clump::body::{Clump, Placed, SphereStateMut, Turned, turn_clumps};
use crate::test_stream::Stream;
use dem_core::{Quat, Vec3};
use dem_geometry::ShearedBox;
use proptest::prelude::*;

const LENGTHS: [f64; 3] = [1.0, 0.8, 0.6];

/// A clump of `count` spheres anywhere in the box (so that some of its spheres stick out of the cell), with
/// angular momentum of scale `spin`.
fn clump(stream: &mut Stream, count: usize, spin: f64) -> Clump {
    let mut clump = Clump::default_for_tests();
    clump.mass = 1e-3 * (1.5 + stream.next());
    clump.principal_inertia = Vec3::new(2.0 + stream.next(), 3.0 + stream.next(), 4.0 + stream.next()) * 1e-7;
    clump.orientation = Quat::from_scaled_axis(stream.vec(3.0));
    clump.centre = Vec3::from_fn(|c, _| (0.5 + 0.5 * stream.next()) * LENGTHS[c]);
    clump.velocity = stream.vec(1.0);
    clump.angular_momentum = stream.vec(spin);
    clump.offsets = (0..count).map(|_| stream.vec(0.05)).collect();
    clump.sphere_orientations = (0..count).map(|_| Quat::from_scaled_axis(stream.vec(2.0))).collect();
    clump.force = stream.vec(1e-2);
    clump.torque = stream.vec(1e-4);
    clump
}

/// Sphere states of a group: positions, velocities, angular velocities, orientations.
#[derive(Clone, Debug)]
struct States(Vec<Vec3>, Vec<Vec3>, Vec<Vec3>, Vec<Quat>);

impl States {
    fn new(n: usize) -> Self {
        Self(vec![Vec3::zeros(); n], vec![Vec3::zeros(); n], vec![Vec3::zeros(); n], vec![Quat::identity(); n])
    }

    fn view(&mut self) -> SphereStateMut<'_> {
        ((&mut self.0[..], &mut self.1[..]), (&mut self.2[..], &mut self.3[..]))
    }
}

fn space() -> ShearedBox {
    let mut space = ShearedBox::new(Vec3::from(LENGTHS)).unwrap();
    space.set_shift(0.3);
    space.set_jump_velocity(0.7);
    space
}

/// One group's first and second half, clump by clump, as the scalar path of [`crate::clump::Clumps`] does;
/// returns whether each half placed only finite values.
fn scalar(
    clumps: &mut [Clump; LANES],
    states: &mut States,
    loads: Loads<'_>,
    steps: (f64, f64),
    placed: Placed,
) -> (bool, bool) {
    let space = space();
    let (h, dt) = steps;
    let count = clumps[0].sphere_count();
    let mut finite = (true, true);
    for (l, clump) in clumps.iter_mut().enumerate() {
        clump.kick(h);
        clump.drift_centre(&space, dt);
        turn_clumps(std::slice::from_mut(clump), dt);
        let w = clump.angular_velocity();
        finite.0 &= clump.place(&space, l * count, states.view(), placed, w);
    }
    for (l, clump) in clumps.iter_mut().enumerate() {
        clump.gather(l * count, loads.0, loads.1);
        clump.kick(h);
        let w = clump.angular_velocity();
        let velocities = Placed { positions: false, orientations: false };
        finite.1 &= clump.place(&space, l * count, states.view(), velocities, w);
        clump.turned = Turned::default();
    }
    finite
}

type Half<'a> = &'a dyn Fn(&mut [Clump; LANES], &GroupContext<'_, ShearedBox>, &mut States, Loads<'_>) -> bool;

fn lanes(
    clumps: &mut [Clump; LANES],
    states: &mut States,
    loads: Loads<'_>,
    halves: (Half<'_>, Half<'_>),
) -> (bool, bool) {
    let space = space();
    let count = clumps[0].sphere_count();
    let context = GroupContext {
        space: &space,
        lower: Vec3::zeros(),
        upper: Vec3::from(LENGTHS),
        first: std::array::from_fn(|l| l * count),
        count,
    };
    let first = (halves.0)(clumps, &context, states, loads);
    let second = (halves.1)(clumps, &context, states, loads);
    (first, second)
}

/// A non-finite value put in the loads the second half gathers: none, a NaN force or an infinite torque on
/// one sphere (only its clump's lane then places non-finite values).
#[derive(Clone, Copy, Debug)]
enum Poison {
    None,
    NanForce(usize),
    InfiniteTorque(usize),
}

fn check(seed: u64, count: usize, spin: f64, orientations: bool, poison: Poison) -> Result<(), TestCaseError> {
    let mut stream = Stream(seed | 1);
    let clumps: [Clump; LANES] = std::array::from_fn(|_| clump(&mut stream, count, spin));
    let n = LANES * count;
    let mut forces = stream.vecs(n, 1e-2);
    let mut torques = stream.vecs(n, 1e-4);
    match poison {
        Poison::None => {}
        Poison::NanForce(s) => forces[s % n].y = f64::NAN,
        Poison::InfiniteTorque(s) => torques[s % n].z = f64::INFINITY,
    }
    let loads = (&forces[..], &torques[..]);
    let (h, dt) = (5e-3, 1e-2);
    let placed = Placed { positions: true, orientations };
    let mut expected = (clumps.clone(), States::new(n));
    let expected_finite = scalar(&mut expected.0, &mut expected.1, loads, (h, dt), placed);
    prop_assert_eq!(expected_finite, (true, matches!(poison, Poison::None)), "the scalar code's finiteness");
    let sse2_first: Half<'_> = &|c, x, s, _| first_half(c, x, s.view(), (h, dt), placed);
    let sse2_second: Half<'_> = &|c, x, s, loads| second_half(c, x, s.view(), (loads, x.first), h);
    let mut kinds = vec![("sse2", sse2_first, sse2_second)];
    #[cfg(target_arch = "x86_64")]
    let (avx_first, avx_second): (Half<'_>, Half<'_>) =
        (&|c, x, s, _| unsafe { super::avx::first_half(c, x, s.view(), (h, dt), placed) }, &|c, x, s, loads| unsafe {
            super::avx::second_half(c, x, s.view(), (loads, x.first), h)
        });
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        kinds.push(("avx", avx_first, avx_second));
    }
    for (kind, first, second) in kinds {
        let mut got = (clumps.clone(), States::new(n));
        let finite = lanes(&mut got.0, &mut got.1, loads, (first, second));
        prop_assert_eq!(finite, expected_finite, "{}", kind);
        // Debug prints every double to the bits (shortest round trip, the sign of zero included).
        prop_assert_eq!(format!("{:?}", got.0), format!("{:?}", expected.0), "{} clumps", kind);
        prop_assert_eq!(format!("{:?}", got.1), format!("{:?}", expected.1), "{} spheres", kind);
    }
    Ok(())
}

proptest! {
    /// Spins from tiny (every rotor angle in the series) to large (angles of order 1 rad, the library's sine
    /// for some lanes); clumps placed anywhere in a sheared box, so that spheres cross every face, the
    /// sliding one included; clumps of up to and beyond the spheres whose branch vectors the second half
    /// keeps; and now and then a non-finite load, which each must report.
    #[test]
    fn each_lane_gives_its_clump_the_scalar_bits(
        seed in any::<u64>(),
        count in 2usize..12,
        spin in prop_oneof![1e-12..1e-9f64, 1e-6..1e-4f64],
        orientations in any::<bool>(),
        poison in prop_oneof![
            6 => Just(Poison::None),
            1 => any::<usize>().prop_map(Poison::NanForce),
            1 => any::<usize>().prop_map(Poison::InfiniteTorque),
        ],
    ) {
        check(seed, count, spin, orientations, poison)?;
    }
}
