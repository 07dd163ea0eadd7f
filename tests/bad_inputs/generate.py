#!/usr/bin/env python3
# Writes the bad-input corpus of tests/bad_inputs/ (run from the repository root, after
#   cargo run -p dem-cli -- run tests/data/tiny_shear.ron --out target/corpus-base \
#       --checkpoint-every 3 --snapshot-every 0
# which makes the valid checkpoint the bad ones are edited from). Each scene file starts with
# `// expect: TEXT` (what the error must name) and `// located` when it must give line and column;
# the checkpoints' expectations are in checkpoint_expectations.txt. Run by crates/dem-cli/tests/bad_inputs.rs.
import os, re, shutil
out = 'tests/bad_inputs'
for old in os.listdir(out) if os.path.isdir(out) else []:
    if old.endswith('.ron') or old.endswith('.txt'):
        os.remove(os.path.join(out, old))
os.makedirs(out, exist_ok=True)
COLL = open('configs/two_rod_collision.ron').read()
COLL = '\n'.join(l for l in COLL.splitlines() if not l.startswith('//')) + '\n'
SHEAR = open('tests/data/tiny_shear.ron').read()
FIG3 = '\n'.join(l for l in open('configs/fig3_cor_sweep.ron').read().splitlines() if not l.startswith('//')) + '\n'
FIG5 = '\n'.join(l for l in open('configs/fig5_shear_sweep.ron').read().splitlines() if not l.startswith('//')) + '\n'
CK = open('target/corpus-base/checkpoint.ron').read()
n = 0
checkpoint_expect = []
def emit(name, text, expect, located=True, header=True, bom=False):
    global n
    n += 1
    if not header:
        checkpoint_expect.append(f'{name}.ron: {expect}')
    lines = [f'// bad input: {name.replace("_", " ")}', f'// expect: {expect}']
    if located: lines.append('// located')
    body = '\n'.join(lines) + '\n' + text if header else text
    if bom: body = '\ufeff' + body
    open(os.path.join(out, name + '.ron'), 'w').write(body)
def sub(base, old, new, count=1):
    assert old in base, old
    return base.replace(old, new, count)
