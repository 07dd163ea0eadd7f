//! Carrying a stored tangential vector (spring displacement or force) into the current contact frame.
//!
//! Between steps the normal turns from `n_prev` to `n` (tumbling) and the pair spins about `n` at the mean
//! rate `(w_i + w_j)/2 . n`. To first order in `dt` the stored vector `F` turns with the frame:
//! `F -= F x (n_prev x n)`, then `F -= F x (dt (w_i + w_j)/2 . n) n`; what is left along `n` is removed and
//! the magnitude restored, so the rotation neither creates nor destroys spring energy.

use crate::geometry::ContactGeometry;
use dem_core::Vec3;

/// `stored` (tangent to the previous normal `previous_normal`, zero on a new contact) turned into the
/// current tangent plane, its magnitude kept.
pub(crate) fn follow_contact_frame(stored: Vec3, previous_normal: Vec3, geometry: &ContactGeometry) -> Vec3 {
    let magnitude = stored.norm();
    if magnitude == 0.0 {
        return Vec3::zeros();
    }
    let normal = geometry.normal;
    let tumbling = previous_normal.cross(&normal);
    let mut turned = stored - stored.cross(&tumbling);
    let spin = normal * (geometry.time_step * geometry.mean_angular_velocity.dot(&normal));
    turned -= turned.cross(&spin);
    turned -= normal * turned.dot(&normal);
    let turned_magnitude = turned.norm();
    if turned_magnitude > 0.0 { turned * (magnitude / turned_magnitude) } else { Vec3::zeros() }
}
