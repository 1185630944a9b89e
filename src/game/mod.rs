//! The game a trainee plays: `roview` with no subcommand opens the launch
//! menu; `roview --scenario FILE` dives straight away. One winit window,
//! the wgpu renderer on its surface, egui over it (menus and the HUD,
//! never in captures or the stream), the fixed-step sim fed the pilot's
//! keyboard and gamepad as commands, sound, and settings that persist in
//! the user's config folder.
//!
//! The loop: the wall clock only decides how many fixed steps a frame
//! takes (capped at 250 ms of catch-up) and how far to interpolate the
//! vehicle between the last two; the sim itself never reads it.

mod audio;
mod devices;
mod dive;
mod egui_layer;
mod egui_painter;
mod hud;
mod progress;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use glam::Vec3;
use roview_dive::{
    CameraKind, FanViewer, FeedOptions, SceneBuilder, StreamFeed, publish_menu, write_rgba_png,
};
use roview_game::{
    Action, DiveDirs, InputEvent, InputMapper, ResultsView, Screen, ScreenEvent, Screens, Settings,
    SettingsStore, Transition,
};
use roview_render::{
    HELD_FRAME_RATE_FPS, Quality, RenderScene, ResolutionGovernor, View, WindowRenderer,
};
use roview_sim::{Scenario, Sim};
use roview_stream::Stream;
use roview_vessel::VesselLibrary;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Fullscreen, Window, WindowId};

use crate::app_error::AppError;
use crate::live::{StreamOptions, start_stream};
use audio::Audio;
use devices::{Gamepads, key_of};
use dive::GameDive;
use egui_layer::EguiLayer;

/// What the command line asked of the game.
pub struct GameArgs {
    /// Dive these scenarios straight away instead of showing the menu,
    /// one after another: "Fly again" on a dive's results takes the next.
    pub scenarios: Vec<PathBuf>,
    /// On the results screen, go on to the next dive by itself after this
    /// many seconds (an unattended classroom rota; scripts and tests).
    pub next_dive_after_s: Option<f64>,
    /// Press the menu's Dive at once, with the saved choices.
    pub dive: bool,
    /// Open this saved dive's results instead of the menu.
    pub results: Option<PathBuf>,
    /// Close cleanly after this many seconds (scripts, tests, benches).
    pub quit_after_s: Option<f64>,
    /// Write the last frame shown, read back from the window, here.
    pub screenshot: Option<PathBuf>,
    /// Window size, px.
    pub size: (u32, u32),
    /// Add every dive to this trainee's record.
    pub trainee: Option<String>,
    /// Serve the instructor's stream.
    pub stream: Option<StreamOptions>,
    /// When the process started, for the startup time.
    pub started: Instant,
}

/// The results screen's state.
struct ResultsScreen {
    view: ResultsView,
    thumbnails: Vec<egui::TextureHandle>,
    enlarged: Option<usize>,
    saved_to: Option<String>,
    /// Table rows wholly on screen, from egui's layout, once drawn.
    rows_shown: Option<usize>,
    /// Whether that has been logged (once per results screen).
    rows_logged: bool,
}

/// The menu's fly-over of the chosen vessel.
struct FlyOver {
    vessel: String,
    sim: Sim,
    builder: SceneBuilder,
    length_m: f32,
}

/// Which ping, at which size, the HUD's fan texture shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct FanDrawn {
    ping: u64,
    size_px: (u32, u32),
}

struct Game {
    args: GameArgs,
    settings: Settings,
    /// No settings file yet: the first run picks defaults for the machine.
    first_run: bool,
    store: Option<SettingsStore>,
    dives: Option<DiveDirs>,
    vessels: Vec<(String, String)>,
    window: Option<Arc<Window>>,
    renderer: Option<WindowRenderer>,
    egui: Option<EguiLayer>,
    screens: Screens,
    input: InputMapper,
    pads: Gamepads,
    audio: Audio,
    fly_over: Option<FlyOver>,
    dive: Option<GameDive>,
    /// The scenario of the last dive, for "fly again".
    last_scenario: Option<Scenario>,
    /// The scenarios still to fly, in order.
    queued: std::collections::VecDeque<Scenario>,
    /// When the results screen opened, for `next_dive_after_s`.
    results_since: Option<Instant>,
    results: Option<ResultsScreen>,
    /// The launch menu's progress window, when open.
    progress: Option<progress::ProgressPanel>,
    /// The trainees the record knows (the menu's picker), read at start
    /// and after each dive.
    trainees: Vec<String>,
    hud_visible: bool,
    /// The sonar's fan on the HUD (V), and its texture with the ping it
    /// shows.
    sonar_shown: bool,
    /// Which of [`hud::SONAR_FAN_SIZES_PX`] the fan is drawn at (B).
    sonar_size: usize,
    sonar_texture: Option<(FanDrawn, egui::TextureHandle)>,
    cue: Option<Cue>,
    /// The instructor's stream, fed by each dive in turn.
    stream: Option<(Arc<Stream>, FeedOptions)>,
    last_frame: Option<Instant>,
    opened: Option<Instant>,
    first_frame: bool,
    /// Dive frames drawn, their time and the sum of their resolution
    /// multipliers.
    dive_frames: (u64, Duration, f64),
    /// The dive's resolution (`settings.dynamic_resolution`), for the
    /// preset it learnt the machine at.
    resolution: (Quality, ResolutionGovernor),
    /// Where the dive frames' time went: sim steps, scene building, the
    /// HUD's UI pass, rendering and presenting (the egui paint included).
    stages: [Duration; 4],
    warned_at: Option<Instant>,
    quitting: bool,
    error: Option<AppError>,
}

