//! Joint sensors with Gaussian measurement noise (docs/model.md sections 2.6 and 3.7).
//!
//! The robot's encoders and rate sensors read the true state `(q, qd)` plus independent
//! zero-mean Gaussian noise, `q_meas_i = q_i + q_noise z_i` and `qd_meas_i = qd_i + qd_noise
//! z_(3+i)`, with six fresh standard normal samples `z` per reading. Only the measurement is
//! noisy; the state that the plant integrates is not touched.
//!
//! The samples come from a small, well-known generator written out here, so that its state is
//! six plain numbers that serialize with serde and the same seed gives the same bits in every
//! run and on every thread:
//!
//! - [`Xoshiro256StarStar`]: Blackman and Vigna's xoshiro256** 1.0, seeded from one `u64` by
//!   four outputs of SplitMix64 (the seeding its authors recommend);
//! - [`StandardNormal`]: Marsaglia's polar method on top of it (only `sqrt` and `ln`, no
//!   trigonometry); each accepted pair gives two samples, the second kept for the next call.
//!
//! A reading draws all six samples whenever either standard deviation is positive, so each
//! output's sample sequence depends on the seed alone: scaling `q_noise` scales the `q` noise
//! and leaves the `qd` noise as it was. A zero standard deviation leaves that output exactly
//! the state (no `+ 0.0 * z`, which would turn -0.0 into 0.0).

use serde::{Deserialize, Serialize};

use crate::params::ParamError;
use crate::plant::PlantState;

/// SplitMix64 (Steele, Lea and Flood 2014; Vigna's reference code): the seeding generator.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The xoshiro256** 1.0 generator (Blackman and Vigna 2018): 256 bits of state, period
/// `2^256 - 1`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Xoshiro256StarStar {
    s: [u64; 4],
}

impl Xoshiro256StarStar {
    /// The generator seeded from `seed` by four outputs of SplitMix64 (never the all-zero
    /// state, which SplitMix64 cannot produce four times in a row).
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut sm = seed;
        Self {
            s: [
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
            ],
        }
    }

    /// The generator with the raw state `s` (for reference tests); `None` for the all-zero
    /// state, a fixed point.
    pub fn from_state(s: [u64; 4]) -> Option<Self> {
        (s != [0; 4]).then_some(Self { s })
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A uniform sample in `[0, 1)`: the top 53 bits of [`Xoshiro256StarStar::next_u64`]
    /// times `2^-53`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Standard normal samples by Marsaglia's polar method on [`Xoshiro256StarStar`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StandardNormal {
    rng: Xoshiro256StarStar,
    /// The second sample of the last accepted pair, not yet returned.
    spare: Option<f64>,
}

impl StandardNormal {
    /// The sample stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: Xoshiro256StarStar::seed_from_u64(seed),
            spare: None,
        }
    }

    /// The next sample (mean 0, standard deviation 1).
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.rng.next_f64() - 1.0;
            let v = 2.0 * self.rng.next_f64() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let m = (-2.0 * s.ln() / s).sqrt();
                self.spare = Some(v * m);
                return u * m;
            }
        }
    }

    /// Whether a restored value could have come from [`StandardNormal::new`] and
    /// [`StandardNormal::sample`]: the generator state is not all zero and the spare sample is
    /// finite.
    pub fn is_valid(&self) -> bool {
        self.rng.s != [0; 4] && self.spare.is_none_or(f64::is_finite)
    }
}

/// The noise levels of the joint sensors (plant FMU parameters `q_noise`, `qd_noise`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SensorNoise {
    /// `q_noise` (rad): standard deviation of the noise on each joint angle.
    #[serde(rename = "q_noise")]
    pub q_std: f64,
    /// `qd_noise` (rad/s): standard deviation of the noise on each joint rate.
    #[serde(rename = "qd_noise")]
    pub qd_std: f64,
}

impl SensorNoise {
    /// No noise: the readings are the state.
    pub const NONE: Self = Self {
        q_std: 0.0,
        qd_std: 0.0,
    };

    /// Checks one noise level: finite and `>= 0`, the error naming `name`.
    pub fn check(name: &'static str, value: f64) -> Result<(), ParamError> {
        if !value.is_finite() {
            Err(ParamError::NotFinite { name, value })
        } else if value < 0.0 {
            Err(ParamError::Negative { name, value })
        } else {
            Ok(())
        }
    }

    /// Checks both levels, in table order.
    pub fn validate(&self) -> Result<(), ParamError> {
        Self::check("q_noise", self.q_std)?;
        Self::check("qd_noise", self.qd_std)
    }

    /// Whether the readings are the state (both levels zero).
    pub fn is_off(&self) -> bool {
        self.q_std == 0.0 && self.qd_std == 0.0
    }

