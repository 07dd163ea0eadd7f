//! Calibration of a damping ratio to a target coefficient of restitution.
//!
//! Finds `beta` with `COR(beta) = e_target` by Brent's method (inverse quadratic interpolation, secant and
//! bisection; Brent 1973) on a bracket `[beta_lo, beta_hi]` with `COR(beta_lo) >= e_target >= COR(beta_hi)`.
//! The restitution comes from a caller-supplied collision, e.g. [`collide_two_spheres`](crate::collide_two_spheres)
//! or a rod–rod impact of the engine, so the same root finder serves spheres and rigid rods.

use thiserror::Error;

/// The calibrated damping ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// Damping ratio `beta` found, within the requested tolerance of the root.
    pub damping_ratio: f64,
    /// Restitution the collision gave at `damping_ratio`.
    pub restitution: f64,
    /// Number of collisions run.
    pub evaluations: usize,
}

/// Why a calibration failed.
#[derive(Debug, Error)]
pub enum CalibrationError<E>
where
    E: std::error::Error + 'static,
{
    /// The target is not a restitution.
    #[error("target restitution {0} must lie in (0, 1)")]
    InvalidTarget(f64),
    /// The bracket is empty, reversed, negative or not finite.
    #[error("damping bracket [{lower}, {upper}] must satisfy 0 <= lower < upper < infinity")]
    InvalidBracket {
        /// Lower end given.
        lower: f64,
        /// Upper end given.
        upper: f64,
    },
    /// The restitution at the ends of the bracket does not straddle the target.
    #[error(
        "restitution is {restitution_lower} at beta = {lower} and {restitution_upper} at beta = {upper}, which does \
         not bracket the target {target}; widen the bracket"
    )]
    NotBracketed {
        /// Lower end of the bracket.
        lower: f64,
        /// Upper end of the bracket.
        upper: f64,
        /// Restitution at `lower`.
        restitution_lower: f64,
        /// Restitution at `upper`.
        restitution_upper: f64,
        /// The target.
        target: f64,
    },
    /// The root was not isolated within the iteration limit.
    #[error("no convergence after {evaluations} collisions; last beta = {damping_ratio}")]
    NoConvergence {
        /// Collisions run.
        evaluations: usize,
        /// Last estimate.
        damping_ratio: f64,
    },
    /// The collision itself failed.
    #[error("the collision at beta = {damping_ratio} failed")]
    Collision {
        /// The damping ratio being tried.
        damping_ratio: f64,
        /// The collision's error.
        #[source]
        source: E,
    },
}

/// Most collisions Brent's method may run; it needs about 10 on smooth monotone curves.
const MAX_EVALUATIONS: usize = 100;

