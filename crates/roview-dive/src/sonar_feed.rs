//! The vehicle's forward-looking imaging sonar during a dive: the
//! structure the sim holds as an acoustic scene (materials from what each
//! collider is), pinged at the sonar's rate in sim steps from the
//! vehicle's mount, on the caller's thread or on a worker of its own
//! (`sonar_worker`, the game's). Turbidity never enters: the picture is
//! the same at 5 m and at 35 m visibility.

use std::borrow::Cow;
use std::sync::Arc;
use std::time::Duration;

use glam::Vec3;
use parry3d::math::Pose;
use parry3d::shape::SharedShape;
use roview_sensors::{
    AcousticHit, AcousticMaterial, AcousticScene, ImagingSonar, ParryAcousticScene, SensorError,
    SonarImage, SonarMount, SonarParameters,
};
use roview_sim::{Look, Sim};
use roview_vessel::HarbourPart;

use crate::sonar_worker::{FanPx, PingRequest, PingWorker};

/// Pings a second (a Gemini 720is-class head runs 10–30 Hz).
pub const PING_HZ: f64 = 10.0;

/// The ranges the pilot steps through, m: a console's range presets from
/// close work on a hull to finding it across a berth.
pub const RANGES_M: [f32; 5] = [5.0, 10.0, 20.0, 40.0, 60.0];

/// One press of the gain control, dB.
pub const GAIN_STEP_DB: f32 = 3.0;

/// The gain the pilot can set, dB: a 40 dB window round the default
/// +30 dB, inside [`SonarParameters`]' bounds.
pub const GAIN_RANGE_DB: (f32, f32) = (10.0, 50.0);

/// Keeps the sonar's speckle apart from the other sensors' noise drawn
/// from the same scenario seed.
const SPECKLE_SEED_KEY: u64 = 0x534F_4E41;

/// Who looks at the sonar's fan, each at its own size.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum FanViewer {
    /// The pilot's HUD.
    Pilot,
    /// The instructor's stream (`/sonar.jpg`).
    Stream,
}

/// A dive's sonar: the head, its mount, and its latest picture.
pub struct SonarFeed {
    sonar: ImagingSonar,
    mount: SonarMount,
    seed: u64,
    every_steps: u64,
    /// Pings asked for (each one's speckle is drawn by its index).
    asked: u64,
    /// Pings whose pictures came.
    pings: u64,
    latest: Option<SonarImage>,
    active: bool,
    /// Where the pings run, when not on the caller's thread.
    worker: Option<PingWorker>,
    /// Pings dropped because the worker was still busy.
    dropped: u64,
    /// The fans each viewer wants drawn with each ping, and those drawn
    /// of the latest picture.
    fans_wanted: std::collections::BTreeMap<FanViewer, FanPx>,
    fans: Vec<(FanPx, Vec<u8>)>,
}

impl SonarFeed {
    /// The sonar the vehicle `profile` carries ([`head_for_profile`]) for
    /// a sim stepping every `dt_s`, its speckle drawn from the scenario's
    /// `seed`.
    pub fn new(dt_s: f64, seed: u64, profile: &str) -> Self {
        let sonar =
            ImagingSonar::new(head_for_profile(profile)).expect("the profiles' heads are valid");
        Self {
            sonar,
            mount: SonarMount::default(),
            seed: seed ^ SPECKLE_SEED_KEY,
            every_steps: ((1.0 / PING_HZ) / dt_s).round().max(1.0) as u64,
            asked: 0,
            pings: 0,
            latest: None,
            active: true,
            worker: None,
            dropped: 0,
            fans_wanted: Default::default(),
            fans: Vec::new(),
        }
    }

    /// Pings on a worker thread from now on (`sonar_worker`): a
    /// picture comes a step or a few after its ping is asked for, and the
    /// fans asked for with [`Self::draw_fans`] come drawn with it, so the
    /// caller's frame never waits on either. Without it (headless runs,
    /// tools and tests) each ping is made as it falls due.
    pub fn ping_on_worker(&mut self) -> std::io::Result<()> {
        if self.worker.is_none() {
            self.worker = Some(PingWorker::spawn()?);
        }
        Ok(())
    }

    /// The fan `viewer` wants drawn of each picture, or none.
    pub fn draw_fans(&mut self, viewer: FanViewer, px: Option<(u32, u32)>) {
        match px {
            Some(px) => self.fans_wanted.insert(viewer, px),
            None => self.fans_wanted.remove(&viewer),
        };
    }

