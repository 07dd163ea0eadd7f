//! A shear flow decomposed over 2 and 3 parts (threads standing in for MPI ranks) gives the one-part run's
//! state bit for bit: flexible damped rods, rigid clumps, frictional contacts (tangential history that
//! must follow the pairs across parts), with refreshes (migrations) along the way and the whole read in
//! the middle, as a run reads it for a snapshot; before it, the stress, virial and energies summed part by
//! part (as a run samples) give the one-part values' bits.
//!
//! The cell is that of `shear_flow.rs` (rods of 6 spheres at solid fraction 0.1) made 3 times taller: 2 x 6
//! x 2 rod lengths, 165 rods, so that each part holds only some of them (a slab of 12 mm or 18 mm, its rods'
//! overhang and the ghost range, 1.5 mm, out of 36 mm); 1800 steps at `dt = 2e-6 s` (a strain of 0.36)
//! refresh the parts 4 or 5 times (when the two largest displacements apart from the mean shear, and the
//! shear's own closing of pairs, could have used up the margin of half a sphere diameter), so rods migrate
//! between parts again and again. Short rods (two spheres) in a 16 mm cube, sheared at 300 1/s, run on six
//! parts cut as a grid of 3 x 2 across y and z.

use dem_bond::{BondLaw, PotyondyCundall};
use dem_contact::{ContactLaw, frictionless_hertz, hertz_mindlin};
use dem_core::{BondMaterial, ContactMaterial};
use dem_integrate::EnergySums;
use dem_integrate::domain::{Distributed, DomainError, InProcess, PartSum};
use dem_scene::{BoxEdges, RodGeometry, RodModel, ShearCellScene, shear_cell_simulation};
use dem_shear::{ShearFrame, StressSums, VirialSums, rod_stress, rod_stress_sums, sphere_virial_sums};

const ROD: RodGeometry = RodGeometry { spheres: 6, sphere_diameter: 1e-3, density: 2500.0 };
const STEPS: u64 = 1800;

fn scene(model: RodModel, friction: f64) -> ShearCellScene {
    ShearCellScene {
        rod: ROD,
        model,
        bond_law: Default::default(),
        contact: ContactMaterial::new(1e8, 0.3, friction, 0.010650).unwrap(),
        contact_law: None,
        calibrate_cor: None,
        bond_strength: None,
        solid_fraction: 0.1,
        box_edges: BoxEdges::RodLengths(2.0, 6.0, 2.0),
        shear_rate: 100.0,
        seed: 3,
        time_step: dem_integrate::TimeStep::Fixed(2e-6),
        allow_unstable_time_step: false,
        total_strain: 1.0,
        averaging_start_strain: 0.5,
        sample_interval_strain: 0.01,
        averaging_blocks: 4,
        max_estimated_hours: dem_scene::budget::DEFAULT_MAX_HOURS,
        replicas: 1,
    }
}

/// A sample's sums over what one part owns, as a run sums them without the whole.
#[derive(serde::Serialize, serde::Deserialize)]
struct PartSample(StressSums, VirialSums, EnergySums);

impl PartSum for PartSample {
    fn merge(&mut self, other: &Self) {
        self.0.merge(&other.0);
        self.1.merge(&other.1);
        self.2.merge(&other.2);
    }
}

impl PartSample {
    fn of<C: ContactLaw, B: BondLaw>(
        simulation: &dem_scene::shear_cell::ShearSimulation<C, B>,
        frame: &ShearFrame,
    ) -> Self {
        PartSample(rod_stress_sums(simulation, frame), sphere_virial_sums(simulation, frame), simulation.energy_sums())
    }

    /// The bits of the stress, the virial and the ledger these sums give.
    fn bits(&self, frame: &ShearFrame) -> Vec<u64> {
        let (stress, virial) = (self.0.stress(frame), self.1.virial(frame));
        let tensors = [stress.kinetic, stress.collisional, virial.kinetic, virial.contact, virial.bond];
        let mut bits: Vec<u64> = tensors.iter().flat_map(|t| t.iter().map(|v| v.to_bits())).collect();
        bits.extend(self.2.rounded().terms().iter().map(|v| v.to_bits()));
        bits
    }
}

/// What is compared: the whole checkpoint as text (every state bit), the energy ledger's bits and the
/// rod stress (from the touching records).
fn fingerprint<C: ContactLaw, B: BondLaw>(
    simulation: &dem_scene::shear_cell::ShearSimulation<C, B>,
    frame: &ShearFrame,
) -> (String, Vec<u64>) {
    let text = ron::to_string(&simulation.checkpoint()).unwrap();
    let stress = rod_stress(simulation, frame);
    let mut bits: Vec<u64> = simulation.energy().terms().iter().map(|v| v.to_bits()).collect();
    bits.extend(stress.kinetic.iter().chain(stress.collisional.iter()).map(|v| v.to_bits()));
    (text, bits)
}

fn compare<C, B>(scene: &ShearCellScene, make_contact: &(impl Fn(&ContactMaterial) -> C + Sync), bond_law: &B)
where
    C: ContactLaw + Clone,
    B: BondLaw + Clone + Sync,
{
    compare_on(scene, make_contact, bond_law, &[2, 3]);
}