    /// One reading `[q_1, q_2, q_3, qd_1, qd_2, qd_3]` of `state`: six fresh samples of
    /// `normal` unless [`SensorNoise::is_off`] (then none is drawn); an output whose level is
    /// zero is the state exactly.
    pub fn measure(&self, state: &PlantState, normal: &mut StandardNormal) -> [f64; 6] {
        let mut reading = state.to_array();
        if self.is_off() {
            return reading;
        }
        for (i, x) in reading.iter_mut().enumerate() {
            let z = normal.sample();
            let std = if i < 3 { self.q_std } else { self.qd_std };
            if std != 0.0 {
                *x += std * z;
            }
        }
        reading
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_reference_outputs() {
        let mut s = 0u64;
        let got = [splitmix64(&mut s), splitmix64(&mut s), splitmix64(&mut s)];
        assert_eq!(
            got,
            [
                0xe220_a839_7b1d_cdaf,
                0x6e78_9e6a_a1b9_65f4,
                0x06c4_5d18_8009_454f
            ]
        );
    }

    #[test]
    fn xoshiro256starstar_matches_the_reference_outputs() {
        // The reference implementation started from the state [1, 2, 3, 4].
        let mut rng = Xoshiro256StarStar::from_state([1, 2, 3, 4]).unwrap();
        let got: Vec<u64> = (0..10).map(|_| rng.next_u64()).collect();
        assert_eq!(
            got,
            [
                11520,
                0,
                1509978240,
                1215971899390074240,
                1216172134540287360,
                607988272756665600,
                16172922978634559625,
                8476171486693032832,
                10595114339597558777,
                2904607092377533576,
            ]
        );
        assert!(Xoshiro256StarStar::from_state([0; 4]).is_none());
    }

    #[test]
    fn standard_normal_has_mean_zero_and_unit_variance() {
        let mut normal = StandardNormal::new(42);
        let n = 200_000;
        let samples: Vec<f64> = (0..n).map(|_| normal.sample()).collect();
        let mean = samples.iter().sum::<f64>() / n as f64;
        let var = samples.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Standard errors: 1 / sqrt(n) = 2.2e-3 for the mean, sqrt(2 / n) = 3.2e-3 for the
        // variance.
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
        let beyond_2 = samples.iter().filter(|z| z.abs() > 2.0).count() as f64 / n as f64;
        assert!((beyond_2 - 0.0455).abs() < 0.003, "{beyond_2}");
    }

    #[test]
    fn the_same_seed_gives_the_same_bits_and_a_clone_continues_them() {
        let mut a = StandardNormal::new(7);
        let first: Vec<u64> = (0..101).map(|_| a.sample().to_bits()).collect();
        let mut b = StandardNormal::new(7);
        let again: Vec<u64> = (0..101).map(|_| b.sample().to_bits()).collect();
        assert_eq!(first, again);
        // Mid-pair (101 samples: a spare is pending) a copy goes on identically.
        let mut c = a.clone();
        assert!(a.spare.is_some());
        for _ in 0..50 {
            assert_eq!(a.sample().to_bits(), c.sample().to_bits());
        }
        let mut other = StandardNormal::new(8);
        assert_ne!(
            other.sample().to_bits(),
            StandardNormal::new(7).sample().to_bits()
        );
    }

    #[test]
    fn zero_noise_reads_the_state_exactly() {
        let state = PlantState {
            q: [-0.0, 0.3, 0.4],
            qd: [-0.0, 1.0, -2.0],
        };
        let mut normal = StandardNormal::new(1);
        let before = normal.clone();
        let reading = SensorNoise::NONE.measure(&state, &mut normal);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&reading), bits(&state.to_array()));
        assert_eq!(normal, before, "no sample drawn without noise");
        // Only the rates noisy: the angles stay exact, -0.0 included; six samples drawn.
        let rates = SensorNoise {
            q_std: 0.0,
            qd_std: 0.1,
        };
        let reading = rates.measure(&state, &mut normal);
        assert_eq!(bits(&reading[..3]), bits(&state.q));
        let mut expected = before.clone();
        let z: Vec<f64> = (0..6).map(|_| expected.sample()).collect();
        for i in 0..3 {
            assert_eq!(reading[3 + i], state.qd[i] + 0.1 * z[3 + i]);
        }
        assert_eq!(normal, expected);
    }

    #[test]
    fn noise_levels_are_checked_naming_them() {
        assert!(SensorNoise::NONE.validate().is_ok());
        for (noise, name) in [
            (
                SensorNoise {
                    q_std: -1e-4,
                    qd_std: 0.0,
                },
                "q_noise",
            ),
            (
                SensorNoise {
                    q_std: 0.0,
                    qd_std: f64::NAN,
                },
                "qd_noise",
            ),
        ] {
            let e = noise.validate().unwrap_err();
            assert!(e.to_string().contains(name), "{e}");
        }
    }

    #[test]
    fn the_generator_serializes_mid_stream() {
        let mut a = StandardNormal::new(3);
        for _ in 0..5 {
            a.sample();
        }
        let bytes = postcard::to_allocvec(&a).unwrap();
        let mut b: StandardNormal = postcard::from_bytes(&bytes).unwrap();
        assert!(b.is_valid());
        for _ in 0..20 {
            assert_eq!(a.sample().to_bits(), b.sample().to_bits());
        }
    }
}
