//! Sim state → render scene: the one place that turns what the sim
//! holds (vehicle pose, umbilical nodes, harbour, ocean) into the plain
//! scene the renderer draws. Static geometry is built once per run and
//! shared by `Arc`, so the renderer uploads it once; the vehicle and the
//! umbilical are rebuilt each frame (a few hundred triangles).

use std::sync::Arc;

use glam::{DVec3, Vec3};
use roview_render::{
    Camera, Material, Quality, RenderMesh, RenderScene, UMBILICAL_DRAWN_RADIUS_M, View,
    flat_seabed, harbour_meshes, umbilical_mesh, vehicle_meshes,
};
use roview_sim::{Look, Sim};

/// Where the camera is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraKind {
    /// The pilot's forward camera on the vehicle.
    Fpv,
    /// Behind and above the vehicle, looking at it.
    Chase,
    /// Abeam of the vessel's midship, underwater (open water: round the vehicle).
    Orbit,
}

/// The pilot camera's offset ahead of the vehicle origin, body x, m: just
/// outside the frame's front face, where the lamps sit too.
pub const FPV_AHEAD_M: f64 = 0.25;
/// The pilot camera's vertical field of view, degrees.
pub const FPV_FOV_Y_DEG: f32 = 60.0;

/// The pilot camera of a vehicle state: eye position and viewing
/// direction (world), the camera tilted on its mount. The renderer's FPV
/// and the mission's captures both use this one.
pub fn fpv_eye(state: &roview_sim::VehicleState) -> (Vec3, Vec3) {
    let eye = state.position_m + state.world_from_body * DVec3::X * FPV_AHEAD_M;
    // Fossen body axes: x forward, z down, so a tilt up leans toward −z.
    let t = state.camera_tilt_rad;
    let look_body = DVec3::new(t.cos(), 0.0, -t.sin());
    (eye.as_vec3(), (state.world_from_body * look_body).as_vec3())
}

/// A drill's gates, drawn at its path's waypoints (a closed path's last,
/// its first again, once): square frames of yellow foam 1.5 m across,
/// facing along the leg that arrives at each (the first along the leg
/// that leaves it). Drawn only: the vehicle flies through them.
fn gates(path: &[[f64; 3]]) -> Vec<Arc<RenderMesh>> {
    const HALF_M: f32 = 0.75;
    const BAR_M: f32 = 0.03;
    let points: Vec<Vec3> = path
        .iter()
        .map(|p| DVec3::from_array(*p).as_vec3())
        .collect();
    let closed = points.len() > 2 && points.first() == points.last();
    let count = if closed {
        points.len() - 1
    } else {
        points.len()
    };
    let mut out = Vec::new();
    for i in 0..count {
        let along = match (i.checked_sub(1).map(|j| points[j]), points.get(i + 1)) {
            (Some(prev), _) => points[i] - prev,
            (None, Some(next)) => *next - points[i],
            (None, None) => Vec3::NEG_Z,
        };
        let along = Vec3::new(along.x, 0.0, along.z)
            .try_normalize()
            .unwrap_or(Vec3::NEG_Z);
        let side = Vec3::Y.cross(along);
        let rotation = glam::Quat::from_mat3(&glam::Mat3::from_cols(side, Vec3::Y, -along));
        let c = points[i];
        for (offset, half) in [
            (Vec3::Y * HALF_M, Vec3::new(HALF_M + BAR_M, BAR_M, BAR_M)),
            (-Vec3::Y * HALF_M, Vec3::new(HALF_M + BAR_M, BAR_M, BAR_M)),
            (side * HALF_M, Vec3::new(BAR_M, HALF_M, BAR_M)),
            (-side * HALF_M, Vec3::new(BAR_M, HALF_M, BAR_M)),
        ] {
            out.push(Arc::new(roview_render::vehicle_scene::oriented_box(
                c + offset,
                half,
                rotation,
                Material::Buoyancy,
            )));
        }
    }
    out
}

