//! What a scene file will compute, before any work: every check `dem run` and `dem sweep` make before their
//! first step (placement and time step included), and the estimated cost. `dem check` prints it; `dem run`
//! and `dem sweep` refuse a file whose plan fails.

use crate::error::{FileError, Result};
use crate::input::{SceneFile, parse};
use crate::laws::{WithLaws, with_laws};
use crate::memory::memory_limit;
use crate::scene::{locate, read};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::ContactMaterial;
use dem_scene::{CollisionScene, Cost, RunPlan, ShearCellScene};

/// The plan of a whole file: one line per case and the total.
pub struct FilePlan {
    /// `(case, plan)` per case, in the order of their indices (`OUT/cases/NNN.ron`); a sweep's case whose
    /// values do not make a runnable scene has why instead.
    pub cases: Vec<(String, Result<RunPlan, String>)>,
}

impl FilePlan {
    /// The cases that cannot run, with why.
    pub fn refused(&self) -> impl Iterator<Item = (usize, &str)> {
        self.cases.iter().enumerate().filter_map(|(k, (_, p))| p.as_ref().err().map(|e| (k, e.as_str())))
    }

    /// The estimated seconds of each case (0 for one that cannot run).
    pub fn seconds(&self) -> Vec<f64> {
        self.cases.iter().map(|(_, p)| p.as_ref().map_or(0.0, |p| p.cost.seconds)).collect()
    }

    /// `Err` naming every case that cannot run (for `dem check`).
    pub fn runnable(&self) -> Result<()> {
        let refused: Vec<&str> = self.refused().map(|(_, e)| e).collect();
        if refused.is_empty() {
            return Ok(());
        }
        Err(FileError::CannotRun { refused: refused.into_iter().map(String::from).collect(), cases: self.cases.len() })
    }
}

impl FilePlan {
    /// The cost of all cases that can run, one after the other.
    pub fn total(&self) -> Cost {
        self.cases
            .iter()
            .filter_map(|(_, p)| p.as_ref().ok().map(|p| p.cost))
            .reduce(Cost::then)
            .unwrap_or(Cost::of(0.0, 0.0))
    }
}

impl std::fmt::Display for FilePlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let [(_, Ok(plan))] = self.cases.as_slice() {
            return write!(f, "{plan}");
        }
        for (case, plan) in &self.cases {
            match plan {
                Ok(plan) => writeln!(f, "  {case}: dt {:.3e} s, {}", plan.time_step, plan.cost_text())?,
                Err(why) => writeln!(f, "  {case}: CANNOT RUN: {why}")?,
            }
        }
        write!(f, "{} cases, in all: {}", self.cases.len(), self.total())
    }
}

/// Reads, parses, validates and plans a scene file: every check made before a first step.
pub fn load_planned(path: &std::path::Path) -> Result<(SceneFile, FilePlan)> {
    let (text, origin) = read(path)?;
    let file = parse(&text, &origin)?;
    let plan = plan(&file, &text, &origin)?;
    Ok((file, plan))
}

/// Plans every case of `file` (read from `origin`, whose `text` locates errors) within the memory this
/// machine has.
pub fn plan(file: &SceneFile, text: &str, origin: &str) -> Result<FilePlan> {
    plan_within(file, text, origin, memory_limit())
}

/// [`plan`] within `memory` bytes.
pub fn plan_within(file: &SceneFile, text: &str, origin: &str, memory: f64) -> Result<FilePlan> {
    let collision = |scene: &CollisionScene| -> Result<RunPlan> {
        let job = PlanCollision { scene, memory };
        with_laws(&scene.contact_law(), scene.bond_law, job).map_err(|e| locate(text, origin, e.field(), &e))
    };
    let shear = |scene: &ShearCellScene| -> Result<RunPlan> {
        let job = PlanShear { scene, memory };
        with_laws(&scene.contact_law(), scene.bond_law, job)
            .map(|plan| plan.replicated(scene.replicas))
            .map_err(|e| locate(text, origin, e.field(), &e))
    };
    let cases = match file {
        SceneFile::TwoRodCollision(scene) => vec![("collision".into(), Ok(collision(scene)?))],
        SceneFile::ShearFlow(scene) => vec![("shear flow".into(), Ok(shear(scene)?))],
        SceneFile::Scene(scene) => {
            let plan =
                crate::general_plan::plan(scene, origin, memory).map_err(|e| locate(text, origin, e.field(), &e))?;
            vec![("scene".into(), Ok(plan.replicated(scene.replicas)))]
        }
        SceneFile::Sweep(sweep) => {
            let mut cases = Vec::new();
            for (k, case) in sweep.cases.iter().enumerate() {
                let planned = case.scene.clone().and_then(|scene| {
                    // A general scene's files are read relative to the base's file.
                    let origin =
                        if matches!(*scene, crate::SingleScene::Scene(_)) { &sweep.base_origin } else { "case" };
                    let scene = SceneFile::from(*scene);
                    let planned = plan_within(&scene, &case.text, origin, memory)
                        .map_err(|e| crate::field_sweep::case_error(case, k, &e).to_string())?;
                    planned.cases.into_iter().next().expect("one scene").1
                });
                cases.push((case.label.clone(), planned));
            }
            cases
        }
    };
    Ok(FilePlan { cases })
}

struct PlanCollision<'a> {
    scene: &'a CollisionScene,
    memory: f64,
}

impl WithLaws for PlanCollision<'_> {
    type Output = Result<RunPlan, dem_scene::CollisionError>;
    fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
        self,
        contact: &F,
        bond: &B,
    ) -> Self::Output {
        self.scene.plan(contact, bond, self.memory)
    }
}

struct PlanShear<'a> {
    scene: &'a ShearCellScene,
    memory: f64,
}

impl WithLaws for PlanShear<'_> {
    type Output = Result<RunPlan, dem_scene::ShearCellError>;
    fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
        self,
        contact: &F,
        bond: &B,
    ) -> Self::Output {
        self.scene.plan(contact, bond, self.memory)
    }
}
