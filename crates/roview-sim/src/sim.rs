//! The fixed-step world: the Fossen vehicle hosted on a rapier rigid body.

use glam::{DQuat, DVec3, Vec3};
use nalgebra::{Vector3, Vector6};
use rapier3d::prelude::*;
use roview_marine::{
    Actuator, ModelInput, PerThruster, PilotLaw, PilotObservation, ThrusterAllocation, VehicleModel,
};
use roview_ocean::Ocean;
use roview_ocean::frames::{
    euler_from_world_rotation, heading_deg_from_yaw, ned_from_world, world_from_body_rotation,
    world_from_compass,
};
use roview_ocean::ocean::Current;
use roview_tether::{Obstacles, Reel, Tether, Water};
use roview_vessel::{Harbour, Vessel};

use crate::camera_mount::{CameraMount, CameraMountParameters};
use crate::command::{Command, Lamps};
use crate::fault::{CurrentGust, FaultState};
use crate::sim_config::{SEABED_HALF_EXTENT_M, SimConfig};
use crate::sim_error::SimError;
use crate::telemetry::Telemetry;

/// Longest downward ray for the altimeter, m.
const ALTIMETER_RANGE_M: f64 = 200.0;

/// The ocean at one instant, as the tether sees it.
struct OceanAt<'a> {
    ocean: &'a Ocean,
    bed: Bed<'a>,
    t_s: f64,
}

impl Water for OceanAt<'_> {
    fn velocity_mps(&self, p: DVec3) -> DVec3 {
        self.ocean
            .water_velocity_above_bed_mps(p, self.t_s, p.y - self.bed.height_m(p.x, p.z))
    }
    fn is_submerged(&self, p: DVec3) -> bool {
        // No trough reaches below the sum of the components' amplitudes:
        // a node under that is wet without summing the swell (most of a
        // cable, every step). A nanometre's slack keeps rounding in the
        // sum from ever making the two answers differ.
        if p.y < -self.ocean.swell.max_height_m() - 1e-9 {
            return true;
        }
        self.ocean.depth_below_surface_m(p, self.t_s) > 0.0
    }
}

/// Where the seabed lies, for the current's boundary layer: the harbour's
/// shaped bed or the flat one of open water.
#[derive(Clone, Copy)]
enum Bed<'a> {
    Flat { depth_m: f64 },
    Harbour(&'a Harbour),
}

impl Bed<'_> {
    /// The bed's height (world y) under (x, z), m.
    fn height_m(&self, x: f64, z: f64) -> f64 {
        match self {
            Self::Flat { depth_m } => -depth_m,
            Self::Harbour(h) => -f64::from(h.seabed_depth_m(x as f32, z as f32)),
        }
    }
}

/// The vehicle's kinematic state in both frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleState {
    /// Vehicle origin, world frame, m.
    pub position_m: DVec3,
    /// `world_from_body` rotation.
    pub world_from_body: DQuat,
    /// Body velocity ν = [u, v, w, p, q, r], Fossen body frame.
    pub nu: Vector6<f64>,
    /// The pilot camera's tilt on its mount, rad, + up.
    pub camera_tilt_rad: f64,
}

impl VehicleState {
    /// Roll, pitch and yaw (φ, θ, ψ), rad.
    pub fn euler_rad(&self) -> (f64, f64, f64) {
        euler_from_world_rotation(self.world_from_body)
    }
}

