//! A total bond law from stored reference orientations, in the spirit of LAMMPS's `bpm/rotational` and
//! Yade's 6-D bond geometry: the deformation is a function of the current configuration alone.
//!
//! When the bond is made, the orientations `q_i^0`, `q_j^0` and the axis `n^0` are stored, the axis in each
//! sphere's body frame, `a_i = (q_i^0)^-1 n^0`, `a_j = (q_j^0)^-1 n^0`. Later, with `R_i = q_i (q_i^0)^-1`
//! the rotation of `i` since then (likewise `R_j`), `n = d/|d|`, and the attached axes `n_i = q_i a_i`,
//! `n_j = q_j a_j`:
//!
//! - stretch `delta_n = |d| - l_b`;
//! - shear `delta_t = P_n [d - |d|/2 (n_i + n_j)] = -|d|/2 P_n (n_i + n_j)`, `P_n = 1 - n n^T`: the offset of
//!   the bond centre seen from `j` relative to `i`, whose rate is `v_t` of the incremental law;
//! - relative rotation `theta = (log(R_j R_i^-1) - log(R_i R_j^-1)) / 2` (the two logarithms are
//!   opposite; taking half their difference makes the swap `(i, j) -> (j, i)` negate `theta` bit for bit),
//!   split into twist `theta_n = theta . n` and bending `theta_t = P_n theta`.
//!
//! Loads on `i`: `F_n = K_n delta_n`, `F_t = K_t delta_t`, `M_n = K_tor theta_n`, `M_t = K_ben theta_t`; the
//! dampers of Eqs. 9–12 and the application at the bond centre are those of the incremental law
//! ([`crate::PotyondyCundall`]), and so is the stored energy (Eq. 16). For small deformations the two laws
//! agree to first order; they differ in how finite rotations compose.

use crate::bond_centre::{BondCentre, ElasticLoads};
use crate::{BondKinematics, BondLaw, BondProperties, BondResponse};
use dem_core::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// The total law from reference orientations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TotalRotation;

/// What a total-rotation bond remembers: its reference configuration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TotalRotationState {
    /// Orientation `q_i^0` of sphere `i` when the bond was made.
    pub reference_orientation_i: Quat,
    /// Orientation `q_j^0` of sphere `j` when the bond was made.
    pub reference_orientation_j: Quat,
    /// Axis at creation in `i`'s body frame, `a_i = (q_i^0)^-1 n^0`.
    pub reference_axis_i: Vec3,
    /// Axis at creation in `j`'s body frame, `a_j = (q_j^0)^-1 n^0`.
    pub reference_axis_j: Vec3,
    /// The bond has broken.
    pub broken: bool,
}

/// Rotation vector `theta e` of a unit quaternion, `2 atan2(|v|, w) v/|v|` with `w >= 0`: accurate for
/// small angles, where `2 acos(w)` loses half the digits.
fn rotation_vector(q: &Quat) -> Vec3 {
    let (w, v) = if q.w >= 0.0 { (q.w, q.imag()) } else { (-q.w, -q.imag()) };
    let sin_half = v.norm();
    if sin_half == 0.0 { Vec3::zeros() } else { v * (2.0 * sin_half.atan2(w) / sin_half) }
}

impl BondLaw for TotalRotation {
    type State = TotalRotationState;

    fn new_state(&self, _properties: &BondProperties, kinematics: &BondKinematics) -> Self::State {
        let axis = kinematics.displacement.normalize();
        TotalRotationState {
            reference_orientation_i: kinematics.orientation_i,
            reference_orientation_j: kinematics.orientation_j,
            reference_axis_i: kinematics.orientation_i.inverse() * axis,
            reference_axis_j: kinematics.orientation_j.inverse() * axis,
            broken: false,
        }
    }

    fn evaluate(
        &self,
        properties: &BondProperties,
        kinematics: &BondKinematics,
        state: &mut Self::State,
    ) -> BondResponse {
        if state.broken {
            return BondResponse::BROKEN;
        }
        let centre = BondCentre::new(kinematics);
        let n = centre.axis;

        let attached_axes =
            kinematics.orientation_i * state.reference_axis_i + kinematics.orientation_j * state.reference_axis_j;
        let shear = (attached_axes - n * attached_axes.dot(&n)) * (-0.5 * centre.length);

        let rotation_i = kinematics.orientation_i * state.reference_orientation_i.inverse();
        let rotation_j = kinematics.orientation_j * state.reference_orientation_j.inverse();
        let theta = (rotation_vector(&(rotation_j * rotation_i.inverse()))
            - rotation_vector(&(rotation_i * rotation_j.inverse())))
            * 0.5;
        let twist = theta.dot(&n);
        let bending = theta - n * twist;

        let loads = ElasticLoads {
            normal_force: properties.normal_stiffness * (centre.length - properties.rest_length),
            shear_force: shear * properties.shear_stiffness,
            twist_moment: properties.twist_stiffness * twist,
            bending_moment: bending * properties.bending_stiffness,
        };
        if loads.failure(properties).is_some() {
            state.broken = true;
            return BondResponse::BROKEN;
        }
        loads.response(properties, &centre)
    }
}
