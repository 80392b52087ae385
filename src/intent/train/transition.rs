//! The self-transition probability from labelled sequences, and the sticky transition matrix it
//! gives.

use super::TrainError;

/// The self-transition estimate of [`self_transition_mle`], with the counts it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfTransitionFit {
    /// The maximum-likelihood probability of staying in the same state for one more tick.
    pub p_stay: f64,
    /// Ticks on which the label stayed: `sum over runs of (length - 1)`.
    pub stays: u64,
    /// Ticks on which the label changed: the number of runs that ended before their sequence
    /// did.
    pub switches: u64,
}

/// The maximum-likelihood self-transition probability from labelled sequences, for a chain
/// that stays with probability `p` each tick (so run lengths are geometric):
/// `p = sum_runs (L - 1) / (sum_runs (L - 1) + completed runs)`. The last run of each sequence
/// is censored (it did not end within the sequence) and contributes its stays only. This is the
/// same as counting same-label and changed-label transitions between consecutive ticks.
pub fn self_transition_mle<L: PartialEq, S: AsRef<[L]>>(
    sequences: &[S],
) -> Result<SelfTransitionFit, TrainError> {
    let (mut stays, mut switches) = (0u64, 0u64);
    for seq in sequences {
        let seq = seq.as_ref();
        let mut run = 0u64;
        for (i, label) in seq.iter().enumerate() {
            run += 1;
            let ends = seq.get(i + 1).is_some_and(|next| next != label);
            if ends {
                stays += run - 1;
                switches += 1;
                run = 0;
            }
        }
        stays += run.saturating_sub(1);
    }
    if stays + switches == 0 {
        return Err(TrainError::NoSamples {
            what: "a self-transition probability (every sequence is shorter than 2 ticks)",
        });
    }
    Ok(SelfTransitionFit {
        p_stay: stays as f64 / (stays + switches) as f64,
        stays,
        switches,
    })
}

/// A transition matrix that stays with probability `p_stay` and moves to each other state with
/// probability `(1 - p_stay) / (K - 1)`. With one state the matrix is `[[1]]` whatever `p_stay`.
pub fn sticky_transmat(n_states: usize, p_stay: f64) -> Result<Vec<Vec<f64>>, TrainError> {
    if n_states == 0 {
        return Err(TrainError::InvalidParameter {
            field: "n_states",
            value: 0.0,
            expected: "at least one state",
        });
    }
    if !(0.0..=1.0).contains(&p_stay) {
        return Err(TrainError::InvalidParameter {
            field: "p_stay",
            value: p_stay,
            expected: "a probability in [0, 1]",
        });
    }
    if n_states == 1 {
        return Ok(vec![vec![1.0]]);
    }
    let off = (1.0 - p_stay) / (n_states - 1) as f64;
    Ok((0..n_states)
        .map(|i| {
            (0..n_states)
                .map(|j| if i == j { p_stay } else { off })
                .collect()
        })
        .collect())
}
