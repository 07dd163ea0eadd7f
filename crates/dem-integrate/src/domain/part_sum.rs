//! What a decomposed domain's parts sum and merge: each part's share of a sample (exact sums over what it
//! owns, and counts), which merged over the parts in any order give the whole's bits.

use serde::Serialize;
use serde::de::DeserializeOwned;

/// A sum over what a simulation owns (its spheres, bodies and the pairs booked with them) that merges, part
/// by part, into the whole's to the bit: exact sums ([`dem_core::ExactSum`]) and counts.
pub trait PartSum: Serialize + DeserializeOwned {
    /// Adds another part's sum.
    fn merge(&mut self, other: &Self);
}
