//! One dive of the game: the library's [`Dive`] under the pilot's hands.
//! This front end keeps what only the game has: the camera shown, the
//! heading-hold and lamp switches, and the pilot's devices turned into each
//! frame's command (recorded by the dive, so it replays).

use std::path::PathBuf;
use std::time::Duration;

use roview_dive::{CameraKind, Control, Dive, DiveEvents, DiveSetup, StreamFeed};
use roview_game::{GalleryImage, InputMapper, PilotCamera, ReelHeld};
use roview_marine::{HeaveMode, YawMode};
use roview_render::{Quality, RenderScene, Renderer};
use roview_sim::{Command, Lamps, Reel, Scenario};

use super::hud::HudData;
use crate::app_error::AppError;

/// The game's photographs, px: the stream's default 960×540.
const GALLERY_PX: (u32, u32) = (960, 540);

/// The dive's camera of a settings' choice.
fn kind_of(camera: PilotCamera) -> CameraKind {
    match camera {
        PilotCamera::Chase => CameraKind::Chase,
        PilotCamera::Fpv => CameraKind::Fpv,
        PilotCamera::Orbit => CameraKind::Orbit,
    }
}

/// The settings' choice of a dive's camera.
fn camera_of(camera: CameraKind) -> PilotCamera {
    match camera {
        CameraKind::Chase => PilotCamera::Chase,
        CameraKind::Fpv => PilotCamera::Fpv,
        CameraKind::Orbit => PilotCamera::Orbit,
    }
}

/// A dive in progress, as the game flies it.
pub struct GameDive {
    /// The dive.
    pub dive: Dive,
    /// Heading hold at neutral yaw stick (the pilot's switch).
    pub heading_hold: bool,
    /// Depth hold at neutral heave stick (the pilot's switch).
    pub depth_hold: bool,
    /// The lamps (the pilot's switch; a command, so the survey and a
    /// replay see them).
    pub lamps: Lamps,
    /// The camera shown: the chase camera while the vehicle is deployed
    /// from the quay, then `pilot_camera`.
    pub camera: CameraKind,
    /// The camera flown once the pilot has control (the settings').
    pub pilot_camera: PilotCamera,
    /// Whose record the dive goes into, if anyone's.
    pub trainee: Option<String>,
}

impl GameDive {
    /// Starts a dive of `scenario` from the quay; photographs, the log and
    /// results go to `dir`; `feed` is its stream.
    pub fn start(
        scenario: Scenario,
        dir: Option<PathBuf>,
        feed: Option<StreamFeed>,
        quality: Quality,
    ) -> Result<Self, AppError> {
        let setup = DiveSetup {
            control: Control::Pilot,
            dir,
            gallery_px: Some(GALLERY_PX),
            deploy: true,
            feed,
            // The pilot's sonar (V shows it); its fan goes to the stream too.
            sonar: true,
            ..DiveSetup::quiet("the game")
        };
        let mut dive = Dive::of_scenario(&scenario, setup)?;
        dive.builder_mut().set_quality(quality);
        // Pinged on its own thread: a ping and its fans would hold up the
        // frames they fall in.
        if let Some(sonar) = dive.sonar_mut()
            && let Err(e) = sonar.ping_on_worker()
        {
            tracing::warn!("the sonar pings on the game's thread: no worker ({e})");
        }
        Ok(Self {
            lamps: Lamps::lit(scenario.render.lights),
            heading_hold: true,
            depth_hold: true,
            camera: CameraKind::Chase,
            pilot_camera: PilotCamera::Fpv,
            trainee: None,
            dive,
        })
    }

