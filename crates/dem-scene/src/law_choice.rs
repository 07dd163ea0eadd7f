//! The contact law a scene file composes, after LAMMPS's granular sub-models: a normal law, a damping law
//! and a tangential law (docs/physics.md §2–3):
//!
//! ```text
//! contact_law: (normal: Hertz | Hooke(stiffness),
//!               damping: Viscous(beta) | Restitution(e) | None,
//!               tangential: None | Mindlin(friction) | ThorntonYin(friction)),
//! ```
//!
//! The material (`contact:`) keeps the elastic constants (`E`, `nu`: Hertz's `E*` and the tangential
//! laws' `G*`); the law section's parameters replace its `damping_ratio` and `friction`. Without a
//! `contact_law`, a scene keeps its short form: Hertz, `Viscous(contact.damping_ratio)`, and
//! `Mindlin(contact.friction)` when the friction is not zero, `None` (no tangential history) when it is.
//! The CLI turns the choice into one monomorphised run (`dem-cli/src/laws.rs`).

use crate::scene_error::SceneError;
use dem_contact::{RestitutionDamping, RestitutionSpring};
use dem_core::ContactMaterial;
use serde::{Deserialize, Serialize};

/// The normal elastic law.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum NormalChoice {
    /// Hertz, `F = 4/3 E* sqrt(R*) delta^(3/2)`, from the material.
    #[default]
    Hertz,
    /// A linear spring, `F = k delta`, of this stiffness `k`, N/m.
    Hooke(f64),
}

/// The normal and tangential dashpots.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum DampingChoice {
    /// The paper's viscous damping of this ratio `beta` (Eqs. 7–8).
    Viscous(f64),
    /// Viscous damping whose ratio gives this restitution `e` in a head-on impact of the normal law.
    Restitution(f64),
    /// No damping.
    None,
}

/// The tangential law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TangentialChoice {
    /// Frictionless: no tangential force and no history kept.
    None,
    /// Mindlin's no-slip spring with a Coulomb cap of this friction coefficient.
    Mindlin(f64),
    /// Thornton–Yin (Mindlin–Deresiewicz) with this friction coefficient.
    ThorntonYin(f64),
}

/// A contact law composed of its three sub-models.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactLawChoice {
    /// The normal law.
    #[serde(default)]
    pub normal: NormalChoice,
    /// The damping law.
    pub damping: DampingChoice,
    /// The tangential law.
    pub tangential: TangentialChoice,
}

impl ContactLawChoice {
    /// The law a scene without a `contact_law` section runs: Hertz, the material's viscous damping, Mindlin
    /// with its friction (none when it is zero).
    pub fn from_material(material: &ContactMaterial) -> Self {
        let tangential = if material.friction == 0.0 {
            TangentialChoice::None
        } else {
            TangentialChoice::Mindlin(material.friction)
        };
        Self { normal: NormalChoice::Hertz, damping: DampingChoice::Viscous(material.damping_ratio), tangential }
    }

    /// Checks every parameter (fields under the scene's `contact_law`).
    pub fn validate(&self) -> Result<(), SceneError> {
        let field = |name: &'static str| -> &'static str {
            match name {
                "normal" => "contact_law.normal",
                "damping" => "contact_law.damping",
                _ => "contact_law.tangential",
            }
        };
        let invalid =
            |name, value, allowed: &str| SceneError::Invalid { field: field(name), value, allowed: allowed.into() };
        if let NormalChoice::Hooke(k) = self.normal
            && !(k.is_finite() && k > 0.0)
        {
            return Err(invalid("normal", k, "a stiffness, a finite number > 0 (N/m)"));
        }
        match self.damping {
            DampingChoice::Viscous(beta) if !(beta.is_finite() && beta >= 0.0) => {
                return Err(invalid("damping", beta, "a damping ratio, a finite number >= 0"));
            }
            DampingChoice::Restitution(e) if !(e.is_finite() && e > 0.0 && e <= 1.0) => {
                return Err(invalid("damping", e, "a coefficient of restitution in (0, 1]"));
            }
            _ => {}
        }
        match self.tangential {
            TangentialChoice::Mindlin(mu) | TangentialChoice::ThorntonYin(mu) if !(mu.is_finite() && mu >= 0.0) => {
                Err(invalid("tangential", mu, "a friction coefficient, a finite number >= 0"))
            }
            _ => Ok(()),
        }
    }

