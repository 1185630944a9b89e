//! `roview render`: one moment of a scenario, rendered headless to PNG.

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};
use roview_render::{Camera, Quality, RenderScene, Renderer, View, flat_seabed, harbour_meshes};
use roview_sim::{InputLog, Scenario, simulate};

use crate::headless::HeadlessError;

/// Where the camera is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum CameraKind {
    /// The pilot's forward camera on the vehicle.
    Fpv,
    /// Behind and above the vehicle, looking at it.
    Chase,
    /// Abeam of the vessel's midship, underwater (open water: round the vehicle).
    Orbit,
}

/// Which image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ViewKind {
    /// What the pilot sees.
    Final,
    /// R = 255 macrofouling, G = 255 slime, B = 255 underwater hull.
    FoulingMask,
    /// 16-bit grey: the view ray's range in centimetres (0: nothing hit).
    Range,
}

/// What the user asked for.
pub struct RenderArgs {
    /// The scenario.
    pub scenario: PathBuf,
    /// The PNG to write.
    pub out: PathBuf,
    /// Image size, px.
    pub size: (u32, u32),
    /// Simulation time of the moment, s.
    pub at_s: f64,
    /// Camera.
    pub camera: CameraKind,
    /// View.
    pub view: ViewKind,
}

/// Parses `WxH`.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or("size must be WxH, e.g. 960x540")?;
    let w: u32 = w.trim().parse().map_err(|_| "width must be a number")?;
    let h: u32 = h.trim().parse().map_err(|_| "height must be a number")?;
    if !(16..=4096).contains(&w) || !(16..=4096).contains(&h) {
        return Err("width and height must be 16..=4096".into());
    }
    Ok((w, h))
}

/// Builds the scene of a scenario's moment.
pub fn scene_of(
    scenario: &Scenario,
    at_s: f64,
    camera: CameraKind,
    view: ViewKind,
) -> Result<RenderScene, HeadlessError> {
    let log = InputLog::from_scenario(scenario);
    let steps = ((at_s * scenario.step_hz).round() as u64).min(log.steps);
    let sim = simulate(&log, steps).map_err(HeadlessError::Sim)?;
    let state = sim.vehicle_state();
    let p = state.position_m;
    let forward = (state.world_from_body * DVec3::X).as_vec3();
    let fpv = p.as_vec3() + forward * 0.25;
    let mut scene = RenderScene::open_water(scenario.visibility_m);
    scene.swell = sim.config().ocean.swell.clone();
    scene.time_s = sim.time_s();
    scene.snow = scenario.render.snow;
    scene.post = scenario.render.post;
    scene.current_mps = sim.config().ocean.current.velocity_mps(0.0).as_vec3();
    scene.fouling_lof = scenario.fouling_lof;
    scene.view = match view {
        ViewKind::Final => View::Final,
        ViewKind::FoulingMask => View::FoulingMask,
        ViewKind::Range => View::Range,
    };
    scene.meshes = match sim.harbour() {
        Some(h) => harbour_meshes(h),
        None => vec![flat_seabed(scenario.seabed_depth_m as f32, 600.0)],
    };
    scene.camera = match (camera, sim.harbour()) {
        (CameraKind::Fpv, _) => Camera {
            position: fpv,
            forward,
            up: Vec3::Y,
            fov_y_deg: 60.0,
        },
        (CameraKind::Chase, _) => {
            let eye = p.as_vec3() - forward * 3.0 + Vec3::Y * 1.0;
            Camera {
                position: eye,
                forward: p.as_vec3() - eye,
                up: Vec3::Y,
                fov_y_deg: 60.0,
            }
        }
        (CameraKind::Orbit, Some(h)) => {
            let f = &h.vessel.description.hull;
            let target = Vec3::new(0.0, -0.5 * f.draft_m, 0.0);
            // Abeam on the open side, close enough to see the plating in
            // the chosen visibility (a third of it, 3–12 m off the side).
            let off = (scenario.visibility_m as f32 / 3.0).clamp(3.0, 12.0);
            let eye = Vec3::new(0.0, -0.5 * f.draft_m, 0.5 * f.beam_m + off);
            Camera {
                position: eye,
                forward: target - eye,
                up: Vec3::Y,
                fov_y_deg: 60.0,
            }
        }
        (CameraKind::Orbit, None) => {
            let eye = p.as_vec3() + Vec3::new(6.0, 1.0, 0.0);
            Camera {
                position: eye,
                forward: p.as_vec3() - eye,
                up: Vec3::Y,
                fov_y_deg: 60.0,
            }
        }
    };
    scene.shadows = scenario.render.shadows;
    scene.quality = match scenario.render.quality.as_str() {
        "low" => Quality::Low,
        "high" => Quality::High,
        _ => Quality::Medium,
    };
    if scenario.render.lights {
        scene.mount_lamp_rig(fpv, forward);
    }
    Ok(scene)
}

/// `roview render`.
pub fn run(args: &RenderArgs) -> Result<(), HeadlessError> {
    let scenario = Scenario::load(&args.scenario)?;
    let scene = scene_of(&scenario, args.at_s, args.camera, args.view)?;
    let renderer = Renderer::new_headless().map_err(|e| HeadlessError::Render(e.to_string()))?;
    let (w, h) = args.size;
    let frame = renderer
        .render(&scene, w, h)
        .map_err(|e| HeadlessError::Render(e.to_string()))?;
    let result = match args.view {
        ViewKind::Final => {
            let pixels = frame
                .display
                .clone()
                .unwrap_or_else(|| frame.to_srgb8(scene.exposure));
            write_png(
                &args.out,
                w,
                h,
                png::ColorType::Rgba,
                png::BitDepth::Eight,
                &pixels,
            )
        }
        ViewKind::FoulingMask => write_png(
            &args.out,
            w,
            h,
            png::ColorType::Rgba,
            png::BitDepth::Eight,
            &frame.to_mask8(),
        ),
        ViewKind::Range => {
            let bytes: Vec<u8> = frame
                .to_range_cm()
                .iter()
                .flat_map(|v| v.to_be_bytes())
                .collect();
            write_png(
                &args.out,
                w,
                h,
                png::ColorType::Grayscale,
                png::BitDepth::Sixteen,
                &bytes,
            )
        }
    };
    result.map_err(|e| HeadlessError::Io {
        context: format!("cannot write {}", args.out.display()),
        source: e,
    })?;
    tracing::info!(
        "rendered {}×{} on {} to {}",
        w,
        h,
        renderer.adapter_name,
        args.out.display()
    );
    Ok(())
}

fn write_png(
    path: &Path,
    w: u32,
    h: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
) -> std::io::Result<()> {
    let file = std::fs::File::create(path)?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    encoder.set_color(color);
    encoder.set_depth(depth);
    let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
    writer.write_image_data(data).map_err(std::io::Error::other)
}
