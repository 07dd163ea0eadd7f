//! VTK snapshots of a run, every `every`-th sample, written atomically as `NAME_00000.vtk`, … (a time
//! series ParaView opens as one). A failed write is kept and reported when the run ends.

use crate::output::write_atomically;
use dem_integrate::World;
use std::path::PathBuf;

/// Writes every `every`-th observed state (0: none).
pub struct Snapshots {
    folder: PathBuf,
    name: &'static str,
    every: usize,
    seen: usize,
    error: Option<anyhow::Error>,
}

impl Snapshots {
    /// Snapshots named `name_NNNNN.vtk` in `folder`.
    pub fn new(folder: PathBuf, name: &'static str, every: usize) -> Self {
        Self { folder, name, every, seen: 0, error: None }
    }

    /// Continues a resumed run that had already observed `seen` states (the numbering goes on).
    pub fn after(mut self, seen: usize) -> Self {
        self.seen = seen;
        self
    }

    /// Called at every sample of the run.
    pub fn observe<S>(&mut self, world: &World<S>, bonds: &[(u32, u32)]) {
        self.observe_spheres(&world.spheres, bonds, world.time);
    }

    /// Called at every sample of the run, with the spheres, the bond pairs and the time.
    pub fn observe_spheres(&mut self, spheres: &dem_core::Spheres, bonds: &[(u32, u32)], time: f64) {
        if self.every > 0 && self.seen.is_multiple_of(self.every) && self.error.is_none() {
            let path = self.folder.join(format!("{}_{:05}.vtk", self.name, self.seen / self.every));
            let written = write_atomically(&path, |out| crate::vtk::write_snapshot(out, spheres, bonds, time));
            self.error = written.err();
        }
        self.seen += 1;
    }

    /// The first write error, if any.
    pub fn finish(self) -> anyhow::Result<()> {
        self.error.map_or(Ok(()), Err)
    }
}
