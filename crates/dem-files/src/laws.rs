//! The one place where the concrete laws are chosen, from the scene's `contact_law` (or its short form:
//! Hertz, viscous damping, Mindlin when `mu > 0` and no tangential history when `mu = 0`) and its
//! `bond_law`. Each combination monomorphises the whole run: the normal law (Hertz, Hooke) and the
//! tangential law (none, Mindlin, Thornton–Yin) are types; the damping (viscous, from a restitution, none)
//! is a viscous ratio in the material. Adding a law is one arm here.

use crate::checkpoint::{CheckpointFile, CheckpointProgress, CheckpointWriter, Resumable, RunOptions};
use crate::error::{FileError, Result};
use dem_bond::{BondLaw, PotyondyCundall, TotalRotation};
use dem_contact::{ContactLaw, ContactModel, Hertz, Hooke, Mindlin, NoTangential, ThorntonYin, ViscousDamping};
use dem_core::ContactMaterial;
use dem_geometry::{OpenSpace, ShearedBox};
use dem_scene::{
    BondLawChoice, CollisionError, CollisionResult, CollisionScene, ContactLawChoice, EverySample, NormalChoice,
    Observer, ShearCellError, ShearCellResult, ShearCellScene, TangentialChoice, Watch, resume_shear_cell_watched,
    run_collision, run_shear_cell_watched,
};

/// A computation generic over the laws: [`with_laws`] runs it with the laws a scene chooses.
pub trait WithLaws {
    /// What it gives.
    type Output;
    /// Runs with contacts `make_contact(material)` and bonds `bond_law`.
    fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
        self,
        make_contact: &F,
        bond_law: &B,
    ) -> Self::Output;
}

/// Runs `job` with the contact law `contact` and the bond law `bond_law`: one monomorphised run per
/// combination. The material handed to the law's maker carries the elastic constants, the damping ratio
/// and the friction (see [`ContactLawChoice::apply_to`]).
pub fn with_laws<W: WithLaws>(contact: &ContactLawChoice, bond_law: BondLawChoice, job: W) -> W::Output {
    match bond_law {
        BondLawChoice::PotyondyCundall => with_contact(contact, &PotyondyCundall, job),
        BondLawChoice::TotalRotation => with_contact(contact, &TotalRotation, job),
    }
}

fn with_contact<W: WithLaws, B: BondLaw + Clone>(contact: &ContactLawChoice, bond: &B, job: W) -> W::Output {
    match contact.normal {
        NormalChoice::Hertz => with_tangential(contact, |m: &ContactMaterial| Hertz::between(m, m), bond, job),
        NormalChoice::Hooke(stiffness) => {
            with_tangential(contact, move |_: &ContactMaterial| Hooke { stiffness }, bond, job)
        }
    }
}

fn with_tangential<W: WithLaws, B: BondLaw + Clone, N: dem_contact::NormalLaw + Clone + 'static>(
    contact: &ContactLawChoice,
    normal: impl Fn(&ContactMaterial) -> N,
    bond: &B,
    job: W,
) -> W::Output {
    let damping = |m: &ContactMaterial| ViscousDamping { damping_ratio: m.damping_ratio };
    match contact.tangential {
        TangentialChoice::None => job.run(
            &|m: &ContactMaterial| ContactModel { normal: normal(m), damping: damping(m), tangential: NoTangential },
            bond,
        ),
        TangentialChoice::Mindlin(_) => job.run(
            &|m: &ContactMaterial| ContactModel {
                normal: normal(m),
                damping: damping(m),
                tangential: Mindlin::between(m, m, m.friction),
            },
            bond,
        ),
        TangentialChoice::ThorntonYin(_) => job.run(
            &|m: &ContactMaterial| ContactModel {
                normal: normal(m),
                damping: damping(m),
                tangential: ThorntonYin { effective_shear_modulus: m.effective_shear_modulus(m), friction: m.friction },
            },
            bond,
        ),
    }
}

/// Runs a collision with the laws its scene asks for.
pub fn collide(
    scene: &CollisionScene,
    observe: &mut Observer<'_, OpenSpace>,
) -> Result<CollisionResult, CollisionError> {
    struct Collide<'a, 'o> {
        scene: &'a CollisionScene,
        observe: &'a mut Observer<'o, OpenSpace>,
    }
    impl WithLaws for Collide<'_, '_> {
        type Output = Result<CollisionResult, CollisionError>;
        fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
            self,
            contact: &F,
            bond: &B,
        ) -> Self::Output {
            run_collision(self.scene, contact, bond, self.observe)
        }
    }
    with_laws(&scene.contact_law(), scene.bond_law, Collide { scene, observe })
}

