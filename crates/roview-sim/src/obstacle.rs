//! Structure a scenario adds for tether drills: piles, beams and plates.
//! Each is one parry shape, used both as a rapier collider (the vehicle
//! hits it) and as a tether obstacle (the cable wraps it).

use glam::{Quat, Vec3};
use rapier3d::prelude::{Pose, SharedShape};
use serde::{Deserialize, Serialize};

/// One obstacle as the scenario describes it (world frame, metres).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ObstacleSpec {
    /// A vertical cylinder standing on its base point.
    Pile {
        /// Centre of the base, world frame, m.
        position_m: [f64; 3],
        /// Radius, m.
        radius_m: f64,
        /// Height above the base, m.
        height_m: f64,
    },
    /// A round bar between two points.
    Beam {
        /// One end, m.
        from_m: [f64; 3],
        /// The other end, m.
        to_m: [f64; 3],
        /// Radius, m.
        radius_m: f64,
    },
    /// A flat plate, `size_m = [length, height, thickness]`, standing
    /// upright with its length along the compass `heading_deg`.
    Plate {
        /// Centre, m.
        center_m: [f64; 3],
        /// Length, height, thickness, m.
        size_m: [f64; 3],
        /// Compass direction of its length, degrees.
        heading_deg: f64,
    },
}

fn v3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

impl ObstacleSpec {
    /// The parry shape and its world pose.
    pub fn shape(&self) -> (Pose, SharedShape) {
        match *self {
            Self::Pile {
                position_m,
                radius_m,
                height_m,
            } => {
                let base = v3(position_m);
                let half = (0.5 * height_m) as f32;
                (
                    Pose::from_translation(base + Vec3::Y * half),
                    SharedShape::cylinder(half, radius_m as f32),
                )
            }
            Self::Beam {
                from_m,
                to_m,
                radius_m,
            } => (
                Pose::IDENTITY,
                SharedShape::capsule(v3(from_m), v3(to_m), radius_m as f32),
            ),
            Self::Plate {
                center_m,
                size_m,
                heading_deg,
            } => {
                // Local x is the length; compass h maps to a world rotation
                // about +y of (90° − h) (north is −z, east +x).
                let angle = (90.0 - heading_deg).to_radians() as f32;
                let half = v3(size_m) * 0.5;
                (
                    Pose::from_parts(v3(center_m), Quat::from_rotation_y(angle)),
                    SharedShape::cuboid(half.x, half.y, half.z),
                )
            }
        }
    }
}
