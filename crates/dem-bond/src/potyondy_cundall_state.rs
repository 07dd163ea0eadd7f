//! What a Potyondy–Cundall bond remembers between steps ([`crate::potyondy_cundall`]): the bond vector and
//! axis of the last evaluation and the loads integrated in time (shear force, twisting and bending moments).
//! Its own file, so that the one-bond law and its SIMD-lane kernel ([`crate::potyondy_cundall_lanes`]) both
//! use it without importing each other.

use dem_core::Vec3;
use serde::{Deserialize, Serialize};

/// What a Potyondy–Cundall bond remembers between steps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PotyondyCundallState {
    /// Bond vector `d_0 = x_j - x_i` of the last evaluation, m.
    pub displacement: Vec3,
    /// Its unit axis `n_0 = d_0 / |d_0|` (kept so the next step need not normalise `d_0` again).
    pub axis: Vec3,
    /// Stored shear force `F_t` on `i`, perpendicular to `axis`, N.
    pub shear_force: Vec3,
    /// Stored twisting moment `M_n` on `i` about `axis`, N m.
    pub twist_moment: f64,
    /// Stored bending moment `M_t` on `i`, perpendicular to `axis`, N m.
    pub bending_moment: Vec3,
    /// The bond has broken.
    pub broken: bool,
}
