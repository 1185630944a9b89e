//! The plain scene description the renderer draws: no rapier, no sim.

use std::sync::Arc;

use glam::Vec3;
use roview_ocean::{GerstnerSwell, WaterOptics};

/// Surface kinds of the PBR-lite model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Material {
    /// Painted steel: antifouling red below the boot-top, black above.
    PaintedSteel = 0,
    /// Concrete (quay, pier).
    Concrete = 1,
    /// Sand and silt (seabed).
    Sand = 2,
    /// Rubber (fenders).
    Rubber = 3,
    /// Bronze and zinc fittings (propellers, anodes, gratings).
    Fitting = 4,
    /// A perfectly black target, for calibration.
    Black = 5,
    /// White paint (draft marks, names).
    WhitePaint = 6,
    /// The vehicle's black HDPE frame and thruster pods.
    Frame = 7,
    /// Yellow syntactic foam and the yellow umbilical jacket.
    Buoyancy = 8,
    /// Nickel-aluminium bronze (propellers).
    Bronze = 9,
    /// Zinc (sacrificial anodes).
    Zinc = 10,
    /// Window glass (the wheelhouse).
    Glass = 11,
    /// Bare and anodised aluminium (the vehicle's end caps and brackets).
    Aluminium = 12,
    /// Clear acrylic (the vehicle's tubes and camera dome).
    Acrylic = 13,
    /// A lamp's face, glowing while the lamps are on.
    LampFace = 14,
    /// Black paint (the lettering of names on their white boards).
    BlackPaint = 15,
}

/// The families of surfaces the scene pass compiles a pipeline for each
/// (scene.wgsl, `MATERIAL`): a software rasteriser pays for every
/// material's code on every pixel if one shader holds them all.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MaterialFamily {
    /// From a table: fenders, paint, glass, the vehicle.
    Plain = 0,
    /// The hull's painted plating.
    Hull = 1,
    /// Bronze, zinc and painted fittings on the hull.
    Fitting = 2,
    /// The seabed.
    Seabed = 3,
    /// The quay, the pier and piles.
    Concrete = 4,
}

impl Material {
    /// Whether fouling grows on it under water: the hull's steel and its
    /// fittings (scene.wgsl's `hull` is the same two families).
    pub fn can_foul(self) -> bool {
        matches!(
            self.family(),
            MaterialFamily::Hull | MaterialFamily::Fitting
        )
    }

    /// Which pipeline family draws it.
    pub fn family(self) -> MaterialFamily {
        match self {
            Self::PaintedSteel => MaterialFamily::Hull,
            Self::Fitting | Self::Bronze | Self::Zinc => MaterialFamily::Fitting,
            Self::Sand => MaterialFamily::Seabed,
            Self::Concrete => MaterialFamily::Concrete,
            _ => MaterialFamily::Plain,
        }
    }

    /// Whether it shades the daylight in the water (the daylight field):
    /// structure, not the seabed, the vehicle and its umbilical (which
    /// move every frame) or the calibration black.
    pub fn shades_daylight(self) -> bool {
        !matches!(
            self,
            Self::Sand
                | Self::Black
                | Self::Frame
                | Self::Buoyancy
                | Self::Aluminium
                | Self::Acrylic
                | Self::LampFace
        )
    }
}

/// A triangle mesh in world coordinates.
#[derive(Clone, Debug)]
pub struct RenderMesh {
    /// Positions, m.
    pub positions: Vec<Vec3>,
    /// Unit normals.
    pub normals: Vec<Vec3>,
    /// Fouling niche weight per vertex, 0..1.
    pub niche: Vec<f32>,
    /// Counter-clockwise triangles.
    pub triangles: Vec<[u32; 3]>,
    /// What it is made of.
    pub material: Material,
}

impl RenderMesh {
    /// A flat-shaded mesh from triangles over shared points (each triangle
    /// gets its own corners and face normal), for small props whose
    /// tessellation has no normals of its own.
    pub fn flat(points: &[Vec3], triangles: &[[u32; 3]], material: Material) -> Self {
        let mut positions = Vec::with_capacity(triangles.len() * 3);
        let mut normals = Vec::with_capacity(triangles.len() * 3);
        let mut out = Vec::with_capacity(triangles.len());
        for t in triangles {
            let [a, b, c] = t.map(|i| points.get(i as usize).copied().unwrap_or(Vec3::ZERO));
            let n = (b - a).cross(c - a).normalize_or_zero();
            let base = positions.len() as u32;
            positions.extend([a, b, c]);
            normals.extend([n; 3]);
            out.push([base, base + 1, base + 2]);
        }
        Self {
            niche: vec![0.0; positions.len()],
            positions,
            normals,
            triangles: out,
            material,
        }
    }
}

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position, world, m.
    pub position: Vec3,
    /// Viewing direction.
    pub forward: Vec3,
    /// Up direction.
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
}

