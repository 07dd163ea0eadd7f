//! Bond mechanics: the forces and moments between neighbouring spheres of a flexible rod.
//!
//! A bond is an elastic cylinder of radius `r_b = r_s` and rest length `l_b` (the initial centre distance,
//! `2 r_s` for touching spheres) joining two sphere centres (Guo et al. 2013, Eqs. 1–4), with dampers
//! (Eqs. 9–12) and stored energy (Eq. 16). Two laws implement [`BondLaw`]:
//!
//! - [`PotyondyCundall`], the paper's incremental law, whose stored loads rotate with the bond;
//! - [`TotalRotation`], a total law from reference orientations, to compare against on the same scene.
//!
//! Both are exactly symmetric under `(i, j) -> (j, i)` and build no stress under rigid motion. Breakage
//! ([`BondStrength`]) is off by default; [`critical_time_step`] gives the explicit stability limit.
//! [`verlet_chain`] is a small integrator over one chain of spheres, used by the tests and benches.
//!
//! A law of one's own implements [`BondLaw`] with the public toolkit of [`bond_centre`]: [`BondCentre`]
//! (kinematics at the bond centre), [`ElasticLoads`] (breakage and the application of the loads) and
//! [`DamperLoads`] (see `examples/custom_bond_law.rs`, which runs one in a `dem_integrate::Simulation`).

pub mod bond_block;
pub mod bond_centre;
pub mod bond_law;
pub mod breakage;
pub mod potyondy_cundall;
pub mod potyondy_cundall_lanes;
pub mod potyondy_cundall_state;
pub mod properties;
pub mod time_step;
pub mod total_rotation;
pub mod verlet_chain;

pub use bond_block::{BOND_BLOCK, BlockVec3, KinematicsBlock, ResponseBlock};
pub use bond_centre::{BondCentre, DamperLoads, ElasticLoads};
pub use bond_law::{BondKinematics, BondLaw, BondResponse};
pub use breakage::{BondFailure, BondStrength};
pub use potyondy_cundall::{PotyondyCundall, PotyondyCundallState};
pub use properties::BondProperties;
pub use time_step::{BondMode, critical_time_step, mode_limits};
pub use total_rotation::{TotalRotation, TotalRotationState};
