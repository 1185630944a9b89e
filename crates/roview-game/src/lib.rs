//! The game's logic without a window, so every rule of it is unit-tested:
//! settings and where they are stored, keyboard and gamepad mapping, the
//! menu/pause/results state machine and the results screen's view model.
//!
//! The binary adapts winit keyboard events and gilrs gamepad events into
//! [`InputEvent`]s, carries out the [`Transition`]s, and draws with egui.
//! This crate therefore must not depend on winit, gilrs, egui or wgpu. It
//! may depend on roview-marine (the pilot's [`Sticks`](roview_marine::Sticks)),
//! roview-ocean (the render [`Quality`](roview_ocean::Quality) preset),
//! roview-mission (results), serde and toml (settings), thiserror, tracing
//! and directories (the platform's config and data folders). Nothing here
//! reads the wall clock: timed behaviour advances by sim time.
//!
//! ```
//! use roview_game::{InputEvent, InputMapper, Key, Screens, ScreenEvent, Transition};
//!
//! let mut screens = Screens::new();
//! assert_eq!(screens.handle(ScreenEvent::StartDive), Transition::StartNewDive);
//!
//! let mut input = InputMapper::new(Default::default());
//! input.handle(&InputEvent::Key { key: Key::W, pressed: true });
//! assert_eq!(input.sticks().surge, 1.0);
//! ```

pub mod dive_dirs;
pub mod input_event;
pub mod input_map;
pub mod results_view;
pub mod screen;
pub mod settings;
pub mod settings_store;

pub use dive_dirs::{DiveDirs, data_dir};
pub use input_event::{GamepadAxis, GamepadButton, InputEvent, Key};
pub use input_map::{
    Action, Device, InputMapper, InputSettings, ReelHeld, control_guide, shape_axis,
};
pub use results_view::{
    CaptureDetail, GalleryImage, GalleryTile, Headline, ImageSummary, MarkRow, PointRow,
    ResultsLayout, ResultsView, mm_ss,
};
pub use screen::{Screen, ScreenEvent, Screens, Transition};
pub use settings::{HudToggles, PilotCamera, Settings, fouling_description};
pub use settings_store::{Loaded, SettingsStore};
