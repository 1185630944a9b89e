//! The vehicle's navigation sensors during a dive: a depth sensor, a DVL
//! with bottom lock and a USBL fix from the quay, each read at its own
//! rate in sim steps and held until its next reading. The HUD shows what
//! they say, never the truth; the telemetry logs both side by side.

use glam::DVec3;
use roview_sensors::{
    DepthSensor, DepthSensorParameters, Dvl, DvlNoLock, DvlParameters, DvlReading,
    ParryAcousticScene, Usbl, UsblFix, UsblParameters, VehicleTruth,
};
use roview_sim::Sim;
use serde::Serialize;

/// DVL pings a second: 5 Hz, argued as the lower end of small inspection
/// DVLs' output rates (the rate was not checked against a datasheet).
pub const DVL_HZ: f64 = 5.0;

/// Depth readings a second: 10 Hz, argued: a pressure sensor read well
/// under its conversion time, fast enough for a depth readout.
pub const DEPTH_HZ: f64 = 10.0;

/// Where the DVL stands: locked, or why not.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DvlStatus {
    /// Not pinged yet.
    #[default]
    NotYet,
    /// Bottom lock.
    Locked,
    /// Too high or too low over the bottom for its beams.
    OutOfRange,
    /// The four beams see surfaces at different heights (steep structure).
    BeamsDisagree,
}

/// The sensors' latest readings, as the `telemetry.csv` columns after
/// the sim's (which are the truth): empty where a sensor has nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct NavigationRow {
    /// The last USBL fix, world x (east), m.
    pub usbl_x_m: Option<f64>,
    /// The last USBL fix, world y (up), m.
    pub usbl_y_m: Option<f64>,
    /// The last USBL fix, world z (south), m.
    pub usbl_z_m: Option<f64>,
    /// Seconds since that fix.
    pub usbl_age_s: Option<f64>,
    /// The depth sensor's reading, m below sea level.
    pub depth_sensor_m: Option<f64>,
    /// The DVL's lock.
    pub dvl_status: DvlStatus,
    /// The DVL's altitude, m (locked only).
    pub dvl_altitude_m: Option<f64>,
    /// The DVL's surge velocity over ground, m/s (locked only).
    pub dvl_u_mps: Option<f64>,
    /// The DVL's sway velocity over ground, m/s (locked only).
    pub dvl_v_mps: Option<f64>,
    /// The DVL's heave velocity over ground (down +), m/s (locked only).
    pub dvl_w_mps: Option<f64>,
    /// The compass's heading, degrees [0, 360) (the truth's unless it
    /// drifts).
    pub compass_deg: Option<f64>,
}

impl NavigationRow {
    /// The CSV header, in column order.
    pub const COLUMNS: [&'static str; 11] = [
        "usbl_x_m",
        "usbl_y_m",
        "usbl_z_m",
        "usbl_age_s",
        "depth_sensor_m",
        "dvl_status",
        "dvl_altitude_m",
        "dvl_u_mps",
        "dvl_v_mps",
        "dvl_w_mps",
        "compass_deg",
    ];
}

/// Sensor seeds are the scenario's, split per sensor so that no two
/// draw the same numbers (the keyed generator separates channels too;
/// this keeps the sonar's and the DVL's streams apart across crates).
const DVL_SEED_KEY: u64 = 0x4456_4C00;
const USBL_SEED_KEY: u64 = 0x5553_424C;
const DEPTH_SEED_KEY: u64 = 0x4445_5054;

/// A dive's depth sensor, DVL and USBL.
pub struct Navigation {
    dvl: Dvl,
    usbl: Usbl,
    depth: DepthSensor,
    seed: u64,
    dvl_every_steps: u64,
    depth_every_steps: u64,
    fix: Option<(UsblFix, f64)>,
    dvl_reading: Option<DvlReading>,
    depth_m: Option<f64>,
    compass_deg: Option<f64>,
}

