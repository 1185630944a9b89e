//! The player's settings: launch choices, video, controls, audio and HUD.
//!
//! Stored as TOML by [`SettingsStore`](crate::SettingsStore). Every field
//! has a default (`#[serde(default)]`), so a file from an older version, or
//! one the player trimmed by hand, still loads; unknown fields are ignored so
//! a newer file loads in an older game.

use serde::{Deserialize, Serialize};

use crate::input_map::InputSettings;
use roview_ocean::Quality;

/// Which HUD panels are shown; all on by default so a new pilot sees
/// everything, and can hide what they have learnt.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct HudToggles {
    /// Depth, heading, speed and attitude readouts.
    pub telemetry: bool,
    /// The mission panel: points captured and score.
    pub mission: bool,
    /// The browser video-stream status.
    pub stream: bool,
    /// The camera reticle.
    pub reticle: bool,
    /// Tether paid out and its tension.
    pub tether: bool,
    /// The control guide of the active input device.
    pub controls: bool,
}

impl Default for HudToggles {
    fn default() -> Self {
        Self {
            telemetry: true,
            mission: true,
            stream: true,
            reticle: true,
            tether: true,
            controls: true,
        }
    }
}

/// The camera a dive is flown on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PilotCamera {
    /// The vehicle seen from behind and above.
    Chase,
    /// The vehicle's own camera, as a real pilot flies.
    #[default]
    Fpv,
    /// A camera circling the vehicle.
    Orbit,
}

impl PilotCamera {
    /// The next in the pilot's "camera view" cycle: chase, orbit, FPV.
    pub fn next(self) -> Self {
        match self {
            Self::Chase => Self::Orbit,
            Self::Orbit => Self::Fpv,
            Self::Fpv => Self::Chase,
        }
    }
}

/// Everything the player can choose, as stored in `settings.toml`.
///
/// Values read from a file may be out of range; [`Settings::validated`]
/// brings them back and says what it changed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The vessel to inspect, by file stem under `assets/vessels/`:
    /// "harbour-tug", the smallest hull, for a first dive.
    pub vessel: String,
    /// Horizontal visibility of the water, m, 5–35: 15 m, a fair day in a
    /// harbour (5 m is a murky estuary, 35 m open coastal water).
    pub visibility_m: f64,
    /// Level of Fouling on the hull, 0–5 (Floerl et al. 2005): 2, weed and
    /// grass on 1–5% of the surface, enough to see without hiding the
    /// fittings. See [`fouling_description`]. Any whole number in the
    /// file is read (saturating at 255), so 300 is clamped like 200 rather
    /// than losing the whole file.
    #[serde(deserialize_with = "saturating_u8")]
    pub fouling_lof: u8,
    /// Tidal current, knots, 0–2: 0.2 kn, a slack-water harbour, felt but
    /// not fought.
    pub current_kn: f64,
    /// Rendering quality preset: medium.
    pub quality: Quality,
    /// Wait for the display's refresh: on, so the GPU does not run flat out.
    pub vsync: bool,
    /// Hold 30 frames a second in a dive by drawing the scene at down to
    /// 0.6 of the preset's resolution while the machine falls behind
    /// (`roview_render::resolution`): on, since the stick's feel needs the
    /// frame rate more than the picture needs its last pixels; off draws
    /// at the preset's resolution whatever the frame rate.
    pub dynamic_resolution: bool,
    /// Start in fullscreen: off, so the first launch does not take over the
    /// screen.
    pub fullscreen: bool,
    /// Gamepad stick dead zone as a fraction of full deflection, 0–0.5: 0.1,
    /// above the rest drift of a worn stick.
    pub dead_zone: f64,
    /// Squared stick response `s·|s|` for fine control near centre: on,
    /// since inspection is flown mostly at small deflections.
    pub squared_response: bool,
    /// Heading hold at neutral yaw stick: on, as inspection ROVs' pilots
    /// fly (the vehicle keeps the heading it settled on against current);
    /// off leaves only the rate damping, and the heading wanders.
    pub heading_hold: bool,
    /// Depth hold at neutral heave stick: on, as inspection ROVs' pilots
    /// mostly fly (the vehicle stays at the depth it stopped at against
    /// its slight negative trim); off, a released stick leaves the
    /// vehicle to settle, sinking gently.
    pub depth_hold: bool,
    /// The camera flown once the vehicle is in the water and the pilot
    /// has control (the launch from the quay is watched on the chase
    /// camera): the one the pilot last chose (the camera-view button
    /// cycles chase, orbit, FPV); the vehicle's own camera at first, as a
    /// real pilot flies.
    pub camera: PilotCamera,
    /// Master volume, 0–1: 0.8, leaving headroom.
    pub volume: f64,
    /// Sound off.
    pub muted: bool,
    /// HUD panels shown.
    pub hud: HudToggles,
    /// Whose record the dives go into (the launch menu's trainee); empty:
    /// nobody's.
    pub trainee: String,
}

