//! What the instructor's plan view draws (`GET /plan`): the harbour's
//! structure as outlines on the plan (the vessel at its waterline and its
//! keel, the quay, piles and fenders, the scenario's obstacles), the
//! vehicle with its heading, camera cone and track, the umbilical as it
//! lies and its state, and the inspection points. The page draws it; the
//! server sends data, not pictures.
//!
//! Plan coordinates: east (world x) and north (world −z), m; depth down.

use std::sync::Arc;

use glam::Vec3;
use roview_sim::{Sim, Telemetry, TetherState};
use serde::Serialize;

/// Track points kept at most: at 2 a second, 30 minutes; beyond it every
/// other point is dropped and the spacing doubles, so a long dive keeps
/// its whole track, coarser.
pub const MAX_TRACK_POINTS: usize = 3600;
/// Cable points sent at most (the cable's nodes thinned to it).
pub const MAX_CABLE_POINTS: usize = 250;

/// A structure's outline on the plan.
#[derive(Clone, Debug, Serialize)]
pub struct Outline {
    /// What it is ("quay", "pile", "vessel waterline", "vessel keel", …).
    pub name: String,
    /// A closed polygon, [east, north] m.
    pub polygon: Vec<[f64; 2]>,
}

/// The vehicle on the plan.
#[derive(Clone, Debug, Serialize)]
pub struct PlanVehicle {
    /// East, m.
    pub east_m: f64,
    /// North, m.
    pub north_m: f64,
    /// Depth, m.
    pub depth_m: f64,
    /// Compass heading, degrees.
    pub heading_deg: f64,
    /// The camera's horizontal field of view, degrees.
    pub camera_fov_deg: f64,
    /// How far the camera sees in this water (the visibility), m.
    pub camera_range_m: f64,
}

/// The umbilical on the plan.
#[derive(Clone, Debug, Serialize)]
pub struct PlanCable {
    /// Its state.
    pub state: TetherState,
    /// Paid out, m.
    pub deployed_m: f64,
    /// As it lies, [east, north, depth] m, from the reel to the vehicle.
    pub points: Vec<[f64; 3]>,
}

/// An inspection point on the plan.
#[derive(Clone, Debug, Serialize)]
pub struct PlanPoint {
    /// Its name.
    pub name: String,
    /// East, m.
    pub east_m: f64,
    /// North, m.
    pub north_m: f64,
    /// Depth, m.
    pub depth_m: f64,
    /// Photographed yet.
    pub captured: bool,
}

/// One `GET /plan`.
#[derive(Clone, Debug, Serialize)]
pub struct PlanView {
    /// Simulation time, s.
    pub t_s: f64,
    /// The vehicle.
    pub vehicle: PlanVehicle,
    /// Where it has been: [t_s, east, north, depth].
    pub track: Vec<[f64; 4]>,
    /// The umbilical, when there is one.
    pub cable: Option<PlanCable>,
    /// The harbour and the scenario's structure.
    #[serde(serialize_with = "shared_list")]
    pub structures: Arc<Vec<Outline>>,
    /// The survey's points.
    pub points: Vec<PlanPoint>,
}

fn shared_list<S: serde::Serializer>(list: &Arc<Vec<Outline>>, s: S) -> Result<S::Ok, S::Error> {
    list.as_slice().serialize(s)
}

fn plan_of(p: Vec3) -> [f64; 2] {
    [p.x as f64, -p.z as f64]
}

/// The convex hull of points on the plan (Andrew's monotone chain),
/// counter-clockwise.
fn convex_hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// The structure's outlines, once per dive: every collider but the
/// seabed as its footprint's hull, the vessel at its waterline and keel.
pub fn structures(sim: &Sim) -> Vec<Outline> {
    let mut out = Vec::new();
    if let Some(h) = sim.harbour() {
        let hull = &h.vessel.hull.positions;
        let lowest = hull.iter().map(|p| p.y).fold(f32::MAX, f32::min);
        for (name, keep) in [("vessel waterline", 0usize), ("vessel keel", 1)] {
            let pts = hull
                .iter()
                .filter(|p| {
                    if keep == 0 {
                        p.y.abs() < 0.35
                    } else {
                        p.y < lowest + 0.35
                    }
                })
                .map(|p| plan_of(*p))
                .collect();
            out.push(Outline {
                name: name.into(),
                polygon: convex_hull(pts),
            });
        }
        for (part, pose, shape) in h.colliders() {
            let name = format!("{part:?}").to_lowercase();
            if name == "seabed" {
                continue;
            }
            out.push(footprint(name, &shape.compute_aabb(pose)));
        }
    }
    for o in &sim.config().obstacles {
        let (pose, shape) = o.shape();
        out.push(footprint("obstacle".into(), &shape.compute_aabb(&pose)));
    }
    out
}

