//! Keyboard and gamepad to stick commands and actions.
//!
//! | control | keyboard | gamepad |
//! |---|---|---|
//! | surge (forward +) | W / S | left stick Y |
//! | yaw (+ to starboard) | D / A | left stick X |
//! | heave (+ up) | R / F | right stick Y |
//! | sway (+ to starboard) | E / Q | right stick X |
//! | fine control (half-rate keys) | hold Left Shift | (the stick is analogue) |
//! | capture | Space | South (A) |
//! | lights | L | North (Y) |
//! | pay out tether (held) | PageUp | Right bumper |
//! | reel in tether (held) | PageDown | Left bumper |
//! | next camera | C | West (X) |
//! | pause | Escape or P | Start |
//! | toggle HUD | H | Select |
//! | fullscreen | F11 | — |
//! | camera tilt up / down (held) | Up / Down | D-pad up / down |
//! | centre camera tilt | Home | right stick click |
//!
//! Stick axes are in gilrs's convention (+X right, +Y up), so pushing the
//! left stick away from the player flies forward and pushing it right turns
//! to starboard, the signs of [`Sticks`]. The right-stick click for centring
//! the tilt is not in the original brief; it is the one spare control a
//! gamepad pilot can reach without letting go of the sticks.
//!
//! Gamepad shaping happens here, not in the pilot law: leave
//! `PilotParameters::squared_response` off when feeding these sticks to
//! `PilotLaw`, or the response is squared twice.

use std::collections::HashSet;

use roview_marine::Sticks;

use crate::input_event::{GamepadAxis, GamepadButton, InputEvent, Key};

/// Camera tilt rate while a tilt control is held, °/s: 30 °/s crosses the
/// ±45° range in 3 s, quick enough to look at a propeller, slow enough to
/// stop on it.
pub const TILT_RATE_DEG_S: f64 = 30.0;

/// Camera tilt limit either way, degrees: ±45°, the pan-tilt unit of a
/// light inspection-class ROV.
pub const TILT_LIMIT_DEG: f64 = 45.0;

/// Keyboard deflection while Left Shift is held: half, for creeping up on a
/// fitting with a binary input.
pub const FINE_KEYBOARD_DEFLECTION: f64 = 0.5;

/// An axis must move past this (or the dead zone, whichever is larger) to
/// make the gamepad the active device, so a drifting stick with the dead
/// zone set to 0 does not keep switching the HUD's control guide.
pub const GAMEPAD_ACTIVITY_THRESHOLD: f64 = 0.1;

/// The largest dead zone the mapper accepts: at 1 the rescale divides by 0.
const DEAD_ZONE_MAX: f64 = 0.95;

/// The controls part of the settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputSettings {
    /// Stick dead zone as a fraction of full deflection (0.1 by default,
    /// see [`Settings::dead_zone`](crate::Settings::dead_zone)).
    pub dead_zone: f64,
    /// Squared stick response `s·|s|` on the gamepad.
    pub squared_response: bool,
}

impl Default for InputSettings {
    fn default() -> Self {
        Self {
            dead_zone: 0.1,
            squared_response: true,
        }
    }
}

/// A discrete command, emitted once on the press (key auto-repeat and a
/// button already held emit nothing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Action {
    /// Take a photograph.
    Capture,
    /// Lamps on or off.
    ToggleLights,
    /// Pay-out pressed; while it is held [`InputMapper::reel`] says so.
    PayOut,
    /// Reel-in pressed; while it is held [`InputMapper::reel`] says so.
    ReelIn,
    /// Switch to the next camera.
    NextCamera,
    /// Pause (or back out of the pause menu).
    Pause,
    /// Show or hide the HUD.
    ToggleHud,
    /// Fullscreen on or off.
    ToggleFullscreen,
    /// Tilt-up pressed; the mapper integrates the tilt itself while held.
    TiltUp,
    /// Tilt-down pressed; the mapper integrates the tilt itself while held.
    TiltDown,
    /// The tilt was re-centred to 0.
    CentreTilt,
    /// Heading hold on or off.
    ToggleHeadingHold,
    /// Depth hold on or off.
    ToggleDepthHold,
    /// The imaging sonar's fan on the HUD, or off.
    ToggleSonar,
    /// The sonar fan's next size on the HUD.
    SonarSize,
    /// The sonar's next shorter range.
    SonarRangeIn,
    /// The sonar's next longer range.
    SonarRangeOut,
    /// The sonar's range: the next longer, from the longest back to the
    /// shortest (a gamepad's one button).
    SonarRangeCycle,
    /// The sonar's gain down a step.
    SonarGainDown,
    /// The sonar's gain up a step.
    SonarGainUp,
}

