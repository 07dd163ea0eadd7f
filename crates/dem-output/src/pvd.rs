//! ParaView collections (`.pvd`): the snapshots of a run with their times, so that ParaView opens them as
//! one time series on the simulation's clock.

use std::fmt::Write as _;

/// The snapshots of a series: `(time, file name)` in the order written.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Collection {
    /// `(time in s, file name relative to the collection)`.
    pub entries: Vec<(f64, String)>,
}

impl Collection {
    /// The collection's XML.
    pub fn to_xml(&self) -> String {
        let mut xml = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  \
             <Collection>\n",
        );
        for (time, file) in &self.entries {
            let _ = writeln!(xml, "    <DataSet timestep=\"{time:e}\" group=\"\" part=\"0\" file=\"{file}\"/>");
        }
        xml + "  </Collection>\n</VTKFile>\n"
    }

    /// The entries of a collection written by [`Collection::to_xml`] (a line it does not recognise is
    /// skipped: the collection is rebuilt from what can be read).
    pub fn parse(xml: &str) -> Self {
        let attribute = |line: &str, name: &str| -> Option<String> {
            let start = line.find(&format!(" {name}=\""))? + name.len() + 3;
            let end = start + line[start..].find('"')?;
            Some(line[start..end].to_string())
        };
        let entries = xml
            .lines()
            .filter(|l| l.trim_start().starts_with("<DataSet "))
            .filter_map(|l| Some((attribute(l, "timestep")?.parse().ok()?, attribute(l, "file")?)))
            .collect();
        Self { entries }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_collection_reads_back_its_times_and_files_exactly() {
        let collection =
            Collection { entries: vec![(0.0, "shear_00000.vtp".into()), (1.0e-3 / 3.0, "shear_00001.vtp".into())] };
        let xml = collection.to_xml();
        assert!(xml.contains("<DataSet timestep=\"0e0\" group=\"\" part=\"0\" file=\"shear_00000.vtp\"/>"), "{xml}");
        assert_eq!(Collection::parse(&xml), collection);
    }
}
