//! The one check of every world a run can start from: a scenario file's
//! and a replay log's header alike pass through [`SimConfig::validate`]
//! (the scenario parser locates its errors in the file, the log loader on
//! the header line, and [`Sim::new`](crate::Sim::new) refuses what slips
//! past both). Every size and count has a bound here, so no input can ask
//! for unbounded work or memory, and the start is checked for the whole
//! vehicle frame against the seabed, the obstacles and the harbour.

use glam::{DQuat, DVec3, Vec3};
use parry3d::math::Pose;
use parry3d::query::{Ray, intersection_test};
use parry3d::shape::SharedShape;
use roview_ocean::frames::world_from_body_rotation;
use roview_tether::TetherError;
use roview_vessel::{FieldError, Harbour, HarbourPart, Vessel, check_in};

use crate::sim_config::{SEABED_HALF_EXTENT_M, SimConfig};

/// What is wrong with a world: the dotted field of [`SimConfig`] and why.
pub type ConfigError = FieldError;

/// Fixed step rates, Hz: 30 (the slowest at which the 0.15 s thruster lag
/// and contacts stay smooth) to 2000.
pub const STEP_HZ_RANGE: (f64, f64) = (30.0, 2000.0);
/// Longest run, s: a day.
pub const MAX_DURATION_S: f64 = 86_400.0;
/// Most fixed steps in one run (duration × step rate): 8 640 000, ten
/// hours at the default 240 Hz. Telemetry is about 260 bytes a step, so
/// the bound keeps a run's `telemetry.csv` under about 2.3 GB.
pub const MAX_STEPS: u64 = 8_640_000;
/// Most `[[input]]` entries in a scenario: 10 000 (a scripted drill has
/// tens).
pub const MAX_INPUTS: usize = 10_000;
/// Most `[[fault]]` entries in a scenario: 256 (a lesson scripts a few).
pub const MAX_FAULTS: usize = 256;
/// Most command changes in a replay log: 2 000 000 (a live dive changes
/// its command at most once a step; two hours at 240 Hz is 1.7 M).
pub const MAX_LOG_COMMANDS: usize = 2_000_000;
/// Largest scenario file read, bytes: 1 MiB (10 000 inputs fit).
pub const MAX_SCENARIO_BYTES: u64 = 1024 * 1024;
/// Largest replay log read, bytes: 512 MiB (2 M command lines).
pub const MAX_LOG_BYTES: u64 = 512 * 1024 * 1024;
/// Longest line of a replay log, bytes: 1 MiB (the header with a vessel
/// is a few kB).
pub const MAX_LOG_LINE_BYTES: usize = 1024 * 1024;
/// Most `[[obstacle]]`s: 256 (each is a collider the tether tests every
/// substep).
pub const MAX_OBSTACLES: usize = 256;
/// Most swell components: 4, what the renderer's surface pass draws.
pub const MAX_WAVES: usize = 4;
/// How far from the origin anything may stand, m (obstacles, anchor).
pub const MAX_COORDINATE_M: f64 = 1000.0;
/// How far from the origin the vehicle may start, horizontally, m: inside
/// the seabed's 600 m with room to move.
pub const MAX_START_OFFSET_M: f64 = 500.0;
/// Highest start, m above sea level (a deployment from a quay or a deck).
pub const MAX_START_HEIGHT_M: f64 = 50.0;
/// Seabed depths of open water, m.
pub const SEABED_DEPTH_RANGE_M: (f64, f64) = (1.0, 1000.0);
/// The world's walls stand this high above the sea, m (a vehicle cannot
/// climb over them from the water).
const WALL_TOP_M: f64 = 60.0;
/// How far into a structure the tether's anchor may sit, m.
const ANCHOR_TOLERANCE_M: f32 = 0.05;
/// Half the thickness of the world's walls, m.
const WALL_HALF_THICKNESS_M: f64 = 1.0;