/// What the tether winch is asked to do now.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ReelHeld {
    /// Neither held, or both (they cancel).
    #[default]
    Hold,
    /// Pay out.
    PayOut,
    /// Reel in.
    ReelIn,
}

/// The device the pilot is using, for the HUD's control guide.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum Device {
    /// Keyboard.
    #[default]
    Keyboard,
    /// A gamepad, by name.
    Gamepad {
        /// As the system names it.
        name: String,
    },
}

/// The state of every control, from the events so far.
#[derive(Clone, Debug)]
pub struct InputMapper {
    settings: InputSettings,
    keys: HashSet<Key>,
    buttons: HashSet<GamepadButton>,
    /// Raw axis values, indexed by [`GamepadAxis::index`].
    axes: [f64; 6],
    tilt_deg: f64,
    device: Device,
    gamepad_name: Option<String>,
}

impl InputMapper {
    /// A mapper with nothing held, the keyboard active and the tilt centred.
    /// The dead zone is kept within 0..0.95.
    pub fn new(settings: InputSettings) -> Self {
        Self {
            settings: sanitized(settings),
            keys: HashSet::new(),
            buttons: HashSet::new(),
            axes: [0.0; 6],
            tilt_deg: 0.0,
            device: Device::Keyboard,
            gamepad_name: None,
        }
    }

    /// New control settings (from the settings panel), keeping what is held.
    pub fn set_settings(&mut self, settings: InputSettings) {
        self.settings = sanitized(settings);
    }

    /// The settings in use.
    pub fn settings(&self) -> InputSettings {
        self.settings
    }

    /// Takes one event; returns the actions it triggers.
    pub fn handle(&mut self, event: &InputEvent) -> Vec<Action> {
        let mut actions = Vec::new();
        match event {
            InputEvent::Key { key, pressed: true } => {
                self.device = Device::Keyboard;
                if self.keys.insert(*key)
                    && let Some(action) = key_action(*key)
                {
                    self.press(action, &mut actions);
                }
            }
            InputEvent::Key {
                key,
                pressed: false,
            } => {
                self.keys.remove(key);
            }
            InputEvent::Button {
                button,
                pressed: true,
            } => {
                self.device = self.gamepad_device();
                if self.buttons.insert(*button)
                    && let Some(action) = button_action(*button)
                {
                    self.press(action, &mut actions);
                }
            }
            InputEvent::Button {
                button,
                pressed: false,
            } => {
                self.buttons.remove(button);
            }
            InputEvent::Axis { axis, value } => {
                let value = if value.is_finite() {
                    value.clamp(-1.0, 1.0)
                } else {
                    0.0
                };
                self.axes[axis.index()] = value;
                let threshold = self.settings.dead_zone.max(GAMEPAD_ACTIVITY_THRESHOLD);
                if value.abs() > threshold {
                    self.device = self.gamepad_device();
                }
            }
            InputEvent::GamepadConnected { name } => {
                self.gamepad_name = Some(name.clone());
                self.device = self.gamepad_device();
            }
            InputEvent::GamepadDisconnected => {
                // The vehicle must not keep flying on a stale stick.
                self.axes = [0.0; 6];
                self.buttons.clear();
                self.gamepad_name = None;
                self.device = Device::Keyboard;
            }
        }
        actions
    }

    /// Releases every key and button and centres the sticks, e.g. when the
    /// window loses focus and the key-up events will never arrive.
    pub fn release_all(&mut self) {
        self.keys.clear();
        self.buttons.clear();
        self.axes = [0.0; 6];
    }