    /// What the HUD shows of this dive, seen from `view`: the stream's
    /// (URL, viewers, fps) if one is served, the pilot's device and a cue
    /// the game holds, unless the launch has its own.
    pub fn hud_data(
        &self,
        view: &roview_mission::CameraView,
        stream: Option<(String, usize, f64)>,
        device: roview_game::Device,
        cue: Option<String>,
    ) -> HudData {
        let d = &self.dive;
        let t = d.telemetry();
        let nav = d.sensors().row(d.sim().time_s());
        let state = d.sim().vehicle_state();
        HudData {
            heading_deg: nav.compass_deg.unwrap_or(t.heading_deg),
            // What the sensors say, never the truth: the compass's
            // heading, depth from the pressure sensor, altitude and speed from the DVL's
            // bottom lock, position from the USBL fix.
            depth_m: nav.depth_sensor_m,
            altitude_m: nav.dvl_altitude_m,
            surge_mps: nav.dvl_u_mps,
            heave_up_mps: nav.dvl_w_mps.map(|w| -w),
            fix: nav
                .usbl_x_m
                .zip(nav.usbl_z_m)
                .zip(nav.usbl_age_s)
                .map(|((x, z), age)| (x, -z, age)),
            yaw_rate_dps: t.r_dps,
            tilt_deg: t.camera_tilt_deg,
            mission: d.survey().progress(d.sim().time_s()),
            dive_s: d.sim().time_s(),
            stream,
            lock: if self.camera == CameraKind::Fpv {
                d.survey().lock(&state)
            } else {
                None
            },
            turns: d.summary().net_turns,
            tether: d.sim().tether().map(|tether| {
                (
                    tether.deployed_m(),
                    tether.parameters().capacity_m,
                    tether.strain(),
                    tether.state(),
                )
            }),
            device,
            cue: (d.deploy().and_then(|p| p.cue()))
                .map(str::to_owned)
                .or(cue),
            lights: d.sim().lamps().is_on(),
            heading_hold: self.heading_hold.then(|| {
                d.sim()
                    .held_heading_rad()
                    .map(roview_sim::frames::heading_deg_from_yaw)
            }),
            depth_hold: self.depth_hold.then(|| d.sim().held_depth_m()),
            splash: d.splash().and_then(|(age, at)| {
                let (x, y, depth) = view.project(at)?;
                Some((age, x, y, depth))
            }),
        }
    }

    /// The pilot's command now, from the devices and the switches.
    fn command(&self, input: &InputMapper) -> Command {
        Command {
            sticks: input.sticks(),
            reel: match input.reel() {
                ReelHeld::Hold => Reel::Hold,
                ReelHeld::PayOut => Reel::PayOut,
                ReelHeld::ReelIn => Reel::ReelIn,
            },
            camera_tilt_rad: input.camera_tilt_deg().to_radians(),
            yaw_mode: if self.heading_hold {
                YawMode::HeadingHold
            } else {
                YawMode::RateOnly
            },
            heave_mode: if self.depth_hold {
                HeaveMode::DepthHold
            } else {
                HeaveMode::Manual
            },
            lamps: self.lamps,
            ..Command::default()
        }
    }

    /// Advances by a frame of wall time, the pilot's inputs as each
    /// step's command; at hand-over the camera goes to the pilot's
    /// (`pilot_camera`).
    pub fn advance(
        &mut self,
        frame: Duration,
        input: &InputMapper,
        renderer: Option<&Renderer>,
    ) -> Result<DiveEvents, AppError> {
        let command = self.command(input);
        let events = self.dive.advance(frame, Some(&command), renderer)?;
        if events.handed_over {
            self.camera = kind_of(self.pilot_camera);
        }
        Ok(events)
    }

    /// The frame's scene from the dive's camera.
    pub fn scene(&self) -> RenderScene {
        self.dive.scene(self.camera)
    }

    /// The next camera (the pilot's "camera view" button): chase, orbit,
    /// FPV; the one flown from then on, hand-over included.
    pub fn next_camera(&mut self) {
        self.pilot_camera = camera_of(self.camera).next();
        self.camera = kind_of(self.pilot_camera);
    }

    /// Toggles the lamps (from the next step).
    pub fn toggle_lights(&mut self) {
        self.lamps = self.lamps.toggled();
    }

    /// The photographs as the results screen lists them.
    pub fn gallery(&self) -> Vec<GalleryImage> {
        (self.dive.gallery_entries().iter())
            .map(|g| GalleryImage {
                path: g.path.clone(),
                components: g.components.clone(),
                time_s: g.time_s,
            })
            .collect()
    }

