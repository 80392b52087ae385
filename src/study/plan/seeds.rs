//! Seeds and shards: the simulated person a trial is for and their seed, the hashes it is made
//! with, and the shards a plan is split into.

use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::StudyError;

/// The simulated person a trial is for: everything random about a trial that is not the mode's
/// own doing belongs to it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Person<'a> {
    /// The scene's name (its file's `name`).
    pub scene: &'a str,
    /// The subject's id (its file's `id`).
    pub subject: &'a str,
    /// The true target's label.
    pub target: &'a str,
    /// The target they head for first, if they change their mind.
    pub first_target: Option<&'a str>,
    /// The repetition, from 0.
    pub repetition: u32,
}

/// One step of SplitMix64 from state `z`: a well-mixed 64-bit value.
pub fn splitmix64(z: u64) -> u64 {
    let mut z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A trial's seed: SplitMix64 of the study seed, then of the FNV-1a hash of the person's scene,
/// subject and target (separated by NUL; then the first target and a NUL for a person who
/// changes their mind) and of the repetition. It does not depend on the mode
/// or on the trial's place in the plan, so the modes of a (scene, subject, target, repetition)
/// meet the same simulated person, and a trial can be run alone, on any machine, in any order,
/// and draw the same numbers. The operator splits it into one stream per purpose.
pub fn person_seed(study_seed: u64, person: &Person) -> u64 {
    let mut key = Vec::with_capacity(person.scene.len() + person.subject.len() + 40);
    for part in [person.scene, person.subject, person.target]
        .into_iter()
        .chain(person.first_target)
    {
        key.extend_from_slice(part.as_bytes());
        key.push(0);
    }
    let z = splitmix64(study_seed);
    let z = splitmix64(z ^ fnv1a64(&key));
    splitmix64(z ^ person.repetition as u64)
}

/// FNV-1a (64-bit) of some bytes: the study's fingerprint in its manifest.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// One shard of a plan: trials whose id modulo `count` is `index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// From 0.
    pub index: u64,
    /// How many shards.
    pub count: u64,
}

impl Shard {
    /// The whole plan.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether trial `id` belongs to this shard.
    pub fn contains(&self, id: u64) -> bool {
        id % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = StudyError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || StudyError::Shard(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}