/// [`compare`] on each count of `parts`.
fn compare_on<C, B>(
    scene: &ShearCellScene,
    make_contact: &(impl Fn(&ContactMaterial) -> C + Sync),
    bond_law: &B,
    part_counts: &[usize],
) where
    C: ContactLaw + Clone,
    B: BondLaw + Clone + Sync,
{
    let (mut one, _) = shear_cell_simulation(scene, make_contact, bond_law).unwrap();
    let frame = ShearFrame::of_box(&one.world.space, scene.shear_rate);
    one.prepare().unwrap();
    one.run(STEPS / 2).unwrap();
    let middle = fingerprint(&one, &frame);
    let middle_sums = PartSample::of(&one, &frame).bits(&frame);
    one.run(STEPS / 2).unwrap();
    let end = fingerprint(&one, &frame);
    for &parts in part_counts {
        let results: Vec<_> = std::thread::scope(|scope| {
            let handles: Vec<_> = InProcess::parts(parts)
                .into_iter()
                .map(|transport| {
                    let frame = &frame;
                    scope.spawn(move || {
                        let (simulation, _) = shear_cell_simulation(scene, make_contact, bond_law).unwrap();
                        let mut part = Distributed::new(simulation, &transport).unwrap();
                        part.run(STEPS / 2).unwrap();
                        // Summed part by part first, as a run samples (without the whole).
                        let sums = part.sum(|simulation| PartSample::of(simulation, frame)).unwrap().bits(frame);
                        let middle = fingerprint(part.whole().unwrap(), frame);
                        part.run(STEPS / 2).unwrap();
                        let end = fingerprint(part.whole().unwrap(), frame);
                        (middle, end, part.stats(), sums)
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (rank, (m, e, stats, sums)) in results.iter().enumerate() {
            assert_eq!(
                sums, &middle_sums,
                "{:?}, {parts} parts, rank {rank}: the stress, virial or energies summed part by part differ",
                scene.model
            );
            assert!(stats.refreshes >= 3, "{parts} parts: too few refreshes to test migration: {stats:?}");
            let total = one.world.spheres.len();
            assert!(stats.ghost_spheres > 0 && stats.own_spheres + stats.ghost_spheres < total, "{total}: {stats:?}");
            assert!(
                m.0 == middle.0,
                "{:?}, {parts} parts, rank {rank}: the state differs at step {}",
                scene.model,
                STEPS / 2
            );
            assert_eq!(m.1, middle.1, "{:?}, {parts} parts, rank {rank}: energies or stress differ", scene.model);
            assert!(e.0 == end.0, "{:?}, {parts} parts, rank {rank}: the state differs at step {STEPS}", scene.model);
            assert_eq!(e.1, end.1, "{:?}, {parts} parts, rank {rank}: energies or stress differ", scene.model);
        }
    }
}

#[test]
fn flexible_damped_rods_on_two_and_three_parts_match_one_bit_for_bit() {
    let bonds = BondMaterial::new(1e7, 0.3, 0.676).unwrap();
    compare(&scene(RodModel::Flexible(bonds), 0.0), &frictionless_hertz, &PotyondyCundall);
}

#[test]
fn frictional_contacts_keep_their_history_across_parts() {
    let bonds = BondMaterial::new(1e7, 0.3, 0.0).unwrap();
    compare(&scene(RodModel::Flexible(bonds), 0.5), &hertz_mindlin, &PotyondyCundall);
}

#[test]
fn rigid_clumps_on_two_and_three_parts_match_one_bit_for_bit() {
    compare(&scene(RodModel::Rigid, 0.3), &hertz_mindlin, &PotyondyCundall);
}

/// Rods of two spheres in a 16 mm cube: six parts are a grid of 3 x 2 across y and z (fewer boundary
/// faces than six slabs), whose boxes (5.3 x 8 mm) are wider than the ghost range and a rod on each axis, so
/// that ghosts are held and followed across both cuts and the sliding faces. Sheared three times as fast,
/// so that the spheres move far enough for the parts to be refreshed (bodies migrating) several times.
fn short_rods(model: RodModel, friction: f64) -> ShearCellScene {
    ShearCellScene {
        rod: RodGeometry { spheres: 2, ..ROD },
        box_edges: BoxEdges::RodLengths(8.0, 8.0, 8.0),
        shear_rate: 300.0,
        ..scene(model, friction)
    }
}

#[test]
fn frictional_flexible_rods_on_a_grid_of_parts_match_one_bit_for_bit() {
    let bonds = BondMaterial::new(1e7, 0.3, 0.676).unwrap();
    let scene = short_rods(RodModel::Flexible(bonds), 0.5);
    let (simulation, _) = shear_cell_simulation(&scene, &hertz_mindlin, &PotyondyCundall).unwrap();
    let grid = dem_integrate::domain::initial_cut(&simulation.world, 6).unwrap().grid.axes;
    assert_eq!(grid, vec![(1, 3), (2, 2)], "six parts of a cube are a 3 x 2 grid across y and z");
    compare_on(&scene, &hertz_mindlin, &PotyondyCundall, &[6]);
}

#[test]
fn rigid_clumps_on_a_grid_of_parts_match_one_bit_for_bit() {
    compare_on(&short_rods(RodModel::Rigid, 0.3), &hertz_mindlin, &PotyondyCundall, &[6]);
}

#[test]
fn a_domain_too_thin_for_the_parts_is_refused_with_the_most_it_allows() {
    let scene = scene(RodModel::Rigid, 0.0);
    let transports = InProcess::parts(193);
    let (simulation, _) = shear_cell_simulation(&scene, &frictionless_hertz, &PotyondyCundall).unwrap();
    // The edges that may be cut are y, 36 mm, and z, 12 mm; ghost range 2 r + r = 1.5 mm: at most 24 x 8.
    match Distributed::new(simulation, &transports[0]) {
        Err(DomainError::TooThin { most, parts, .. }) => assert_eq!((most, parts), (192, 193)),
        other => panic!("expected TooThin, got {:?}", other.err()),
    }
}