/// The longest trainee name, characters (the record's bound).
pub const TRAINEE_NAME_MAX_CHARS: usize = 64;

impl Default for Settings {
    fn default() -> Self {
        Self {
            vessel: "harbour-tug".to_owned(),
            visibility_m: 15.0,
            fouling_lof: 2,
            current_kn: 0.2,
            quality: Quality::Medium,
            vsync: true,
            dynamic_resolution: true,
            fullscreen: false,
            dead_zone: 0.1,
            squared_response: true,
            heading_hold: true,
            depth_hold: true,
            camera: PilotCamera::Fpv,
            volume: 0.8,
            muted: false,
            hud: HudToggles::default(),
            trainee: String::new(),
        }
    }
}

/// Bounds of visibility, m: the launch menu's slider.
pub const VISIBILITY_RANGE_M: (f64, f64) = (5.0, 35.0);
/// Highest Level of Fouling.
pub const FOULING_LOF_MAX: u8 = 5;
/// Bounds of the tidal current, knots.
pub const CURRENT_RANGE_KN: (f64, f64) = (0.0, 2.0);
/// Bounds of the dead zone: above half a stick the stick is useless.
pub const DEAD_ZONE_RANGE: (f64, f64) = (0.0, 0.5);
/// A whole number of any size, saturated into a `u8` (the bound check
/// that follows clamps it and warns).
fn saturating_u8<'de, D: serde::Deserializer<'de>>(d: D) -> Result<u8, D::Error> {
    let v = i64::deserialize(d)?;
    Ok(v.clamp(0, u8::MAX as i64) as u8)
}

/// Bounds of the volume.
pub const VOLUME_RANGE: (f64, f64) = (0.0, 1.0);

impl Settings {
    /// These settings with every out-of-range value clamped to its bound (a
    /// non-finite number takes its default), and one warning per change
    /// naming the field, so a hand-edited file never crashes the game or
    /// silently plays differently from what it says.
    pub fn validated(self) -> (Settings, Vec<String>) {
        let defaults = Settings::default();
        let mut warnings = Vec::new();
        let mut s = self;
        s.visibility_m = clamp_field(
            "visibility_m",
            s.visibility_m,
            VISIBILITY_RANGE_M,
            defaults.visibility_m,
            &mut warnings,
        );
        s.current_kn = clamp_field(
            "current_kn",
            s.current_kn,
            CURRENT_RANGE_KN,
            defaults.current_kn,
            &mut warnings,
        );
        s.dead_zone = clamp_field(
            "dead_zone",
            s.dead_zone,
            DEAD_ZONE_RANGE,
            defaults.dead_zone,
            &mut warnings,
        );
        s.volume = clamp_field(
            "volume",
            s.volume,
            VOLUME_RANGE,
            defaults.volume,
            &mut warnings,
        );
        if s.fouling_lof > FOULING_LOF_MAX {
            warnings.push(format!(
                "fouling_lof = {} is above the highest Level of Fouling; using {FOULING_LOF_MAX}",
                s.fouling_lof
            ));
            s.fouling_lof = FOULING_LOF_MAX;
        }
        if s.vessel.trim().is_empty() {
            warnings.push(format!("vessel is empty; using \"{}\"", defaults.vessel));
            s.vessel = defaults.vessel;
        }
        let name = s.trainee.trim();
        if name.chars().count() > TRAINEE_NAME_MAX_CHARS || name.chars().any(char::is_control) {
            warnings.push(format!(
                "trainee: a name is at most {TRAINEE_NAME_MAX_CHARS} printable characters; cleared"
            ));
            s.trainee = String::new();
        } else {
            s.trainee = name.to_owned();
        }
        (s, warnings)
    }

    /// The input mapper's part of the settings.
    pub fn input_settings(&self) -> InputSettings {
        InputSettings {
            dead_zone: self.dead_zone,
            squared_response: self.squared_response,
        }
    }
}

fn clamp_field(
    name: &str,
    value: f64,
    (lo, hi): (f64, f64),
    default: f64,
    warnings: &mut Vec<String>,
) -> f64 {
    if !value.is_finite() {
        warnings.push(format!("{name} = {value} is not a number; using {default}"));
        default
    } else if value < lo {
        warnings.push(format!("{name} = {value} is below {lo}; using {lo}"));
        lo
    } else if value > hi {
        warnings.push(format!("{name} = {value} is above {hi}; using {hi}"));
        hi
    } else {
        value
    }
}

