//! `dem sweep`: the Fig. 3 grid (bond Young's modulus × bond damping) and the Fig. 2 energy histories,
//! run in parallel, written as CSV with charts; or one shard of the cases (`--shard K/N`), kept for a merge.
//!
//! `beta_c` is calibrated once on rigid rods and used by every flexible case, as the paper does (see
//! `calibration.rs` for shards).

use crate::calibration::{self, Calibration};
use crate::cases::{Outcomes, Provenance, run_cases};
use crate::chart::{Chart, Curve, SeriesLabelPosition, draw};
use crate::laws::collide;
use crate::output::{OutputFolder, Reuse, write_atomically, write_csv};
use crate::run::{ENERGY_HEADER, energy_chart, energy_rows};
use crate::scene::{CollisionSweep, SceneFile, parse, read};
use crate::shard::{Part, Shard};
use anyhow::{Result, bail};
use dem_shear::{CollisionResult, CollisionScene, RodModel};
use std::path::Path;
use std::time::Instant;

/// Runs the sweep in `path` and writes results under `out` (a sweep run again into its folder goes on from
/// the cases already finished; `force` replaces another run's results). With `shard`, runs that part of the
/// cases only and keeps them in `out/cases/` (its manifest `out/manifest.shard-K-of-N.ron`), for a merge.
pub fn sweep(path: &Path, out: &Path, force: bool, shard: Option<Shard>) -> Result<()> {
    let (text, origin) = read(path)?;
    let file = parse(&text, &origin)?;
    if let SceneFile::TwoRodCollision(_) | SceneFile::ShearFlow(_) | SceneFile::Scene(_) = file {
        bail!("{origin} holds a single scene: run it with `dem run {origin}`");
    }
    let plan = crate::plan::plan(&file, &text, &origin)?;
    eprintln!("{plan}");
    let part = shard.map(|shard| Part::of(shard, &plan));
    let output = match &part {
        None => OutputFolder::open(out, "sweep", &origin, &text, Reuse::Continue, force)?,
        Some(part) => {
            eprintln!("shard {}: {} of {} cases", part.shard, part.cases.len(), plan.sweep_cases().len());
            let command = format!("sweep --shard {}", part.shard);
            let output = OutputFolder::open(out, &command, &origin, &text, Reuse::Share(part.shard.name()), false)?;
            match file {
                SceneFile::CollisionSweep(_) => output.declare(&["cases", &calibration::file_name(part.shard)])?,
                _ => output.declare(&["cases"])?,
            }
            output
        }
    };
    match file {
        SceneFile::CollisionSweep(sweep) => collision_sweep(&sweep, out, part.as_ref())?,
        SceneFile::ShearSweep(sweep) => crate::shear::sweep_shear(&sweep, out, part.as_ref())?,
        SceneFile::TwoRodCollision(_) | SceneFile::ShearFlow(_) | SceneFile::Scene(_) => unreachable!("refused above"),
    }
    output.complete()
}

/// The Fig. 3 grid and the Fig. 2 energy histories (or a shard's part of them).
fn collision_sweep(sweep: &CollisionSweep, out: &Path, part: Option<&Part>) -> Result<()> {
    let start = Instant::now();
    let calibration = Calibration::compute(sweep)?;
    eprintln!("beta_c = {:.6} gives rigid rods COR {:.5}", calibration.damping_ratio, calibration.rigid_cor);
    let cases = calibration.cases(sweep)?;
    let run = |scene: &CollisionScene| Ok(collide(scene, &mut |_, _| {})?);
    if let Some(part) = part {
        calibration.keep(out, part.shard)?;
        return part.report(&run_cases(out, &cases, &part.cases, run), out);
    }
    let all: Vec<usize> = (0..cases.len()).collect();
    let outcomes = run_cases(out, &cases, &all, run);
    collision_results(sweep, &calibration, &cases, &outcomes, out, &Provenance::Run(start))
}

/// Writes `cor_sweep.csv`, the Fig. 3 charts, the Fig. 2 energy histories and `summary.txt` from the
/// outcomes of every case (run here, or merged), then fails naming the failed cases if any.
pub fn collision_results(
    sweep: &CollisionSweep,
    calibration: &Calibration,
    cases: &[(String, CollisionScene)],
    outcomes: &Outcomes<CollisionResult>,
    out: &Path,
    provenance: &Provenance,
) -> Result<()> {
    let grid = sweep.bond_youngs_moduli.len() * sweep.bond_damping_ratios.len();
    let mut rows = Vec::new();
    for ((_, scene), (_, outcome)) in cases.iter().zip(&outcomes.cases).take(grid) {
        let (Ok((r, wall)), RodModel::Flexible(bond)) = (outcome, scene.model) else { continue };
        let (e, b) = (bond.youngs_modulus, bond.damping_ratio);
        rows.push(vec![e, b, r.cor, r.cor_first_episode, r.episodes as f64, r.time_step, r.steps as f64, *wall]);
    }
    if rows.is_empty() {
        return outcomes.failures();
    }
    let header = [
        "bond_youngs_modulus_pa",
        "bond_damping_ratio",
        "cor",
        "cor_first_episode",
        "episodes",
        "time_step_s",
        "steps",
        "wall_s",
    ];
    write_csv(&out.join("cor_sweep.csv"), &header, &rows)?;
    let curves = |column: usize| -> Vec<Curve> {
        sweep
            .bond_damping_ratios
            .iter()
            .map(|&b| Curve {
                label: format!("beta_b = {b}"),
                points: rows.iter().filter(|r| r[1] == b).map(|r| (r[0], r[column])).collect(),
                errors: None,
            })
            .collect()
    };
    let reference = Some((format!("rigid rods (clumps): {:.3}", calibration.rigid_cor), calibration.rigid_cor));
    draw(
        &out.join("fig3_cor.svg"),
        &Chart {
            title: "COR of two flexible rods vs bond Young's modulus (after the last contact episode)",
            x_label: "bond Young's modulus E_b (Pa)",
            y_label: "coefficient of restitution",
            log_x: true,
            log_y: false,
            curves: curves(2),
            legend: SeriesLabelPosition::LowerRight,
            reference: reference.clone(),
        },
    )?;
    draw(
        &out.join("fig3_episodes.svg"),
        &Chart {
            title: "Number of contact episodes per collision",
            x_label: "bond Young's modulus E_b (Pa)",
            y_label: "contact episodes",
            log_x: true,
            log_y: false,
            curves: curves(4),
            legend: SeriesLabelPosition::LowerRight,
            reference: None,
        },
    )?;

    let histories = cases.iter().zip(&outcomes.cases).skip(grid);
    for (((_, scene), (_, outcome)), &b) in histories.zip(&sweep.energy_history_damping_ratios) {
        let (Ok((result, _)), RodModel::Flexible(_)) = (outcome, scene.model) else { continue };
        let name = format!("energy_beta_b_{b}");
        write_csv(&out.join(format!("{name}.csv")), &ENERGY_HEADER, &energy_rows(&result.series))?;
        let title = format!(
            "Energy history, E_b = {:e} Pa, beta_b = {b} (COR {:.3})",
            sweep.energy_history_youngs_modulus, result.cor
        );
        energy_chart(&out.join(format!("fig2_{name}.svg")), &title, &result.series)?;
    }
    let text = format!(
        "beta_c = {:.6} (rigid rods COR {:.5})\n{}",
        calibration.damping_ratio,
        calibration.rigid_cor,
        provenance.summary(outcomes, 2)
    );
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    print!("{text}");
    println!("results in {}", out.display());
    outcomes.failures()
}
