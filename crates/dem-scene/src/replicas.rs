//! Replicas: one scene run again from independent seeds, so that the scatter of its results can be
//! measured rather than assumed. Replica 0 is the scene itself (its `seed`); replica `r >= 1` takes the
//! `r`-th output of SplitMix64 started at `seed` (Steele, Lea & Flood, OOPSLA 2014):
//! `z = seed + r 0x9E3779B97F4A7C15`, `z = (z ^ z >> 30) 0xBF58476D1CE4E5B9`, `z = (z ^ z >> 27) 0x94D049BB133111EB`,
//! `seed_r = z ^ z >> 31` — well apart from the neighbouring seeds a user would try by hand.

/// The seed of replica `replica` of a scene of seed `seed`.
pub fn replica_seed(seed: u64, replica: usize) -> u64 {
    if replica == 0 {
        return seed;
    }
    let mut z = seed.wrapping_add((replica as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The most replicas a scene may ask for (each is a whole run).
pub const MAX_REPLICAS: usize = 1000;

/// The default number of replicas: the scene alone.
pub(crate) fn one_replica() -> usize {
    1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replica_zero_is_the_scene_and_the_others_are_splitmix64() {
        assert_eq!(replica_seed(1, 0), 1);
        // SplitMix64 from state 0: its first output is 0xE220A8397B1DCDAF (the reference implementation's).
        assert_eq!(replica_seed(0, 1), 0xE220_A839_7B1D_CDAF);
        let seeds: std::collections::HashSet<u64> = (0..100).map(|r| replica_seed(1, r)).collect();
        assert_eq!(seeds.len(), 100, "the seeds of 100 replicas are distinct");
    }
}