/// One of the vehicle's lamps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lamp {
    /// Position, world, m.
    pub position: Vec3,
    /// Beam axis.
    pub axis: Vec3,
    /// Half angle of the beam, degrees: where the intensity has fallen to
    /// half the axis's (the beam falls off smoothly past it, with no hard
    /// rim: common.wgsl, `beam_profile`).
    pub half_angle_deg: f32,
    /// On-axis luminous intensity relative to the surface daylight: cd
    /// per lx of daylight, so the illuminance at 1 m in units of the
    /// daylight.
    pub intensity: f32,
}

/// The surface daylight the renderer's `daylight = 1` stands for, lx: a
/// bright overcast sky (CIE overcast daylight is of the order of 10 klx;
/// full daylight out of the sun 10–25 klx).
pub const DAYLIGHT_LUX: f32 = 10_000.0;

/// The Blue Robotics Lumen subsea light, the BlueROV2's lamp: 1500 lm,
/// a 135° beam in air (Blue Robotics, BlueROV2 specifications), which the
/// flat port narrows in water to 2·asin(sin 67.5° / 1.333) ≈ 88°.
pub const LUMEN_LUMENS: f32 = 1500.0;
/// The Lumen's beam half angle in water, degrees (see [`LUMEN_LUMENS`]).
pub const LUMEN_HALF_ANGLE_IN_WATER_DEG: f32 = 43.9;

impl Lamp {
    /// A lamp of a rating: its luminous flux (lm) spread over the beam
    /// profile of `half_angle_deg` (half power there, common.wgsl's
    /// `beam_profile`), as an on-axis intensity relative to the daylight.
    /// For the profile 2^(−(1 − cos θ)/k), k = 1 − cos θ_half, the flux
    /// over the forward hemisphere is 2π I₀ k/ln 2 (1 − 2^(−1/k)).
    pub fn rated(position: Vec3, axis: Vec3, lumens: f32, half_angle_deg: f32) -> Self {
        let k = 1.0 - half_angle_deg.to_radians().cos();
        let solid_angle_sr =
            std::f32::consts::TAU * k / std::f32::consts::LN_2 * (1.0 - (-1.0 / k).exp2());
        Self {
            position,
            axis: axis.normalize(),
            half_angle_deg,
            intensity: lumens / solid_angle_sr / DAYLIGHT_LUX,
        }
    }

    /// A Blue Robotics Lumen at `position` pointing along `axis`.
    pub fn lumen(position: Vec3, axis: Vec3) -> Self {
        Self::rated(position, axis, LUMEN_LUMENS, LUMEN_HALF_ANGLE_IN_WATER_DEG)
    }
}

/// Quality presets, for lower-end machines: the one enum the scenario and
/// the settings name too.
pub use roview_ocean::Quality;

/// What each preset costs: low draws no in-water beams, 256² shadow maps
/// without filtering, the scene at half the output's width and height;
/// medium beams in 8 steps, 512² shadow maps, a 3×3 PCF tent (four
/// bilinear comparison taps), the scene at 3/4 size; high beams in 16
/// steps, 1024² shadow maps, a 5×5 PCF tent (nine taps), full resolution.
pub trait QualityPreset {
    /// (beam steps, shadow map size, PCF radius: 0 one tap, 1 four, 2 nine).
    fn settings(self) -> (u32, u32, u32);
    /// Scale of the scene's internal resolution against the output's.
    fn render_scale(self) -> f32;
}

impl QualityPreset for Quality {
    /// (beam steps, shadow map size, PCF radius: 0 one tap, 1 four, 2 nine).
    fn settings(self) -> (u32, u32, u32) {
        match self {
            Self::Low => (0, 256, 0),
            Self::Medium => (8, 512, 1),
            Self::High => (16, 1024, 2),
        }
    }

    /// Scale of the scene's internal resolution against the output's, per
    /// axis, on the product's display paths (post upsamples; the fouling
    /// and the haze are low-frequency, and grain and blur hide the rest).
    /// Tools and tests (`Renderer::render`) always draw at full size.
    fn render_scale(self) -> f32 {
        match self {
            Self::Low => 0.5,
            Self::Medium => 0.75,
            Self::High => 1.0,
        }
    }
}

/// How far either side of the camera the vehicle's two lamps sit, m: the
/// BlueROV2 carries its pair of Lumens on the front of the frame, a hand's
/// breadth off the camera.
pub const LAMP_SPACING_M: f32 = 0.14;

impl RenderScene {
    /// Mounts the vehicle's lamps at a camera: two Blue Robotics Lumens
    /// (1500 lm each, 88° in water), one either side of the camera, toed
    /// in a little; both cast shadows. With the lamps this close to each
    /// other and what they light metres away, the renderer shades them
    /// with one shadow map.
    pub fn mount_lamp_rig(&mut self, position: Vec3, forward: Vec3) {
        let forward = forward.normalize();
        self.lamp = None;
        let right = forward.cross(Vec3::Y).normalize_or_zero();
        self.side_lamps = [-1.0f32, 1.0]
            .map(|side| {
                Lamp::lumen(
                    position + right * (LAMP_SPACING_M * side),
                    (forward - right * (0.03 * side)).normalize(),
                )
            })
            .to_vec();
    }
}