impl SimConfig {
    /// Checks every value, size and count against its bound, then the
    /// start against the built world (building the harbour when there is
    /// a vessel).
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_values()?;
        let harbour = match &self.vessel {
            None => None,
            Some(d) => {
                Some(Harbour::new(Vessel::build(d.clone()).map_err(|e| {
                    ConfigError::new("vessel.components", e.to_string())
                })?))
            }
        };
        self.validate_placement(harbour.as_ref())
    }

    /// As [`SimConfig::validate`] for a run of `steps` fixed steps.
    pub fn validate_run(&self, steps: u64) -> Result<(), ConfigError> {
        check_steps(steps)?;
        self.validate()
    }

    /// The values alone: ranges, sizes and counts, nothing built.
    pub fn validate_values(&self) -> Result<(), ConfigError> {
        check_in("step_hz", self.step_hz, STEP_HZ_RANGE.0, STEP_HZ_RANGE.1)?;
        self.vehicle
            .validate()
            .map_err(|e| ConfigError::new("vehicle", e.to_string()))?;
        check_vehicle(&self.vehicle)?;
        check_pilot(&self.pilot)?;
        check_ocean(&self.ocean)?;
        check_in(
            "seabed_depth_m",
            self.seabed_depth_m,
            SEABED_DEPTH_RANGE_M.0,
            SEABED_DEPTH_RANGE_M.1,
        )?;
        let p = self.start_position_m;
        if !p.is_finite() {
            return Err(ConfigError::new("start_position_m", "must be finite"));
        }
        if p.x.abs() > MAX_START_OFFSET_M
            || p.z.abs() > MAX_START_OFFSET_M
            || p.y > MAX_START_HEIGHT_M
        {
            return Err(ConfigError::new(
                "start_position_m",
                format!(
                    "must lie within {MAX_START_OFFSET_M} m of the origin and below {MAX_START_HEIGHT_M} m, got {:?}",
                    p.to_array()
                ),
            ));
        }
        check_in(
            "start_heading_rad",
            self.start_heading_rad,
            -std::f64::consts::TAU,
            std::f64::consts::TAU,
        )?;
        if let Some(t) = &self.tether {
            // The tether's own documented bounds (substeps 1..=64,
            // segments 2..=2000, a reel up to 10 km, …), named by field.
            t.parameters.validate().map_err(|e| match e {
                TetherError::Parameter { field, message } => {
                    ConfigError::new(format!("tether.parameters.{field}"), message)
                }
                other => ConfigError::new("tether.parameters", other.to_string()),
            })?;
            if !(t.anchor_m.is_finite() && t.anchor_m.abs().max_element() <= MAX_COORDINATE_M) {
                return Err(ConfigError::new(
                    "tether.anchor_m",
                    format!("must be finite and within {MAX_COORDINATE_M} m"),
                ));
            }
        }
        if self.obstacles.len() > MAX_OBSTACLES {
            return Err(ConfigError::new(
                "obstacles",
                format!(
                    "at most {MAX_OBSTACLES} obstacles, got {}",
                    self.obstacles.len()
                ),
            ));
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            o.validate()
                .map_err(|e| e.within(&format!("obstacles[{i}]")))?;
        }
        if let Some(v) = &self.vessel {
            v.validate().map_err(|e| e.within("vessel"))?;
        }
        Ok(())
    }

    /// The start against the world: the whole vehicle frame (its box at the
    /// start heading) clear of the seabed, every obstacle and the harbour,
    /// a seabed below it, and the tether's anchor outside all structure
    /// and within the reel's reach.
    pub fn validate_placement(&self, harbour: Option<&Harbour>) -> Result<(), ConfigError> {
        let frame = self.vehicle.size_m * 0.5;
        // The same box as the vehicle's collider: Fossen body axes (x
        // forward, y starboard, z down) turned by `world_from_body`.
        let frame_shape = SharedShape::cuboid(frame.x as f32, frame.y as f32, frame.z as f32);
        let rotation: DQuat = world_from_body_rotation(0.0, 0.0, self.start_heading_rad);
        let frame_pose = Pose::from_parts(self.start_position_m.as_vec3(), rotation.as_quat());
        let structure = self.structure(harbour);
        let first_obstacle = structure.len() - self.obstacles.len();
        let origin = self.start_position_m.as_vec3();
        for (i, (what, pose, shape)) in structure.iter().enumerate() {
            // A frame wholly inside a closed mesh (the hull) crosses none of
            // its triangles: the origin's inside test catches that case.
            let overlaps =
                intersection_test(&frame_pose, frame_shape.as_ref(), pose, shape.as_ref())
                    .is_ok_and(|hit| hit.intersecting)
                    || shape.contains_point(pose, origin);
            if overlaps {
                // An obstacle put where the vehicle starts is named as the
                // obstacle; the seabed or the harbour as the start.
                let field = match i.checked_sub(first_obstacle) {
                    Some(o) => format!("obstacles[{o}]"),
                    None => "start_position_m".to_string(),
                };
                return Err(ConfigError::new(
                    field,
                    format!(
                        "the vehicle's frame ({:.2} × {:.2} × {:.2} m) at the start overlaps {what}",
                        self.vehicle.size_m.x, self.vehicle.size_m.y, self.vehicle.size_m.z
                    ),
                ));
            }
        }
        let down = Ray::new(self.start_position_m.as_vec3(), Vec3::NEG_Y);
        let below = structure.iter().any(|(_, pose, shape)| {
            shape.intersects_ray(pose, &down, 2.0 * MAX_COORDINATE_M as f32)
        });
        if !below {
            return Err(ConfigError::new(
                "start_position_m",
                format!(
                    "there is no seabed below the start {:?}: it lies off the edge of the world",
                    self.start_position_m.to_array()
                ),
            ));
        }
        if let Some(t) = &self.tether {
            let anchor = t.anchor_m.as_vec3();
            // An anchor made fast on a surface (the quay's edge, where the
            // harbour puts it) is outside; one more than 5 cm into a
            // structure is not.
            let buried = |pose: &Pose, shape: &SharedShape| {
                let p = shape.project_point(pose, anchor, false);
                p.is_inside && p.point.distance(anchor) > ANCHOR_TOLERANCE_M
            };
            if let Some((what, _, _)) = structure
                .iter()
                .find(|(_, pose, shape)| buried(pose, shape))
            {
                return Err(ConfigError::new(
                    "tether.anchor_m",
                    format!("the anchor lies inside {what}"),
                ));
            }
            let reach = t.anchor_m.distance(self.start_position_m);
            let capacity = t.parameters.capacity_m;
            if reach > capacity {
                return Err(ConfigError::new(
                    "tether.anchor_m",
                    format!(
                        "the start is {reach:.1} m from the anchor, beyond the {capacity} m reel"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The world's fixed shapes with what each is, for the start checks:
    /// the open-water seabed or the harbour, and the obstacles.
    fn structure(&self, harbour: Option<&Harbour>) -> Vec<(String, Pose, SharedShape)> {
        let mut shapes: Vec<(String, Pose, SharedShape)> = match harbour {
            Some(h) => h
                .colliders()
                .iter()
                .map(|(part, pose, shape)| (harbour_part_name(*part), *pose, shape.clone()))
                .collect(),
            None => {
                let (pose, shape) = open_water_seabed(self.seabed_depth_m);
                vec![(
                    format!("the seabed at -{} m", self.seabed_depth_m),
                    pose,
                    shape,
                )]
            }
        };
        shapes.extend(self.obstacles.iter().enumerate().map(|(i, o)| {
            let (pose, shape) = o.shape();
            (
                format!("obstacle {} (a {})", i + 1, o.kind_name()),
                pose,
                shape,
            )
        }));
        shapes
    }
}

/// Steps of a run within [`MAX_STEPS`].
pub fn check_steps(steps: u64) -> Result<(), ConfigError> {
    if steps > MAX_STEPS {
        return Err(ConfigError::new(
            "steps",
            format!(
                "a run is at most {MAX_STEPS} steps (duration_s × step_hz; 10 h at 240 Hz), got {steps}"
            ),
        ));
    }
    Ok(())
}

/// The flat seabed of open water: a slab 600 m each way from the origin.
pub(crate) fn open_water_seabed(depth_m: f64) -> (Pose, SharedShape) {
    let half_thickness = 1.0;
    (
        Pose::from_translation(Vec3::new(0.0, (-depth_m - half_thickness) as f32, 0.0)),
        SharedShape::cuboid(
            SEABED_HALF_EXTENT_M as f32,
            half_thickness as f32,
            SEABED_HALF_EXTENT_M as f32,
        ),
    )
}

/// Invisible walls round the world's extent, from below `floor_y_m` to
/// above the sea, along the edges of the horizontal box `min..max`: the
/// vehicle stops at the edge of the seabed (a current drifts it there)
/// rather than falling off it. For the vehicle's body only: the cable
/// never reaches them and they stay out of its obstacles.
pub fn world_edge_walls(
    min_xz: [f64; 2],
    max_xz: [f64; 2],
    floor_y_m: f64,
) -> Vec<(Pose, SharedShape)> {
    let bottom = floor_y_m - 2.0 * WALL_HALF_THICKNESS_M;
    let half_h = 0.5 * (WALL_TOP_M - bottom);
    let centre_y = 0.5 * (WALL_TOP_M + bottom);
    let t = WALL_HALF_THICKNESS_M;
    let (cx, cz) = (0.5 * (min_xz[0] + max_xz[0]), 0.5 * (min_xz[1] + max_xz[1]));
    let (hx, hz) = (
        0.5 * (max_xz[0] - min_xz[0]) + 2.0 * t,
        0.5 * (max_xz[1] - min_xz[1]) + 2.0 * t,
    );
    let wall = |x: f64, z: f64, half_x: f64, half_z: f64| {
        (
            Pose::from_translation(DVec3::new(x, centre_y, z).as_vec3()),
            SharedShape::cuboid(half_x as f32, half_h as f32, half_z as f32),
        )
    };
    vec![
        wall(min_xz[0] - t, cz, t, hz),
        wall(max_xz[0] + t, cz, t, hz),
        wall(cx, min_xz[1] - t, hx, t),
        wall(cx, max_xz[1] + t, hx, t),
    ]
}

/// [`world_edge_walls`] round the horizontal extent of the seabed shape
/// (the open-water slab, or the harbour's seabed, the first collider).
pub fn world_edge_walls_round(seabed: &SharedShape, pose: &Pose) -> Vec<(Pose, SharedShape)> {
    let aabb = seabed.compute_aabb(pose);
    let (lo, hi) = (aabb.mins.as_dvec3(), aabb.maxs.as_dvec3());
    world_edge_walls([lo.x, lo.z], [hi.x, hi.z], lo.y)
}

fn harbour_part_name(part: HarbourPart) -> String {
    match part {
        HarbourPart::Seabed => "the harbour's seabed".into(),
        other => format!("the harbour's {other:?}").to_lowercase(),
    }
}

fn check_vehicle(v: &roview_marine::VehicleParameters) -> Result<(), ConfigError> {
    let at = |e: ConfigError| e.within("vehicle");
    check_in("mass_kg", v.mass_kg, 0.1, 1000.0).map_err(at)?;
    check_in("weight_n", v.weight_n, 0.1, 1e4).map_err(at)?;
    check_in("buoyancy_n", v.buoyancy_n, 0.1, 1e4).map_err(at)?;
    check_in(
        "actuator_time_constant_s",
        v.actuator_time_constant_s,
        0.01,
        10.0,
    )
    .map_err(at)?;
    let vectors: [(&str, &[f64], f64, f64); 9] = [
        ("inertia_kgm2", v.inertia_kgm2.as_slice(), 1e-4, 1e3),
        ("added_mass", v.added_mass.as_slice(), 0.0, 1e4),
        ("linear_damping", v.linear_damping.as_slice(), 0.0, 1e5),
        (
            "quadratic_damping",
            v.quadratic_damping.as_slice(),
            0.0,
            1e5,
        ),
        (
            "thrust_max_positive",
            v.thrust_max_positive.as_slice(),
            0.0,
            1e4,
        ),
        (
            "thrust_max_negative",
            v.thrust_max_negative.as_slice(),
            0.0,
            1e4,
        ),
        // A frame from 5 cm to 5 m each way: an inspection-class ROV is
        // about half a metre.
        ("size_m", v.size_m.as_slice(), 0.05, 5.0),
        ("air_drag_area_m2", v.air_drag_area_m2.as_slice(), 0.0, 25.0),
        ("r_bg_m", v.r_bg_m.as_slice(), -5.0, 5.0),
    ];
    for (name, values, lo, hi) in vectors {
        for (i, x) in values.iter().enumerate() {
            check_in(&format!("{name}[{i}]"), *x, lo, hi).map_err(at)?;
        }
    }
    for (i, x) in v.r_bb_m.iter().enumerate() {
        check_in(&format!("r_bb_m[{i}]"), *x, -5.0, 5.0).map_err(at)?;
    }
    Ok(())
}

fn check_pilot(p: &roview_marine::PilotParameters) -> Result<(), ConfigError> {
    let at = |e: ConfigError| e.within("pilot");
    for (i, x) in p.envelope.iter().enumerate() {
        check_in(&format!("envelope[{i}]"), *x, 1e-3, 10.0).map_err(at)?;
    }
    for (i, x) in p.tracking_gain_full.iter().enumerate() {
        check_in(&format!("tracking_gain_full[{i}]"), *x, 0.0, 1e4).map_err(at)?;
    }
    for (i, x) in p.tracking_gain_coast.iter().enumerate() {
        check_in(&format!("tracking_gain_coast[{i}]"), *x, 0.0, 1e4).map_err(at)?;
    }
    check_in(
        "stick_filter_time_constant_s",
        p.stick_filter_time_constant_s,
        0.0,
        10.0,
    )
    .map_err(at)?;
    check_in("surface_fade_depth_m", p.surface_fade_depth_m, 0.0, 10.0).map_err(at)?;
    check_in("velocity_clamp_factor", p.velocity_clamp_factor, 1.0, 10.0).map_err(at)?;
    Ok(())
}

fn check_ocean(o: &roview_ocean::Ocean) -> Result<(), ConfigError> {
    let waves = &o.swell.waves;
    if waves.len() > MAX_WAVES {
        return Err(ConfigError::new(
            "ocean.swell.waves",
            format!("at most {MAX_WAVES} swell components, got {}", waves.len()),
        ));
    }
    for (i, w) in waves.iter().enumerate() {
        let at = |e: ConfigError| e.within(&format!("ocean.swell.waves[{i}]"));
        check_in("amplitude_m", w.amplitude_m, 0.0, 5.0).map_err(at)?;
        check_in("wavelength_m", w.wavelength_m, 1.0, 1000.0).map_err(at)?;
        check_in("steepness", w.steepness, 0.0, 1.0).map_err(at)?;
        check_in("phase_rad", w.phase_rad, -1e6, 1e6).map_err(at)?;
        let d = w.direction_xz;
        let length = (d[0] * d[0] + d[1] * d[1]).sqrt();
        if !(length.is_finite() && length > 1e-6 && length < 1e6) {
            return Err(at(ConfigError::new(
                "direction_xz",
                "must be a finite, non-zero direction",
            )));
        }
    }
    let c = &o.current;
    // 5 kn: the strongest tidal streams of a harbour approach.
    check_in(
        "ocean.current.surface_speed_mps",
        c.surface_speed_mps,
        0.0,
        5.0 * roview_ocean::frames::KNOT_MPS * (1.0 + 1e-9),
    )?;
    check_in(
        "ocean.current.toward_rad",
        c.toward_rad,
        -std::f64::consts::TAU,
        std::f64::consts::TAU,
    )?;
    check_in(
        "ocean.current.falloff_depth_m",
        c.falloff_depth_m,
        1.0,
        1000.0,
    )?;
    Ok(())
}
