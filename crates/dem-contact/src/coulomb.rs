//! Coulomb's cap on the tangential force, `|F_t| <= mu F_ne`, shared by the tangential laws.
//!
//! A spring force `S` beyond the cap means gross sliding and is handled by the law (it rescales its
//! history). A spring within the cap may still, together with its dashpot `f_d = -eta v_t`, exceed it:
//! then only the fraction `s` of the dashpot that the cap allows acts, the largest `s` in `[0, 1]` with
//! `|S + s f_d| <= cap`, i.e. the positive root of `s^2 |f_d|^2 + 2 s S.f_d + |S|^2 - cap^2 = 0`.
//! The dashpot's power `s eta |v_t|^2` stays non-negative.

use dem_core::Vec3;

/// The fraction of the dashpot force `damper` that keeps `|spring + s damper| <= cap`, given
/// `|spring| <= cap`.
pub(crate) fn damper_fraction_within_cap(spring: Vec3, damper: Vec3, cap: f64) -> f64 {
    if (spring + damper).norm_squared() <= cap * cap {
        return 1.0;
    }
    let damper_squared = damper.norm_squared();
    if damper_squared == 0.0 {
        return 0.0;
    }
    let projection = spring.dot(&damper);
    let excess = spring.norm_squared() - cap * cap; // <= 0 by precondition
    let discriminant = (projection * projection - damper_squared * excess).max(0.0);
    ((discriminant.sqrt() - projection) / damper_squared).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_allowed_dashpot_fraction_lands_on_the_cap() {
        let spring = Vec3::new(0.6, 0.0, 0.0);
        let damper = Vec3::new(0.3, 0.8, 0.0);
        let s = damper_fraction_within_cap(spring, damper, 1.0);
        assert!(s > 0.0 && s < 1.0);
        // A root of a quadratic with O(1) coefficients: exact to a few ulps.
        assert!(((spring + s * damper).norm() - 1.0).abs() < 1e-14);
        assert_eq!(damper_fraction_within_cap(spring, 0.1 * damper, 1.0), 1.0);
    }
}