/// How long past `--quit-after-s` the loop waits for a frame to do the
/// quitting before it quits by itself, s.
const QUIT_BACKSTOP_S: f64 = 5.0;

/// Runs the game until the player quits.
pub fn run(args: GameArgs) -> Result<(), AppError> {
    let store = std::env::var_os("ROVIEW_CONFIG_DIR")
        .map(|d| SettingsStore::at(PathBuf::from(d).join("settings.toml")))
        .or_else(SettingsStore::default_location);
    let dives = std::env::var_os("ROVIEW_DATA_DIR")
        .map(|d| DiveDirs::at(PathBuf::from(d).join("dives")))
        .or_else(DiveDirs::default_location);
    let first_run = store.as_ref().is_none_or(|s| !s.path().exists());
    let (mut settings, mut cue) = load_settings(store.as_ref());
    let vessels = installed_vessels(&mut settings, &mut cue)?;
    // Every scenario asked for is checked before the window opens: a bad
    // file is the command line's error (exit 2), not a surprise mid-rota.
    let queued = (args.scenarios.iter())
        .map(|p| Scenario::load(p))
        .collect::<Result<std::collections::VecDeque<_>, _>>()?;
    // The stream outlives the dives: each feeds it with its own scene.
    let stream = args.stream.as_ref().map(start_stream).transpose()?;
    if let Some((s, _)) = &stream {
        publish_menu(s);
    }
    let mut input = InputMapper::new(settings.input_settings());
    let pads = Gamepads::open();
    if let Some(name) = pads.connected() {
        input.handle(&InputEvent::GamepadConnected { name });
    }
    let audio = Audio::open(settings.volume, settings.muted);
    let event_loop = EventLoop::new()
        .map_err(|e| AppError::Window(format!("no window system to open a window on: {e}")))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut game = Game {
        args,
        settings,
        first_run,
        store,
        dives,
        vessels,
        window: None,
        progress: None,
        trainees: crate::record_cmd::known_trainees(),
        renderer: None,
        egui: None,
        screens: Screens::new(),
        input,
        pads,
        audio,
        fly_over: None,
        dive: None,
        last_scenario: None,
        queued,
        results_since: None,
        results: None,
        hud_visible: true,
        sonar_shown: false,
        sonar_size: hud::SONAR_FAN_DEFAULT,
        sonar_texture: None,
        cue,
        stream,
        last_frame: None,
        opened: None,
        first_frame: true,
        dive_frames: (0, Duration::ZERO, 0.0),
        resolution: (Quality::Low, ResolutionGovernor::new(HELD_FRAME_RATE_FPS)),
        stages: [Duration::ZERO; 4],
        warned_at: None,
        quitting: false,
        error: None,
    };
    event_loop
        .run_app(&mut game)
        .map_err(|e| AppError::Window(format!("the window's event loop failed: {e}")))?;
    log_dive_frames(game.dive_frames, game.stages);
    match game.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// A line on screen and until when it shows.
type Cue = (String, Instant);

/// The saved settings, or the defaults where there are none or they
/// cannot be read (with a cue saying so; the store keeps such a file
/// aside).
fn load_settings(store: Option<&SettingsStore>) -> (Settings, Option<Cue>) {
    let Some(store) = store else {
        tracing::warn!("no config folder on this system: settings will not be kept");
        return (Settings::default(), None);
    };
    let loaded = store.load();
    for w in &loaded.warnings {
        tracing::warn!("{w}");
    }
    let cue = (!loaded.warnings.is_empty()).then(|| {
        (
            "Your settings file could not be read: defaults are in use (see the log)".to_owned(),
            Instant::now() + Duration::from_secs(6),
        )
    });
    (loaded.settings, cue)
}

/// The installed vessels (name, title). A saved vessel whose file has
/// gone is replaced by the first installed one, and a cue says so,
/// rather than finding nothing to show; none installed is an error.
fn installed_vessels(
    settings: &mut Settings,
    cue: &mut Option<Cue>,
) -> Result<Vec<(String, String)>, AppError> {
    let library = VesselLibrary::discover();
    let vessels: Vec<(String, String)> = (library.entries.iter())
        .filter_map(|e| e.description.as_ref().ok())
        .map(|d| (d.name.clone(), d.title.clone()))
        .collect();
    if !vessels.iter().any(|(name, _)| *name == settings.vessel) {
        let Some((first, title)) = vessels.first() else {
            return Err(AppError::Usage(
                "no vessel is installed (assets/vessels or $ROVIEW_ASSETS/vessels)".into(),
            ));
        };
        let text = format!(
            "The saved vessel {} is not installed: {title} is chosen instead",
            roview_vessel::shorten(&settings.vessel, 40)
        );
        tracing::warn!("{text}");
        *cue = Some((text, Instant::now() + Duration::from_secs(8)));
        settings.vessel = first.clone();
    }
    Ok(vessels)
}

/// Logs the dive frames' mean time and its stages (the benches read it).
fn log_dive_frames((n, total, scales): (u64, Duration, f64), stages: [Duration; 4]) {
    if n == 0 {
        return;
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3 / n as f64;
    tracing::info!(
        "dive frames: {n}, mean frame {:.1} ms (sim + render + HUD), at {:.0}% of the preset's resolution",
        ms(total),
        100.0 * scales / n as f64
    );
    let [sim, scene, ui, present] = stages;
    tracing::info!(
        "dive frame stages: sim {:.1} ms, scene {:.1} ms, HUD {:.1} ms, render and present {:.1} ms",
        ms(sim),
        ms(scene),
        ms(ui),
        ms(present)
    );
}

/// The scenario of the menu's choices: the chosen vessel at the quay, its
/// water and fouling, the current, the umbilical on the reel.
fn scenario_of(settings: &Settings) -> Result<Scenario, AppError> {
    let quality = settings.quality.name();
    let text = format!(
        "duration_s = 7200.0\nvessel = \"{}\"\nvisibility_m = {:.1}\nfouling_lof = {}\n\
         [ocean]\npreset = \"calm\"\ncurrent_kn = {:.2}\ncurrent_toward_deg = 90.0\n\
         [tether]\nenabled = true\n[render]\nquality = \"{quality}\"\n",
        settings.vessel.replace(['"', '\\'], ""),
        settings.visibility_m,
        settings.fouling_lof,
        settings.current_kn,
    );
    Ok(Scenario::parse(&text, "the launch menu's choices")?)
}

impl Game {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: AppError) {
        tracing::error!("{e}");
        self.error = Some(e);
        self.quit(event_loop);
    }

    fn quit(&mut self, event_loop: &ActiveEventLoop) {
        self.save_settings();
        // A dive cut short by quitting is kept too: its results so far and
        // the commands that replay it.
        if let Some(dive) = self.dive.as_mut()
            && let Err(e) = dive.save(self.renderer.as_ref().map(|r| &r.renderer))
        {
            tracing::warn!("cannot save the dive: {e}");
        }
        self.quitting = true;
        event_loop.exit();
    }

    fn save_settings(&self) {
        if let Some(store) = &self.store
            && let Err(e) = store.save(&self.settings)
        {
            tracing::warn!("cannot save settings to {}: {e}", store.path().display());
        }
    }

    fn show_cue(&mut self, text: impl Into<String>, for_s: f64) {
        self.cue = Some((text.into(), Instant::now() + Duration::from_secs_f64(for_s)));
    }

    fn apply_settings(&mut self) {
        self.input.set_settings(self.settings.input_settings());
        self.audio
            .set_volume(self.settings.volume, self.settings.muted);
        if let Some(r) = self.renderer.as_mut() {
            r.set_vsync(self.settings.vsync);
        }
        if let Some(w) = &self.window {
            let want = self
                .settings
                .fullscreen
                .then_some(Fullscreen::Borderless(None));
            if w.fullscreen().is_some() != want.is_some() {
                w.set_fullscreen(want);
            }
        }
        let quality = self.settings.quality;
        if let Some(d) = self.dive.as_mut() {
            d.dive.builder_mut().set_quality(quality);
        }
    }

    fn start_dive(&mut self, scenario: Scenario) {
        let dir = self.dives.as_ref().map(|d| {
            let secs = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |t| t.as_secs());
            let vessel = scenario
                .vessel
                .as_ref()
                .map_or("open-water", |v| v.name.as_str());
            d.new_dive_dir(&format!("{secs}-{vessel}"))
        });
        // Each dive gives the stream its own scene, water and clock.
        let feed = (self.stream.as_ref()).map(|(s, o)| StreamFeed::new(s.clone(), *o));
        let quality = self.settings.quality;
        match GameDive::start(scenario.clone(), dir, feed, quality) {
            Ok(mut dive) => {
                // The command line's trainee, else the launch menu's.
                dive.trainee = self.args.trainee.clone().or_else(|| {
                    let name = self.settings.trainee.trim();
                    (!name.is_empty()).then(|| name.to_owned())
                });
                dive.heading_hold = self.settings.heading_hold;
                dive.depth_hold = self.settings.depth_hold;
                dive.pilot_camera = self.settings.camera;
                self.input.release_all();
                self.last_scenario = Some(scenario);
                // Compile the dive's pipelines now rather than freezing in
                // its first second; its clock starts after.
                if let Some(r) = &self.renderer {
                    r.renderer.warm_up(&dive.scene(), r.format());
                    release_free_heap();
                    self.last_frame = None;
                }
                self.dive = Some(dive);
                self.results = None;
            }
            Err(e) => {
                tracing::error!("cannot start the dive: {e}");
                self.show_cue(format!("Cannot start the dive: {e}"), 8.0);
                self.screens.handle(ScreenEvent::BackToMenu);
            }
        }
    }

    fn carry_out(
        &mut self,
        event: ScreenEvent,
        transition: Transition,
        event_loop: &ActiveEventLoop,
    ) {
        match transition {
            Transition::StartNewDive => {
                self.save_settings();
                // A dive restarted part-way is kept too.
                if let Some(d) = self.dive.as_mut()
                    && let Err(e) = d.save(self.renderer.as_ref().map(|r| &r.renderer))
                {
                    tracing::warn!("cannot save the dive: {e}");
                }
                // "Dive" on the menu takes the menu's choices; restart and
                // fly again repeat the last dive, as does a scenario file.
                let fresh = event == ScreenEvent::StartDive && self.args.scenarios.is_empty();
                let next = (event != ScreenEvent::RestartDive)
                    .then(|| self.queued.pop_front())
                    .flatten();
                let scenario = match (&self.last_scenario, next) {
                    (_, Some(next)) => Ok(next),
                    (Some(s), None) if !fresh => Ok(s.clone()),
                    _ => scenario_of(&self.settings),
                };
                match scenario {
                    Ok(s) => self.start_dive(s),
                    Err(e) => {
                        self.show_cue(format!("{e}"), 8.0);
                        self.screens.handle(ScreenEvent::BackToMenu);
                    }
                }
            }
            Transition::ShowResults => self.show_results(),
            Transition::ShowSavedResults => {}
            Transition::AbandonDive | Transition::ShowMenu => {
                if let Some(d) = self.dive.as_mut()
                    && let Err(e) = d.save(self.renderer.as_ref().map(|r| &r.renderer))
                {
                    tracing::warn!("cannot save the dive: {e}");
                }
                self.dive = None;
                self.results = None;
                if let Some((s, _)) = &self.stream {
                    publish_menu(s);
                }
            }
            Transition::SaveAndQuit => self.quit(event_loop),
            Transition::HideSettings => {
                self.apply_settings();
                self.save_settings();
            }
            Transition::PauseSim
            | Transition::ResumeSim
            | Transition::ShowSettings
            | Transition::None => {}
        }
    }

    fn event(&mut self, event: ScreenEvent, event_loop: &ActiveEventLoop) {
        let transition = self.screens.handle(event);
        self.carry_out(event, transition, event_loop);
    }

    fn show_results(&mut self) {
        let Some(dive) = self.dive.as_mut() else {
            return;
        };
        self.results_since = Some(Instant::now());
        let saved_to = match dive.save(self.renderer.as_ref().map(|r| &r.renderer)) {
            Ok(dir) => dir.map(|d| d.display().to_string()),
            Err(e) => {
                tracing::warn!("cannot save the dive: {e}");
                None
            }
        };
        // The dive may have added a trainee to the record.
        self.trainees = crate::record_cmd::known_trainees();
        // A dive without a survey (an open-water drill) still gets its
        // results screen: the time and the drill's marks.
        let survey = dive.dive.results();
        let finished = dive
            .dive
            .finish(self.renderer.as_ref().map(|r| &r.renderer))
            .ok();
        let assessment = finished.as_ref().map(|r| r.assessment.saved());
        let dive_s = finished.map_or(0.0, |r| r.summary.sim_time_s);
        let (points, gallery) = (dive.dive.points(), dive.gallery());
        self.open_results(
            survey.as_ref(),
            dive_s,
            &points,
            &gallery,
            saved_to,
            assessment.as_ref(),
        );
    }

    /// Shows a saved dive's results (`--results DIR`).
    fn show_saved_results(&mut self, dir: &std::path::Path) -> Result<(), String> {
        let saved = roview_dive::SavedDive::load(dir).map_err(|e| e.to_string())?;
        let Some(results) = &saved.mission else {
            return Err(format!("{}: no survey in this dive", dir.display()));
        };
        // The missed points' names come from the vessel, when installed.
        let library = VesselLibrary::discover();
        let points: Vec<(String, String)> = (saved.vessel.as_deref())
            .and_then(|name| library.build(name)?.ok())
            .map(|v| {
                (v.points.iter())
                    .map(|p| (p.name.clone(), format!("{:?}", p.category)))
                    .collect()
            })
            .unwrap_or_default();
        let gallery: Vec<roview_game::GalleryImage> = (saved.gallery.iter())
            .map(|g| roview_game::GalleryImage {
                path: dir.join("gallery").join(&g.image),
                components: g.components.clone(),
                time_s: g.time_s,
            })
            .collect();
        self.open_results(
            Some(results),
            results.dive_s,
            &points,
            &gallery,
            Some(dir.display().to_string()),
            saved.assessment.as_ref(),
        );
        Ok(())
    }

    fn open_results(
        &mut self,
        survey: Option<&roview_mission::MissionResults>,
        dive_s: f64,
        points: &[(String, String)],
        gallery: &[roview_game::GalleryImage],
        saved_to: Option<String>,
        assessment: Option<&roview_dive::SavedAssessment>,
    ) {
        let mut view = match survey {
            Some(results) => ResultsView::new(results, points, gallery),
            None => ResultsView::without_survey(dive_s),
        };
        if let Some(a) = assessment.filter(|a| !a.thresholds.is_empty()) {
            let marks = (a.thresholds.iter())
                .map(|m| {
                    roview_game::MarkRow::new(
                        m.metric.name(),
                        m.value,
                        m.pass_below,
                        m.pass_above,
                        m.passed,
                    )
                })
                .collect();
            let name = a.drill.clone().unwrap_or_else(|| "Drill".into());
            view = view.with_marks(&name, a.passed.unwrap_or(false), marks);
        }
        let thumbnails = match &self.egui {
            Some(layer) => gallery
                .iter()
                .filter_map(|g| load_texture(&layer.ctx, &g.path))
                .collect(),
            None => Vec::new(),
        };
        self.results = Some(ResultsScreen {
            view,
            thumbnails,
            enlarged: None,
            saved_to,
            rows_shown: None,
            rows_logged: false,
        });
    }

    fn act(&mut self, action: Action, event_loop: &ActiveEventLoop) {
        match action {
            Action::Pause => self.event(ScreenEvent::Pause, event_loop),
            Action::ToggleHud => self.hud_visible = !self.hud_visible,
            Action::ToggleSonar => self.sonar_shown = !self.sonar_shown,
            Action::SonarSize => {
                self.sonar_size = (self.sonar_size + 1) % hud::SONAR_FAN_SIZES_PX.len();
            }
            Action::SonarRangeIn
            | Action::SonarRangeOut
            | Action::SonarRangeCycle
            | Action::SonarGainDown
            | Action::SonarGainUp => {
                if let Some(sonar) = self.dive.as_mut().and_then(|d| d.dive.sonar_mut()) {
                    match action {
                        Action::SonarRangeIn => sonar.step_range(false),
                        Action::SonarRangeOut => sonar.step_range(true),
                        Action::SonarRangeCycle => sonar.cycle_range(),
                        Action::SonarGainDown => sonar.step_gain(false),
                        _ => sonar.step_gain(true),
                    }
                }
            }
            Action::ToggleFullscreen => {
                self.settings.fullscreen = !self.settings.fullscreen;
                self.apply_settings();
            }
            _ if !self.screens.sim_running() => {}
            Action::Capture => {
                if let Some(d) = self.dive.as_mut() {
                    d.dive.press_shutter();
                }
            }
            Action::ToggleLights => {
                if let Some(d) = self.dive.as_mut() {
                    d.toggle_lights();
                }
            }
            Action::ToggleHeadingHold => {
                self.settings.heading_hold = !self.settings.heading_hold;
                if let Some(d) = self.dive.as_mut() {
                    d.heading_hold = self.settings.heading_hold;
                }
            }
            Action::ToggleDepthHold => {
                self.settings.depth_hold = !self.settings.depth_hold;
                if let Some(d) = self.dive.as_mut() {
                    d.depth_hold = self.settings.depth_hold;
                }
            }
            Action::NextCamera => {
                if let Some(d) = self.dive.as_mut() {
                    d.next_camera();
                    self.settings.camera = d.pilot_camera;
                }
            }
            _ => {}
        }
    }

    fn input_event(&mut self, event: InputEvent, event_loop: &ActiveEventLoop) {
        for action in self.input.handle(&event) {
            self.act(action, event_loop);
        }
    }

    /// The dive's resolution multiplier (`settings.dynamic_resolution`):
    /// the governor's, which starts afresh for another preset; 1 outside
    /// a dive and with the setting off.
    fn resolution_scale(&mut self, quality: Quality) -> f32 {
        let in_dive = matches!(self.screens.screen(), Screen::Dive { .. } | Screen::Results);
        if !(self.settings.dynamic_resolution && in_dive && self.dive.is_some()) {
            return 1.0;
        }
        if self.resolution.0 != quality {
            self.resolution = (quality, ResolutionGovernor::new(HELD_FRAME_RATE_FPS));
        }
        self.resolution.1.scale()
    }

    /// The menu's scene: an orbit above the water round the chosen vessel.
    fn fly_over_scene(&mut self, t_s: f64) -> Option<RenderScene> {
        if self
            .fly_over
            .as_ref()
            .is_none_or(|f| f.vessel != self.settings.vessel)
        {
            let mut look = self.settings.clone();
            look.quality = Quality::Low;
            let scenario = scenario_of(&look).ok()?;
            let sim = Sim::new(scenario.sim_config()).ok()?;
            let builder = SceneBuilder::new(&sim, &scenario.look());
            let length_m = scenario.vessel.as_ref().map_or(30.0, |v| v.hull.length_m);
            self.fly_over = Some(FlyOver {
                vessel: self.settings.vessel.clone(),
                sim,
                builder,
                length_m,
            });
        }
        let f = self.fly_over.as_ref()?;
        let mut scene = f.builder.scene(&f.sim, CameraKind::Orbit, View::Final);
        let a = (0.06 * t_s) as f32;
        let r = 0.55 * f.length_m + 12.0;
        let eye = Vec3::new(r * a.cos(), 0.18 * f.length_m + 4.0, r * a.sin());
        scene.camera.position = eye;
        scene.camera.forward = Vec3::new(0.0, -1.0, 0.0) - eye;
        scene.water = roview_ocean::WaterOptics::from_visibility(self.settings.visibility_m);
        scene.fouling_lof = self.settings.fouling_lof;
        Some(scene)
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        let frame = self.last_frame.map_or(Duration::ZERO, |t| now - t);
        let frame_s = frame.as_secs_f64();
        self.last_frame = Some(now);
        let t_s = self.opened.map_or(0.0, |t| (now - t).as_secs_f64());
        for event in self.pads.poll() {
            self.input_event(event, event_loop);
        }
        if self.quitting {
            return;
        }
        let running = self.screens.sim_running();
        if running {
            self.input.advance(frame_s);
        }
        let mut marks = [Instant::now(); 5];
        // The dive's fixed steps.
        if running && self.dive.is_some() {
            match self.step_dive(frame, now) {
                Ok(true) => self.event(ScreenEvent::DiveEnded, event_loop),
                Ok(false) => {}
                Err(e) => return self.fail(event_loop, e),
            }
        } else {
            self.audio.set_thrust(0.0);
        }
        // An unattended rota: the results stand for a while, then the
        // next dive starts as if "Fly again" were pressed.
        if self.screens.screen() == Screen::Results
            && let (Some(after), Some(since)) = (self.args.next_dive_after_s, self.results_since)
            && since.elapsed().as_secs_f64() >= after
        {
            self.results_since = None;
            self.event(ScreenEvent::FlyAgain, event_loop);
        }
        marks[1] = Instant::now();
        // The picture.
        let scene = match (&self.dive, self.screens.screen()) {
            (Some(d), Screen::Dive { .. } | Screen::Results) => Some(d.scene()),
            _ => self.fly_over_scene(t_s),
        };
        let quit_now = self.args.quit_after_s.is_some_and(|q| t_s >= q);
        let Some(mut scene) = scene else {
            // Nothing to draw yet: still honour the quit timer, and keep
            // the loop waiting for the window rather than spinning.
            if quit_now {
                return self.quit(event_loop);
            }
            if let Some(w) = &self.window {
                w.request_redraw();
            }
            return;
        };
        scene.resolution_scale = self.resolution_scale(scene.quality);
        let scene_scale = scene.resolution_scale;
        // The UI over it.
        marks[2] = Instant::now();
        let choice = self.ui(&scene);
        marks[3] = Instant::now();
        let (Some(renderer), Some(layer)) = (self.renderer.as_mut(), self.egui.as_mut()) else {
            if quit_now {
                return self.quit(event_loop);
            }
            return;
        };
        if let Some(Err(e)) = renderer.renderer.reload_if_changed() {
            tracing::warn!("shader reload failed, keeping the last good pipelines: {e}");
        }
        let mut paint = |device: &wgpu::Device,
                         queue: &wgpu::Queue,
                         encoder: &mut wgpu::CommandEncoder,
                         view: &wgpu::TextureView,
                         format: wgpu::TextureFormat,
                         size: (u32, u32)| {
            layer.paint((device, queue, encoder), view, format, size)
        };
        if quit_now && self.args.screenshot.is_some() {
            let _ = renderer.read_next_frame();
        }
        let mirror = (self.dive.as_mut()).and_then(|d| d.dive.take_window_copy());
        let presented = renderer.present_mirrored(&scene, Some(&mut paint), mirror);
        let shot = quit_now.then(|| renderer.take_read_frame()).flatten();
        if let Err(e) = presented {
            return self.fail(event_loop, e.into());
        }
        if self.first_frame {
            self.first_frame = false;
            tracing::info!(
                "first frame after {:.0} ms",
                self.args.started.elapsed().as_secs_f64() * 1e3
            );
        }
        if matches!(self.screens.screen(), Screen::Dive { paused: false }) {
            marks[4] = Instant::now();
            let took = now.elapsed();
            self.dive_frames.0 += 1;
            self.dive_frames.1 += took;
            self.dive_frames.2 += f64::from(scene_scale);
            self.resolution.1.observe(took.as_secs_f64() * 1e3);
            for (i, stage) in self.stages.iter_mut().enumerate() {
                *stage += marks[i + 1] - marks[i];
            }
        }
        if let Some(c) = choice {
            self.event(c, event_loop);
        }
        if quit_now {
            if let (Some(path), Some(frame)) = (&self.args.screenshot, shot)
                && let Err(e) = write_rgba_png(path, &frame)
            {
                return self.fail(event_loop, e.into());
            }
            tracing::info!("quitting after {t_s:.1} s as asked");
            return self.quit(event_loop);
        }
        if let Some(w) = &self.window {
            w.request_redraw();
        }
    }

    /// Steps the dive by the frame's wall time `frame`, with the sonar
    /// pinging for whoever watches it, and sounds what happened; whether
    /// the dive is over.
    fn step_dive(&mut self, frame: Duration, now: Instant) -> Result<bool, AppError> {
        let Some(dive) = self.dive.as_mut() else {
            return Ok(false);
        };
        if let Some(r) = &self.renderer {
            dive.dive.take_stream_pictures_from(r, dive.camera);
        }
        let watched = self.sonar_shown || self.stream.is_some();
        if let Some(sonar) = dive.dive.sonar_mut() {
            sonar.set_active(watched);
            let fan = hud::SONAR_FAN_SIZES_PX[self.sonar_size];
            sonar.draw_fans(FanViewer::Pilot, self.sonar_shown.then_some(fan));
        }
        let lent = self.renderer.as_ref().map(|r| &r.renderer);
        let events = dive.advance(frame, &self.input, lent)?;
        if events.splash {
            self.audio.splash();
        }
        if events.shutter {
            self.audio.shutter();
        }
        for c in &events.captured {
            let text = format!("Captured {} · +{}", c.name, c.score);
            self.cue = Some((text, Instant::now() + Duration::from_secs(3)));
        }
        let t = dive.dive.telemetry();
        let thrust = (t.tau_x_n.hypot(t.tau_y_n).hypot(t.tau_z_n) / 120.0).min(1.0);
        self.audio.set_thrust(thrust);
        let strained = t.tether_strain.is_some_and(|s| s > 0.8)
            || t.tether_state == Some(roview_sim::TetherState::Snagged);
        if strained
            && self
                .warned_at
                .is_none_or(|w| now - w > Duration::from_millis(1500))
        {
            self.audio.warning();
            self.warned_at = Some(now);
        }
        Ok(dive.dive.is_over())
    }

    /// The sonar's fan texture for the HUD when it is shown, with its
    /// size and settings, redrawn only when a new ping has come or the
    /// size changed (a fan costs more to draw than a ping).
    fn sonar_fan(&mut self) -> Option<hud::SonarPanel> {
        if !self.sonar_shown {
            return None;
        }
        let sonar = self.dive.as_ref()?.dive.sonar()?;
        let ctx = &self.egui.as_ref()?.ctx;
        let (w, h) = hud::SONAR_FAN_SIZES_PX[self.sonar_size];
        let drawn = FanDrawn {
            ping: sonar.pings(),
            size_px: (w, h),
        };
        let stale = self.sonar_texture.as_ref().is_none_or(|(d, _)| *d != drawn);
        if stale {
            let fan = egui::ColorImage::from_rgba_unmultiplied(
                [w as usize, h as usize],
                &sonar.fan_rgba(w, h)?,
            );
            match &mut self.sonar_texture {
                Some((shown, texture)) => {
                    texture.set(fan, egui::TextureOptions::LINEAR);
                    *shown = drawn;
                }
                slot => {
                    let texture = ctx.load_texture("sonar", fan, egui::TextureOptions::LINEAR);
                    *slot = Some((drawn, texture));
                }
            }
        }
        let texture = self.sonar_texture.as_ref()?.1.clone();
        Some(hud::SonarPanel {
            texture,
            size_px: (w, h),
            range_m: sonar.range_m(),
            gain_db: sonar.gain_db(),
            fov_deg: sonar.parameters().fov_h_deg,
        })
    }

    /// Runs this frame's UI; returns the screen event the player chose.
    fn ui(&mut self, scene: &RenderScene) -> Option<ScreenEvent> {
        let (w, h) = self.renderer.as_ref().map_or((16, 9), |r| r.size());
        let view = roview_mission::CameraView {
            position: scene.camera.position,
            forward: scene.camera.forward,
            up: scene.camera.up,
            fov_y_deg: scene.camera.fov_y_deg,
            aspect: w as f32 / h.max(1) as f32,
        };
        let window = self.window.clone()?;
        let mut event = None;
        let screen = self.screens.screen();
        let settings_open = self.screens.settings_open();
        let cue = self
            .cue
            .as_ref()
            .filter(|(_, until)| Instant::now() < *until)
            .map(|(t, _)| t.clone());
        let stream = (self.stream.as_ref()).map(|(s, o)| (s.console_url(), s.viewers(), o.fps));
        let device = self.input.active_device();
        let hud_data = (self.dive.as_ref())
            .map(|g| g.hud_data(&view, stream.clone(), device.clone(), cue.clone()));
        let audio = self.audio.is_available();
        let sonar = self.sonar_fan();
        let layer = self.egui.as_mut()?;
        let settings = &mut self.settings;
        let vessels = &self.vessels;
        let hud_visible = self.hud_visible;
        let progress = &mut self.progress;
        let trainees = &self.trainees;
        let mut results = self.results.as_mut();
        layer.run(&window, |ctx| {
            if settings_open {
                if hud::settings_panel(ctx, settings, audio) {
                    event = Some(ScreenEvent::CloseSettings);
                }
                return;
            }
            match screen {
                Screen::Menu => {
                    if let Some(c) = &cue {
                        egui::Area::new(egui::Id::unique("notice"))
                            .anchor(egui::Align2::CENTER_TOP, egui::vec2(0.0, 20.0))
                            .show(ctx, |ui| ui.label(egui::RichText::new(c).color(hud::WARN)));
                    }
                    event = match hud::menu(ctx, settings, vessels, trainees) {
                        Some(hud::MenuChoice::Dive) => Some(ScreenEvent::StartDive),
                        Some(hud::MenuChoice::Settings) => Some(ScreenEvent::OpenSettings),
                        Some(hud::MenuChoice::Progress) => {
                            *progress = Some(progress::ProgressPanel::load(&settings.trainee));
                            None
                        }
                        Some(hud::MenuChoice::Quit) => Some(ScreenEvent::Quit),
                        None => None,
                    };
                    if let Some(panel) = progress.as_ref()
                        && progress::window(ctx, panel)
                    {
                        *progress = None;
                    }
                }
                Screen::Dive { paused } => {
                    if let Some(d) = &hud_data {
                        hud::hud(ctx, d, &settings.hud, hud_visible && !paused);
                        if let Some(panel) = sonar.as_ref().filter(|_| hud_visible && !paused) {
                            hud::sonar(ctx, panel);
                        }
                    }
                    if paused {
                        event = match hud::pause(ctx) {
                            Some(hud::PauseChoice::Resume) => Some(ScreenEvent::Resume),
                            Some(hud::PauseChoice::Restart) => Some(ScreenEvent::RestartDive),
                            Some(hud::PauseChoice::EndDive) => Some(ScreenEvent::DiveEnded),
                            Some(hud::PauseChoice::Settings) => Some(ScreenEvent::OpenSettings),
                            Some(hud::PauseChoice::Quit) => Some(ScreenEvent::Quit),
                            None => None,
                        };
                    }
                }
                Screen::Results => {
                    if let Some(r) = results.as_mut() {
                        if let (Some(n), false) = (r.rows_shown, r.rows_logged) {
                            r.rows_logged = true;
                            let captured = r.view.rows.iter().filter(|p| p.captured()).count();
                            tracing::info!(
                                "results table: {n} of {} rows on screen, {captured} captured",
                                r.view.rows.len()
                            );
                        }
                        event = match hud::results(
                            ctx,
                            &r.view,
                            &r.thumbnails,
                            &mut r.enlarged,
                            r.saved_to.as_deref(),
                            &mut r.rows_shown,
                        ) {
                            Some(hud::ResultsChoice::FlyAgain) => Some(ScreenEvent::FlyAgain),
                            Some(hud::ResultsChoice::Menu) => Some(ScreenEvent::BackToMenu),
                            None => None,
                        };
                    }
                }
                Screen::Quitting => {}
            }
        });
        event
    }
}

