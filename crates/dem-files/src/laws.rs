//! The one place where the concrete laws are chosen, from the scene's `contact_law` (or its short form:
//! Hertz, viscous damping, Mindlin when `mu > 0` and no tangential history when `mu = 0`) and its
//! `bond_law`. Each combination monomorphises the whole run: the normal law (Hertz, Hooke) and the
//! tangential law (none, Mindlin, Thornton–Yin) are types; the damping (viscous, from a restitution, none)
//! is a viscous ratio in the material. Adding a law is one arm here.

use crate::checkpoint::{CheckpointKind, CheckpointProgress, CheckpointWriter, GeneralProgress, Resumable, RunOptions};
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
use dem_scene::{
    Boundaries, GeneralCheckpoint, GeneralResult, GeneralScene, GeneralSpace, SphereWatch, WithSpace,
    check_general_checkpoint as check_general_checkpoint_of, resume_general_watched, run_general_checkpointed,
    with_space,
};
use std::path::Path;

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
            let Resumable { checkpoint: CheckpointProgress { scene, .. }, .. } =
                crate::checkpoint::parse_kind(text, origin, CheckpointKind::ShearFlow)?;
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
            let Resumable { checkpoint, .. } = crate::checkpoint::parse_kind(text, origin, CheckpointKind::ShearFlow)?;
            resume_shear_cell_watched(checkpoint, make_contact, bond_law, watch, every, save)
                .map_err(|source: ShearCellError| FileError::Resume { origin: origin.to_string(), source })
        }
    }
}

/// Every check a resume of the checkpoint `text` (from `origin`) makes before its first step.
pub fn check_checkpoint(text: &str, origin: &str) -> Result<()> {
    if crate::checkpoint::kind_of(text, origin)? == CheckpointKind::Scene {
        return check_general_checkpoint(text, origin);
    }
    let Resumable { checkpoint: CheckpointProgress { scene, .. }, .. } =
        crate::checkpoint::parse_kind(text, origin, CheckpointKind::ShearFlow)?;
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
            let Resumable { checkpoint, .. } =
                crate::checkpoint::parse_kind(self.text, self.origin, CheckpointKind::ShearFlow)?;
            dem_scene::check_shear_checkpoint(checkpoint, contact, bond)
                .map_err(|source| FileError::Resume { origin: self.origin.to_string(), source })
        }
    }
    with_laws(&scene.contact_law(), scene.bond_law, Check { text, origin })
}

/// Where a general scene starts: its scene (with the folder its files are read from), or the text of a
/// checkpoint file (and the file's name).
#[derive(Clone, Copy)]
pub enum GeneralStart<'a> {
    /// From time 0.
    Scene { scene: &'a GeneralScene, folder: &'a Path },
    /// From a checkpoint of `dem run --checkpoint-every`.
    Checkpoint { text: &'a str, origin: &'a str },
}

/// Runs a general scene with the laws its scene asks for; `watch` sees every sample, `checkpoints` gets
/// every `checkpoints.options.checkpoint_every`-th after the first. On ranks, the whole is assembled only
/// where some rank's watch wants it (a snapshot), a checkpoint is due, and at the last sample.
pub fn general_watched(
    start: GeneralStart<'_>,
    watch: &mut dyn SphereWatch,
    checkpoints: &CheckpointWriter,
) -> Result<GeneralResult> {
    let scene = match start {
        GeneralStart::Scene { scene, .. } => scene.clone(),
        GeneralStart::Checkpoint { text, origin } => {
            let Resumable { checkpoint: GeneralProgress { scene, .. }, .. } =
                crate::checkpoint::parse_kind(text, origin, CheckpointKind::Scene)?;
            scene
        }
    };
    struct General<'a, 'o> {
        start: GeneralStart<'a>,
        boundaries: &'a Boundaries,
        watch: &'a mut (dyn SphereWatch + 'o),
        checkpoints: &'a CheckpointWriter,
    }
    impl WithLaws for General<'_, '_> {
        type Output = Result<GeneralResult>;
        fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
            self,
            contact: &F,
            bond: &B,
        ) -> Self::Output {
            let General { start, boundaries, watch, checkpoints } = self;
            let every = checkpoints.options.checkpoint_every;
            match start {
                GeneralStart::Scene { scene, folder } => {
                    let (limit, mut save) = (crate::memory_limit(), checkpoints);
                    Ok(run_general_checkpointed(scene, folder, contact, bond, limit, watch, every, &mut save)?)
                }
                GeneralStart::Checkpoint { text, origin } => {
                    with_space(boundaries, Resume { text, origin, contact, bond, watch, checkpoints, every })
                }
            }
        }
    }
    struct Resume<'a, 'o, F, B> {
        text: &'a str,
        origin: &'a str,
        contact: &'a F,
        bond: &'a B,
        watch: &'a mut (dyn SphereWatch + 'o),
        checkpoints: &'a CheckpointWriter,
        every: usize,
    }
    impl<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C> WithSpace
        for Resume<'_, '_, F, B>
    {
        type Output = Result<GeneralResult>;
        fn run<S: GeneralSpace>(self) -> Self::Output {
            let Resume { text, origin, contact, bond, watch, checkpoints, every } = self;
            let Resumable { checkpoint, .. } = crate::checkpoint::parse_kind::<
                GeneralCheckpoint<S, C::History, B::State>,
            >(text, origin, CheckpointKind::Scene)?;
            let mut save = checkpoints;
            resume_general_watched(checkpoint, contact, bond, watch, every, &mut save)
                .map_err(|source| FileError::ResumeScene { origin: origin.to_string(), source })
        }
    }
    let boundaries = &scene.boundaries;
    with_laws(&scene.contact_law(), scene.bond_law, General { start, boundaries, watch, checkpoints })
}

/// Every check a resume of the general scene's checkpoint `text` (from `origin`) makes before its first step.
fn check_general_checkpoint(text: &str, origin: &str) -> Result<()> {
    let Resumable { checkpoint: GeneralProgress { scene, .. }, .. } =
        crate::checkpoint::parse_kind(text, origin, CheckpointKind::Scene)?;
    struct Check<'a> {
        text: &'a str,
        origin: &'a str,
        boundaries: &'a Boundaries,
    }
    impl WithLaws for Check<'_> {
        type Output = Result<()>;
        fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
            self,
            contact: &F,
            bond: &B,
        ) -> Self::Output {
            struct Space<'a, F, B> {
                text: &'a str,
                origin: &'a str,
                contact: &'a F,
                bond: &'a B,
            }
            impl<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C> WithSpace for Space<'_, F, B> {
                type Output = Result<()>;
                fn run<S: GeneralSpace>(self) -> Self::Output {
                    let Resumable { checkpoint, .. } = crate::checkpoint::parse_kind::<
                        GeneralCheckpoint<S, C::History, B::State>,
                    >(
                        self.text, self.origin, CheckpointKind::Scene
                    )?;
                    check_general_checkpoint_of(checkpoint, self.contact, self.bond)
                        .map_err(|source| FileError::ResumeScene { origin: self.origin.to_string(), source })
                }
            }
            let (text, origin) = (self.text, self.origin);
            with_space(self.boundaries, Space { text, origin, contact, bond })
        }
    }
    let boundaries = &scene.boundaries;
    with_laws(&scene.contact_law(), scene.bond_law, Check { text, origin, boundaries })
}