/// Builds render scenes of one run's sim.
pub struct SceneBuilder {
    statics: Vec<Arc<RenderMesh>>,
    visibility_m: f64,
    fouling_lof: u8,
    snow: bool,
    post: bool,
    shadows: bool,
    /// The lamps as drawn regardless of the command (the view tool's L),
    /// else as the sim's last command has them.
    lights_override: Option<bool>,
    /// The cameras' auto exposure (`[render] auto_exposure`).
    auto_exposure: bool,
    quality: Quality,
}

impl SceneBuilder {
    /// The static geometry of the sim's world, in the dive's look.
    pub fn new(sim: &Sim, look: &Look) -> Self {
        let mut statics = match sim.harbour() {
            Some(h) => harbour_meshes(h),
            None => vec![flat_seabed(sim.config().seabed_depth_m as f32, 600.0)],
        };
        // The scenario's piles, beams and plates, from their collider shapes.
        statics.extend(sim.config().obstacles.iter().map(|o| {
            let (points, triangles) = o.triangles();
            Arc::new(RenderMesh::flat(&points, &triangles, Material::Concrete))
        }));
        if let Some(drill) = &look.drill {
            statics.extend(gates(&drill.path_m));
        }
        let render = &look.render;
        Self {
            statics,
            visibility_m: look.visibility_m,
            fouling_lof: look.fouling_lof,
            snow: render.snow,
            post: render.post,
            shadows: render.shadows,
            lights_override: None,
            auto_exposure: render.auto_exposure,
            quality: render.quality,
        }
    }

    /// Draws the lamps on or off whatever the commands say (`None`: as
    /// they say). The view tool's L; a pilot's lamps are a command.
    pub fn override_lights(&mut self, on: Option<bool>) {
        self.lights_override = on;
    }

    /// Whether the lamps are drawn now.
    pub fn lights_on(&self, sim: &Sim) -> bool {
        self.lights_override.unwrap_or(sim.lamps().is_on())
    }

    /// Sets the quality preset (the game's settings).
    pub fn set_quality(&mut self, quality: Quality) {
        self.quality = quality;
    }

    /// The scene of the sim's present moment from `camera`.
    pub fn scene(&self, sim: &Sim, camera: CameraKind, view: View) -> RenderScene {
        self.scene_with(sim, &sim.vehicle_state(), camera, view)
    }