    /// The damping ratio the choice gives (`Restitution(e)` mapped for its normal law's spring).
    pub fn damping_ratio(&self) -> f64 {
        match self.damping {
            DampingChoice::Viscous(beta) => beta,
            DampingChoice::None => 0.0,
            DampingChoice::Restitution(e) => {
                let spring = match self.normal {
                    NormalChoice::Hertz => RestitutionSpring::Hertzian,
                    NormalChoice::Hooke(_) => RestitutionSpring::Linear,
                };
                RestitutionDamping { restitution: e, spring }.damping_ratio()
            }
        }
    }

    /// The friction coefficient (0 without a tangential law).
    pub fn friction(&self) -> f64 {
        match self.tangential {
            TangentialChoice::None => 0.0,
            TangentialChoice::Mindlin(mu) | TangentialChoice::ThorntonYin(mu) => mu,
        }
    }

    /// `material` with the choice's damping ratio and friction: the material the laws are made from.
    pub fn apply_to(&self, material: &ContactMaterial) -> ContactMaterial {
        ContactMaterial { damping_ratio: self.damping_ratio(), friction: self.friction(), ..*material }
    }

    /// Whether this is the paper's Hertz law, whose time step the material formula gives exactly.
    pub fn is_hertz(&self) -> bool {
        self.normal == NormalChoice::Hertz
    }
}

impl std::fmt::Display for ContactLawChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.normal {
            NormalChoice::Hertz => write!(f, "Hertz")?,
            NormalChoice::Hooke(k) => write!(f, "Hooke (k = {k:e} N/m)")?,
        }
        match self.damping {
            DampingChoice::Viscous(beta) => write!(f, ", viscous damping beta = {beta}")?,
            DampingChoice::Restitution(e) => {
                write!(f, ", damping for restitution {e} (beta = {:.6})", self.damping_ratio())?
            }
            DampingChoice::None => write!(f, ", undamped")?,
        }
        match self.tangential {
            TangentialChoice::None => write!(f, ", frictionless (no tangential history)"),
            TangentialChoice::Mindlin(mu) => write!(f, ", Mindlin with friction {mu}"),
            TangentialChoice::ThorntonYin(mu) => write!(f, ", Thornton–Yin with friction {mu}"),
        }
    }
}

/// `material` with the friction and damping ratio of `choice` (unchanged without one).
pub fn normalized(choice: Option<&ContactLawChoice>, material: &ContactMaterial) -> ContactMaterial {
    choice.map_or(*material, |law| law.apply_to(material))
}

/// The law a scene runs: its `contact_law`, or the short form of its material.
pub fn resolved(choice: Option<&ContactLawChoice>, material: &ContactMaterial) -> ContactLawChoice {
    choice.copied().unwrap_or_else(|| ContactLawChoice::from_material(material))
}

/// The time-step advice for a scene's contacts: the material's Hertz formula for the Hertz law (the one the
/// studies' figures were made with), the contact law itself (its stiffness and dashpots probed) otherwise,
/// so that a Hooke spring gets a Hooke step.
pub fn contact_advice<S: dem_geometry::Space, C: dem_contact::ContactLaw, B: dem_bond::BondLaw>(
    choice: Option<&ContactLawChoice>,
    bonds: &dem_integrate::Bonds<B>,
    world: &dem_integrate::World<S>,
    material: &ContactMaterial,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    impact_speed: f64,
) -> dem_integrate::TimeStepAdvice {
    match choice {
        Some(law) if !law.is_hertz() => {
            bonds.time_step_advice_for_law(world, Some(&make_contact(material)), impact_speed)
        }
        _ => bonds.time_step_advice(world, Some(material), impact_speed),
    }
}

/// Checks a scene's contact section: the `contact_law` (first: its parameters set the material's), the
/// material, and that the material's friction and damping ratio are the law's (as
/// [`ContactLawChoice::apply_to`] makes them; the CLI does so on reading).
pub fn check_contact_law(choice: Option<&ContactLawChoice>, material: &ContactMaterial) -> Result<(), SceneError> {
    if let Some(law) = choice {
        law.validate()?;
    }
    material.validate().map_err(|source| SceneError::Material { section: "contact", source })?;
    let Some(law) = choice else { return Ok(()) };
    let allowed = |what: &str, value: f64| format!("{value} as `contact_law` gives (leave the {what} to the law)");
    if material.friction != law.friction() {
        let allowed = allowed("friction", law.friction());
        return Err(SceneError::Invalid { field: "contact.friction", value: material.friction, allowed });
    }
    if material.damping_ratio != law.damping_ratio() {
        let allowed = allowed("damping", law.damping_ratio());
        return Err(SceneError::Invalid { field: "contact.damping_ratio", value: material.damping_ratio, allowed });
    }
    Ok(())
}

