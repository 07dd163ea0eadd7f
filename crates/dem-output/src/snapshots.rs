//! Snapshots of a run, every `every`-th sample, written atomically: `NAME_00000.vtp`, … with the collection
//! `NAME.pvd` that lists each with its time (rewritten after every snapshot, so a killed run's series still
//! opens), or with `--snapshot-format vtk` the legacy ASCII `NAME_00000.vtk`, …. A failed write is kept and
//! reported when the run ends.

use crate::error::OutputError;
use crate::output::write_atomically;
use crate::pvd::Collection;
use dem_integrate::{Fields, Sample, World};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The file format of snapshots.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SnapshotFormat {
    /// VTK XML PolyData with raw appended binary arrays, and a `.pvd` collection with the times.
    #[default]
    Vtp,
    /// Legacy VTK, ASCII (the format before `.vtp`).
    Vtk,
}

impl SnapshotFormat {
    /// Whether this is the default, [`SnapshotFormat::Vtp`].
    pub fn is_default(&self) -> bool {
        *self == SnapshotFormat::Vtp
    }

    /// The file extension of a snapshot.
    pub fn extension(self) -> &'static str {
        match self {
            SnapshotFormat::Vtp => "vtp",
            SnapshotFormat::Vtk => "vtk",
        }
    }
}

impl std::fmt::Display for SnapshotFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.extension())
    }
}

impl std::str::FromStr for SnapshotFormat {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        match text {
            "vtp" => Ok(SnapshotFormat::Vtp),
            "vtk" => Ok(SnapshotFormat::Vtk),
            _ => Err(format!(
                "`{text}` is not a snapshot format: `vtp` (VTK XML, binary, with a .pvd) or `vtk` (legacy ASCII)"
            )),
        }
    }
}

/// Writes every `every`-th observed state (0: none).
pub struct Snapshots {
    folder: PathBuf,
    name: &'static str,
    every: usize,
    format: SnapshotFormat,
    seen: usize,
    collection: Option<Collection>,
    error: Option<OutputError>,
}

impl Snapshots {
    /// Snapshots named `name_NNNNN.vtp` (and the collection `name.pvd`) in `folder`.
    pub fn new(folder: PathBuf, name: &'static str, every: usize) -> Self {
        Self { folder, name, every, format: SnapshotFormat::Vtp, seen: 0, collection: None, error: None }
    }

    /// In `format` instead.
    pub fn format(mut self, format: SnapshotFormat) -> Self {
        self.format = format;
        self
    }

    /// Continues a resumed run that had already observed `seen` states (the numbering goes on, and the
    /// collection keeps the snapshots written before).
    pub fn after(mut self, seen: usize) -> Self {
        self.seen = seen;
        self
    }

    /// Called at every sample of the run, with what else the run shows of its state: the bonds, and the
    /// fields of a `.vtp` snapshot (computed only when one is written).
    pub fn observe<S>(&mut self, world: &World<S>, sample: &dyn Sample) {
        self.observe_sample(&world.spheres, sample, world.time);
    }

    /// [`Snapshots::observe`] with the spheres and the time.
    pub fn observe_sample(&mut self, spheres: &dem_core::Spheres, sample: &dyn Sample, time: f64) {
        if self.due() {
            let fields = (self.format == SnapshotFormat::Vtp).then(|| sample.fields());
            self.write(spheres, &sample.bond_pairs(), fields.as_ref(), time);
        }
        self.seen += 1;
    }

    /// Called at every sample of the run, with the spheres, the bond pairs and the time (no fields).
    pub fn observe_spheres(&mut self, spheres: &dem_core::Spheres, bonds: &[(u32, u32)], time: f64) {
        if self.due() {
            self.write(spheres, bonds, None, time);
        }
        self.seen += 1;
    }

    /// Called at a sample whose state the run did not read (none was due: [`Snapshots::due`]).
    pub fn pass(&mut self) {
        debug_assert!(!self.due(), "a snapshot was due");
        self.seen += 1;
    }

    /// Whether the state seen next is written.
    pub fn due(&self) -> bool {
        self.every > 0 && self.seen.is_multiple_of(self.every) && self.error.is_none()
    }

    fn write(&mut self, spheres: &dem_core::Spheres, bonds: &[(u32, u32)], fields: Option<&Fields>, time: f64) {
        let index = self.seen / self.every;
        let file = format!("{}_{index:05}.{}", self.name, self.format.extension());
        let path = self.folder.join(&file);
        let written = match self.format {
            SnapshotFormat::Vtk => write_atomically(&path, |out| crate::vtk::write_snapshot(out, spheres, bonds, time)),
            SnapshotFormat::Vtp => {
                write_atomically(&path, |out| crate::vtp::write_snapshot(out, spheres, bonds, fields, time))
                    .and_then(|()| self.list(index, time, file))
            }
        };
        self.error = written.err();
    }

    /// Adds snapshot `index` to the collection and rewrites it (a resumed run first reads the snapshots
    /// written before it from the collection on disk).
    fn list(&mut self, index: usize, time: f64, file: String) -> Result<(), OutputError> {
        let path = self.folder.join(format!("{}.pvd", self.name));
        let collection = self.collection.get_or_insert_with(|| {
            let mut earlier = std::fs::read_to_string(&path).map(|xml| Collection::parse(&xml)).unwrap_or_default();
            earlier.entries.truncate(index);
            earlier
        });
        collection.entries.push((time, file));
        let xml = collection.to_xml();
        write_atomically(&path, |out| out.write_all(xml.as_bytes()))
    }

    /// The first write error, if any.
    pub fn finish(self) -> Result<(), OutputError> {
        self.error.map_or(Ok(()), Err)
    }
}
