//! The Lees–Edwards shear cell's physics and its analysis: the driver that slides the images of a sheared
//! box ([`LeesEdwards`]), the stress tensor of a cell (per rod and per sphere, [`stress`]), the running
//! averages of a sheared run ([`shear_averages`]), estimates with errors that hold for correlated samples ([`blocking`],
//! [`statistics`]),
//! and the kinetic theory of smooth inelastic spheres in simple shear ([`kinetic_theory`], Lun et al. 1984).
//!
//! Nothing here knows a scene file: the studies built on it (the shear-flow study, the two-rod collision)
//! live in `dem-scene`.

pub mod blocking;
pub mod ensemble;
pub mod kinetic_theory;
pub mod lees_edwards;
pub mod shear_averages;
pub mod stationarity;
pub mod statistics;
pub mod stress;

pub use ensemble::Ensemble;
pub use kinetic_theory::{SimpleShearTheory, lun_simple_shear};
pub use lees_edwards::LeesEdwards;
pub use shear_averages::{ShearAverages, ShearSample, Steadiness, WorkBalance};
pub use stationarity::Halves;
pub use statistics::Estimate;
pub use stress::{
    ShearFrame, SphereVirial, StressSums, StressTensor, TensorSum, VirialSums, rod_stress, rod_stress_sums,
    sphere_virial, sphere_virial_sums,
};