/// Checks a calibration target `target` (the scene field `field`): a COR in (0, 1), and a contact law
/// whose damping is `Viscous` (the calibration sets its ratio) or no law section.
pub fn check_calibration(
    field: &'static str,
    target: Option<f64>,
    law: Option<&ContactLawChoice>,
) -> Result<(), SceneError> {
    let Some(target) = target else { return Ok(()) };
    if let Some(law) = law
        && !matches!(law.damping, DampingChoice::Viscous(_))
    {
        let allowed = "absent: the calibration sets a `Viscous` damping ratio, and the law asks for another damping";
        return Err(SceneError::Invalid { field, value: target, allowed: allowed.into() });
    }
    if !(target > 0.0 && target < 1.0) {
        return Err(SceneError::Invalid { field, value: target, allowed: "in (0, 1)".into() });
    }
    Ok(())
}

/// Checks that a resumed run's time step, `stored` (with the stable limit `stored_limit` found at its start),
/// is the one its scene gives now, `dt` (limit `limit`): an edited step, friction or material would otherwise
/// go on silently with other physics. The limit is recomputed from the present state (a rigid rod's from its
/// spheres' present positions), so it may differ from the stored one by round-off (2e-15 relative seen):
/// 1e-12 is far below any edit of a scene, and the run goes on with the stored step.
pub(crate) fn check_resumed_step(
    stored: f64,
    stored_limit: f64,
    dt: f64,
    limit: f64,
) -> Result<(), dem_integrate::CheckpointError> {
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    if close(dt, stored) && close(limit, stored_limit) {
        return Ok(());
    }
    Err(dem_integrate::CheckpointError::Inconsistent(format!(
        "time step {stored:e} s (stable limit {stored_limit:e} s), but the scene gives {dt:e} s (limit {limit:e} s)"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_short_form_is_the_papers_law_and_the_choice_overrides_damping_and_friction() {
        let material = ContactMaterial::new(1e8, 0.3, 0.3, 0.01).unwrap();
        let short = ContactLawChoice::from_material(&material);
        assert_eq!(short.apply_to(&material), material);
        let frictionless = ContactLawChoice::from_material(&ContactMaterial { friction: 0.0, ..material });
        assert_eq!(frictionless.tangential, TangentialChoice::None);
        let hooke = ContactLawChoice {
            normal: NormalChoice::Hooke(1e4),
            damping: DampingChoice::Restitution(0.8),
            tangential: TangentialChoice::ThorntonYin(0.5),
        };
        let applied = hooke.apply_to(&material);
        assert_eq!(applied.friction, 0.5);
        // The linear mapping is exact: beta = -ln e / sqrt(pi^2 + ln^2 e).
        let beta = -(0.8f64.ln()) / (std::f64::consts::PI.powi(2) + 0.8f64.ln().powi(2)).sqrt();
        assert!((applied.damping_ratio - beta).abs() < 1e-15);
        assert_eq!(applied.youngs_modulus, material.youngs_modulus);
    }

    #[test]
    fn out_of_range_parameters_are_refused_with_their_field() {
        let bad = ContactLawChoice {
            normal: NormalChoice::Hooke(-1.0),
            damping: DampingChoice::None,
            tangential: TangentialChoice::None,
        };
        assert_eq!(bad.validate().unwrap_err().field(), "contact_law.normal");
        let bad = ContactLawChoice { normal: NormalChoice::Hertz, damping: DampingChoice::Restitution(1.5), ..bad };
        assert_eq!(bad.validate().unwrap_err().field(), "contact_law.damping");
        let bad = ContactLawChoice {
            damping: DampingChoice::Viscous(0.1),
            tangential: TangentialChoice::Mindlin(f64::NAN),
            ..bad
        };
        assert_eq!(bad.validate().unwrap_err().field(), "contact_law.tangential");
    }
}
