//! The energy ledger (paper Eqs. 13–16): global and local kinetic energy of each rod, bond potential,
//! contact elastic energy, and the work dissipated so far by contact and bond dampers.
//!
//! `E_kin^glo = 1/2 m_p v_O^2` (Eq. 14), `E_kin^loc = sum 1/2 m_s |v_s - v_O|^2 + sum 1/2 J_s |w_s|^2`
//! (Eq. 15). The bond dampers' work is booked in every kick, as the kinetic energy their force changes
//! there; the contacts' dissipative forces' work over the kicks likewise (once per step), what their springs
//! lose at each evaluation. In a closed system `E_kin + E_pot + E_contact + W_dissipated` is conserved up to
//! the integrator's second-order error.

use dem_core::{Body, ExactSum, Spheres};
use serde::{Deserialize, Serialize};

/// The kinetic energy of one rod split as in Eqs. 13–15.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RodEnergy {
    /// `1/2 m_p v_O^2`, J.
    pub global_kinetic: f64,
    /// `sum 1/2 m_s |v_s - v_O|^2 + sum 1/2 J_s |w_s|^2`, J.
    pub local_kinetic: f64,
}

/// Eqs. 14–15 for one body in `space`. Sphere velocities are taken in the y-image of the body's first
/// sphere ([`crate::world::velocity_in_body_image`]), so a rod straddling the sliding boundary of a
/// sheared box does not count the image velocity jump `U` as local motion.
pub fn rod_energy(spheres: &Spheres, body: &Body, space: &impl dem_geometry::Space) -> RodEnergy {
    let centre_velocity = crate::world::body_velocity(space, spheres, body);
    let mut local_kinetic = 0.0;
    for s in body.spheres() {
        let velocity = crate::world::velocity_in_body_image(space, spheres, body, s);
        local_kinetic += 0.5 * spheres.mass[s] * (velocity - centre_velocity).norm_squared()
            + 0.5 * spheres.inertia[s] * spheres.angular_velocity[s].norm_squared();
    }
    RodEnergy { global_kinetic: 0.5 * body.mass(spheres) * centre_velocity.norm_squared(), local_kinetic }
}

/// Where the energy of the whole scene is, J.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Sum of the rods' global kinetic energies (Eq. 14).
    pub global_kinetic: f64,
    /// Sum of the rods' local kinetic energies (Eq. 15).
    pub local_kinetic: f64,
    /// Bond potential energy (Eq. 16).
    pub bond_potential: f64,
    /// Elastic energy stored in contacts (with walls too).
    pub contact_elastic: f64,
    /// Work dissipated by contact dampers and sliding so far (in wall contacts too).
    pub dissipated_contact: f64,
    /// Work dissipated by bond dampers so far.
    pub dissipated_bond: f64,
}

impl EnergyLedger {
    /// The six terms, in the order of the fields.
    pub fn terms(&self) -> [f64; 6] {
        [
            self.global_kinetic,
            self.local_kinetic,
            self.bond_potential,
            self.contact_elastic,
            self.dissipated_contact,
            self.dissipated_bond,
        ]
    }

    /// Kinetic energy, `E_kin = E_kin^glo + E_kin^loc` (Eq. 13).
    pub fn kinetic(&self) -> f64 {
        self.global_kinetic + self.local_kinetic
    }

    /// Mechanical energy: kinetic + bond potential + contact elastic.
    pub fn mechanical(&self) -> f64 {
        self.kinetic() + self.bond_potential + self.contact_elastic
    }

    /// Mechanical energy plus all that was dissipated: constant in a closed system.
    pub fn total(&self) -> f64 {
        self.mechanical() + self.dissipated_contact + self.dissipated_bond
    }
}

/// The running sums of the energy ledger and the energies of the last evaluation, J, as exact sums (the
/// order of their terms, and how they were split between threads or ranks, changes no bit).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LedgerSums {
    /// Bond potential energy of the last evaluation.
    pub bond_potential: ExactSum,
    /// Contact elastic energy of the last evaluation.
    pub contact_elastic: ExactSum,
    /// Work dissipated by contact dampers and sliding so far.
    pub dissipated_contact: ExactSum,
    /// Work dissipated by bond dampers so far.
    pub dissipated_bond: ExactSum,
}

impl LedgerSums {
    /// Adds another part's sums (a part of a decomposed domain books its own spheres).
    pub fn merge(&mut self, other: &LedgerSums) {
        self.bond_potential.merge(&other.bond_potential);
        self.contact_elastic.merge(&other.contact_elastic);
        self.dissipated_contact.merge(&other.dissipated_contact);
        self.dissipated_bond.merge(&other.dissipated_bond);
    }

    /// The ledger with these sums rounded and the kinetic energies given.
    pub fn rounded(&self, global_kinetic: f64, local_kinetic: f64) -> EnergyLedger {
        EnergyLedger {
            global_kinetic,
            local_kinetic,
            bond_potential: self.bond_potential.value(),
            contact_elastic: self.contact_elastic.value(),
            dissipated_contact: self.dissipated_contact.value(),
            dissipated_bond: self.dissipated_bond.value(),
        }
    }
}

/// The ledger's sums with the kinetic energies of the same bodies, as exact sums: what one part of a
/// decomposed domain holds of the whole's [`EnergyLedger`]; the parts' merged give the whole's bits.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergySums {
    /// The ledger's running sums.
    pub ledger: LedgerSums,
    /// `sum E_kin^glo` of the bodies (Eq. 14).
    pub global_kinetic: ExactSum,
    /// `sum E_kin^loc` of the bodies (Eq. 15).
    pub local_kinetic: ExactSum,
}

impl EnergySums {
    /// Adds another part's sums.
    pub fn merge(&mut self, other: &EnergySums) {
        self.ledger.merge(&other.ledger);
        self.global_kinetic.merge(&other.global_kinetic);
        self.local_kinetic.merge(&other.local_kinetic);
    }

    /// The ledger, each sum rounded once.
    pub fn rounded(&self) -> EnergyLedger {
        self.ledger.rounded(self.global_kinetic.value(), self.local_kinetic.value())
    }
}
