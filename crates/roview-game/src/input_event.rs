//! The game's own input vocabulary. The binary translates winit keyboard
//! events and gilrs gamepad events into these, so the mapping in
//! [`InputMapper`](crate::InputMapper) is tested without either library.

/// The keyboard keys the game uses, by physical position (a US layout's
/// names: W is the key left of E on any layout); every other key is
/// [`Key::Other`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// Surge forward.
    W,
    /// Yaw to port.
    A,
    /// Surge back.
    S,
    /// Yaw to starboard.
    D,
    /// Sway to port.
    Q,
    /// Sway to starboard.
    E,
    /// Heave up.
    R,
    /// Heave down.
    F,
    /// Camera tilt up.
    Up,
    /// Camera tilt down.
    Down,
    /// Unused by the mapping; menus may use it.
    Left,
    /// Unused by the mapping; menus may use it.
    Right,
    /// Capture.
    Space,
    /// Menus' confirm.
    Enter,
    /// Pause.
    Escape,
    /// Menus' next field.
    Tab,
    /// Next camera.
    C,
    /// Lights.
    L,
    /// HUD.
    H,
    /// Heading hold.
    G,
    /// Depth hold.
    T,
    /// The sonar's fan on the HUD.
    V,
    /// The sonar fan's size.
    B,
    /// Sonar range in.
    BracketLeft,
    /// Sonar range out.
    BracketRight,
    /// Sonar gain down.
    Minus,
    /// Sonar gain up.
    Equal,
    /// Pause.
    P,
    /// Pay out tether.
    PageUp,
    /// Reel in tether.
    PageDown,
    /// Centre the camera tilt.
    Home,
    /// Unused by the mapping.
    End,
    /// Fullscreen.
    F11,
    /// Held: half-rate keyboard sticks for fine control.
    ShiftLeft,
    /// Any other key.
    Other,
}

/// A gamepad axis, in gilrs's convention: sticks −1..1 with +X right and
/// +Y up; triggers 0..1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GamepadAxis {
    /// Left stick, + right.
    LeftStickX,
    /// Left stick, + up (pushed away from the player).
    LeftStickY,
    /// Right stick, + right.
    RightStickX,
    /// Right stick, + up.
    RightStickY,
    /// Left analogue trigger, 0 released to 1 fully pulled.
    LeftTrigger,
    /// Right analogue trigger.
    RightTrigger,
}

impl GamepadAxis {
    /// All six, in index order.
    pub const ALL: [GamepadAxis; 6] = [
        Self::LeftStickX,
        Self::LeftStickY,
        Self::RightStickX,
        Self::RightStickY,
        Self::LeftTrigger,
        Self::RightTrigger,
    ];

    /// Index into per-axis arrays.
    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

/// A gamepad button, by position (gilrs names, Xbox letters in brackets).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GamepadButton {
    /// Bottom face button (A).
    South,
    /// Right face button (B).
    East,
    /// Left face button (X).
    West,
    /// Top face button (Y).
    North,
    /// Left shoulder (LB).
    LeftBumper,
    /// Right shoulder (RB).
    RightBumper,
    /// Left trigger as a button (LT).
    LeftTrigger,
    /// Right trigger as a button (RT).
    RightTrigger,
    /// The left centre button (View / Back).
    Select,
    /// The right centre button (Menu / Start).
    Start,
    /// D-pad up.
    DPadUp,
    /// D-pad down.
    DPadDown,
    /// D-pad left.
    DPadLeft,
    /// D-pad right.
    DPadRight,
    /// Left stick pressed.
    LeftThumb,
    /// Right stick pressed.
    RightThumb,
}

/// One input event, already translated from winit or gilrs.
#[derive(Clone, Debug, PartialEq)]
pub enum InputEvent {
    /// A key went down (`pressed`, also on auto-repeat) or up.
    Key {
        /// Which key.
        key: Key,
        /// Down or up.
        pressed: bool,
    },
    /// A gamepad axis moved to `value`.
    Axis {
        /// Which axis.
        axis: GamepadAxis,
        /// Its new value, −1..1 for sticks.
        value: f64,
    },
    /// A gamepad button went down or up.
    Button {
        /// Which button.
        button: GamepadButton,
        /// Down or up.
        pressed: bool,
    },
    /// A gamepad was plugged in (or found at start).
    GamepadConnected {
        /// Its name, for the HUD.
        name: String,
    },
    /// The gamepad was unplugged.
    GamepadDisconnected,
}
