//! What a user checks first about a recorded stream: its rate and jitter, gaps, clutch
//! periods, and the ranges of position and orientation.

use nalgebra::Vector3;

use super::{RecordedStream, StreamFormat, StreamWarning, USF_DEFAULT_RATE_HZ};
use crate::kinematics::{orientation_error_rad, Pose};
use crate::operator::MasterSample;

/// A time step longer than this multiple of the median is a gap.
pub const GAP_FACTOR: f64 = 1.5;

/// Statistics of the time steps between samples, seconds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DtStats {
    /// The median step.
    pub median_s: f64,
    /// The shortest step.
    pub min_s: f64,
    /// The longest step.
    pub max_s: f64,
    /// The mean step.
    pub mean_s: f64,
    /// The standard deviation of the steps (population).
    pub std_s: f64,
}

/// A time step longer than [`GAP_FACTOR`] times the median.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Gap {
    /// The index of the sample after the gap.
    pub index: usize,
    /// The time of the sample before the gap, s.
    pub from_s: f64,
    /// The time of the sample after the gap, s.
    pub to_s: f64,
}

/// A run of consecutive samples with the clutch held.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ClutchPeriod {
    /// The first sample's time, s.
    pub from_s: f64,
    /// The last sample's time, s.
    pub to_s: f64,
    /// The number of samples in it.
    pub samples: usize,
}

/// The largest move between two consecutive samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Step {
    /// The index of the sample after the step.
    pub index: usize,
    /// Its time, s.
    pub t_s: f64,
    /// The size of the step, metres (position) or radians (orientation).
    pub size: f64,
}

/// A summary of a recorded stream.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StreamSummary {
    /// The format's name.
    pub format: &'static str,
    /// The MCAP topic, if any.
    pub topic: Option<String>,
    /// The frame the source names, if any.
    pub frame_id: Option<String>,
    /// The number of samples.
    pub samples: usize,
    /// First sample to last, s.
    pub duration_s: f64,
    /// The first sample's time, s.
    pub start_s: f64,
    /// Whether the times come from a given rate because the format has none (USF).
    pub synthetic_times: bool,
    /// `1 / median dt`, Hz (`None` with fewer than two samples).
    pub rate_hz: Option<f64>,
    /// The time steps (`None` with fewer than two samples).
    pub dt: Option<DtStats>,
    /// Steps longer than [`GAP_FACTOR`] times the median, in time order.
    pub gaps: Vec<Gap>,
    /// Runs with the clutch held, in time order.
    pub clutch_periods: Vec<ClutchPeriod>,
    /// The smallest x, y, z of the stylus position, metres.
    pub position_min_m: [f64; 3],
    /// The largest x, y, z of the stylus position, metres.
    pub position_max_m: [f64; 3],
    /// The smallest and largest angle of the stylus orientation from the base frame, rad.
    pub angle_from_base_rad: [f64; 2],
    /// The largest angle between any sample's orientation and the first one's, rad.
    pub max_turn_from_start_rad: f64,
    /// The largest position step between consecutive samples.
    pub largest_position_step: Option<Step>,
    /// The largest orientation step between consecutive samples.
    pub largest_rotation_step: Option<Step>,
    /// The reader's warnings, as text.
    pub warnings: Vec<String>,
}

pub(super) fn dts(samples: &[MasterSample]) -> Vec<f64> {
    samples.windows(2).map(|w| w[1].t_s - w[0].t_s).collect()
}

fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    Some(if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    })
}

/// The median time step, or `None` with fewer than two samples.
pub(super) fn median_dt(samples: &[MasterSample]) -> Option<f64> {
    median(&mut dts(samples))
}

/// The median time step, or the default period with fewer than two samples.
pub(super) fn median_dt_or(samples: &[MasterSample]) -> f64 {
    median_dt(samples).unwrap_or(1.0 / USF_DEFAULT_RATE_HZ)
}

pub(super) fn summarize(stream: &RecordedStream) -> StreamSummary {
    let samples = &stream.samples;
    let steps = dts(samples);
    let dt = {
        let mut sorted = steps.clone();
        median(&mut sorted).map(|median_s| {
            let n = steps.len() as f64;
            let mean_s = steps.iter().sum::<f64>() / n;
            let var = steps.iter().map(|d| (d - mean_s).powi(2)).sum::<f64>() / n;
            DtStats {
                median_s,
                min_s: sorted[0],
                max_s: sorted[sorted.len() - 1],
                mean_s,
                std_s: var.sqrt(),
            }
        })
    };
    let gaps = match dt {
        Some(d) => steps
            .iter()
            .enumerate()
            .filter(|(_, &s)| s > GAP_FACTOR * d.median_s)
            .map(|(i, _)| Gap {
                index: i + 1,
                from_s: samples[i].t_s,
                to_s: samples[i + 1].t_s,
            })
            .collect(),
        None => Vec::new(),
    };
    let mut clutch_periods: Vec<ClutchPeriod> = Vec::new();
    let mut open = false;
    for s in samples {
        if s.buttons.clutch() {
            match clutch_periods.last_mut() {
                Some(p) if open => {
                    p.to_s = s.t_s;
                    p.samples += 1;
                }
                _ => clutch_periods.push(ClutchPeriod {
                    from_s: s.t_s,
                    to_s: s.t_s,
                    samples: 1,
                }),
            }
            open = true;
        } else {
            open = false;
        }
    }
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    let mut angle = [f64::INFINITY, f64::NEG_INFINITY];
    let mut max_turn: f64 = 0.0;
    let first = samples.first().map(|s| s.pose).unwrap_or_default();
    for s in samples {
        lo = lo.inf(&s.pose.translation);
        hi = hi.sup(&s.pose.translation);
        let a = orientation_error_rad(&Pose::identity(), &s.pose);
        angle = [angle[0].min(a), angle[1].max(a)];
        max_turn = max_turn.max(orientation_error_rad(&first, &s.pose));
    }
    if samples.is_empty() {
        lo = Vector3::zeros();
        hi = Vector3::zeros();
        angle = [0.0, 0.0];
    }
    let largest = |size: &dyn Fn(&Pose, &Pose) -> f64| {
        samples
            .windows(2)
            .enumerate()
            .map(|(i, w)| Step {
                index: i + 1,
                t_s: w[1].t_s,
                size: size(&w[0].pose, &w[1].pose),
            })
            .max_by(|a, b| a.size.total_cmp(&b.size))
    };
    StreamSummary {
        format: stream.format.name(),
        topic: stream.topic.clone(),
        frame_id: stream.frame_id.clone(),
        samples: samples.len(),
        duration_s: stream.duration_s(),
        start_s: samples.first().map_or(0.0, |s| s.t_s),
        synthetic_times: stream.format == StreamFormat::Usf,
        rate_hz: dt.map(|d| 1.0 / d.median_s),
        dt,
        gaps,
        clutch_periods,
        position_min_m: lo.into(),
        position_max_m: hi.into(),
        angle_from_base_rad: angle,
        max_turn_from_start_rad: max_turn,
        largest_position_step: largest(&|a, b| (b.translation - a.translation).norm()),
        largest_rotation_step: largest(&orientation_error_rad),
        warnings: stream
            .warnings
            .iter()
            .map(StreamWarning::to_string)
            .collect(),
    }
}