    /// Ends the dive and writes its results and log; returns the folder.
    pub fn save(&mut self, renderer: Option<&Renderer>) -> Result<Option<PathBuf>, AppError> {
        let results = self.dive.finish(renderer)?;
        // Once per dive: a second save (the results screen, then quitting)
        // records nothing more.
        if let Some(trainee) = self.trainee.take() {
            crate::record_cmd::save(&results, &trainee, self.dive.dir().map(|d| d.as_path()));
        }
        Ok(self.dive.dir().cloned())
    }
}

#[cfg(test)]
mod tests {
    use roview_game::{InputEvent, InputMapper, Key};

    use super::*;

    fn dive() -> GameDive {
        let scenario = Scenario::parse(
            "duration_s = 60.0\nvessel = \"patrol-boat\"\nvisibility_m = 20.0\n",
            "test.toml",
        )
        .unwrap();
        GameDive::start(scenario, None, None, Quality::Low).unwrap()
    }

    const FRAME: Duration = Duration::from_nanos(33_333_333);

    /// The launch is watched on the chase camera whatever the pilot flies;
    /// at hand-over the camera goes to the pilot's choice, and the
    /// camera-view button cycles it, the choice following.
    #[test]
    fn hand_over_goes_to_the_pilots_camera_and_the_button_cycles_it() {
        let mut d = dive();
        d.pilot_camera = PilotCamera::Orbit;
        let input = InputMapper::new(Default::default());
        assert_eq!(d.camera, CameraKind::Chase);
        let mut frames = 0;
        while !d.dive.pilot_enabled() {
            assert_eq!(d.camera, CameraKind::Chase, "left the launch's camera");
            d.advance(FRAME, &input, None).unwrap();
            frames += 1;
            assert!(frames < 300, "control never handed over");
        }
        assert!(frames > 30, "handed over at once");
        assert_eq!(d.camera, CameraKind::Orbit);
        d.next_camera();
        assert_eq!(
            (d.camera, d.pilot_camera),
            (CameraKind::Fpv, PilotCamera::Fpv)
        );
        d.next_camera();
        assert_eq!(
            (d.camera, d.pilot_camera),
            (CameraKind::Chase, PilotCamera::Chase)
        );
    }

    /// The pilot's sticks are ignored until the deploy sequence hands over
    /// control, then become the commands; the camera goes to the pilot's
    /// view at hand-over; the shutter and the lamps are commands; the
    /// recorded commands replay the dive exactly.
    #[test]
    fn sticks_fly_the_vehicle_only_after_deployment_and_the_log_replays() {
        let mut d = dive();
        let mut input = InputMapper::new(Default::default());
        input.handle(&InputEvent::Key {
            key: Key::W,
            pressed: true,
        });
        assert_eq!(d.camera, CameraKind::Chase);
        // Frames of 1/30 s through the 6 s deploy sequence.
        let mut t = 0.0;
        while !d.dive.pilot_enabled() {
            d.advance(FRAME, &input, None).unwrap();
            t += 1.0 / 30.0;
            assert!(t < 10.0, "control never handed over");
        }
        let deployed_u = d.dive.sim().vehicle_state().nu[0];
        assert!(
            deployed_u.abs() < 0.05,
            "surged while deploying: {deployed_u}"
        );
        for _ in 0..90 {
            d.advance(FRAME, &input, None).unwrap();
        }
        assert_eq!(d.camera, CameraKind::Fpv);
        let u = d.dive.sim().vehicle_state().nu[0];
        assert!(u > 0.8, "full surge for 3 s reached only {u} m/s");
        // The shutter is one step's command.
        d.dive.press_shutter();
        d.advance(FRAME, &input, None).unwrap();
        d.toggle_lights();
        d.advance(FRAME, &input, None).unwrap();
        assert!(!d.dive.sim().lamps().is_on());
        let log = d.dive.flown().clone();
        let shots = log.commands.iter().filter(|(_, c)| c.capture).count();
        assert_eq!(shots, 1);
        assert!(log.commands.iter().any(|(_, c)| c.lamps == Lamps::Off));
        // Replaying the recorded commands reaches the same state, bit for bit.
        let steps = d.dive.sim().step_index();
        let replayed = roview_sim::simulate(&log, steps).unwrap();
        assert_eq!(
            replayed.vehicle_state().position_m,
            d.dive.sim().vehicle_state().position_m
        );
    }
}