    /// The latest picture's fan at `w × h` (RGBA, [`SonarImage::fan_rgba`]):
    /// as the worker drew it, or drawn now.
    pub fn fan_rgba(&self, w: u32, h: u32) -> Option<Cow<'_, [u8]>> {
        let image = self.latest.as_ref()?;
        Some(match self.fans.iter().find(|(px, _)| *px == (w, h)) {
            Some((_, rgba)) => Cow::Borrowed(rgba.as_slice()),
            None => Cow::Owned(image.fan_rgba(w, h)),
        })
    }

    /// Waits up to `timeout` for the worker's pings in flight and takes
    /// the newest picture (tools and tests); whether none is left.
    pub fn settle(&mut self, timeout: Duration) -> bool {
        let settled = self.worker.as_ref().is_none_or(|w| w.settle(timeout));
        self.collect();
        settled
    }

    /// Pings dropped so far because the worker was still on the last.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Takes the worker's newest picture; whether one came.
    fn collect(&mut self) -> bool {
        let Some(pinged) = self.worker.as_ref().and_then(PingWorker::take) else {
            return false;
        };
        self.latest = Some(pinged.image);
        self.fans = pinged.fans;
        self.pings += 1;
        true
    }

    /// After each step: pings when one is due (or hands it to the
    /// worker); returns whether a new picture came.
    pub fn after_step(&mut self, sim: &Sim, structure: &Arc<ParryAcousticScene>) -> bool {
        let came = self.collect();
        if !self.active || !sim.step_index().is_multiple_of(self.every_steps) {
            return came;
        }
        let Some(worker) = &self.worker else {
            self.ping(sim, structure);
            return true;
        };
        let pose = self.pose(sim);
        let request = PingRequest {
            params: self.sonar.parameters().clone(),
            structure: structure.clone(),
            cable: cable_scene(sim, pose.position_m, self.sonar.parameters()),
            pose,
            seed: self.seed,
            index: self.asked,
            fans_px: self.fans_wanted.values().copied().collect(),
        };
        if worker.submit(request) {
            self.asked += 1;
        } else {
            self.dropped += 1;
        }
        came
    }

    /// Pings now, on the caller's thread, from where the vehicle is, into
    /// the structure and the cable as it lies this step.
    pub fn ping(&mut self, sim: &Sim, structure: &ParryAcousticScene) -> &SonarImage {
        let pose = self.pose(sim);
        let scene = WithCable {
            structure,
            cable: cable_scene(sim, pose.position_m, self.sonar.parameters()),
        };
        let image = self.sonar.ping(&scene, &pose, self.seed, self.asked);
        self.asked += 1;
        self.pings += 1;
        self.fans.clear();
        self.latest.insert(image)
    }

    /// The head's pose on the vehicle now.
    fn pose(&self, sim: &Sim) -> roview_sensors::SonarPose {
        let state = sim.vehicle_state();
        self.mount.pose(state.position_m, state.world_from_body)
    }

    /// Pings only while someone looks (the HUD's fan shown, a stream fed):
    /// a ping costs a few milliseconds of the sim's thread (or its
    /// worker's), and nothing else reads the picture. The range and gain stay as set.
    pub fn set_active(&mut self, active: bool) {
        self.active = active;
    }

    /// Whether it pings.
    pub fn is_active(&self) -> bool {
        self.active
    }

    /// The last ping's image.
    pub fn latest(&self) -> Option<&SonarImage> {
        self.latest.as_ref()
    }

    /// Pings whose pictures have come.
    pub fn pings(&self) -> u64 {
        self.pings
    }

    /// The head's parameters as set now.
    pub fn parameters(&self) -> &SonarParameters {
        self.sonar.parameters()
    }

    /// The farthest range shown, m.
    pub fn range_m(&self) -> f32 {
        self.sonar.parameters().range_max_m
    }

    /// The receiver gain, dB.
    pub fn gain_db(&self) -> f32 {
        self.sonar.parameters().gain_db
    }

    /// Steps the range through [`RANGES_M`]: `out` to the next longer,
    /// else the next shorter; stays at either end.
    pub fn step_range(&mut self, out: bool) {
        let now = self.range_m();
        let next = if out {
            RANGES_M.iter().copied().find(|r| *r > now + 1e-3)
        } else {
            RANGES_M.iter().rev().copied().find(|r| *r < now - 1e-3)
        };
        if let Some(range_max_m) = next {
            self.retune(SonarParameters {
                range_max_m,
                ..self.sonar.parameters().clone()
            });
        }
    }

    /// Steps the range out, from the longest back to the shortest.
    pub fn cycle_range(&mut self) {
        if self.range_m() >= RANGES_M[RANGES_M.len() - 1] - 1e-3 {
            self.retune(SonarParameters {
                range_max_m: RANGES_M[0],
                ..self.sonar.parameters().clone()
            });
        } else {
            self.step_range(true);
        }
    }

    /// Raises (`up`) or lowers the gain by [`GAIN_STEP_DB`] within
    /// [`GAIN_RANGE_DB`].
    pub fn step_gain(&mut self, up: bool) {
        let step = if up { GAIN_STEP_DB } else { -GAIN_STEP_DB };
        let gain_db = (self.gain_db() + step).clamp(GAIN_RANGE_DB.0, GAIN_RANGE_DB.1);
        self.retune(SonarParameters {
            gain_db,
            ..self.sonar.parameters().clone()
        });
    }

    fn retune(&mut self, params: SonarParameters) {
        // The presets lie inside the parameters' bounds, so this holds.
        let _ = self.set_parameters(params);
    }

    /// Fits a head with other parameters (more beams, another field),
    /// or says which field is out of bounds and keeps the old one.
    pub fn set_parameters(&mut self, params: SonarParameters) -> Result<(), SensorError> {
        self.sonar = ImagingSonar::new(params)?;
        Ok(())
    }
}

