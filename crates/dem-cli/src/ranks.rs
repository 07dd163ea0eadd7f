//! `mpirun -np N dem run SCENE.ron`: the ranks of an MPI launcher. With the `mpi` feature, MPI is
//! initialised when a launcher started more than one rank, and the scene's loop decomposes over them
//! (rank 0 writes every output; the others compute only). Without it, a launch on several ranks is
//! refused, not run as N copies into one folder.

use anyhow::{Result, bail};

/// The number of ranks an MPI launcher (Open MPI's `mpirun`, a PMI launcher such as MPICH's, or SLURM's
/// `srun`, whose PMIx plugin names the rank but not the count: its step's task count) says this process is
/// one of.
pub fn launcher_ranks() -> Option<usize> {
    ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_STEP_NUM_TASKS"]
        .iter()
        .find_map(|name| std::env::var(name).ok().and_then(|v| v.trim().parse().ok()))
}

/// This process's place among the ranks: its rank and how many there are.
pub struct Ranks {
    #[cfg(feature = "mpi")]
    transport: Option<std::rc::Rc<dem_mpi::MpiTransport>>,
}

impl Ranks {
    /// Starts MPI when launched on more than one rank (with the `mpi` feature), and installs its transport
    /// for the scene loops of this thread; refuses a launch on several ranks without the feature.
    pub fn start() -> Result<Ranks> {
        let launched = launcher_ranks().unwrap_or(1);
        #[cfg(feature = "mpi")]
        {
            if launched > 1 {
                let Some(transport) = dem_mpi::MpiTransport::initialize() else {
                    bail!("MPI could not be initialised");
                };
                let parts = dem_integrate::domain::Transport::parts(&transport);
                if parts != launched {
                    bail!(
                        "the launcher started {launched} tasks, but MPI sees {parts}: they would be separate runs \
                         writing into one folder. Under SLURM, start them with `srun --mpi=pmix` (an MPI plugin that \
                         suits Open MPI) or `mpirun` inside the allocation"
                    );
                }
                let transport = std::rc::Rc::new(transport);
                dem_integrate::domain::install(transport.clone());
                return Ok(Ranks { transport: Some(transport) });
            }
            Ok(Ranks { transport: None })
        }
        #[cfg(not(feature = "mpi"))]
        {
            if launched > 1 {
                bail!(
                    "this `dem` was built without MPI, and the launcher started {launched} ranks: they would be {launched} \
                     copies of one run writing into one folder. Build it with `cargo build --release -p dem-cli \
                     --features mpi` (needs libopenmpi-dev, openmpi-bin and libclang-dev), or run it without mpirun"
                );
            }
            Ok(Ranks {})
        }
    }

    /// This rank (0 alone).
    pub fn rank(&self) -> usize {
        #[cfg(feature = "mpi")]
        if let Some(t) = &self.transport {
            return dem_integrate::domain::Transport::rank(&**t);
        }
        0
    }

    /// How many ranks run the scene.
    pub fn count(&self) -> usize {
        #[cfg(feature = "mpi")]
        if let Some(t) = &self.transport {
            return dem_integrate::domain::Transport::parts(&**t);
        }
        1
    }

    /// Ends the whole job after this rank's error was printed (so no rank waits for this one forever).
    pub fn abort_others(&self, code: i32) {
        #[cfg(feature = "mpi")]
        if let Some(t) = &self.transport
            && self.count() > 1
        {
            t.abort(code);
        }
        let _ = code;
    }
}