/// The simulation. Advance it with [`Sim::step`]; it knows only its fixed
/// `dt` and a step counter.
///
/// Each step: the pilot law turns the command into a thruster demand; the
/// actuator lags and saturates it; the Fossen model gives ν̇ with the full
/// mass matrix (added mass included), all six degrees of freedom free; the
/// velocity is advanced, clamped to the safety envelope and kept below the
/// surface; rapier then integrates the pose and resolves contacts.
pub struct Sim {
    config: SimConfig,
    world: PhysicsWorld,
    vehicle: RigidBodyHandle,
    model: VehicleModel,
    actuator: Actuator,
    pilot: PilotLaw,
    step_index: u64,
    dt_s: f64,
    last_submerged_fraction: f64,
    tether: Option<Tether>,
    obstacles: Obstacles,
    harbour: Option<Harbour>,
    tether_load_world_n: DVec3,
    camera_mount: CameraMount,
    /// The lamps of the last step's command (on before the first).
    lamps: Lamps,
    /// The thrusters and their allocation.
    allocation: ThrusterAllocation,
    /// What each thruster delivered last step, N.
    thrust_n: PerThruster,
    /// The wrench the thrusters delivered last step (the actuator's, less
    /// what faulty thrusters left out).
    delivered_tau: Vector6<f64>,
    /// The last step's faults.
    faults: FaultState,
    /// The vehicle's collider, for its contacts.
    vehicle_collider: ColliderHandle,
    /// Whether the frame touched structure after the last step.
    touching: bool,
    /// A contact that began on the last step: the speed the frame came
    /// in at along the contact's normal, m/s.
    impact_mps: Option<f64>,
}

/// The water round the vehicle at the start of a step.
struct Surroundings {
    /// The frame's top's depth, m (negative: out of the water).
    top_depth_m: f64,
    /// How much of the frame is under water, 0..1.
    submerged_fraction: f64,
    /// The water's velocity (current and swell orbits), body frame, m/s.
    water_mps: Vector3<f64>,
    /// The swell's orbital acceleration, body frame, m/s² (0 out of the
    /// water).
    water_mps2: Vector3<f64>,
    /// How fast the surface above rises, m/s, where the frame breaches
    /// it (evaluated only then: the Gerstner surface is found under a
    /// point by iteration).
    breaching_surface_vy_mps: Option<f64>,
}

/// The scenario's ocean with a gust's current added: both currents share
/// one profile with depth and the bed's layer, so their sum is one current
/// of the summed surface velocity.
fn with_gust(ocean: &Ocean, gust: &CurrentGust) -> Ocean {
    let c = &ocean.current;
    let v = world_from_compass(gust.toward_deg.to_radians()) * gust.speed_mps
        + world_from_compass(c.toward_rad) * c.surface_speed_mps;
    let v_ned = ned_from_world(v);
    let mut out = ocean.clone();
    out.current = Current {
        surface_speed_mps: v.length(),
        toward_rad: v_ned.y.atan2(v_ned.x),
        falloff_depth_m: c.falloff_depth_m,
    };
    out
}