impl Navigation {
    /// The default sensors for a sim stepping at `sim.dt_s()`, the USBL's
    /// transceiver at `transceiver_m` (world, m), noise from `seed`.
    pub fn new(sim: &Sim, transceiver_m: DVec3, seed: u64) -> Self {
        let every = |hz: f64| ((1.0 / hz) / sim.dt_s()).round().max(1.0) as u64;
        let usbl = UsblParameters {
            transceiver_position_m: transceiver_m,
            ..UsblParameters::default()
        };
        Self {
            dvl: Dvl::new(DvlParameters::default()).expect("the default DVL is valid"),
            usbl: Usbl::new(usbl, sim.dt_s()).expect("the default USBL is valid"),
            depth: DepthSensor::new(DepthSensorParameters::default())
                .expect("the default depth sensor is valid"),
            seed,
            dvl_every_steps: every(DVL_HZ),
            depth_every_steps: every(DEPTH_HZ),
            fix: None,
            dvl_reading: None,
            depth_m: None,
            compass_deg: None,
        }
    }

    /// After each step: reads every sensor that is due.
    pub fn after_step(&mut self, sim: &Sim, scene: &ParryAcousticScene) {
        let step = sim.step_index();
        let state = sim.vehicle_state();
        if let Some(fix) = self
            .usbl
            .fix(state.position_m, self.seed ^ USBL_SEED_KEY, step)
        {
            self.fix = Some((fix, sim.time_s()));
        }
        let faults = sim.faults();
        let t_s = sim.time_s();
        // The compass (the AHRS's heading, every step) and the depth
        // sensor read the truth plus any drift the instructor set.
        let (_, _, psi) = state.euler_rad();
        self.compass_deg = Some(roview_sim::frames::heading_deg_from_yaw(
            psi + faults.compass_error_rad(t_s),
        ));
        if step.is_multiple_of(self.depth_every_steps) {
            let depth_m = faults.sensed_depth_m(-state.position_m.y, t_s);
            self.depth_m = Some(self.depth.read(depth_m, self.seed ^ DEPTH_SEED_KEY, step));
        }
        if step.is_multiple_of(self.dvl_every_steps) {
            let truth = VehicleTruth {
                position_m: state.position_m,
                world_from_body: state.world_from_body,
                velocity_body_mps: DVec3::new(state.nu[0], state.nu[1], state.nu[2]),
            };
            self.dvl_reading =
                Some(
                    self.dvl
                        .measure(scene, &truth, self.seed ^ DVL_SEED_KEY, step),
                );
        }
    }

    /// The last USBL fix and the sim time it came, s.
    pub fn fix(&self) -> Option<&(UsblFix, f64)> {
        self.fix.as_ref()
    }

    /// The last DVL reading.
    pub fn dvl(&self) -> Option<&DvlReading> {
        self.dvl_reading.as_ref()
    }

    /// The last depth reading, m.
    pub fn depth_m(&self) -> Option<f64> {
        self.depth_m
    }

    /// The USBL's parameters (its transceiver, its σ).
    pub fn usbl_parameters(&self) -> &UsblParameters {
        self.usbl.parameters()
    }

    /// The readings as the telemetry's columns at sim time `t_s`.
    pub fn row(&self, t_s: f64) -> NavigationRow {
        let fix = self.fix.as_ref();
        let locked = match self.dvl_reading {
            Some(DvlReading::Locked(l)) => Some(l),
            _ => None,
        };
        NavigationRow {
            usbl_x_m: fix.map(|(f, _)| f.position_m.x),
            usbl_y_m: fix.map(|(f, _)| f.position_m.y),
            usbl_z_m: fix.map(|(f, _)| f.position_m.z),
            usbl_age_s: fix.map(|(_, at)| t_s - at),
            depth_sensor_m: self.depth_m,
            dvl_status: match self.dvl_reading {
                None => DvlStatus::NotYet,
                Some(DvlReading::Locked(_)) => DvlStatus::Locked,
                Some(DvlReading::NoLock(DvlNoLock::OutOfRange)) => DvlStatus::OutOfRange,
                Some(DvlReading::NoLock(DvlNoLock::BeamsDisagree)) => DvlStatus::BeamsDisagree,
            },
            dvl_altitude_m: locked.map(|l| l.altitude_m),
            dvl_u_mps: locked.map(|l| l.velocity_body_mps.x),
            dvl_v_mps: locked.map(|l| l.velocity_body_mps.y),
            dvl_w_mps: locked.map(|l| l.velocity_body_mps.z),
            compass_deg: self.compass_deg,
        }
    }
}