# --- two-rod collision: every field
c = COLL
emit('collision_spheres_zero', sub(c, 'spheres: 6', 'spheres: 0'), 'rod.spheres')
emit('collision_sphere_diameter_negative', sub(c, 'sphere_diameter: 1.0e-3', 'sphere_diameter: -1.0e-3'), 'rod.sphere_diameter')
emit('collision_sphere_diameter_huge', sub(c, 'sphere_diameter: 1.0e-3', 'sphere_diameter: 1.0e300'), 'rod.sphere_diameter')
emit('collision_sphere_diameter_nan', sub(c, 'sphere_diameter: 1.0e-3', 'sphere_diameter: NaN'), 'rod.sphere_diameter')
emit('collision_sphere_diameter_1e19', sub(c, 'sphere_diameter: 1.0e-3', 'sphere_diameter: 18446744073709551615'), 'sample_interval', located=True)
emit('collision_density_denormal', sub(c, 'density: 2500.0', 'density: 5e-324'), 'rod.density')
emit('collision_density_zero', sub(c, 'density: 2500.0', 'density: 0.0'), 'rod.density')
emit('collision_density_infinite', sub(c, 'density: 2500.0', 'density: inf'), 'rod.density')
emit('collision_bond_modulus_negative', sub(c, 'Flexible((youngs_modulus: 1.0e8', 'Flexible((youngs_modulus: -1.0e8'), 'model.youngs_modulus')
emit('collision_bond_modulus_1e300', sub(c, 'Flexible((youngs_modulus: 1.0e8', 'Flexible((youngs_modulus: 1.0e300'), 'max_estimated_hours', located=False)
emit('collision_bond_poisson_out_of_range', sub(c, 'poisson_ratio: 0.3, damping_ratio: 0.676', 'poisson_ratio: 0.6, damping_ratio: 0.676'), 'model.poisson_ratio')
emit('collision_bond_damping_negative', sub(c, 'damping_ratio: 0.676', 'damping_ratio: -0.1'), 'model.damping_ratio')
emit('collision_bond_damping_1e9', sub(c, 'damping_ratio: 0.676', 'damping_ratio: 1.0e9'), 'max_estimated_hours', located=False)
emit('collision_bond_law_unknown', sub(c, 'bond_law: PotyondyCundall', 'bond_law: Cundall'), 'Cundall')
emit('collision_contact_modulus_zero', sub(c, 'contact: (youngs_modulus: 1.0e8', 'contact: (youngs_modulus: 0.0'), 'contact.youngs_modulus')
emit('collision_contact_poisson_half', sub(c, 'poisson_ratio: 0.3, friction', 'poisson_ratio: 0.5, friction'), 'contact.poisson_ratio')
emit('collision_friction_negative', sub(c, 'friction: 0.0', 'friction: -0.3'), 'contact.friction')
emit('collision_contact_damping_negative', sub(c, 'friction: 0.0, damping_ratio: 0.0', 'friction: 0.0, damping_ratio: -1.0'), 'contact.damping_ratio')
emit('collision_bond_strength_negative', sub(c, 'calibrate_rigid_cor: Some(0.95),', 'calibrate_rigid_cor: Some(0.95),\n    bond_strength: Some((tensile: -1.0e6, compressive: 1.0e7, shear: 1.0e6)),'), 'bond_strength.tensile')
emit('collision_bond_strength_rigid', sub(sub(c, 'model: Flexible((youngs_modulus: 1.0e8, poisson_ratio: 0.3, damping_ratio: 0.676))', 'model: Rigid'), 'calibrate_rigid_cor: Some(0.95),', 'calibrate_rigid_cor: Some(0.95),\n    bond_strength: Some((tensile: 1.0e6, compressive: 1.0e7, shear: 1.0e6)),'), 'no bonds to break')
emit('collision_calibration_target_above_one', sub(c, 'Some(0.95)', 'Some(1.5)'), 'calibrate_rigid_cor')
emit('collision_impact_speed_zero', sub(c, 'impact_speed: 1.0', 'impact_speed: 0.0'), 'impact_speed')
emit('collision_impact_speed_1e6', sub(c, 'impact_speed: 1.0', 'impact_speed: 1.0e6'), 'outside any contact law')
emit('collision_gap_negative', sub(c, 'gap: 0.05e-3', 'gap: -0.05e-3'), 'gap')
emit('collision_time_step_fixed_nan', sub(c, 'time_step: Auto', 'time_step: Fixed(NaN)'), 'time_step')
emit('collision_time_step_fixed_too_large', sub(c, 'time_step: Auto', 'time_step: Fixed(1.0)'), 'stable limit')
emit('collision_time_step_fraction_two', sub(c, 'time_step: Auto', 'time_step: Fraction(2.0)'), 'Fraction')
emit('collision_time_step_tiny', sub(c, 'time_step: Auto', 'time_step: Fixed(1.0e-300)'), 'max_estimated_hours', located=False)
emit('collision_time_step_unknown_kind', sub(c, 'time_step: Auto', 'time_step: Adaptive'), 'Adaptive')
emit('collision_separation_zero', sub(c, 'separation_distance: 3.0e-3', 'separation_distance: 0.0'), 'separation_distance')
emit('collision_max_time_negative', sub(c, 'max_time: 0.05', 'max_time: -0.05'), 'max_time')
emit('collision_sample_interval_zero', sub(c, 'sample_interval: 1.0e-5', 'sample_interval: 0.0'), 'sample_interval')
emit('collision_sample_interval_below_time_step', sub(c, 'sample_interval: 1.0e-5', 'sample_interval: 1.0e-12'), 'sample_interval')
emit('collision_max_hours_zero', sub(c, 'sample_interval: 1.0e-5,', 'sample_interval: 1.0e-5,\n    max_estimated_hours: 0.0,'), 'max_estimated_hours')
emit('collision_unknown_field', sub(c, 'impact_speed: 1.0,', 'impact_sped: 1.0,'), 'impact_sped')
emit('collision_missing_field', sub(c, '    impact_speed: 1.0,\n', ''), 'impact_speed')
emit('collision_wrong_type', sub(c, 'spheres: 6', 'spheres: "six"'), 'spheres' )
emit('collision_negative_count', sub(c, 'spheres: 6', 'spheres: -6'), '1:')
emit('collision_truncated', c[:len(c)//2], ':')
emit('collision_unknown_kind', sub(c, 'TwoRodCollision', 'ThreeRodCollision'), 'ThreeRodCollision')
emit('collision_byte_order_mark_and_typo', sub(c, 'gap: 0.05e-3', 'gap: 0.05e-3e'), 'gap', located=True, header=True, bom=True)
emit('collision_billions_of_spheres', sub(c, 'spheres: 6', 'spheres: 1000000000'), 'memory', located=True)
emit('shear_ten_million_spheres_per_rod', sub(SHEAR, 'spheres: 2', 'spheres: 10000000'), 'box_edges', located=True)
emit('empty_file', '', '1:', located=True)
emit('not_ron', 'this is not a scene\n', ':', located=True)
# --- shear flow: every field
s = SHEAR
emit('shear_solid_fraction_half', sub(s, 'solid_fraction: 0.1', 'solid_fraction: 0.5'), 'solid_fraction')
emit('shear_solid_fraction_zero', sub(s, 'solid_fraction: 0.1', 'solid_fraction: 0.0'), 'solid_fraction')
emit('shear_solid_fraction_unreachable', sub(sub(s, 'solid_fraction: 0.1', 'solid_fraction: 0.3'), 'spheres: 2', 'spheres: 12'), 'solid_fraction')
emit('shear_box_1e100', sub(s, 'RodLengths(2.0, 2.0, 2.0)', 'RodLengths(1.0e100, 1.0e100, 1.0e100)'), 'box_edges')
emit('shear_box_too_small', sub(s, 'RodLengths(2.0, 2.0, 2.0)', 'RodLengths(1.0, 2.0, 2.0)'), 'box_edges.x')
emit('shear_box_metres_nan', sub(s, 'RodLengths(2.0, 2.0, 2.0)', 'Metres(NaN, 0.01, 0.01)'), 'box_edges.x')
emit('shear_box_memory', sub(s, 'RodLengths(2.0, 2.0, 2.0)', 'Metres(1.0, 1.0, 1.0)'), 'memory', located=True)
emit('shear_rate_1e6', sub(s, 'shear_rate: 100.0', 'shear_rate: 1.0e6'), 'outside any contact law')
emit('shear_sample_interval_below_step', sub(s, 'sample_interval_strain: 0.05', 'sample_interval_strain: 1.0e-9'), 'sample_interval_strain')
emit('shear_replicas_zero', sub(s, '    averaging_blocks: 2,\n', '    averaging_blocks: 2,\n    replicas: 0,\n'), 'replicas')
emit('shear_rate_negative', sub(s, 'shear_rate: 100.0', 'shear_rate: -100.0'), 'shear_rate')
emit('shear_seed_negative', sub(s, 'seed: 1', 'seed: -1'), 'seed')
emit('shear_total_strain_1e300', sub(s, 'total_strain: 1.0', 'total_strain: 1.0e300'), 'max_estimated_hours', located=False)
emit('shear_total_strain_zero', sub(s, 'total_strain: 1.0', 'total_strain: 0.0'), 'total_strain')
emit('shear_averaging_start_after_end', sub(s, 'averaging_start_strain: 0.2', 'averaging_start_strain: 2.0'), 'averaging_start_strain')
emit('shear_sample_interval_zero', sub(s, 'sample_interval_strain: 0.05', 'sample_interval_strain: 0.0'), 'sample_interval_strain')
emit('shear_sample_interval_too_long', sub(s, 'sample_interval_strain: 0.05', 'sample_interval_strain: 0.9'), 'sample_interval_strain')
emit('shear_averaging_blocks_one', sub(s, 'averaging_blocks: 2', 'averaging_blocks: 1'), 'averaging_blocks')
emit('shear_time_step_fixed_too_large', sub(s, 'seed: 1,', 'seed: 1,\n    time_step: Fixed(1.0),'), 'stable limit')
emit('shear_time_step_fraction_negative', sub(s, 'seed: 1,', 'seed: 1,\n    time_step: Fraction(-0.5),'), 'Fraction')
emit('shear_bond_damping_1e9', sub(s, 'damping_ratio: 0.5', 'damping_ratio: 1.0e9'), 'max_estimated_hours', located=False)
emit('shear_bond_modulus_zero', sub(s, 'Flexible((youngs_modulus: 1.0e7', 'Flexible((youngs_modulus: 0.0'), 'model.youngs_modulus')
emit('shear_contact_friction_nan', sub(s, 'friction: 0.3', 'friction: NaN'), 'contact.friction')
emit('shear_rod_spheres_zero', sub(s, 'spheres: 2', 'spheres: 0'), 'rod.spheres')
emit('shear_unknown_field', sub(s, 'seed: 1,', 'seed: 1,\n    temperature: 300.0,'), 'temperature')
emit('shear_unknown_model', sub(s, 'model: Flexible(', 'model: Elastic('), 'Elastic')
emit('shear_max_hours_negative', sub(s, 'seed: 1,', 'seed: 1,\n    max_estimated_hours: -1.0,'), 'max_estimated_hours')
# --- general scenes (base: tests/data/tiny_pour.ron)
g = '\n'.join(l for l in open('tests/data/tiny_pour.ron').read().splitlines() if not l.startswith('//')) + '\n'
emit('scene_no_particles', re.sub(r'particles: \[\(.*?\)\],\n', 'particles: [],\n', g, flags=re.S), 'particles')
emit('scene_placement_count_zero', sub(g, 'Random(count: 12', 'Random(count: 0'), 'placement.count', located=False)
emit('scene_placement_box_inverted', sub(g, 'max: (0.008, 0.008, 0.008)', 'max: (-0.008, 0.008, 0.008)'), 'placement.max', located=False)
emit('scene_placement_full', sub(g, 'Random(count: 12', 'Random(count: 5000'), 'placement', located=True)
emit('scene_placement_file_missing', sub(g, 'Random(count: 12, min: (0.0, 0.0, 0.001), max: (0.008, 0.008, 0.008))', 'File("no_such_rods.csv")'), 'no_such_rods.csv', located=True)
emit('scene_wall_zero_normal', sub(g, 'normal: (0.0, 0.0, 1.0)', 'normal: (0.0, 0.0, 0.0)'), 'normal', located=True)
emit('scene_wall_cuboid_negative', sub(g, 'half_extents: (0.005, 0.01, 0.01)', 'half_extents: (-0.005, 0.01, 0.01)'), 'half_extents', located=True)
emit('scene_wall_mesh_missing', sub(g, 'Cuboid(centre: (-0.005, 0.004, 0.005), half_extents: (0.005, 0.01, 0.01))', 'Mesh(file: "no_such_floor.stl", position: (0.0, 0.0, 0.0))'), 'no_such_floor.stl', located=True)
emit('scene_wall_unknown_shape', sub(g, 'Cuboid(', 'Cone('), 'Cone')
emit('scene_wall_material_bad', sub(g, 'poisson_ratio: 0.25', 'poisson_ratio: 0.75'), 'walls[4].material.poisson_ratio', located=True)
emit('scene_duration_zero', sub(g, 'duration: 0.3', 'duration: 0.0'), 'duration')
emit('scene_sample_interval_longer_than_run', sub(g, 'sample_interval: 0.003', 'sample_interval: 3.0'), 'sample_interval')
emit('scene_gravity_nan', sub(g, 'gravity: (0.0, 0.0, -9.81)', 'gravity: (0.0, NaN, -9.81)'), 'gravity')
emit('scene_stop_when_at_rest_two', sub(g, 'stop_when_at_rest: 1.0e-3', 'stop_when_at_rest: 2.0'), 'stop_when_at_rest')
emit('scene_contact_law_restitution_zero', sub(g, 'Restitution(0.5)', 'Restitution(0.0)'), 'contact_law.damping')
emit('scene_lees_edwards_with_walls', sub(g, 'seed: 2,', 'seed: 2,\n    boundaries: LeesEdwards(lengths: (0.01, 0.01, 0.01), shear_rate: 100.0),'), 'walls[0].shape', located=True)
emit('scene_axes_lees_edwards_on_x', sub(g, 'seed: 2,', 'seed: 2,\n    boundaries: Axes(x: LeesEdwards(length: 0.01, shear_rate: 100.0), y: Periodic(0.01), z: Open),'), 'slide across y only', located=True)
emit('scene_axes_lees_edwards_open_x', sub(g, 'seed: 2,', 'seed: 2,\n    boundaries: Axes(x: Open, y: LeesEdwards(length: 0.01, shear_rate: 100.0), z: Open),'), 'slide along x', located=True)
emit('scene_axes_periodic_zero', sub(g, 'seed: 2,', 'seed: 2,\n    boundaries: Axes(x: Periodic(0.0), y: Open, z: Open),'), 'boundaries.x', located=True)
emit('scene_axes_wall_across_periodic', sub(g, 'seed: 2,', 'seed: 2,\n    boundaries: Axes(x: Periodic(0.01), y: Open, z: Open),'), 'walls[1].shape', located=True)
emit('scene_axes_mesh_periodic', sub(sub(g, 'Cuboid(centre: (-0.005, 0.004, 0.005), half_extents: (0.005, 0.01, 0.01))', 'Mesh(file: "floor.stl", position: (0.0, 0.0, 0.0))'), 'seed: 2,', 'seed: 2,\n    boundaries: Axes(x: Open, y: Periodic(0.01), z: Open),'), 'a mesh cannot be used', located=True)
emit('scene_stress_in_open_box', sub(g, 'measurements: [', 'measurements: [Stress(from_time: 0.0), '), 'Stress', located=True)
emit('scene_wall_overlaps_packing', sub(g, 'shape: Plane(point: (0.0, 0.0, 0.0), normal: (0.0, 0.0, 1.0))', 'shape: Plane(point: (0.0, 0.0, 0.004), normal: (0.0, 0.0, 1.0))'), 'overlaps the initial packing', located=True)
emit('scene_placement_unknown_field', sub(g, 'Random(count: 12,', 'Random(count: 12, spacing: 3.0,'), 'spacing')
emit('scene_wall_unknown_field', sub(g, 'normal: (0.0, 0.0, 1.0))', 'normal: (0.0, 0.0, 1.0), radius: 2.0)'), 'radius')
emit('scene_second_kind_count_zero', sub(g, '    )],\n    contact:', '    ),\n    (\n        rod: (spheres: 2, sphere_diameter: 1.0e-3, density: 2500.0),\n        model: Rigid,\n        placement: Random(count: 0, min: (0.0, 0.0, 0.001), max: (0.008, 0.008, 0.008)),\n    )],\n    contact:'), 'particles[1].placement.count', located=True)
emit('scene_wall_friction_frictionless', sub(g, 'tangential: Mindlin(0.5)', 'tangential: None'), 'walls[4].material.friction', located=True)
P1 = """Scene((
    particles: [(
        rod: (spheres: 1, sphere_diameter: 1.0e-3, density: 2500.0),
        model: Rigid,
        placement: Lattice(origin: (0.0002, 0.005, 0.005), spacing: (0.0096, 1.0, 1.0), counts: (COUNT, 1, 1), axis: (1.0, 0.0, 0.0)),
    )],
    contact: (youngs_modulus: 1.0e7, poisson_ratio: 0.3, friction: 0.0, damping_ratio: 0.0),
    boundaries: BOX,
    duration: 0.01,
    sample_interval: 0.001,
))
"""
emit('scene_periodic_box_too_small', P1.replace('COUNT', '1').replace('BOX', 'Periodic(0.0015, 0.01, 0.01)'), 'twice the interaction range', located=True)
emit('scene_lattice_overlap_through_periodic_face', P1.replace('COUNT', '2').replace('BOX', 'Periodic(0.01, 0.01, 0.01)'), 'through a periodic face', located=True)
emit('scene_lees_edwards_negative_rate', sub(g, 'seed: 2,', 'seed: 2,\n    boundaries: LeesEdwards(lengths: (0.01, 0.01, 0.01), shear_rate: -100.0),'), 'boundaries.shear_rate', located=True)
emit('scene_periodic_zero', sub(g, 'seed: 2,', 'seed: 2,\n    boundaries: Periodic(0.0, 0.01, 0.01),'), 'boundaries.x', located=True)
emit('scene_placement_count_huge', sub(g, 'Random(count: 12', 'Random(count: 18446744073709551615'), 'memory', located=True)
emit('scene_duration_1e300', sub(g, 'duration: 0.3', 'duration: 1.0e300'), 'max_estimated_hours', located=False)
# --- sweeps over fields (`Sweep((...))`): paths, values, blocks, charts, the base
f3 = FIG3
emit('sweep_path_misspelt', sub(f3, '"model.Flexible.damping_ratio", [', '"model.Flexible.damping_ration", ['), 'damping_ration')
emit('sweep_path_other_variant', sub(f3, '"model.Flexible.youngs_modulus", [', '"model.Rigid.youngs_modulus", ['), 'has no `Rigid`')
emit('sweep_path_not_in_base', sub(f3, '"model.Flexible.youngs_modulus", [', '"rods.spheres", ['), 'has no field `rods`')
emit('sweep_path_empty_segment', sub(f3, '"model.Flexible.youngs_modulus", [', '"model..youngs_modulus", ['), 'empty segment')
emit('sweep_value_wrong_type', sub(f3, '[0.0, 0.1, 0.3, 0.676, 1.0]', '[0.0, "high"]'), 'damping_ratio')
emit('sweep_value_negative_modulus', sub(f3, '[1.0e6, 2.154e6', '[-1.0e6, 2.154e6'), 'youngs_modulus')
emit('sweep_value_nan_damping', sub(f3, '[0.0, 0.1, 0.3, 0.676, 1.0]', '[0.0, NaN]'), 'damping_ratio')
emit('sweep_value_unknown_variant', sub(f3, 'Zip([("model", [Rigid])])', 'Zip([("model", [Stiff])])'), 'Stiff')
emit('sweep_values_empty', sub(f3, '[0.0, 0.1, 0.3, 0.676, 1.0]', '[]'), 'lists no value')
emit('sweep_zip_lengths_differ', sub(f3, 'Zip([("model", [Rigid])])', 'Zip([("model", [Rigid]), ("gap", [1.0e-5, 2.0e-5])])'), 'lists 2 values')
emit('sweep_block_unknown', sub(f3, 'Zip([', 'Zipp(['), 'Grid')
emit('sweep_cases_empty', re.sub(r'cases: \[.*?\n    \],', 'cases: [],', f3, flags=re.S), 'is empty')
emit('sweep_unknown_field', sub(f3, 'charts: [', 'chart: ['), 'unknown field `chart`')
emit('sweep_chart_output_unknown', sub(f3, 'y: "cor"', 'y: "restitution"'), 'not an output')
emit('sweep_chart_axis_unknown', sub(f3, 'x: "model.Flexible.youngs_modulus"', 'x: "gap"'), 'no block sets')
emit('sweep_chart_file_path', sub(f3, 'file: "fig3_cor"', 'file: "../fig3_cor"'), 'letters, digits')
emit('sweep_base_gap', sub(f3, 'gap: 0.05e-3', 'gap: 0.0'), 'gap')
emit('sweep_base_fixed_step_too_large', sub(f3, 'time_step: Auto', 'time_step: Fixed(1.0)'), 'stable limit')
emit('sweep_base_missing_file', re.sub(r'base: TwoRodCollision\(\(.*?\n    \)\),', 'base: "no_such_scene.ron",', f3, flags=re.S), 'cannot read the base scene')
emit('sweep_base_is_a_sweep', re.sub(r'base: TwoRodCollision\(\(.*?\n    \)\),', 'base: Sweep((cases: [])),', f3, flags=re.S), 'the base is one scene')
emit('sweep_unclosed', f3.rstrip().rstrip(')'), 'expected')
emit('sweep_legacy_grid', 'CollisionSweep((\n    base: (rod: (spheres: 6, sphere_diameter: 1.0e-3, density: 2500.0)),\n))\n', 'now written as a sweep over fields', located=False)
f5 = FIG5
emit('sweep_shear_infinite_modulus', sub(f5, '1.0e9, 1.0e10]', '1.0e9, inf]'), 'youngs_modulus')
emit('sweep_shear_base_solid_fraction', sub(f5, 'solid_fraction: 0.1', 'solid_fraction: 0.9'), 'solid_fraction')
# A step too large for every case refuses the sweep; one too large for some cases only is their failure
# (crates/dem-cli/tests/field_sweeps.rs).
emit('sweep_shear_step_too_large_for_every_case', sub(f5, 'time_step: Auto', 'time_step: Fixed(1.0)'), 'stable limit')
emit('sweep_shear_calibration_with_restitution', sub(f5, 'averaging_blocks: 10,', 'averaging_blocks: 10,\n        calibrate_cor: Some(0.9),\n        contact_law: (normal: Hertz, damping: Restitution(0.9), tangential: None),'), 'calibrate_cor')
# --- checkpoints (named checkpoint_*.ron: resumed by the test in a folder of a real run)
def fnv(b):
    h = 0xcbf29ce484222325
    for x in b:
        h = ((h ^ x) * 0x100000001b3) & 0xffffffffffffffff
    return '%016x' % h
body = CK.rsplit('\n// digest:', 1)[0]
def sealed(t):
    return t + '\n// digest: fnv1a64 ' + fnv(t.encode()) + '\n'
def ck_sub(old, new, reseal):
    assert old in body, old
    t = body.replace(old, new, 1)
    return sealed(t) if reseal else t + CK[len(body):]
import re as _re
emit('checkpoint_skin_nan', ck_sub('skin: 5e-5', 'skin: NaN', True), 'contacts.skin', located=False, header=False)
emit('checkpoint_skin_negative', ck_sub('skin: 5e-5', 'skin: -1.0', True), 'contacts.skin', located=False, header=False)
emit('checkpoint_step_zero', ck_sub(_re.search(r'\n +step: \d+', body).group(0), '\n                step: 0', True), 'clock', located=False, header=False)
emit('checkpoint_time_step_one', ck_sub(_re.search(r'\n            time_step: [0-9.e-]+', body).group(0), '\n            time_step: 1.0', True), 'time step', located=False, header=False)
emit('checkpoint_friction_changed', ck_sub('friction: 0.3', 'friction: 0.5', False), 'digest', located=False, header=False)
emit('checkpoint_negative_radius', ck_sub('radius: [0.0005', 'radius: [-0.0005', True), 'spheres.radius', located=False, header=False)
emit('checkpoint_edited_without_digest', ck_sub('shear_rate: 100.0', 'shear_rate: 101.0', False), 'digest', located=False, header=False)
emit('checkpoint_truncated', CK[:len(CK)*2//3], 'checkpoint', located=True, header=False)
emit('checkpoint_no_digest', body + '\n', 'digest', located=False, header=False)
emit('checkpoint_options_edited', ck_sub('checkpoint_every: 3', 'checkpoint_every: 4', False), 'digest', located=False, header=False)
emit('checkpoint_scene_invalid', ck_sub('solid_fraction: 0.1', 'solid_fraction: 0.7', True), 'solid_fraction', located=False, header=False)
open(os.path.join(out, 'checkpoint_expectations.txt'), 'w').write(
    '# What the error for each bad checkpoint must name (a checkpoint ends with its digest line, so it\n'
    '# carries no header comment). Files: checkpoint_*.ron, resumed in the folder of a real run.\n'
    + '\n'.join(checkpoint_expect) + '\n')
print(n, 'files')
