//! The time-step limits that walls set, from each wall's own contact law (docs/physics.md §4).
//!
//! A sphere on a wall is one oscillator, not a pair: the wall has infinite mass, so the contact's
//! effective mass is the sphere's body mass `m` (not `m/2`) and its radius the equivalent radius `R_e`
//! (`r` on a flat wall, not `r/2`). For the same material a flat wall is softer than a sphere
//! (`omega^2` lower by `2^0.4` for Hertz), but a wall of a stiffer material or law is not, so every wall
//! gets its own limit:
//!
//! The limits are those of [`crate::law_limits`] (peak overlap, stiffnesses and dashpots and the contact
//! time, all from the wall's law) with `R* = R_e` (the largest equivalent radius the wall's shape allows),
//! `m* = m` and the mobility of the most mobile point a wall can hit on the sphere's side alone
//! ([`crate::timestep::contact_mobility`], `w_n = 1/m` normally and `w_t = 3.5/m` tangentially for a free
//! sphere). The lightest body and the smallest sphere stand for the scene, as in the sphere–sphere limit.

use crate::law_limits::{ContactLimits, contact_limits};
use crate::timestep::{LimitSource, STEPS_PER_CONTACT, TimeStepAdvice, most_mobile};
use crate::walls::WallSet;
use crate::world::World;
use dem_contact::ContactLaw;
use dem_geometry::Space;

impl<L: ContactLaw> WallSet<L> {
    /// The limits each wall sets for the spheres of `world` hitting it at up to `impact_speed`, in the
    /// order of [`WallSet::walls`] (the index in [`LimitSource::Wall`] is the wall's index in this set).
    pub fn time_step_limits<S: Space>(&self, world: &World<S>, impact_speed: f64) -> Vec<ContactLimits> {
        let s = &world.spheres;
        if s.is_empty() {
            return Vec::new();
        }
        let (mobility, mass) = most_mobile(s, &world.bodies, &|a, b| world.space.displacement(a, b));
        let radius = s.radius.iter().copied().fold(f64::INFINITY, f64::min);
        let speed = impact_speed;
        self.walls()
            .iter()
            .zip(self.laws())
            .enumerate()
            .map(|(wall, (shape, law))| {
                let sources =
                    (LimitSource::Wall { wall, impact_speed }, LimitSource::WallTangential { wall, impact_speed });
                contact_limits(law, shape.shape.largest_effective_radius(radius), mass, mobility, speed, sources)
            })
            .collect()
    }
}

impl TimeStepAdvice {
    /// This advice with more contacts' limits (the walls', say): the smallest stable limit, the shortest
    /// contact, and the recommendation recomputed from them (half the limit, at most
    /// `t_c / STEPS_PER_CONTACT`).
    pub fn including(self, contacts: &[ContactLimits]) -> Self {
        let mut stable = self.stable;
        let mut contact_time = self.contact_time;
        for limits in contacts {
            for limit in std::iter::once(limits.normal).chain(limits.tangential) {
                if limit.limit < stable.limit {
                    stable = limit;
                }
            }
            contact_time = Some(contact_time.map_or(limits.contact_time, |t| t.min(limits.contact_time)));
        }
        let recommended = (0.5 * stable.limit).min(contact_time.map_or(f64::INFINITY, |t| t / STEPS_PER_CONTACT));
        Self { stable, contact_time, recommended }
    }
}