    /// The scene with the vehicle at `state` rather than where the sim has
    /// it: the game's render interpolation between the last two steps, and
    /// the vehicle hanging from the quay before it is deployed.
    pub fn scene_with(
        &self,
        sim: &Sim,
        state: &roview_sim::VehicleState,
        camera: CameraKind,
        view: View,
    ) -> RenderScene {
        let state = *state;
        let p = state.position_m.as_vec3();
        let (fpv, look) = fpv_eye(&state);
        // The frame's own forward: the lamps are fixed to it, and only the
        // camera tilts.
        let forward = (state.world_from_body * DVec3::X).as_vec3();
        let mut scene = RenderScene::open_water(self.visibility_m);
        scene.swell = sim.config().ocean.swell.clone();
        scene.time_s = sim.time_s();
        scene.snow = self.snow;
        scene.post = self.post;
        scene.shadows = self.shadows;
        scene.quality = self.quality;
        scene.current_mps = sim.config().ocean.current.velocity_mps(0.0).as_vec3();
        // The vehicle's camera shows what its dome and link suffer.
        if camera == CameraKind::Fpv && view == View::Final {
            let faults = sim.faults();
            scene.dome_fog = faults.camera_fog as f32;
            scene.video_lost = faults.video_down(sim.time_s());
        }
        scene.fouling_lof = self.fouling_lof;
        scene.view = view;
        // One auto exposure state per camera (the renderer keeps them).
        scene.auto_exposure = self.auto_exposure.then_some(camera as u32);
        scene.meshes = self.statics.clone();
        scene
            .meshes
            .extend(vehicle_meshes(p, state.world_from_body.as_quat()));
        if let Some(tube) = sim.tether().and_then(|t| {
            let shown_offset = state.position_m - sim.vehicle_state().position_m;
            umbilical_mesh(
                &drawn_umbilical(t.nodes(), shown_offset),
                UMBILICAL_DRAWN_RADIUS_M,
            )
        }) {
            scene.meshes.push(tube);
        }
        scene.camera = match (camera, sim.harbour()) {
            (CameraKind::Fpv, _) => Camera {
                position: fpv,
                forward: look,
                up: Vec3::Y,
                fov_y_deg: FPV_FOV_Y_DEG,
            },
            (CameraKind::Chase, _) => {
                let eye = p - forward * 3.0 + Vec3::Y * 1.0;
                Camera {
                    position: eye,
                    forward: p - eye,
                    up: Vec3::Y,
                    fov_y_deg: 60.0,
                }
            }
            (CameraKind::Orbit, Some(h)) => {
                let f = &h.vessel.description.hull;
                let target = Vec3::new(0.0, -0.5 * f.draft_m, 0.0);
                // Abeam on the open side, close enough to see the plating in
                // the chosen visibility (a third of it, 3–12 m off the side).
                let off = (self.visibility_m as f32 / 3.0).clamp(3.0, 12.0);
                let eye = Vec3::new(0.0, -0.5 * f.draft_m, 0.5 * f.beam_m + off);
                Camera {
                    position: eye,
                    forward: target - eye,
                    up: Vec3::Y,
                    fov_y_deg: 60.0,
                }
            }
            (CameraKind::Orbit, None) => {
                let eye = p + Vec3::new(6.0, 1.0, 0.0);
                Camera {
                    position: eye,
                    forward: p - eye,
                    up: Vec3::Y,
                    fov_y_deg: 60.0,
                }
            }
        };
        if camera != CameraKind::Fpv {
            // Moved down, the eye still looks at what it looked at.
            let crest_m = scene.swell.waves.iter().map(|w| w.amplitude_m).sum::<f64>() as f32;
            let eye = scene.camera.position;
            let target = eye + scene.camera.forward;
            let kept = keep_on_vehicles_side(eye, p, scene.sea_level_y, crest_m);
            if kept != eye {
                scene.camera.position = kept;
                scene.camera.forward = target - kept;
            }
        }
        if self.lights_on(sim) {
            scene.mount_lamp_rig(fpv, forward);
        }
        // The daylight field round the vehicle for the cameras near it, so
        // the window's chase camera and the stream's FPV share one (the
        // orbit camera abeam a vessel may be far from the vehicle).
        let near_vehicle = !(camera == CameraKind::Orbit && sim.harbour().is_some());
        scene.daylight_anchor = near_vehicle.then_some(p);
        scene
    }
}

/// A chase or orbit eye kept on the side of the sea surface the vehicle
/// is on (the chase camera rose out of the water beside a hull and showed
/// a flat grey sea): under water, at least the swell's highest crest
/// plus 0.3 m below the mean surface, so no wave lifts the surface past
/// it, and never below the vehicle.
fn keep_on_vehicles_side(eye: Vec3, vehicle: Vec3, sea_level_y: f32, crest_m: f32) -> Vec3 {
    let ceiling_y = sea_level_y - crest_m - 0.3;
    if vehicle.y < sea_level_y && eye.y > ceiling_y {
        Vec3::new(eye.x, ceiling_y.max(vehicle.y), eye.z)
    } else {
        eye
    }
}

/// How much of the cable, from the vehicle end, follows the drawn vehicle
/// where it is shown away from the sim's (between two steps, or lowered
/// from the quay while it deploys), m.
const UMBILICAL_FOLLOW_M: f64 = 3.0;