    /// Advances held controls by `dt_s` of sim time: the camera tilt moves
    /// at [`TILT_RATE_DEG_S`] while tilt up or down is held, within
    /// ±[`TILT_LIMIT_DEG`]. A non-positive or non-finite step does nothing.
    pub fn advance(&mut self, dt_s: f64) {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return;
        }
        let up = self.keys.contains(&Key::Up) || self.buttons.contains(&GamepadButton::DPadUp);
        let down =
            self.keys.contains(&Key::Down) || self.buttons.contains(&GamepadButton::DPadDown);
        let direction = f64::from(i8::from(up) - i8::from(down));
        self.tilt_deg = (self.tilt_deg + direction * TILT_RATE_DEG_S * dt_s)
            .clamp(-TILT_LIMIT_DEG, TILT_LIMIT_DEG);
    }

    /// The camera tilt, degrees, + up.
    pub fn camera_tilt_deg(&self) -> f64 {
        self.tilt_deg
    }

    /// The stick command: keyboard and gamepad merged per axis, the larger
    /// magnitude winning, so either device can fly at any time.
    pub fn sticks(&self) -> Sticks {
        let keyboard = self.keyboard_sticks();
        let gamepad = self.gamepad_sticks();
        let merge = |k: f64, g: f64| if g.abs() > k.abs() { g } else { k };
        Sticks {
            surge: merge(keyboard.surge, gamepad.surge),
            sway: merge(keyboard.sway, gamepad.sway),
            heave: merge(keyboard.heave, gamepad.heave),
            yaw: merge(keyboard.yaw, gamepad.yaw),
        }
    }

    /// The keyboard's share of [`sticks`](Self::sticks): ±1 per held key,
    /// ±0.5 with Left Shift, 0 when both keys of an axis are held.
    pub fn keyboard_sticks(&self) -> Sticks {
        let scale = if self.keys.contains(&Key::ShiftLeft) {
            FINE_KEYBOARD_DEFLECTION
        } else {
            1.0
        };
        let axis = |plus: Key, minus: Key| {
            let d = i8::from(self.keys.contains(&plus)) - i8::from(self.keys.contains(&minus));
            scale * f64::from(d)
        };
        Sticks {
            surge: axis(Key::W, Key::S),
            sway: axis(Key::E, Key::Q),
            heave: axis(Key::R, Key::F),
            yaw: axis(Key::D, Key::A),
        }
    }

    /// The gamepad's share of [`sticks`](Self::sticks), shaped by
    /// [`shape_axis`].
    pub fn gamepad_sticks(&self) -> Sticks {
        let s = |axis: GamepadAxis| {
            shape_axis(
                self.axes[axis.index()],
                self.settings.dead_zone,
                self.settings.squared_response,
            )
        };
        Sticks {
            surge: s(GamepadAxis::LeftStickY),
            sway: s(GamepadAxis::RightStickX),
            heave: s(GamepadAxis::RightStickY),
            yaw: s(GamepadAxis::LeftStickX),
        }
    }

    /// The tether winch command from the held pay-out and reel-in controls
    /// of either device.
    pub fn reel(&self) -> ReelHeld {
        let out =
            self.keys.contains(&Key::PageUp) || self.buttons.contains(&GamepadButton::RightBumper);
        let reel_in =
            self.keys.contains(&Key::PageDown) || self.buttons.contains(&GamepadButton::LeftBumper);
        match (out, reel_in) {
            (true, false) => ReelHeld::PayOut,
            (false, true) => ReelHeld::ReelIn,
            _ => ReelHeld::Hold,
        }
    }

    /// The device of the most recent deliberate input (a key, a button, an
    /// axis past the dead zone, or a gamepad plugged in).
    pub fn active_device(&self) -> &Device {
        &self.device
    }

    fn gamepad_device(&self) -> Device {
        Device::Gamepad {
            name: self
                .gamepad_name
                .clone()
                .unwrap_or_else(|| "Gamepad".to_owned()),
        }
    }

    fn press(&mut self, action: Action, actions: &mut Vec<Action>) {
        if action == Action::CentreTilt {
            self.tilt_deg = 0.0;
        }
        actions.push(action);
    }
}

