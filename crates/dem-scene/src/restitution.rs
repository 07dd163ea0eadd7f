//! Coefficient of restitution of two bodies: `e = -(v_B - v_A).n_after / (v_B - v_A).n_before` for the
//! centres of mass along the line of the initial approach `n`, with contact episodes counted.
//!
//! A soft rod hit by stiff contacts can touch the other rod several times; the meter records the COR at the
//! end of the first episode and the COR after the last episode, once the rods have separated by a stated
//! distance without touching again.

/// Follows a collision step by step.
#[derive(Clone, Debug, PartialEq)]
pub struct RestitutionMeter {
    /// Relative normal approach velocity before the collision, `(v_B - v_A).n` (< 0), m/s.
    pub approach_velocity: f64,
    /// Separation (relative normal travel) without contact that ends the measurement, m.
    pub separation_distance: f64,
    /// Number of contact episodes so far.
    pub episodes: usize,
    /// COR at the end of the first episode.
    pub first_episode: Option<f64>,
    /// COR at the end of the latest episode.
    pub latest: Option<f64>,
    in_contact: bool,
    travel_since_contact: f64,
}

impl RestitutionMeter {
    /// A meter for an approach at relative normal velocity `approach_velocity` (< 0).
    pub fn new(approach_velocity: f64, separation_distance: f64) -> Self {
        Self {
            approach_velocity,
            separation_distance,
            episodes: 0,
            first_episode: None,
            latest: None,
            in_contact: false,
            travel_since_contact: 0.0,
        }
    }

    /// Records one step: whether the bodies touch and their relative normal velocity `(v_B - v_A).n`.
    pub fn record(&mut self, touching: bool, relative_normal_velocity: f64, dt: f64) {
        let cor = -relative_normal_velocity / self.approach_velocity;
        match (self.in_contact, touching) {
            (false, true) => {
                self.episodes += 1;
                self.travel_since_contact = 0.0;
            }
            (true, false) => {
                if self.episodes == 1 {
                    self.first_episode = Some(cor);
                }
                self.latest = Some(cor);
            }
            (false, false) => self.travel_since_contact += relative_normal_velocity * dt,
            (true, true) => {}
        }
        self.in_contact = touching;
    }

    /// True once the bodies have touched, parted, and travelled `separation_distance` apart since.
    pub fn finished(&self) -> bool {
        self.episodes > 0 && !self.in_contact && self.travel_since_contact >= self.separation_distance
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_episodes_are_counted_and_the_last_one_gives_the_cor() {
        let mut meter = RestitutionMeter::new(-1.0, 0.1);
        let dt = 0.01;
        meter.record(false, -1.0, dt);
        meter.record(true, -0.5, dt);
        meter.record(false, 0.2, dt);
        assert_eq!(meter.first_episode, Some(0.2));
        meter.record(true, 0.1, dt);
        meter.record(false, 0.9, dt);
        assert_eq!(meter.episodes, 2);
        assert_eq!(meter.latest, Some(0.9));
        assert!(!meter.finished());
        for _ in 0..12 {
            meter.record(false, 0.9, dt);
        }
        assert!(meter.finished());
    }
}