impl Sim {
    /// Builds the world: the vehicle at its start pose and the flat seabed.
    pub fn new(config: SimConfig) -> Result<Self, SimError> {
        config
            .validate_values()
            .map_err(|e| SimError::InvalidConfig(e.to_string()))?;
        let p = &config.vehicle;
        let mut world = PhysicsWorld::new();
        // Weight and buoyancy are in the Fossen model's g(η); rapier only
        // integrates the pose and resolves contacts.
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = (1.0 / config.step_hz) as Real;

        let q = world_from_body_rotation(0.0, 0.0, config.start_heading_rad);
        let body = RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(
                config.start_position_m.as_vec3(),
                q.as_quat(),
            ))
            .gravity_scale(0.0)
            .linear_damping(0.0)
            .angular_damping(0.0)
            .gyroscopic_forces_enabled(false)
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                p.r_bg_m.map(|x| x as f32).into(),
                p.mass_kg as Real,
                p.inertia_kgm2.map(|x| x as f32).into(),
            ));
        let half = p.size_m * 0.5;
        let collider = ColliderBuilder::cuboid(half.x as Real, half.y as Real, half.z as Real)
            .density(0.0)
            .friction(0.3);
        let (vehicle, vehicle_collider) = world.insert(body, collider);

        // The seabed (or the harbour round a vessel) and the scenario's
        // structure: each shape is a rapier collider for the vehicle and a
        // tether obstacle for the cable.
        let harbour = match &config.vessel {
            None => None,
            Some(d) => Some(Harbour::new(
                Vessel::build(d.clone()).map_err(|e| SimError::InvalidConfig(e.to_string()))?,
            )),
        };
        let seabed_half_thickness = 1.0;
        let mut shapes = match &harbour {
            Some(h) => h
                .colliders()
                .iter()
                .map(|(_, pose, shape)| (*pose, shape.clone()))
                .collect(),
            None => vec![(
                Pose::from_translation(Vec3::new(
                    0.0,
                    (-config.seabed_depth_m - seabed_half_thickness) as f32,
                    0.0,
                )),
                SharedShape::cuboid(
                    SEABED_HALF_EXTENT_M as Real,
                    seabed_half_thickness as Real,
                    SEABED_HALF_EXTENT_M as Real,
                ),
            )],
        };
        shapes.extend(config.obstacles.iter().map(|o| o.shape()));
        config
            .validate_placement(harbour.as_ref())
            .map_err(|e| SimError::InvalidConfig(e.to_string()))?;
        let mut obstacles = Obstacles::new();
        let ground = world.insert_body(RigidBodyBuilder::fixed());
        // The world's edge: walls round the seabed, for the vehicle only.
        let walls = shapes
            .first()
            .map(|(pose, floor)| crate::validation::world_edge_walls_round(floor, pose));
        for (pose, shape) in walls.into_iter().flatten() {
            world.insert_collider(ColliderBuilder::new(shape).position(pose), Some(ground));
        }
        for (pose, shape) in shapes {
            world.insert_collider(
                ColliderBuilder::new(shape.clone())
                    .position(pose)
                    .friction(0.6),
                Some(ground),
            );
            obstacles.push(pose, shape);
        }
        let tether = match &config.tether {
            None => None,
            Some(t) => Some(Tether::new(
                t.parameters.clone(),
                t.anchor_m,
                config.start_position_m,
                &obstacles,
            )?),
        };

        let model = VehicleModel::new(config.vehicle.clone());
        let actuator = Actuator::new(&config.vehicle);
        let config_vehicle = config.vehicle.clone();
        let pilot = PilotLaw::new(config.pilot.clone());
        let dt_s = config.dt_s();
        let mut sim = Self {
            config,
            world,
            vehicle,
            model,
            actuator,
            pilot,
            step_index: 0,
            dt_s,
            last_submerged_fraction: 0.0,
            tether,
            obstacles,
            harbour,
            tether_load_world_n: DVec3::ZERO,
            camera_mount: CameraMount::new(CameraMountParameters::default()),
            lamps: Lamps::On,
            allocation: ThrusterAllocation::for_vehicle(&config_vehicle),
            thrust_n: PerThruster::zeros(),
            delivered_tau: Vector6::zeros(),
            faults: FaultState::default(),
            vehicle_collider,
            touching: false,
            impact_mps: None,
        };
        sim.last_submerged_fraction = sim.submerged_fraction(&sim.vehicle_state());
        Ok(sim)
    }

    /// The configuration the world was built from.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The fixed step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Steps taken so far.
    pub fn step_index(&self) -> u64 {
        self.step_index
    }

    /// Simulation time, s (steps × dt: no clock).
    pub fn time_s(&self) -> f64 {
        self.step_index as f64 * self.dt_s
    }

    /// The harbour and its vessel, if the scenario has one.
    pub fn harbour(&self) -> Option<&Harbour> {
        self.harbour.as_ref()
    }

    /// The umbilical, if the vehicle is tethered.
    pub fn tether(&self) -> Option<&Tether> {
        self.tether.as_ref()
    }

    /// The structure the cable and the vehicle can touch (seabed first).
    pub fn obstacles(&self) -> &Obstacles {
        &self.obstacles
    }

    /// The lamps as the last step's command set them (on before the
    /// first step): what the survey scores and the scene draws.
    pub fn lamps(&self) -> Lamps {
        self.lamps
    }

    /// The heading the pilot law's heading hold is holding, rad, if it
    /// holds one (yaw stick at neutral, the rotation settled).
    pub fn held_heading_rad(&self) -> Option<f64> {
        self.pilot.held_heading_rad()
    }

    /// The depth the pilot law's depth hold is holding, m (the pressure
    /// sensor's), if it holds one (heave stick at neutral, the climb or
    /// descent stopped, depth hold on).
    pub fn held_depth_m(&self) -> Option<f64> {
        self.pilot.held_depth_m()
    }

    /// The applied thruster wrench τ.
    pub fn applied_thrust(&self) -> Vector6<f64> {
        self.delivered_tau
    }

    /// The faults the last step ran with.
    pub fn faults(&self) -> &FaultState {
        &self.faults
    }

    /// The thrusters' allocation.
    pub fn allocation(&self) -> &ThrusterAllocation {
        &self.allocation
    }

    /// The vehicle's current state.
    pub fn vehicle_state(&self) -> VehicleState {
        let body = &self.world.bodies[self.vehicle];
        let q = body.rotation().as_dquat();
        let inv = q.conjugate();
        let v = inv * body.linvel().as_dvec3();
        let w = inv * body.angvel().as_dvec3();
        VehicleState {
            position_m: body.translation().as_dvec3(),
            world_from_body: q,
            nu: Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z),
            camera_tilt_rad: self.camera_mount.tilt_rad(),
        }
    }

    /// Smoothed submerged fraction of the frame: a smoothstep over its
    /// height around the local wave surface, so buoyancy and drag change
    /// continuously through the surface.
    fn submerged_fraction(&self, state: &VehicleState) -> f64 {
        let half_h = self.config.vehicle.size_m.z * 0.5;
        let depth = self
            .config
            .ocean
            .depth_below_surface_m(state.position_m, self.time_s());
        let x = ((depth + half_h) / (2.0 * half_h)).clamp(0.0, 1.0);
        x * x * (3.0 - 2.0 * x)
    }

    /// Advances one fixed step with `command` held over it.
    pub fn step(&mut self, command: &Command) -> Result<Telemetry, SimError> {
        let t_s = self.time_s();
        let dt = self.dt_s;
        let state = self.vehicle_state();
        let faults = command.faults;
        let gusted = faults
            .current
            .filter(|g| t_s < g.until_s)
            .map(|g| with_gust(&self.config.ocean, &g));
        let env = self.surroundings(&state, gusted.as_ref().unwrap_or(&self.config.ocean), t_s);
        let tau_c = self.commanded_wrench(command, &state, &env, t_s);
        let input = self.delivered_input(command, &state, &env, &tau_c)?;
        // All six degrees of freedom are free: roll and pitch stay near
        // level by the restoring moment of the CG under the CB, not by
        // locked axes, so the frame rocks in a swell and pitches under
        // thrust as the class does.
        let nu_dot = self.model.acceleration(&input);
        self.check_finite(nu_dot.as_slice(), "acceleration")?;
        let (mut v_world, w_world) = self.next_velocity(command, &state, &env, &nu_dot)?;

        // The tether runs after the pilot step: it constrains the
        // post-thrust velocity at the reach limit, then follows the vehicle.
        if let Some(tether) = &mut self.tether {
            let ocean = gusted.as_ref().unwrap_or(&self.config.ocean);
            let bed = match &self.harbour {
                Some(h) => Bed::Harbour(h),
                None => Bed::Flat {
                    depth_m: self.config.seabed_depth_m,
                },
            };
            // The reach limit stops the vehicle along the cable: its
            // resistance is the effective mass (rigid body and added mass)
            // in that direction, which differs between surge and heave.
            let m = self.config.vehicle.effective_mass();
            let body_from_world = state.world_from_body.conjugate();
            let mass_along = |world_dir: DVec3| {
                let d = body_from_world * world_dir;
                m[0] * d.x * d.x + m[1] * d.y * d.y + m[2] * d.z * d.z
            };
            v_world = tether.constrain_velocity(state.position_m, v_world, &mass_along, dt);
            let next = state.position_m + v_world * dt;
            let water = OceanAt { ocean, bed, t_s };
            let reel = if faults.reel_jammed {
                Reel::Hold
            } else {
                command.reel
            };
            tether.step(dt, next, reel, &self.obstacles, &water);
            if !tether.is_finite() {
                return Err(self.non_finite("tether"));
            }
            self.tether_load_world_n = tether.load_on_vehicle_n();
        }

        let body = &mut self.world.bodies[self.vehicle];
        body.set_linvel(v_world.as_vec3(), true);
        body.set_angvel(w_world.as_vec3(), true);
        self.world.step();
        self.note_contact(v_world);
        self.camera_mount.step(command.camera_tilt_rad, dt);
        self.lamps = if faults.lamp_failed {
            Lamps::Off
        } else {
            command.lamps
        };
        self.faults = faults;
        self.step_index += 1;
        self.last_submerged_fraction = env.submerged_fraction;

        let after = self.vehicle_state();
        let p = after.position_m;
        self.check_finite(&[p.x, p.y, p.z], "pose")?;
        Ok(self.telemetry_of(&after))
    }

    /// The water round the vehicle this step: how deep it is, how much of
    /// it is under, and the water's velocity (current and swell orbits)
    /// and acceleration in the body frame.
    fn surroundings(&self, state: &VehicleState, ocean: &Ocean, t_s: f64) -> Surroundings {
        let body_from_world = state.world_from_body.conjugate();
        let half_h = self.config.vehicle.size_m.z * 0.5;
        let depth_m = ocean.depth_below_surface_m(state.position_m, t_s);
        let bed = match &self.harbour {
            Some(h) => Bed::Harbour(h),
            None => Bed::Flat {
                depth_m: self.config.seabed_depth_m,
            },
        };
        let p = state.position_m;
        let above_bed_m = p.y - bed.height_m(p.x, p.z);
        let water_body = body_from_world * ocean.water_velocity_above_bed_mps(p, t_s, above_bed_m);
        let accel_body = if depth_m > 0.0 {
            body_from_world * ocean.swell.orbital_acceleration_mps2(p, t_s)
        } else {
            DVec3::ZERO
        };
        let top_depth_m = depth_m - half_h;
        let submerged_fraction = self.submerged_fraction(state);
        Surroundings {
            top_depth_m,
            submerged_fraction,
            water_mps: Vector3::new(water_body.x, water_body.y, water_body.z),
            water_mps2: Vector3::new(accel_body.x, accel_body.y, accel_body.z),
            breaching_surface_vy_mps: (top_depth_m <= 0.0 && submerged_fraction > 0.0)
                .then(|| ocean.surface_vertical_velocity_mps(p.x, p.z, t_s)),
        }
    }

    /// What the pilot law (or an open-loop command) asks of the
    /// thrusters, body frame.
    fn commanded_wrench(
        &mut self,
        command: &Command,
        state: &VehicleState,
        env: &Surroundings,
        t_s: f64,
    ) -> Vector6<f64> {
        if let Some(t) = command.thrust_n {
            return Vector6::from_column_slice(&t);
        }
        let (_, _, psi) = state.euler_rad();
        let faults = command.faults;
        let mut nu_r = state.nu;
        for i in 0..3 {
            nu_r[i] -= env.water_mps[i];
        }
        // The autopilot holds the compass's heading and the pressure
        // sensor's depth, drift and all.
        let observation = PilotObservation {
            nu_r,
            top_depth_m: env.top_depth_m,
            heading_rad: psi + faults.compass_error_rad(t_s),
            depth_m: faults.sensed_depth_m(-state.position_m.y, t_s),
        };
        self.pilot.step(
            &command.sticks,
            (command.yaw_mode, command.heave_mode),
            &observation,
            &self.config.vehicle,
            self.dt_s,
        )
    }

    /// The model's input this step: the wrench the actuators and thrusters
    /// deliver of `tau_c` (after the lag and saturation, less what faulty
    /// thrusters leave out), with the thrust line's moments and the
    /// cable's pull.
    fn delivered_input(
        &mut self,
        command: &Command,
        state: &VehicleState,
        env: &Surroundings,
        tau_c: &Vector6<f64>,
    ) -> Result<ModelInput, SimError> {
        let (phi, theta, _) = state.euler_rad();
        let faults = command.faults;
        let mut input = ModelInput {
            nu: state.nu,
            water_velocity_mps: env.water_mps,
            water_acceleration_mps2: env.water_mps2,
            phi_rad: phi,
            theta_rad: theta,
            tau: Vector6::zeros(),
            submerged_fraction: env.submerged_fraction,
        };
        input.tau = self.actuator.step(tau_c, self.dt_s);
        self.check_finite(input.tau.as_slice(), "thrust")?;
        // A sound vehicle delivers the actuator's wrench as it is (B B⁺ τ
        // = τ over the whole envelope, tested in roview-marine; taking it
        // as is keeps sound runs bit for bit what they were); faulty
        // thrusters deliver their share of what the allocation asks.
        if faults.thrusters_sound() {
            self.thrust_n = self.allocation.allocate(&input.tau);
        } else {
            let (f, tau) = self.allocation.deliver(&input.tau, &faults.health());
            self.thrust_n = f;
            input.tau = tau;
        }
        self.delivered_tau = input.tau;
        // Surge and sway thrust act on the thrusters' line, below the body
        // origin (open-loop wrenches are given about the origin already).
        if command.thrust_n.is_none() {
            let (k, m) = self
                .config
                .vehicle
                .horizontal_thrust_moments(input.tau[0], input.tau[1]);
            input.tau[3] += k;
            input.tau[4] += m;
        }
        // The cable's pull (last step's tension at the vehicle) acts at the
        // vehicle origin, so it adds a force and no moment.
        let load = state.world_from_body.conjugate() * self.tether_load_world_n;
        for (i, f) in [load.x, load.y, load.z].into_iter().enumerate() {
            input.tau[i] += f;
        }
        Ok(input)
    }

    /// The world velocity and angular velocity after this step's
    /// acceleration `nu_dot` (semi-implicit Euler: the new velocity moves
    /// the pose), clamped through the water where the pilot law flies and
    /// held to the surface's own rise once the frame breaches it.
    fn next_velocity(
        &self,
        command: &Command,
        state: &VehicleState,
        env: &Surroundings,
        nu_dot: &Vector6<f64>,
    ) -> Result<(DVec3, DVec3), SimError> {
        let dt = self.dt_s;
        let mut nu_new = state.nu + nu_dot * dt;
        // The final safety clamp on the velocity through the water acts
        // only where the pilot law flies: in the water. A vehicle falling
        // through the air, or driven by open-loop thrust for a model
        // study, moves as the model says.
        if command.thrust_n.is_none() && env.submerged_fraction >= 0.5 {
            let mut nu_r_new = nu_new;
            for i in 0..3 {
                nu_r_new[i] -= env.water_mps[i];
            }
            let clamped = self.pilot.clamp_velocity(&nu_r_new);
            for i in 0..6 {
                nu_new[i] += clamped[i] - nu_r_new[i];
            }
        }
        // ν̇ is the body-frame rate, which already carries the transport
        // term −ω × v inside C_RB. The world velocity rapier holds rotates
        // with nothing, so it advances by R (ν̇ + ω × v) dt: converting
        // ν_new alone would apply the frame's rotation twice.
        let world_from_body = state.world_from_body;
        let v_body = DVec3::new(state.nu[0], state.nu[1], state.nu[2]);
        let omega_body = DVec3::new(state.nu[3], state.nu[4], state.nu[5]);
        let transport = omega_body.cross(v_body) * dt;
        let mut v_world =
            world_from_body * (DVec3::new(nu_new[0], nu_new[1], nu_new[2]) + transport);
        // Surface-breach constraint: once the frame's top reaches the
        // surface it may not rise faster than the surface itself.
        if let Some(surface_vy) = env.breaching_surface_vy_mps
            && v_world.y > surface_vy
        {
            v_world.y = surface_vy;
        }
        // The angular velocity needs no transport term: d(R ω)/dt = R ω̇.
        let w_world = world_from_body * DVec3::new(nu_new[3], nu_new[4], nu_new[5]);
        self.check_finite(
            &[
                v_world.x, v_world.y, v_world.z, w_world.x, w_world.y, w_world.z,
            ],
            "velocity",
        )?;
        Ok((v_world, w_world))
    }

    /// Whether the frame touches structure now, and if the touch began
    /// this step, the speed it came in at: the velocity handed to the
    /// solver (before the contact stopped it) along the contact normal.
    fn note_contact(&mut self, v_world: DVec3) {
        let normal = self
            .world
            .narrow_phase
            .contact_pairs_with(self.vehicle_collider)
            .flat_map(|p| p.manifolds().iter())
            .find(|m| !m.data.solver_contacts.is_empty())
            .map(|m| m.data.normal);
        let touching = normal.is_some();
        self.impact_mps = match normal {
            Some(n) if !self.touching => Some(v_world.dot(n.as_dvec3()).abs()),
            _ => None,
        };
        self.touching = touching;
    }

    /// A contact with structure that began on the last step, with the
    /// speed the frame hit at, m/s.
    pub fn impact_mps(&self) -> Option<f64> {
        self.impact_mps
    }

    fn check_finite(&self, values: &[f64], quantity: &'static str) -> Result<(), SimError> {
        if values.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(self.non_finite(quantity))
        }
    }

    fn non_finite(&self, quantity: &'static str) -> SimError {
        SimError::NonFinite {
            step: self.step_index,
            t_s: self.time_s(),
            quantity,
        }
    }

    /// Height of the frame's bottom above the first collider below, m.
    pub fn altitude_m(&self, state: &VehicleState) -> Option<f64> {
        let half_h = self.config.vehicle.size_m.z * 0.5;
        let ray = Ray::new(state.position_m.as_vec3(), Vec3::NEG_Y);
        let filter = QueryFilter::default().exclude_rigid_body(self.vehicle);
        self.world
            .cast_ray(&ray, ALTIMETER_RANGE_M as Real, true, filter)
            .map(|(_, toi)| toi as f64 - half_h)
    }

    fn telemetry_of(&self, state: &VehicleState) -> Telemetry {
        let t_s = self.time_s();
        let (phi, theta, psi) = state.euler_rad();
        let tau = self.delivered_tau;
        let f = &self.thrust_n;
        let nu = state.nu;
        Telemetry {
            t_s,
            x_m: state.position_m.x,
            y_m: state.position_m.y,
            z_m: state.position_m.z,
            depth_m: self
                .config
                .ocean
                .depth_below_surface_m(state.position_m, t_s),
            altitude_m: self.altitude_m(state),
            heading_deg: heading_deg_from_yaw(psi),
            roll_deg: phi.to_degrees(),
            pitch_deg: theta.to_degrees(),
            u_mps: nu[0],
            v_mps: nu[1],
            w_mps: nu[2],
            p_dps: nu[3].to_degrees(),
            q_dps: nu[4].to_degrees(),
            r_dps: nu[5].to_degrees(),
            tau_x_n: tau[0],
            tau_y_n: tau[1],
            tau_z_n: tau[2],
            tau_n_nm: tau[5],
            submerged_fraction: self.last_submerged_fraction,
            tether_deployed_m: self.tether.as_ref().map(|t| t.deployed_m()),
            tether_required_m: self.tether.as_ref().map(|t| t.required_m()),
            tether_strain: self.tether.as_ref().map(|t| t.strain()),
            tether_state: self.tether.as_ref().map(|t| t.state()),
            camera_tilt_deg: state.camera_tilt_rad.to_degrees(),
            lamps_on: self.lamps.is_on(),
            thrust_1_n: f[0],
            thrust_2_n: f[1],
            thrust_3_n: f[2],
            thrust_4_n: f[3],
            thrust_5_n: f[4],
            thrust_6_n: f[5],
            thrust_7_n: f[6],
            thrust_8_n: f[7],
        }
    }
}