/// The imaging sonar each vehicle profile carries. The `roview`
/// profile's is the default inspection head (256 beams over 130° × 20°,
/// a Gemini 720is-class unit); the `bluerov2` profile carries a head
/// often fitted to that vehicle, an Oculus M750d-class unit: 512 beams
/// over the same field (the figures [`SonarParameters`] cites). Any other
/// name gets the default.
pub fn head_for_profile(profile: &str) -> SonarParameters {
    match profile {
        "bluerov2" => SonarParameters {
            beams: 512,
            ..SonarParameters::default()
        },
        _ => SonarParameters::default(),
    }
}

/// The structure and the cable together: the nearer hit of the two.
pub(crate) struct WithCable<'a> {
    pub structure: &'a ParryAcousticScene,
    pub cable: ParryAcousticScene,
}

impl AcousticScene for WithCable<'_> {
    fn cast(&self, origin: Vec3, dir: Vec3, max_m: f32) -> Option<AcousticHit> {
        let wall = self.structure.cast(origin, dir, max_m);
        let reach = wall.map_or(max_m, |h| h.distance_m);
        self.cable.cast(origin, dir, reach).or(wall)
    }
}

/// Within this range of the head the cable is drawn as wide as a beam, m.
pub const CABLE_SEEN_WITHIN_M: f32 = 10.0;

/// The tether as it lies now, as one compound of capsules (its own
/// bounding tree) of the links within range of the head.
///
/// A beam is about half a degree wide, and a cable anywhere across it
/// echoes into it; but the model samples each beam with rays at one
/// azimuth, 0.6° apart in elevation, which slip past an 8 mm cable a few
/// metres off. So within [`CABLE_SEEN_WITHIN_M`] each link is fattened
/// to the beam's footprint at its range (a thin line one beam wide, as a
/// real fan shows a tether); farther out it keeps its own radius and is
/// seldom hit: the cable shows close in, not across the harbour.
fn cable_scene(sim: &Sim, sonar_m: Vec3, params: &SonarParameters) -> ParryAcousticScene {
    let mut scene = ParryAcousticScene::new();
    let Some(tether) = sim.tether() else {
        return scene;
    };
    let radius_m = (0.5 * tether.parameters().diameter_m) as f32;
    let beam_rad = (params.fov_h_deg / params.beams as f32)
        .max(params.fov_v_deg / params.rays_per_beam as f32)
        .to_radians();
    let links: Vec<(Pose, SharedShape)> = tether
        .nodes()
        .windows(2)
        .map(|w| (w[0].as_vec3(), w[1].as_vec3()))
        .filter_map(|(a, b)| {
            let range_m = sonar_m.distance(0.5 * (a + b));
            if range_m > params.range_max_m + a.distance(b) {
                return None;
            }
            let r = if range_m <= CABLE_SEEN_WITHIN_M {
                radius_m.max(0.5 * beam_rad * range_m)
            } else {
                radius_m
            };
            Some((Pose::IDENTITY, SharedShape::capsule(a, b, r)))
        })
        .collect();
    if !links.is_empty() {
        scene.push(
            Pose::IDENTITY,
            SharedShape::compound(links),
            AcousticMaterial::Cable,
        );
    }
    scene
}

/// The sim's structure as sound sees it: the harbour's parts by what they
/// are made of (the hull steel, or fouling from LoF 3 on, when growth
/// covers most of it; the quay, pier and piles concrete; the dredged
/// berth's floor mud), or the open-water seabed (sand) and the scenario's
/// structure (concrete). The cable moves, so each ping adds it as it lies.
pub(crate) fn acoustic_world(sim: &Sim, look: &Look) -> ParryAcousticScene {
    let mut scene = ParryAcousticScene::new();
    let hull = if look.fouling_lof >= 3 {
        AcousticMaterial::Fouling
    } else {
        AcousticMaterial::Steel
    };
    match sim.harbour() {
        Some(h) => {
            for (part, pose, shape) in h.colliders() {
                let material = match part {
                    HarbourPart::Seabed => AcousticMaterial::Mud,
                    HarbourPart::Quay
                    | HarbourPart::Fender
                    | HarbourPart::Pier
                    | HarbourPart::Pile => AcousticMaterial::Concrete,
                    HarbourPart::Hull => hull,
                    HarbourPart::Component => AcousticMaterial::Steel,
                };
                scene.push(*pose, shape.clone(), material);
            }
            for o in &sim.config().obstacles {
                let (pose, shape) = o.shape();
                scene.push(pose, shape, AcousticMaterial::Concrete);
            }
        }
        None => {
            // Open water: the seabed is the sim's first obstacle, then the
            // scenario's structure.
            for (i, o) in sim.obstacles().iter().enumerate() {
                let material = if i == 0 {
                    AcousticMaterial::Sand
                } else {
                    AcousticMaterial::Concrete
                };
                scene.push(o.pose, o.shape.clone(), material);
            }
        }
    }
    scene
}
