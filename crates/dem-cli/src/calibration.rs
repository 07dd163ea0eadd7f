//! `beta_c` of a collision sweep: calibrated once on rigid rods (to the sweep's `calibrate_rigid_cor`) and
//! used by every flexible case, as the paper does; the rigid rods' COR is the charts' reference line.
//!
//! Each shard calibrates again (the calibration is deterministic) and keeps what it found in
//! `OUT/calibration.shard-K-of-N.ron`. A shard that finds another shard's calibration different from its own
//! refuses to run, and a merge refuses folders whose calibrations differ: the cases of one sweep all use one
//! `beta_c`.

use crate::laws::{calibrate, collide};
use crate::output::write_atomically;
use crate::plan::collision_cases;
use crate::scene::CollisionSweep;
use crate::shard::Shard;
use anyhow::{Context, Result, bail};
use dem_shear::{CollisionScene, RodModel};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What the calibration found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// `beta_c`, the contact damping ratio every case uses.
    pub damping_ratio: f64,
    /// COR of the rigid rods with it.
    pub rigid_cor: f64,
}

impl Calibration {
    /// Calibrates `beta_c` of `sweep` (or takes its base's, if it asks for no calibration) and collides the
    /// rigid rods with it.
    pub fn compute(sweep: &CollisionSweep) -> Result<Self> {
        let mut base = sweep.base.clone();
        if let Some(target) = base.calibrate_rigid_cor.take() {
            base.contact.damping_ratio = calibrate(&base, target).context("calibrating beta_c on rigid rods")?;
        }
        let rigid = collide(&CollisionScene { model: RodModel::Rigid, ..base.clone() }, &mut |_, _| {})?;
        Ok(Self { damping_ratio: base.contact.damping_ratio, rigid_cor: rigid.cor })
    }

    /// The flexible cases of `sweep` with this `beta_c`.
    pub fn cases(&self, sweep: &CollisionSweep) -> Result<Vec<(String, CollisionScene)>> {
        let mut cases = collision_cases(sweep)?;
        for (_, scene) in &mut cases {
            scene.contact.damping_ratio = self.damping_ratio;
        }
        Ok(cases)
    }

    /// Keeps this calibration of `shard` in `out`, after checking it against those other shards kept there.
    pub fn keep(&self, out: &Path, shard: Shard) -> Result<()> {
        for (path, other) in kept(out)? {
            if other != *self {
                bail!(
                    "{} holds beta_c = {} (rigid rods COR {}), but shard {shard} calibrated beta_c = {} (rigid rods COR \
                     {}): the shards of one sweep must agree (were they run by different builds of dem?)",
                    path.display(),
                    other.damping_ratio,
                    other.rigid_cor,
                    self.damping_ratio,
                    self.rigid_cor
                );
            }
        }
        let text = ron::ser::to_string(self).context("cannot encode the calibration")?;
        write_atomically(&out.join(file_name(shard)), |o| o.write_all(text.as_bytes()))
    }

    /// The one calibration kept in `folders` (by the shards that ran there): refused if there is none, or
    /// if two differ.
    pub fn gather(folders: &[PathBuf]) -> Result<Self> {
        let mut found: Option<(PathBuf, Self)> = None;
        for folder in folders {
            for (path, calibration) in kept(folder)? {
                match &found {
                    Some((first, seen)) if *seen != calibration => bail!(
                        "{} holds beta_c = {} (rigid rods COR {}) but {} holds beta_c = {} (rigid rods COR {}): \
                         the shards of one sweep must agree (were they run by different builds of dem?)",
                        first.display(),
                        seen.damping_ratio,
                        seen.rigid_cor,
                        path.display(),
                        calibration.damping_ratio,
                        calibration.rigid_cor
                    ),
                    Some(_) => {}
                    None => found = Some((path, calibration)),
                }
            }
        }
        let shown: Vec<String> = folders.iter().map(|f| f.display().to_string()).collect();
        found.map(|(_, calibration)| calibration).with_context(|| {
            format!(
                "no shard's calibration (calibration.shard-K-of-N.ron) in {}: merge the folders of `dem sweep FILE \
                 --shard K/N`",
                shown.join(", ")
            )
        })
    }
}

/// The file that keeps `shard`'s calibration.
pub fn file_name(shard: Shard) -> String {
    format!("calibration.{}.ron", shard.name())
}

/// The calibrations kept in `folder`, by path, in name order.
fn kept(folder: &Path) -> Result<Vec<(PathBuf, Calibration)>> {
    let list = std::fs::read_dir(folder).with_context(|| format!("cannot read {}", folder.display()))?;
    let mut paths: Vec<PathBuf> = list
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_str().is_some_and(|n| n.starts_with("calibration.") && n.ends_with(".ron")))
        .map(|e| e.path())
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
            let calibration = ron::from_str(&text).with_context(|| format!("{} is damaged", path.display()))?;
            Ok((path, calibration))
        })
        .collect()
}
