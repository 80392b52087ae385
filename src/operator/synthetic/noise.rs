//! The operator's random streams and noise processes: one ChaCha8 stream per purpose from the
//! person's seed, the draws of unit and normal vectors, and the per-tick update of the
//! perceptual error and the velocity noise.

use nalgebra::{Vector3, Vector6};
use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

use super::SyntheticOperator;

/// The operator's random streams, one per purpose, all from the person's seed (ChaCha8 streams
/// [`Streams::PERSON`] to [`Streams::ENDPOINT`]): the `k`-th draw of a purpose is the same
/// whatever the other purposes drew, so two trials of one person in different modes see the same
/// perception and motor noise tick by tick, and the same endpoint scatter submovement by
/// submovement, however differently their arms moved.
#[derive(Debug)]
pub(super) struct Streams {
    /// Per-tick perceptual error.
    perception: ChaCha8Rng,
    /// Per-tick velocity noise.
    motor: ChaCha8Rng,
    /// Per-submovement endpoint scatter.
    pub(super) endpoint: ChaCha8Rng,
}

impl Streams {
    /// The person's constants: the mapping error's axis, the tremor.
    pub(super) const PERSON: u64 = 0;
    /// [`Streams::perception`].
    const PERCEPTION: u64 = 1;
    /// [`Streams::motor`].
    const MOTOR: u64 = 2;
    /// [`Streams::endpoint`].
    const ENDPOINT: u64 = 3;

    pub(super) fn stream(seed: u64, stream: u64) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        rng
    }

    pub(super) fn new(seed: u64) -> Self {
        Self {
            perception: Self::stream(seed, Self::PERCEPTION),
            motor: Self::stream(seed, Self::MOTOR),
            endpoint: Self::stream(seed, Self::ENDPOINT),
        }
    }
}

/// The operator's noise processes after the last sample: what its per-tick perception and
/// motor draws made of them (equal draws give equal states).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseState {
    /// Perceptual position error, m.
    pub perception_position_m: Vector3<f64>,
    /// Perceptual orientation error (rotation vector), rad.
    pub perception_rotation_rad: Vector3<f64>,
    /// The velocity noise (unit variance, six axes).
    pub velocity: Vector6<f64>,
}

pub(super) fn unit_vector(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::<f64>::from_fn(|_, _| StandardNormal.sample(rng));
        let n = v.norm();
        if n > 1e-6 {
            return v / n;
        }
    }
}

pub(super) fn normal3(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::from_fn(|_, _| StandardNormal.sample(rng))
}

impl SyntheticOperator {
    pub(super) fn update_noise(&mut self) {
        let dt = self.period_s;
        let pr = self.profile.perception;
        let a = (-dt / pr.noise_time_constant_s).exp();
        let b = (1.0 - a * a).sqrt();
        let np = normal3(&mut self.streams.perception);
        let nr = normal3(&mut self.streams.perception);
        self.seen_err_p = self.seen_err_p * a + np * (b * pr.position_noise_mm * 1e-3);
        self.seen_err_r = self.seen_err_r * a + nr * (b * pr.orientation_noise_deg.to_radians());
        // Two first-order stages of the same time constant (the limb's low-pass on the motor
        // command's noise), each of unit variance: a second stage of gain `(1 - a^2) /
        // sqrt(1 + a^2)` keeps its output at unit variance.
        let av = (-dt / self.profile.motor.velocity_noise_time_constant_s).exp();
        let bv = (1.0 - av * av).sqrt();
        let cv = (1.0 - av * av) / (1.0 + av * av).sqrt();
        let nv = Vector6::<f64>::from_fn(|_, _| StandardNormal.sample(&mut self.streams.motor));
        self.vel_noise_stage = self.vel_noise_stage * av + nv * bv;
        self.vel_noise = self.vel_noise * av + self.vel_noise_stage * cv;
    }
}