fn sanitized(settings: InputSettings) -> InputSettings {
    let dead_zone = if settings.dead_zone.is_finite() {
        settings.dead_zone.clamp(0.0, DEAD_ZONE_MAX)
    } else {
        InputSettings::default().dead_zone
    };
    InputSettings {
        dead_zone,
        ..settings
    }
}

fn key_action(key: Key) -> Option<Action> {
    Some(match key {
        Key::Space => Action::Capture,
        Key::L => Action::ToggleLights,
        Key::PageUp => Action::PayOut,
        Key::PageDown => Action::ReelIn,
        Key::C => Action::NextCamera,
        Key::Escape | Key::P => Action::Pause,
        Key::H => Action::ToggleHud,
        Key::F11 => Action::ToggleFullscreen,
        Key::Up => Action::TiltUp,
        Key::Down => Action::TiltDown,
        Key::Home => Action::CentreTilt,
        Key::G => Action::ToggleHeadingHold,
        Key::T => Action::ToggleDepthHold,
        Key::V => Action::ToggleSonar,
        Key::B => Action::SonarSize,
        Key::BracketLeft => Action::SonarRangeIn,
        Key::BracketRight => Action::SonarRangeOut,
        Key::Minus => Action::SonarGainDown,
        Key::Equal => Action::SonarGainUp,
        _ => return None,
    })
}

fn button_action(button: GamepadButton) -> Option<Action> {
    Some(match button {
        GamepadButton::South => Action::Capture,
        GamepadButton::North => Action::ToggleLights,
        GamepadButton::RightBumper => Action::PayOut,
        GamepadButton::LeftBumper => Action::ReelIn,
        GamepadButton::West => Action::NextCamera,
        GamepadButton::Start => Action::Pause,
        GamepadButton::Select => Action::ToggleHud,
        GamepadButton::DPadUp => Action::TiltUp,
        GamepadButton::DPadDown => Action::TiltDown,
        GamepadButton::RightThumb => Action::CentreTilt,
        GamepadButton::LeftThumb => Action::ToggleHeadingHold,
        GamepadButton::East => Action::ToggleDepthHold,
        GamepadButton::DPadRight => Action::ToggleSonar,
        GamepadButton::DPadLeft => Action::SonarRangeCycle,
        _ => return None,
    })
}

/// One stick axis shaped for flying: per-axis (not radial) dead zone, so
/// noise on one axis never leaks a small yaw into a straight run; inside
/// it 0, outside rescaled `(|s| − dz)/(1 − dz)` with the sign of `s`, so
/// the output is continuous at the edge and still reaches 1; then `s·|s|`
/// when `squared`; clamped to −1..1. A non-finite input reads as 0.
pub fn shape_axis(value: f64, dead_zone: f64, squared: bool) -> f64 {
    if !value.is_finite() {
        return 0.0;
    }
    let dz = if dead_zone.is_finite() {
        dead_zone.clamp(0.0, DEAD_ZONE_MAX)
    } else {
        0.0
    };
    let magnitude = value.abs().min(1.0);
    if magnitude < dz {
        return 0.0;
    }
    let rescaled = (magnitude - dz) / (1.0 - dz);
    let shaped = if squared {
        rescaled * rescaled
    } else {
        rescaled
    };
    (shaped * value.signum()).clamp(-1.0, 1.0)
}