/// A gallery PNG as an egui texture.
fn load_texture(ctx: &egui::Context, path: &std::path::Path) -> Option<egui::TextureHandle> {
    let file = std::fs::File::open(path).ok()?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .ok()?;
    let mut buf = vec![0; reader.output_buffer_size()?];
    let info = reader.next_frame(&mut buf).ok()?;
    if info.color_type != png::ColorType::Rgba {
        return None;
    }
    let image = egui::ColorImage::from_rgba_unmultiplied(
        [info.width as usize, info.height as usize],
        &buf[..info.buffer_size()],
    );
    Some(ctx.load_texture(
        path.display().to_string(),
        image,
        egui::TextureOptions::LINEAR,
    ))
}

impl ApplicationHandler for Game {
    /// The quit timer's backstop, whatever the loop is waiting for (a
    /// window that never opens or never redraws): a frame normally quits
    /// on time, with its screenshot; this ends the game 5 s later at most.
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(q) = self.args.quit_after_s else {
            return;
        };
        let since = self.opened.unwrap_or(self.args.started).elapsed();
        if !self.quitting && since.as_secs_f64() >= q + QUIT_BACKSTOP_S {
            tracing::warn!("quitting after {q:.1} s as asked (no frame was drawn in time)");
            self.quit(event_loop);
        }
    }

    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let (w, h) = self.args.size;
        let mut attributes = Window::default_attributes()
            .with_title("ROView")
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        if self.settings.fullscreen {
            attributes = attributes.with_fullscreen(Some(Fullscreen::Borderless(None)));
        }
        let (window, mut renderer) = match crate::windowing::open(event_loop, attributes) {
            Ok(opened) => opened,
            Err(e) => return self.fail(event_loop, e),
        };
        if self.first_run && renderer.renderer.software {
            // A machine without a GPU driver: start where it runs smoothly.
            tracing::info!(
                "software renderer ({}): starting at the low preset (Settings changes it)",
                renderer.renderer.adapter_name
            );
            self.settings.quality = Quality::Low;
        }
        renderer.set_vsync(self.settings.vsync);
        self.renderer = Some(renderer);
        self.egui = Some(EguiLayer::new(&window));
        self.opened = Some(Instant::now());
        window.request_redraw();
        self.window = Some(window);
        if let Some(dir) = self.args.results.clone() {
            match self.show_saved_results(&dir) {
                Ok(()) => self.event(ScreenEvent::OpenSavedDive, event_loop),
                Err(e) => self.fail(event_loop, AppError::Usage(e)),
            }
        } else if !self.queued.is_empty() || self.args.dive {
            self.event(ScreenEvent::StartDive, event_loop);
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let consumed = match (&mut self.egui, &self.window) {
            (Some(layer), Some(window)) => layer.on_window_event(window, &event),
            _ => false,
        };
        match event {
            WindowEvent::CloseRequested => self.quit(event_loop),
            WindowEvent::Resized(size) => {
                if let Some(r) = self.renderer.as_mut() {
                    r.resize(size.width, size.height);
                }
            }
            WindowEvent::Focused(false) => self.input.release_all(),
            WindowEvent::KeyboardInput { event, .. } => {
                let typing = self.egui.as_ref().is_some_and(EguiLayer::wants_keyboard);
                if (consumed && typing) || event.repeat {
                    return;
                }
                let pressed = event.state == ElementState::Pressed;
                let key = key_of(event.physical_key);
                self.input_event(InputEvent::Key { key, pressed }, event_loop);
            }
            WindowEvent::RedrawRequested => self.frame(event_loop),
            _ => {}
        }
    }
}

/// Hands the heap that the warm-up's pipeline compiles left free back to
/// the system. The warm-up compiles on every core, and glibc keeps each
/// compiling thread's arena after the thread ends: ~40 MB of a software
/// driver's compiler memory (lavapipe's LLVM), which would stay in the
/// game's resident set for the whole session.
fn release_free_heap() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only returns free pages of the allocator's
    // arenas to the kernel; it touches no live allocation.
    unsafe {
        libc::malloc_trim(0);
    }
}