/// The damping ratio giving restitution `target_cor`, to within `tolerance` in `beta`, on `bracket`, where
/// `restitution(beta)` runs the collision and decreases with `beta`.
pub fn calibrate_damping<E, F>(
    target_cor: f64,
    bracket: (f64, f64),
    tolerance: f64,
    mut restitution: F,
) -> Result<Calibration, CalibrationError<E>>
where
    E: std::error::Error + 'static,
    F: FnMut(f64) -> Result<f64, E>,
{
    if !(target_cor > 0.0 && target_cor < 1.0) {
        return Err(CalibrationError::InvalidTarget(target_cor));
    }
    let (lower, upper) = bracket;
    if !(lower >= 0.0 && lower < upper && upper.is_finite()) {
        return Err(CalibrationError::InvalidBracket { lower, upper });
    }
    let evaluations = std::cell::Cell::new(0);
    let mut residual = |beta: f64| {
        evaluations.set(evaluations.get() + 1);
        restitution(beta)
            .map(|cor| cor - target_cor)
            .map_err(|source| CalibrationError::Collision { damping_ratio: beta, source })
    };
    let (mut a, mut b) = (lower, upper);
    let (mut fa, mut fb) = (residual(a)?, residual(b)?);
    if fa * fb > 0.0 {
        return Err(CalibrationError::NotBracketed {
            lower,
            upper,
            restitution_lower: fa + target_cor,
            restitution_upper: fb + target_cor,
            target: target_cor,
        });
    }
    let (mut c, mut fc) = (b, fb);
    let (mut step, mut previous_step) = (b - a, b - a);
    while evaluations.get() < MAX_EVALUATIONS {
        if (fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0) {
            (c, fc) = (a, fa);
            step = b - a;
            previous_step = step;
        }
        if fc.abs() < fb.abs() {
            (a, fa) = (b, fb);
            (b, fb) = (c, fc);
            (c, fc) = (a, fa);
        }
        let tolerance_here = 2.0 * f64::EPSILON * b.abs() + 0.5 * tolerance;
        let half_width = 0.5 * (c - b);
        if half_width.abs() <= tolerance_here || fb == 0.0 {
            return Ok(Calibration { damping_ratio: b, restitution: fb + target_cor, evaluations: evaluations.get() });
        }
        if previous_step.abs() >= tolerance_here && fa.abs() > fb.abs() {
            // Interpolate: secant when only two points are distinct, inverse quadratic otherwise.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * half_width * s, 1.0 - s)
            } else {
                let (q, r) = (fa / fc, fb / fc);
                (s * (2.0 * half_width * q * (q - r) - (b - a) * (r - 1.0)), (q - 1.0) * (r - 1.0) * (s - 1.0))
            };
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * half_width * q - (tolerance_here * q).abs()).min((previous_step * q).abs()) {
                previous_step = step;
                step = p / q;
            } else {
                step = half_width;
                previous_step = step;
            }
        } else {
            step = half_width;
            previous_step = step;
        }
        (a, fa) = (b, fb);
        b += if step.abs() > tolerance_here { step } else { tolerance_here.copysign(half_width) };
        fb = residual(b)?;
    }
    Err(CalibrationError::NoConvergence { evaluations: evaluations.get(), damping_ratio: b })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    #[test]
    fn the_root_of_a_known_curve_is_found_within_tolerance() {
        // COR(beta) = exp(-pi beta / sqrt(1 - beta^2)) inverts in closed form.
        let target: f64 = 0.5;
        let exact = -target.ln() / (std::f64::consts::PI.powi(2) + target.ln().powi(2)).sqrt();
        let cor = |beta: f64| Ok::<_, Infallible>(crate::hooke::linear_restitution(beta));
        let calibration = calibrate_damping(target, (0.0, 0.99), 1e-10, cor).unwrap();
        assert!((calibration.damping_ratio - exact).abs() < 1e-10, "{calibration:?}");
        assert!(calibration.evaluations < 20, "Brent should converge fast: {calibration:?}");
    }

    #[test]
    fn a_bracket_that_misses_the_target_is_reported_with_its_values() {
        let cor = |beta: f64| Ok::<_, Infallible>(1.0 - beta);
        let error = calibrate_damping(0.5, (0.0, 0.25), 1e-6, cor).unwrap_err();
        assert_eq!(
            error.to_string(),
            "restitution is 1 at beta = 0 and 0.75 at beta = 0.25, which does not bracket the target 0.5; widen the \
             bracket"
        );
        assert!(matches!(calibrate_damping(1.5, (0.0, 1.0), 1e-6, cor), Err(CalibrationError::InvalidTarget(_))));
        assert!(matches!(calibrate_damping(0.5, (1.0, 0.0), 1e-6, cor), Err(CalibrationError::InvalidBracket { .. })));
    }

    #[test]
    fn a_failing_collision_is_passed_through_with_its_beta() {
        #[derive(Debug, Error)]
        #[error("spheres never separated")]
        struct Stuck;
        let error = calibrate_damping(0.5, (0.0, 1.0), 1e-6, |_| Err::<f64, _>(Stuck)).unwrap_err();
        assert_eq!(error.to_string(), "the collision at beta = 0 failed");
        assert_eq!(std::error::Error::source(&error).unwrap().to_string(), "spheres never separated");
    }
}