/// The HUD's control guide for `device`: (control, what it does).
pub fn control_guide(device: &Device) -> Vec<(&'static str, &'static str)> {
    match device {
        Device::Keyboard => vec![
            ("W / S", "forward / back"),
            ("A / D", "turn to port / starboard"),
            ("R / F", "up / down"),
            ("Q / E", "slide to port / starboard"),
            ("Left Shift", "fine control (half rate)"),
            ("Up / Down", "tilt camera"),
            ("Home", "centre camera"),
            ("Space", "capture"),
            ("L", "lights"),
            ("G", "heading hold"),
            ("T", "depth hold"),
            ("V / B", "sonar / its size"),
            ("[ / ]", "sonar range"),
            ("- / =", "sonar gain"),
            ("PageUp / PageDown", "pay out / reel in tether"),
            ("C", "next camera"),
            ("H", "hide HUD"),
            ("F11", "fullscreen"),
            ("Esc / P", "pause"),
        ],
        Device::Gamepad { .. } => vec![
            ("Left stick", "forward / back, turn"),
            ("Right stick", "up / down, slide"),
            ("D-pad up / down", "tilt camera"),
            ("Right stick click", "centre camera"),
            ("A", "capture"),
            ("Y", "lights"),
            ("Left stick click", "heading hold"),
            ("B", "depth hold"),
            ("D-pad right / left", "sonar / its range"),
            ("RB / LB", "pay out / reel in tether"),
            ("X", "next camera"),
            ("Select", "hide HUD"),
            ("Start", "pause"),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mapper() -> InputMapper {
        InputMapper::new(InputSettings {
            dead_zone: 0.1,
            squared_response: false,
        })
    }

    fn key(key: Key, pressed: bool) -> InputEvent {
        InputEvent::Key { key, pressed }
    }

    fn button(button: GamepadButton, pressed: bool) -> InputEvent {
        InputEvent::Button { button, pressed }
    }

    fn axis(axis: GamepadAxis, value: f64) -> InputEvent {
        InputEvent::Axis { axis, value }
    }

    fn feed(m: &mut InputMapper, events: &[InputEvent]) -> Vec<Action> {
        events.iter().flat_map(|e| m.handle(e)).collect()
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn keyboard_keys_fly_each_axis_with_the_sticks_signs() {
        let cases = [
            (
                Key::W,
                Sticks {
                    surge: 1.0,
                    ..Sticks::default()
                },
            ),
            (
                Key::S,
                Sticks {
                    surge: -1.0,
                    ..Sticks::default()
                },
            ),
            (
                Key::D,
                Sticks {
                    yaw: 1.0,
                    ..Sticks::default()
                },
            ),
            (
                Key::A,
                Sticks {
                    yaw: -1.0,
                    ..Sticks::default()
                },
            ),
            (
                Key::R,
                Sticks {
                    heave: 1.0,
                    ..Sticks::default()
                },
            ),
            (
                Key::F,
                Sticks {
                    heave: -1.0,
                    ..Sticks::default()
                },
            ),
            (
                Key::E,
                Sticks {
                    sway: 1.0,
                    ..Sticks::default()
                },
            ),
            (
                Key::Q,
                Sticks {
                    sway: -1.0,
                    ..Sticks::default()
                },
            ),
        ];
        for (k, expected) in cases {
            let mut m = mapper();
            assert!(m.handle(&key(k, true)).is_empty());
            assert_eq!(m.sticks(), expected, "{k:?}");
            m.handle(&key(k, false));
            assert_eq!(m.sticks(), Sticks::default(), "{k:?} released");
        }
    }

    #[test]
    fn shift_halves_keys_and_opposite_keys_cancel() {
        let mut m = mapper();
        feed(
            &mut m,
            &[
                key(Key::ShiftLeft, true),
                key(Key::W, true),
                key(Key::A, true),
            ],
        );
        assert_eq!(m.sticks().surge, 0.5);
        assert_eq!(m.sticks().yaw, -0.5);
        feed(&mut m, &[key(Key::ShiftLeft, false), key(Key::D, true)]);
        assert_eq!(m.sticks().surge, 1.0);
        assert_eq!(m.sticks().yaw, 0.0);
    }

    #[test]
    fn gamepad_sticks_map_to_surge_yaw_heave_sway() {
        let mut m = mapper();
        feed(
            &mut m,
            &[
                axis(GamepadAxis::LeftStickY, 1.0),
                axis(GamepadAxis::LeftStickX, -1.0),
                axis(GamepadAxis::RightStickY, -1.0),
                axis(GamepadAxis::RightStickX, 1.0),
            ],
        );
        assert_eq!(
            m.sticks(),
            Sticks {
                surge: 1.0,
                sway: 1.0,
                heave: -1.0,
                yaw: -1.0
            }
        );
    }

    #[test]
    fn keys_emit_their_actions_once_per_press() {
        let mut m = mapper();
        let cases = [
            (Key::Space, Action::Capture),
            (Key::L, Action::ToggleLights),
            (Key::PageUp, Action::PayOut),
            (Key::PageDown, Action::ReelIn),
            (Key::C, Action::NextCamera),
            (Key::Escape, Action::Pause),
            (Key::P, Action::Pause),
            (Key::H, Action::ToggleHud),
            (Key::F11, Action::ToggleFullscreen),
            (Key::Up, Action::TiltUp),
            (Key::Down, Action::TiltDown),
            (Key::Home, Action::CentreTilt),
            (Key::V, Action::ToggleSonar),
            (Key::B, Action::SonarSize),
            (Key::BracketLeft, Action::SonarRangeIn),
            (Key::BracketRight, Action::SonarRangeOut),
            (Key::Minus, Action::SonarGainDown),
            (Key::Equal, Action::SonarGainUp),
            (Key::G, Action::ToggleHeadingHold),
            (Key::T, Action::ToggleDepthHold),
        ];
        for (k, action) in cases {
            assert_eq!(m.handle(&key(k, true)), vec![action], "{k:?}");
            // Auto-repeat emits nothing more.
            assert!(m.handle(&key(k, true)).is_empty(), "{k:?} repeat");
            assert!(m.handle(&key(k, false)).is_empty());
            assert_eq!(m.handle(&key(k, true)), vec![action], "{k:?} again");
            m.handle(&key(k, false));
        }
        assert!(m.handle(&key(Key::Other, true)).is_empty());
        assert!(m.handle(&key(Key::W, true)).is_empty());
    }

    #[test]
    fn buttons_emit_their_actions_once_per_press() {
        let mut m = mapper();
        let cases = [
            (GamepadButton::South, Action::Capture),
            (GamepadButton::North, Action::ToggleLights),
            (GamepadButton::RightBumper, Action::PayOut),
            (GamepadButton::LeftBumper, Action::ReelIn),
            (GamepadButton::West, Action::NextCamera),
            (GamepadButton::Start, Action::Pause),
            (GamepadButton::Select, Action::ToggleHud),
            (GamepadButton::DPadUp, Action::TiltUp),
            (GamepadButton::DPadDown, Action::TiltDown),
            (GamepadButton::RightThumb, Action::CentreTilt),
            (GamepadButton::LeftThumb, Action::ToggleHeadingHold),
            (GamepadButton::East, Action::ToggleDepthHold),
        ];
        for (b, action) in cases {
            assert_eq!(m.handle(&button(b, true)), vec![action], "{b:?}");
            assert!(m.handle(&button(b, true)).is_empty(), "{b:?} held");
            m.handle(&button(b, false));
        }
        assert!(
            m.handle(&button(GamepadButton::LeftTrigger, true))
                .is_empty()
        );
    }

    #[test]
    fn reel_reports_the_held_state_of_either_device() {
        let mut m = mapper();
        assert_eq!(m.reel(), ReelHeld::Hold);
        m.handle(&key(Key::PageUp, true));
        assert_eq!(m.reel(), ReelHeld::PayOut);
        m.handle(&button(GamepadButton::LeftBumper, true));
        assert_eq!(m.reel(), ReelHeld::Hold, "both held cancel");
        m.handle(&key(Key::PageUp, false));
        assert_eq!(m.reel(), ReelHeld::ReelIn);
        m.handle(&button(GamepadButton::LeftBumper, false));
        assert_eq!(m.reel(), ReelHeld::Hold);
    }

    #[test]
    fn dead_zone_swallows_small_deflections() {
        let mut m = mapper();
        m.handle(&axis(GamepadAxis::LeftStickY, 0.09));
        assert_eq!(m.sticks().surge, 0.0);
        m.handle(&axis(GamepadAxis::LeftStickY, -0.0999));
        assert_eq!(m.sticks().surge, 0.0);
        m.handle(&axis(GamepadAxis::LeftStickY, 0.2));
        assert!(m.sticks().surge > 0.0);
    }

    #[test]
    fn rescale_is_continuous_at_the_dead_zone_and_reaches_one() {
        let dz = 0.2;
        assert_eq!(shape_axis(dz, dz, false), 0.0);
        assert!(shape_axis(dz + 1e-9, dz, false) < 1e-8);
        assert!(close(shape_axis(0.6, dz, false), 0.5));
        assert!(close(shape_axis(-0.6, dz, false), -0.5));
        assert_eq!(shape_axis(1.0, dz, false), 1.0);
        assert_eq!(shape_axis(-1.0, dz, false), -1.0);
        // Monotonic across the range.
        let mut last = -2.0;
        for i in -100..=100 {
            let y = shape_axis(f64::from(i) / 100.0, dz, true);
            assert!(y >= last, "not monotonic at {i}");
            last = y;
        }
    }

    #[test]
    fn squared_response_keeps_the_sign_and_the_ends() {
        let dz = 0.1;
        assert!(close(shape_axis(0.55, dz, true), 0.25));
        assert!(close(shape_axis(-0.55, dz, true), -0.25));
        assert_eq!(shape_axis(1.0, dz, true), 1.0);
        assert!(close(shape_axis(0.55, dz, false), 0.5));
        let mut m = InputMapper::new(InputSettings {
            dead_zone: dz,
            squared_response: true,
        });
        m.handle(&axis(GamepadAxis::RightStickY, -0.55));
        assert!(close(m.sticks().heave, -0.25));
    }

    #[test]
    fn out_of_range_and_non_finite_axes_are_tamed() {
        let mut m = mapper();
        m.handle(&axis(GamepadAxis::LeftStickX, 1.7));
        assert_eq!(m.sticks().yaw, 1.0);
        m.handle(&axis(GamepadAxis::LeftStickX, f64::NAN));
        assert_eq!(m.sticks().yaw, 0.0);
    }

    #[test]
    fn keyboard_and_gamepad_merge_by_larger_magnitude() {
        let mut m = mapper();
        feed(
            &mut m,
            &[
                key(Key::ShiftLeft, true),
                key(Key::W, true),
                axis(GamepadAxis::LeftStickY, -0.91),
                axis(GamepadAxis::RightStickX, 0.28),
                key(Key::E, true),
            ],
        );
        let s = m.sticks();
        assert!(
            close(s.surge, -0.9),
            "gamepad's 0.9 beats shift-W's 0.5: {s:?}"
        );
        assert_eq!(s.sway, 0.5, "shift-E's 0.5 beats the stick's 0.2: {s:?}");
        feed(&mut m, &[key(Key::W, false), key(Key::E, false)]);
        let s = m.sticks();
        assert!(close(s.surge, -0.9));
        assert!(close(s.sway, 0.2));
    }

    #[test]
    fn releasing_returns_to_zero() {
        let mut m = mapper();
        feed(
            &mut m,
            &[
                key(Key::W, true),
                key(Key::R, true),
                axis(GamepadAxis::RightStickX, 0.8),
                key(Key::W, false),
                key(Key::R, false),
                axis(GamepadAxis::RightStickX, 0.0),
            ],
        );
        assert_eq!(m.sticks(), Sticks::default());
        feed(&mut m, &[key(Key::S, true), key(Key::PageUp, true)]);
        m.release_all();
        assert_eq!(m.sticks(), Sticks::default());
        assert_eq!(m.reel(), ReelHeld::Hold);
    }

    #[test]
    fn disconnect_zeroes_the_gamepad_and_falls_back_to_keyboard() {
        let mut m = mapper();
        feed(
            &mut m,
            &[
                InputEvent::GamepadConnected {
                    name: "Xbox Controller".to_owned(),
                },
                axis(GamepadAxis::LeftStickY, 1.0),
                axis(GamepadAxis::RightStickY, -0.5),
                button(GamepadButton::RightBumper, true),
                button(GamepadButton::DPadUp, true),
            ],
        );
        assert_eq!(m.sticks().surge, 1.0);
        assert_eq!(m.reel(), ReelHeld::PayOut);
        m.handle(&InputEvent::GamepadDisconnected);
        assert_eq!(m.sticks(), Sticks::default());
        assert_eq!(m.reel(), ReelHeld::Hold);
        assert_eq!(m.active_device(), &Device::Keyboard);
        m.advance(1.0);
        assert_eq!(m.camera_tilt_deg(), 0.0, "the d-pad is released too");
    }

    #[test]
    fn active_device_follows_the_last_deliberate_input() {
        let mut m = mapper();
        assert_eq!(m.active_device(), &Device::Keyboard);
        let pad = Device::Gamepad {
            name: "Pad".to_owned(),
        };
        m.handle(&InputEvent::GamepadConnected {
            name: "Pad".to_owned(),
        });
        assert_eq!(m.active_device(), &pad, "plugging in makes it active");
        m.handle(&key(Key::W, true));
        assert_eq!(m.active_device(), &Device::Keyboard);
        m.handle(&axis(GamepadAxis::LeftStickX, 0.05));
        assert_eq!(
            m.active_device(),
            &Device::Keyboard,
            "stick noise is not input"
        );
        m.handle(&axis(GamepadAxis::LeftStickX, 0.5));
        assert_eq!(m.active_device(), &pad);
        m.handle(&key(Key::W, false));
        assert_eq!(m.active_device(), &pad, "a key release is not new input");
        m.handle(&key(Key::Space, true));
        assert_eq!(m.active_device(), &Device::Keyboard);
        m.handle(&button(GamepadButton::East, true));
        assert_eq!(m.active_device(), &pad);
    }

    #[test]
    fn tilt_integrates_while_held_clamps_and_recentres() {
        let mut m = mapper();
        m.handle(&key(Key::Up, true));
        for _ in 0..10 {
            m.advance(0.1);
        }
        assert!(close(m.camera_tilt_deg(), 30.0), "{}", m.camera_tilt_deg());
        m.advance(5.0);
        assert_eq!(m.camera_tilt_deg(), 45.0);
        m.handle(&key(Key::Up, false));
        m.advance(1.0);
        assert_eq!(m.camera_tilt_deg(), 45.0, "holds when released");
        m.handle(&button(GamepadButton::DPadDown, true));
        m.advance(0.5);
        assert!(close(m.camera_tilt_deg(), 30.0));
        m.advance(10.0);
        assert_eq!(m.camera_tilt_deg(), -45.0);
        m.advance(-1.0);
        m.advance(f64::NAN);
        assert_eq!(m.camera_tilt_deg(), -45.0);
        assert_eq!(m.handle(&key(Key::Home, true)), vec![Action::CentreTilt]);
        assert_eq!(m.camera_tilt_deg(), 0.0);
        // Up and down together cancel.
        m.handle(&key(Key::Up, true));
        m.advance(1.0);
        assert_eq!(m.camera_tilt_deg(), 0.0);
    }

    #[test]
    fn control_guides_name_each_device_s_controls() {
        let keyboard = control_guide(&Device::Keyboard);
        let gamepad = control_guide(&Device::Gamepad {
            name: "Pad".to_owned(),
        });
        assert_ne!(keyboard, gamepad);
        let has = |guide: &[(&str, &str)], control: &str, what: &str| {
            guide.iter().any(|(c, w)| *c == control && w.contains(what))
        };
        assert!(has(&keyboard, "Space", "capture"));
        assert!(has(&keyboard, "W / S", "forward"));
        assert!(has(&gamepad, "A", "capture"));
        assert!(has(&gamepad, "Left stick", "forward"));
    }

    #[test]
    fn settings_are_sanitised() {
        let m = InputMapper::new(InputSettings {
            dead_zone: 3.0,
            squared_response: true,
        });
        assert_eq!(m.settings().dead_zone, 0.95);
        let mut m = InputMapper::new(InputSettings {
            dead_zone: f64::NAN,
            squared_response: false,
        });
        assert_eq!(m.settings().dead_zone, 0.1);
        m.set_settings(InputSettings {
            dead_zone: 0.3,
            squared_response: false,
        });
        m.handle(&axis(GamepadAxis::LeftStickY, 0.25));
        assert_eq!(m.sticks().surge, 0.0);
    }
}