/// Which image to produce.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// What the pilot sees.
    Final,
    /// R: macrofouling, G: slime, B: underwater hull (tools and tests).
    FoulingMask,
    /// The view ray's range.
    Range,
}

/// Everything one frame draws.
#[derive(Clone, Debug)]
pub struct RenderScene {
    /// The camera.
    pub camera: Camera,
    /// The meshes. Shared: the renderer keeps each one's GPU buffers for
    /// as long as some scene holds the `Arc`, so static geometry is
    /// uploaded once; a mesh that changes is a new `Arc`.
    pub meshes: Vec<Arc<RenderMesh>>,
    /// The water's optics (visibility).
    pub water: WaterOptics,
    /// Sea level, world y, m.
    pub sea_level_y: f32,
    /// The swell: the ocean crate's height field, drawn as the surface.
    pub swell: GerstnerSwell,
    /// Simulation time of the frame, s (the swell's phase).
    pub time_s: f64,
    /// Draw the sea surface.
    pub surface: bool,
    /// Draw marine snow (off in calibration scenes).
    pub snow: bool,
    /// Post-process the final view on the GPU (exposure, grade, blur,
    /// grain, vignette) into 8-bit display colour; off in calibration
    /// scenes, which read the linear radiance.
    pub post: bool,
    /// Exposure applied before tone mapping.
    pub exposure: f32,
    /// The camera's auto exposure, on the final view: `None` holds
    /// `exposure` (tools, tests, calibration); `Some(channel)` meters each
    /// frame and stops down below `exposure` (never above it) when the
    /// picture is bright, such as the lamps on a hull at arm's length,
    /// following over a fraction of a second of scene time. Each channel
    /// (one per camera) keeps its own state between frames.
    pub auto_exposure: Option<u32>,
    /// The water's drift velocity for the snow (the current), world, m/s.
    pub current_mps: Vec3,
    /// Surface daylight irradiance (relative; 1 is a bright overcast day).
    pub daylight: f32,
    /// The flood lamp, when the lights are on.
    pub lamp: Option<Lamp>,
    /// The two narrower side accents (shadowed), when the lights are on.
    pub side_lamps: Vec<Lamp>,
    /// Side-lamp shadows.
    pub shadows: bool,
    /// The lamps' beams in the water (in-scatter), where the quality has
    /// beam steps.
    pub beams: bool,
    /// Quality preset.
    pub quality: Quality,
    /// A multiplier of the preset's render scale on the display paths,
    /// 0.6–1 (`resolution`: a window holding its frame rate); 1 draws at
    /// the preset's scale. Tools and tests draw at full size regardless.
    pub resolution_scale: f32,
    /// Level of Fouling, 0–5.
    pub fouling_lof: u8,
    /// Which view.
    pub view: View,
    /// The camera dome's fog or fouling, 0..1: a blur and a veil over the
    /// picture (an instructor's fault).
    pub dome_fog: f32,
    /// The video link is down: the picture is the topside's "no video"
    /// screen (an instructor's fault).
    pub video_lost: bool,
    /// The point the daylight field is placed round, world (it snaps to a
    /// 16 m grid): the vehicle, so that its cameras a few metres apart (the
    /// window's chase camera and the stream's FPV, drawn in one frame)
    /// share one field instead of each baking its own where they straddle
    /// a snap line; `None`: the camera.
    pub daylight_anchor: Option<Vec3>,
}

impl RenderScene {
    /// Open water: no meshes, the camera 5 m deep looking north.
    pub fn open_water(visibility_m: f64) -> Self {
        Self {
            camera: Camera {
                position: Vec3::new(0.0, -5.0, 0.0),
                forward: Vec3::NEG_Z,
                up: Vec3::Y,
                fov_y_deg: 60.0,
            },
            meshes: Vec::new(),
            water: WaterOptics::from_visibility(visibility_m),
            sea_level_y: 0.0,
            swell: GerstnerSwell::default(),
            time_s: 0.0,
            surface: true,
            snow: false,
            post: false,
            exposure: 6.0,
            auto_exposure: None,
            current_mps: Vec3::ZERO,
            daylight: 1.0,
            lamp: None,
            side_lamps: Vec::new(),
            shadows: true,
            beams: true,
            quality: Quality::Medium,
            resolution_scale: 1.0,
            fouling_lof: 0,
            view: View::Final,
            dome_fog: 0.0,
            video_lost: false,
            daylight_anchor: None,
        }
    }
}

/// A closed axis-aligned box as a render mesh.
pub fn box_render_mesh(centre: Vec3, half: Vec3, material: Material) -> Arc<RenderMesh> {
    Arc::new(crate::vehicle_scene::oriented_box(
        centre,
        half,
        glam::Quat::IDENTITY,
        material,
    ))
}