/// The cable's nodes for drawing: the vehicle end moved by the drawn
/// vehicle's offset from the sim's, the move fading out over the last
/// [`UMBILICAL_FOLLOW_M`] of cable, so the line stays clipped to the
/// vehicle wherever it is drawn.
fn drawn_umbilical(nodes: &[DVec3], shown_offset: DVec3) -> Vec<glam::Vec3> {
    let mut from_end_m = 0.0;
    let mut drawn = vec![glam::Vec3::ZERO; nodes.len()];
    for i in (0..nodes.len()).rev() {
        if i + 1 < nodes.len() {
            from_end_m += nodes[i].distance(nodes[i + 1]);
        }
        let w = (1.0 - from_end_m / UMBILICAL_FOLLOW_M).clamp(0.0, 1.0);
        drawn[i] = (nodes[i] + shown_offset * (w * w * (3.0 - 2.0 * w))).as_vec3();
    }
    drawn
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chase_eye_stays_under_water_with_the_vehicle() {
        // The vehicle 1.2 m down beside the hull; the chase eye 1 m above
        // it would sit in the troughs of a 0.4 m swell.
        let vehicle = Vec3::new(0.0, -1.2, 0.0);
        let eye = keep_on_vehicles_side(Vec3::new(-3.0, -0.2, 0.0), vehicle, 0.0, 0.4);
        assert!(eye.y <= -0.7 && eye.y >= vehicle.y, "{eye}");
        assert_eq!((eye.x, eye.z), (-3.0, 0.0));
        // Deep enough already: untouched; the vehicle on the quay: free.
        let deep = Vec3::new(-3.0, -4.0, 0.0);
        assert_eq!(keep_on_vehicles_side(deep, vehicle, 0.0, 0.4), deep);
        let above = Vec3::new(-3.0, 3.0, 0.0);
        assert_eq!(
            keep_on_vehicles_side(above, Vec3::new(0.0, 2.0, 0.0), 0.0, 0.4),
            above
        );
    }

    /// The hull survey flown by the autopilot: the chase camera never
    /// rises through the surface while the vehicle is under it (it did
    /// beside the tug at 129 s).
    #[test]
    fn the_chase_camera_stays_under_the_surface_through_the_hull_survey() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/scenarios/hull-survey.toml");
        let scenario = roview_sim::Scenario::load(&path).expect("the shipped survey");
        let setup = crate::DiveSetup::quiet("hull-survey.toml");
        let mut dive = crate::Dive::of_scenario(&scenario, setup).unwrap();
        let mut checked = 0;
        while !dive.is_over() && dive.sim().time_s() < 200.0 {
            for _ in 0..24 {
                dive.step(None, None).unwrap();
            }
            let sim = dive.sim();
            let vehicle_y = sim.vehicle_state().position_m.y;
            let surface_y = sim.config().ocean.surface_height_m(
                sim.vehicle_state().position_m.x,
                sim.vehicle_state().position_m.z,
                sim.time_s(),
            );
            if vehicle_y < surface_y - 0.3 {
                let scene = dive.scene(CameraKind::Chase);
                let eye = scene.camera.position;
                let eye_surface = sim.config().ocean.surface_height_m(
                    f64::from(eye.x),
                    f64::from(eye.z),
                    sim.time_s(),
                );
                assert!(
                    f64::from(eye.y) < eye_surface,
                    "at {:.1} s the chase eye {eye} is above the surface {eye_surface:.2}",
                    sim.time_s()
                );
                checked += 1;
            }
        }
        assert!(checked > 500, "only {checked} moments under water");
    }

    /// The FPV and the chase camera (the stream's and the window's, drawn
    /// in one frame) place the daylight field round the vehicle, so they
    /// share it; the orbit camera abeam the vessel places it round itself.
    #[test]
    fn the_vehicles_cameras_share_the_daylight_fields_anchor() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/scenarios/hull-survey.toml");
        let scenario = roview_sim::Scenario::load(&path).expect("the shipped survey");
        let dive = crate::Dive::of_scenario(&scenario, crate::DiveSetup::quiet("survey")).unwrap();
        let vehicle = dive.sim().vehicle_state().position_m.as_vec3();
        for camera in [CameraKind::Fpv, CameraKind::Chase] {
            let scene = dive.scene(camera);
            assert_eq!(scene.daylight_anchor, Some(vehicle), "{camera:?}");
            assert_ne!(scene.camera.position, vehicle, "{camera:?}");
        }
        assert_eq!(dive.scene(CameraKind::Orbit).daylight_anchor, None);
    }
}