/// The launch menu's line for a Level of Fouling: the Floerl et al. (2005)
/// percent cover with the simplified Fouling Rating tier of that level
/// (reference anchors, "Fouling scales"). Levels above 5 read as 5.
pub fn fouling_description(lof: u8) -> &'static str {
    match lof {
        0 => "LoF 0: clean, no visible fouling",
        1 => "LoF 1: slime film only",
        2 => "LoF 2: weed and grass on 1–5% of the hull",
        3 => "LoF 3: light barnacles and tubeworms on 6–15% of the hull",
        4 => "LoF 4: heavy calcareous growth on 16–40% of the hull",
        _ => "LoF 5: composite growth on 41–100% of the hull",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_in_range_and_validate_without_warnings() {
        let (s, warnings) = Settings::default().validated();
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(s, Settings::default());
    }

    #[test]
    fn out_of_range_values_are_clamped_with_a_warning_naming_each_field() {
        let s = Settings {
            visibility_m: 80.0,
            fouling_lof: 9,
            current_kn: -1.0,
            dead_zone: 0.9,
            volume: f64::NAN,
            vessel: " ".to_owned(),
            ..Settings::default()
        };
        let (s, warnings) = s.validated();
        assert_eq!(s.visibility_m, 35.0);
        assert_eq!(s.fouling_lof, 5);
        assert_eq!(s.current_kn, 0.0);
        assert_eq!(s.dead_zone, 0.5);
        assert_eq!(s.volume, 0.8);
        assert_eq!(s.vessel, "harbour-tug");
        assert_eq!(warnings.len(), 6, "{warnings:?}");
        for field in [
            "visibility_m",
            "fouling_lof",
            "current_kn",
            "dead_zone",
            "volume",
            "vessel",
        ] {
            assert!(
                warnings.iter().any(|w| w.starts_with(field)),
                "no warning names {field}: {warnings:?}"
            );
        }
    }

    #[test]
    fn in_range_values_are_kept() {
        let s = Settings {
            visibility_m: 5.0,
            current_kn: 2.0,
            dead_zone: 0.0,
            volume: 1.0,
            fouling_lof: 5,
            ..Settings::default()
        };
        let (v, warnings) = s.clone().validated();
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(v, s);
    }

    #[test]
    fn quality_is_written_lowercase_and_missing_fields_take_defaults() {
        let text = toml::to_string(&Settings {
            quality: Quality::High,
            ..Settings::default()
        })
        .unwrap();
        assert!(text.contains("quality = \"high\""), "{text}");
        let partial: Settings =
            toml::from_str("visibility_m = 7.5\n[hud]\nreticle = false\n").unwrap();
        assert_eq!(partial.visibility_m, 7.5);
        assert!(!partial.hud.reticle);
        assert!(partial.hud.telemetry);
        assert_eq!(partial.vessel, "harbour-tug");
        assert_eq!(partial.quality, Quality::Medium);
    }

    #[test]
    fn the_camera_is_written_lowercase_and_cycles_through_all_three() {
        let text = toml::to_string(&Settings {
            camera: PilotCamera::Fpv,
            ..Settings::default()
        })
        .unwrap();
        assert!(text.contains("camera = \"fpv\""), "{text}");
        let read: Settings = toml::from_str("camera = \"orbit\"\n").unwrap();
        assert_eq!(read.camera, PilotCamera::Orbit);
        assert_eq!(Settings::default().camera, PilotCamera::Fpv);
        let mut seen = vec![PilotCamera::Chase];
        for _ in 0..3 {
            seen.push(seen.last().unwrap().next());
        }
        assert_eq!(
            seen,
            [
                PilotCamera::Chase,
                PilotCamera::Orbit,
                PilotCamera::Fpv,
                PilotCamera::Chase
            ]
        );
        assert!(toml::from_str::<Settings>("camera = \"periscope\"\n").is_err());
    }

    #[test]
    fn unknown_fields_are_ignored() {
        let s: Settings =
            toml::from_str("future_option = 3\nvolume = 0.3\n[hud]\nminimap = true\n").unwrap();
        assert_eq!(s.volume, 0.3);
        assert_eq!(s.hud, HudToggles::default());
    }

    #[test]
    fn fouling_descriptions_follow_the_fouling_rating_tiers() {
        assert!(fouling_description(0).contains("clean"));
        assert!(fouling_description(1).contains("slime"));
        assert!(fouling_description(2).contains("weed"));
        assert!(fouling_description(3).contains("barnacles"));
        assert!(fouling_description(4).contains("calcareous"));
        assert!(fouling_description(5).contains("composite"));
        assert_eq!(fouling_description(7), fouling_description(5));
    }

    #[test]
    fn input_settings_carry_dead_zone_and_response() {
        let s = Settings {
            dead_zone: 0.25,
            squared_response: false,
            ..Settings::default()
        };
        let i = s.input_settings();
        assert_eq!(i.dead_zone, 0.25);
        assert!(!i.squared_response);
    }
}