/// Where a shear flow starts: its scene, or the text of a checkpoint file (and the file's name).
#[derive(Clone, Copy)]
pub enum ShearStart<'a> {
    /// From strain 0.
    Scene(&'a ShearCellScene),
    /// From a checkpoint of `dem run --checkpoint-every`.
    Checkpoint { text: &'a str, origin: &'a str },
}

/// Runs a shear flow with the laws its scene asks for; `observe` sees every sample, `checkpoints` gets
/// every `checkpoints.options.checkpoint_every`-th.
pub fn shear(
    start: ShearStart<'_>,
    observe: &mut Observer<'_, ShearedBox>,
    checkpoints: &CheckpointWriter,
) -> Result<ShearCellResult> {
    shear_watched(start, &mut EverySample(observe), checkpoints)
}

/// [`shear`] with a [`Watch`]: on ranks, the whole is assembled only where some rank's watch wants it (a
/// snapshot) or a checkpoint is due.
pub fn shear_watched(
    start: ShearStart<'_>,
    watch: &mut dyn Watch<ShearedBox>,
    checkpoints: &CheckpointWriter,
) -> Result<ShearCellResult> {
    let scene = match start {
        ShearStart::Scene(scene) => scene.clone(),
        ShearStart::Checkpoint { text, origin } => {
            let CheckpointFile::ShearFlow(Resumable { checkpoint: CheckpointProgress { scene, .. }, .. }) =
                crate::checkpoint::parse(text, origin)?;
            scene
        }
    };
    struct Shear<'a, 'o> {
        start: ShearStart<'a>,
        watch: &'a mut (dyn Watch<ShearedBox> + 'o),
        checkpoints: &'a CheckpointWriter,
    }
    impl WithLaws for Shear<'_, '_> {
        type Output = Result<ShearCellResult>;
        fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
            self,
            contact: &F,
            bond: &B,
        ) -> Self::Output {
            shear_with(self.start, contact, bond, self.watch, self.checkpoints)
        }
    }
    with_laws(&scene.contact_law(), scene.bond_law, Shear { start, watch, checkpoints })
}

/// Runs a shear flow without checkpoints (the sweeps).
pub fn shear_scene(scene: &ShearCellScene, observe: &mut Observer<'_, ShearedBox>) -> Result<ShearCellResult> {
    let none = CheckpointWriter { path: Default::default(), options: RunOptions::default() };
    shear(ShearStart::Scene(scene), observe, &none)
}

fn shear_with<C: ContactLaw + Clone, B: BondLaw + Clone>(
    start: ShearStart<'_>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    watch: &mut dyn Watch<ShearedBox>,
    checkpoints: &CheckpointWriter,
) -> Result<ShearCellResult> {
    let every = checkpoints.options.checkpoint_every;
    let save = &mut |c: &_| checkpoints.save(c);
    match start {
        ShearStart::Scene(scene) => Ok(run_shear_cell_watched(scene, make_contact, bond_law, watch, every, save)?),
        ShearStart::Checkpoint { text, origin } => {
            let CheckpointFile::ShearFlow(Resumable { checkpoint, .. }) = crate::checkpoint::parse(text, origin)?;
            resume_shear_cell_watched(checkpoint, make_contact, bond_law, watch, every, save)
                .map_err(|source: ShearCellError| FileError::Resume { origin: origin.to_string(), source })
        }
    }
}

/// Every check a resume of the checkpoint `text` (from `origin`) makes before its first step.
pub fn check_checkpoint(text: &str, origin: &str) -> Result<()> {
    let CheckpointFile::ShearFlow(Resumable { checkpoint: CheckpointProgress { scene, .. }, .. }) =
        crate::checkpoint::parse(text, origin)?;
    struct Check<'a> {
        text: &'a str,
        origin: &'a str,
    }
    impl WithLaws for Check<'_> {
        type Output = Result<()>;
        fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
            self,
            contact: &F,
            bond: &B,
        ) -> Self::Output {
            let CheckpointFile::ShearFlow(Resumable { checkpoint, .. }) =
                crate::checkpoint::parse(self.text, self.origin)?;
            dem_scene::check_shear_checkpoint(checkpoint, contact, bond)
                .map_err(|source| FileError::Resume { origin: self.origin.to_string(), source })
        }
    }
    with_laws(&scene.contact_law(), scene.bond_law, Check { text, origin })
}
