//! The game's sound, synthesised (no sample files to ship): a thruster
//! hum that follows the applied thrust, a splash at deployment, the
//! camera's shutter, and a warning tone for tether strain and snags.
//! Played through rodio on the default output; with no audio device the
//! game runs silently and says so once in the log.

use std::f32::consts::TAU;
use std::num::NonZero;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::Duration;

use rodio::Source;

const RATE_HZ: u32 = 44_100;

/// The sound output, or nothing when there is no device.
pub struct Audio {
    sink: Option<rodio::MixerDeviceSink>,
    /// Thruster level 0..1 (f32 bits), read by the hum on the audio thread.
    hum_level: Arc<AtomicU32>,
    volume: f32,
    muted: bool,
}

impl Audio {
    /// Opens the default output device at `volume` (0..1).
    pub fn open(volume: f64, muted: bool) -> Self {
        let hum_level = Arc::new(AtomicU32::new(0f32.to_bits()));
        let sink = match rodio::DeviceSinkBuilder::open_default_sink() {
            Ok(mut sink) => {
                sink.log_on_drop(false);
                sink.mixer().add(Hum::new(hum_level.clone()));
                Some(sink)
            }
            Err(e) => {
                tracing::info!("no audio device ({e}): the game runs silently");
                None
            }
        };
        Self {
            sink,
            hum_level,
            volume: volume as f32,
            muted,
        }
    }

    /// Whether sound is playing at all.
    pub fn is_available(&self) -> bool {
        self.sink.is_some()
    }

    /// Follows the settings' volume and mute.
    pub fn set_volume(&mut self, volume: f64, muted: bool) {
        self.volume = volume as f32;
        self.muted = muted;
    }

    fn gain(&self) -> f32 {
        if self.muted { 0.0 } else { self.volume }
    }

    /// Sets the hum from the applied thrust as a fraction of full (0..1).
    pub fn set_thrust(&self, fraction: f64) {
        let level = (fraction as f32).clamp(0.0, 1.0) * self.gain();
        self.hum_level.store(level.to_bits(), Ordering::Relaxed);
    }

    fn play(&self, tone: Tone) {
        if let Some(sink) = &self.sink
            && self.gain() > 0.0
        {
            sink.mixer().add(tone.with_gain(self.gain()));
        }
    }

    /// The splash of the vehicle going in.
    pub fn splash(&self) {
        self.play(Tone::noise(0.9, 0.5));
    }

    /// The camera's shutter.
    pub fn shutter(&self) {
        self.play(Tone::click());
    }

    /// A tether warning (strain high, or snagged).
    pub fn warning(&self) {
        self.play(Tone::beep(880.0, 0.18));
    }
}

/// A cheap deterministic noise source for the synthesis.
struct Noise(u32);

impl Noise {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (self.0 >> 8) as f32 / (1u32 << 23) as f32 - 1.0
    }
}

/// The thrusters' hum: two harmonics and a little wash, pitch and level
/// rising with thrust, smoothed over ~50 ms so changes never click.
struct Hum {
    level: Arc<AtomicU32>,
    smooth: f32,
    phase: f32,
    noise: Noise,
    low: f32,
}

impl Hum {
    fn new(level: Arc<AtomicU32>) -> Self {
        Self {
            level,
            smooth: 0.0,
            phase: 0.0,
            noise: Noise(7),
            low: 0.0,
        }
    }
}

impl Iterator for Hum {
    type Item = f32;
    fn next(&mut self) -> Option<f32> {
        let target = f32::from_bits(self.level.load(Ordering::Relaxed));
        self.smooth += (target - self.smooth) * (1.0 / (0.05 * RATE_HZ as f32));
        let f = 90.0 + 90.0 * self.smooth;
        self.phase = (self.phase + f / RATE_HZ as f32).fract();
        self.low += 0.05 * (self.noise.next() - self.low);
        let s = 0.5 * (TAU * self.phase).sin() + 0.25 * (2.0 * TAU * self.phase).sin() + self.low;
        Some(0.25 * self.smooth * s)
    }
}

impl Source for Hum {
    fn current_span_len(&self) -> Option<usize> {
        None
    }
    fn channels(&self) -> rodio::ChannelCount {
        NonZero::<u16>::MIN
    }
    fn sample_rate(&self) -> rodio::SampleRate {
        NonZero::new(RATE_HZ).unwrap_or(NonZero::<u32>::MIN)
    }
    fn total_duration(&self) -> Option<Duration> {
        None
    }
}

/// A short sound: a tone or noise under an exponential decay.
struct Tone {
    frequency_hz: f32,
    noise: Option<Noise>,
    decay_s: f32,
    samples_left: usize,
    t: usize,
    gain: f32,
}

impl Tone {
    fn beep(frequency_hz: f32, length_s: f32) -> Self {
        Self {
            frequency_hz,
            noise: None,
            decay_s: length_s,
            samples_left: (length_s * RATE_HZ as f32) as usize,
            t: 0,
            gain: 0.3,
        }
    }

    fn noise(length_s: f32, decay_s: f32) -> Self {
        Self {
            frequency_hz: 0.0,
            noise: Some(Noise(11)),
            decay_s,
            samples_left: (length_s * RATE_HZ as f32) as usize,
            t: 0,
            gain: 0.5,
        }
    }

    fn click() -> Self {
        Self {
            decay_s: 0.012,
            ..Self::noise(0.08, 0.012)
        }
    }

    fn with_gain(mut self, gain: f32) -> Self {
        self.gain *= gain;
        self
    }
}

impl Iterator for Tone {
    type Item = f32;
    fn next(&mut self) -> Option<f32> {
        if self.samples_left == 0 {
            return None;
        }
        self.samples_left -= 1;
        let t = self.t as f32 / RATE_HZ as f32;
        self.t += 1;
        let envelope = (-t / self.decay_s).exp();
        let s = match &mut self.noise {
            Some(n) => n.next(),
            None => (TAU * self.frequency_hz * t).sin(),
        };
        Some(self.gain * envelope * s)
    }
}

impl Source for Tone {
    fn current_span_len(&self) -> Option<usize> {
        Some(self.samples_left)
    }
    fn channels(&self) -> rodio::ChannelCount {
        NonZero::<u16>::MIN
    }
    fn sample_rate(&self) -> rodio::SampleRate {
        NonZero::new(RATE_HZ).unwrap_or(NonZero::<u32>::MIN)
    }
    fn total_duration(&self) -> Option<Duration> {
        Some(Duration::from_secs_f32(
            self.samples_left as f32 / RATE_HZ as f32,
        ))
    }
}
