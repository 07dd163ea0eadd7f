//! `dem sweep`: the Fig. 3 grid (bond Young's modulus × bond damping) and the Fig. 2 energy histories,
//! run in parallel, written as CSV with charts.
//!
//! `beta_c` is calibrated once on rigid rods and used by every flexible case, as the paper does.

use crate::chart::{Chart, Curve, SeriesLabelPosition, draw};
use crate::laws::{calibrate, collide};
use crate::output::{write_atomically, write_csv};
use crate::run::{ENERGY_HEADER, energy_chart, energy_rows};
use crate::scene::{CollisionSweep, SceneFile, load};
use anyhow::{Context, Result, bail};
use dem_core::BondMaterial;
use dem_shear::{CollisionResult, CollisionScene, RodModel};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

/// A case's bond modulus and damping, and its result with the wall time it took.
type CaseOutcome = (f64, f64, Result<(CollisionResult, f64)>);

fn flexible(
    base: &CollisionScene,
    sweep: &CollisionSweep,
    youngs_modulus: f64,
    damping_ratio: f64,
) -> Result<CollisionScene> {
    let bond = BondMaterial::new(youngs_modulus, sweep.bond_poisson_ratio, damping_ratio)?;
    Ok(CollisionScene { model: RodModel::Flexible(bond), ..base.clone() })
}

/// Runs the sweep in `path` and writes results under `out`.
pub fn sweep(path: &Path, out: &Path) -> Result<()> {
    let sweep = match load(path)? {
        SceneFile::CollisionSweep(sweep) => sweep,
        SceneFile::ShearSweep(sweep) => return crate::shear::sweep_shear(&sweep, out),
        SceneFile::TwoRodCollision(_) | SceneFile::ShearFlow(_) => {
            bail!("{} holds a single scene: run it with `dem run`", path.display())
        }
    };
    let start = Instant::now();
    let mut base = sweep.base.clone();
    if let Some(target) = base.calibrate_rigid_cor.take() {
        base.contact.damping_ratio = calibrate(&base, target).context("calibrating beta_c on rigid rods")?;
    }
    let rigid = collide(&CollisionScene { model: RodModel::Rigid, ..base.clone() }, &mut |_, _| {})?;
    eprintln!("beta_c = {:.6} gives rigid rods COR {:.5}", base.contact.damping_ratio, rigid.cor);

    let mut cases = Vec::new();
    for &b in &sweep.bond_damping_ratios {
        for &e in &sweep.bond_youngs_moduli {
            cases.push((e, b, flexible(&base, &sweep, e, b)?));
        }
    }
    let progress = ProgressBar::new(cases.len() as u64);
    progress.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {per_sec}, ETA {eta}").expect("a valid template"),
    );
    let results: Vec<CaseOutcome> = cases
        .par_iter()
        .map(|(e, b, scene)| {
            let t = Instant::now();
            let result = collide(scene, &mut |_, _| {})
                .map(|r| (r, t.elapsed().as_secs_f64()))
                .with_context(|| format!("case E_b = {e:e} Pa, beta_b = {b}"));
            progress.inc(1);
            (*e, *b, result)
        })
        .collect();
    progress.finish_and_clear();
    let mut rows = Vec::new();
    for (e, b, result) in results {
        let (r, wall) = result?;
        rows.push(vec![e, b, r.cor, r.cor_first_episode, r.episodes as f64, r.time_step, r.steps as f64, wall]);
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
            })
            .collect()
    };
    let reference = Some((format!("rigid rods (clumps): {:.3}", rigid.cor), rigid.cor));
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

    for &b in &sweep.energy_history_damping_ratios {
        let scene = flexible(&base, &sweep, sweep.energy_history_youngs_modulus, b)?;
        let result = collide(&scene, &mut |_, _| {})?;
        let name = format!("energy_beta_b_{b}");
        write_csv(&out.join(format!("{name}.csv")), &ENERGY_HEADER, &energy_rows(&result.series))?;
        let title = format!(
            "Energy history, E_b = {:e} Pa, beta_b = {b} (COR {:.3})",
            sweep.energy_history_youngs_modulus, result.cor
        );
        energy_chart(&out.join(format!("fig2_{name}.svg")), &title, &result.series)?;
    }
    let wall = start.elapsed().as_secs_f64();
    let text = format!(
        "beta_c = {:.6} (rigid rods COR {:.5})\ncases: {} on {} threads\nwall time: {wall:.2} s\n",
        base.contact.damping_ratio,
        rigid.cor,
        rows.len(),
        rayon::current_num_threads()
    );
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    print!("{text}");
    println!("results in {}", out.display());
    Ok(())
}
