//! The edge of the input path: winit's keys and gilrs's gamepads turned
//! into the game's own [`InputEvent`]s, which `roview-game` maps (and
//! tests) without either library. Hot-plugging arrives as gilrs's
//! connect/disconnect events.

use roview_game::{GamepadAxis, GamepadButton, InputEvent, Key};
use winit::keyboard::{KeyCode, PhysicalKey};

/// The game's key for a physical key (layout-independent, so WASD sits
/// under the left hand on any keyboard).
pub fn key_of(physical: PhysicalKey) -> Key {
    let PhysicalKey::Code(code) = physical else {
        return Key::Other;
    };
    match code {
        KeyCode::KeyW => Key::W,
        KeyCode::KeyA => Key::A,
        KeyCode::KeyS => Key::S,
        KeyCode::KeyD => Key::D,
        KeyCode::KeyQ => Key::Q,
        KeyCode::KeyE => Key::E,
        KeyCode::KeyR => Key::R,
        KeyCode::KeyF => Key::F,
        KeyCode::KeyC => Key::C,
        KeyCode::KeyL => Key::L,
        KeyCode::KeyH => Key::H,
        KeyCode::KeyG => Key::G,
        KeyCode::KeyT => Key::T,
        KeyCode::KeyV => Key::V,
        KeyCode::KeyB => Key::B,
        KeyCode::BracketLeft => Key::BracketLeft,
        KeyCode::BracketRight => Key::BracketRight,
        KeyCode::Minus => Key::Minus,
        KeyCode::Equal => Key::Equal,
        KeyCode::KeyP => Key::P,
        KeyCode::ArrowUp => Key::Up,
        KeyCode::ArrowDown => Key::Down,
        KeyCode::ArrowLeft => Key::Left,
        KeyCode::ArrowRight => Key::Right,
        KeyCode::Space => Key::Space,
        KeyCode::Enter => Key::Enter,
        KeyCode::Escape => Key::Escape,
        KeyCode::Tab => Key::Tab,
        KeyCode::PageUp => Key::PageUp,
        KeyCode::PageDown => Key::PageDown,
        KeyCode::Home => Key::Home,
        KeyCode::End => Key::End,
        KeyCode::F11 => Key::F11,
        KeyCode::ShiftLeft | KeyCode::ShiftRight => Key::ShiftLeft,
        _ => Key::Other,
    }
}

/// Gamepads through gilrs; absent when the platform offers none (the game
/// then plays on the keyboard and says so once).
pub struct Gamepads {
    gilrs: Option<gilrs::Gilrs>,
}

impl Gamepads {
    /// Opens the platform's gamepad backend.
    pub fn open() -> Self {
        let gilrs = match gilrs::Gilrs::new() {
            Ok(g) => Some(g),
            Err(gilrs::Error::NotImplemented(g)) => {
                tracing::info!("gamepads are not supported on this platform; keyboard only");
                Some(g)
            }
            Err(e) => {
                tracing::info!("no gamepad support ({e}); keyboard only");
                None
            }
        };
        Self { gilrs }
    }

    /// The name of a gamepad already connected at start.
    pub fn connected(&self) -> Option<String> {
        let g = self.gilrs.as_ref()?;
        g.gamepads().next().map(|(_, pad)| pad.name().to_owned())
    }

    /// The events since the last call, as the game's events.
    pub fn poll(&mut self) -> Vec<InputEvent> {
        let Some(gilrs) = self.gilrs.as_mut() else {
            return Vec::new();
        };
        let mut out = Vec::new();
        while let Some(gilrs::Event { id, event, .. }) = gilrs.next_event() {
            use gilrs::EventType as E;
            match event {
                E::ButtonPressed(b, _) => out.extend(button(b).map(|button| InputEvent::Button {
                    button,
                    pressed: true,
                })),
                E::ButtonReleased(b, _) => out.extend(button(b).map(|button| InputEvent::Button {
                    button,
                    pressed: false,
                })),
                E::ButtonChanged(gilrs::Button::LeftTrigger2, v, _) => out.push(InputEvent::Axis {
                    axis: GamepadAxis::LeftTrigger,
                    value: f64::from(v),
                }),
                E::ButtonChanged(gilrs::Button::RightTrigger2, v, _) => {
                    out.push(InputEvent::Axis {
                        axis: GamepadAxis::RightTrigger,
                        value: f64::from(v),
                    })
                }
                E::AxisChanged(a, v, _) => out.extend(axis(a).map(|axis| InputEvent::Axis {
                    axis,
                    value: f64::from(v),
                })),
                E::Connected => {
                    let name = gilrs.gamepad(id).name().to_owned();
                    tracing::info!("gamepad connected: {name}");
                    out.push(InputEvent::GamepadConnected { name });
                }
                E::Disconnected => {
                    tracing::info!("gamepad disconnected");
                    out.push(InputEvent::GamepadDisconnected);
                }
                _ => {}
            }
        }
        out
    }
}

fn button(b: gilrs::Button) -> Option<GamepadButton> {
    use gilrs::Button as B;
    Some(match b {
        B::South => GamepadButton::South,
        B::East => GamepadButton::East,
        B::West => GamepadButton::West,
        B::North => GamepadButton::North,
        B::LeftTrigger => GamepadButton::LeftBumper,
        B::RightTrigger => GamepadButton::RightBumper,
        B::LeftTrigger2 => GamepadButton::LeftTrigger,
        B::RightTrigger2 => GamepadButton::RightTrigger,
        B::Select => GamepadButton::Select,
        B::Start => GamepadButton::Start,
        B::DPadUp => GamepadButton::DPadUp,
        B::DPadDown => GamepadButton::DPadDown,
        B::DPadLeft => GamepadButton::DPadLeft,
        B::DPadRight => GamepadButton::DPadRight,
        B::LeftThumb => GamepadButton::LeftThumb,
        B::RightThumb => GamepadButton::RightThumb,
        _ => return None,
    })
}

fn axis(a: gilrs::Axis) -> Option<GamepadAxis> {
    use gilrs::Axis as A;
    Some(match a {
        A::LeftStickX => GamepadAxis::LeftStickX,
        A::LeftStickY => GamepadAxis::LeftStickY,
        A::RightStickX => GamepadAxis::RightStickX,
        A::RightStickY => GamepadAxis::RightStickY,
        _ => return None,
    })
}