fn footprint(name: String, aabb: &parry3d::bounding_volume::Aabb) -> Outline {
    let (lo, hi) = (aabb.mins, aabb.maxs);
    Outline {
        name,
        polygon: vec![
            [lo.x as f64, -lo.z as f64],
            [hi.x as f64, -lo.z as f64],
            [hi.x as f64, -hi.z as f64],
            [lo.x as f64, -hi.z as f64],
        ],
    }
}

/// Samples over time, [t, a, b, c], kept within [`MAX_TRACK_POINTS`] by
/// thinning: when full, every other sample goes and the spacing doubles,
/// so a long dive keeps its whole span, coarser.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    points: Vec<[f64; 4]>,
    spacing_s: f64,
    next_s: f64,
}

impl Trace {
    /// A trace sampled every `spacing_s`.
    pub fn every(spacing_s: f64) -> Self {
        Self {
            points: Vec::new(),
            spacing_s,
            next_s: 0.0,
        }
    }

    /// Adds a sample at `t_s` when one is due.
    pub fn add(&mut self, t_s: f64, values: [f64; 3]) {
        if t_s + 1e-9 < self.next_s {
            return;
        }
        self.next_s = t_s + self.spacing_s;
        if self.points.len() >= MAX_TRACK_POINTS {
            let mut k = 0;
            self.points.retain(|_| {
                k += 1;
                k % 2 == 1
            });
            self.spacing_s *= 2.0;
        }
        self.points.push([t_s, values[0], values[1], values[2]]);
    }

    /// The samples so far.
    pub fn points(&self) -> &[[f64; 4]] {
        &self.points
    }
}

/// The vehicle's track on the plan: [t, east, north, depth], twice a
/// second.
#[derive(Clone, Debug)]
pub struct Track(Trace);

impl Default for Track {
    fn default() -> Self {
        Self::new()
    }
}

impl Track {
    /// A track sampled every half second.
    pub fn new() -> Self {
        Self(Trace::every(0.5))
    }

    /// Adds the row's position when it is due.
    pub fn add(&mut self, row: &Telemetry) {
        self.0.add(row.t_s, [row.x_m, -row.z_m, row.depth_m]);
    }

    /// The points so far.
    pub fn points(&self) -> &[[f64; 4]] {
        self.0.points()
    }
}

/// The plan now.
pub fn plan_view(
    sim: &Sim,
    row: &Telemetry,
    track: &Track,
    structures: &Arc<Vec<Outline>>,
    points: Vec<PlanPoint>,
    visibility_m: f64,
) -> PlanView {
    let aspect = 16.0f64 / 9.0;
    let v_fov = (crate::scene_builder::FPV_FOV_Y_DEG as f64).to_radians();
    let camera_fov_deg = (2.0 * ((0.5 * v_fov).tan() * aspect).atan()).to_degrees();
    let cable = sim.tether().map(|t| {
        let nodes = t.nodes();
        let stride = nodes.len().div_ceil(MAX_CABLE_POINTS).max(1);
        let mut pts: Vec<[f64; 3]> = nodes
            .iter()
            .step_by(stride)
            .map(|n| [n.x, -n.z, -n.y])
            .collect();
        if let Some(last) = nodes.last()
            && (nodes.len() - 1) % stride != 0
        {
            pts.push([last.x, -last.z, -last.y]);
        }
        PlanCable {
            state: t.state(),
            deployed_m: t.deployed_m(),
            points: pts,
        }
    });
    PlanView {
        t_s: row.t_s,
        vehicle: PlanVehicle {
            east_m: row.x_m,
            north_m: -row.z_m,
            depth_m: row.depth_m,
            heading_deg: row.heading_deg,
            camera_fov_deg,
            camera_range_m: visibility_m,
        },
        track: track.points().to_vec(),
        cable,
        structures: structures.clone(),
        points,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_of_a_square_with_inner_points_is_its_corners() {
        let pts = vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 1.0],
            [2.0, 2.0],
            [0.0, 2.0],
            [0.5, 1.5],
        ];
        let hull = convex_hull(pts);
        assert_eq!(hull, vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]);
    }

    #[test]
    fn a_long_track_thins_itself_and_stays_bounded() {
        let mut track = Track::new();
        let mut row = Telemetry::default();
        for k in 0..(4 * 3600 * 4) {
            row.t_s = k as f64 * 0.25;
            track.add(&row);
        }
        assert!(track.points().len() <= MAX_TRACK_POINTS);
        let first = track.points()[0][0];
        let last = track.points().last().unwrap()[0];
        assert_eq!(first, 0.0);
        assert!(last > 4.0 * 3600.0 - 10.0, "{last}");
    }
}
