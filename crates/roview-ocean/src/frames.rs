//! The one place that converts between the world frame and the marine
//! frames. Nowhere else flips a sign.
//!
//! - **World**: right-handed, y up, sea level at y = 0, metres; north is
//!   −z and east is +x (the render convention of glam and wgpu, with the
//!   camera's default forward −z pointing north).
//! - **NED** (Fossen): x north, y east, z down.
//! - **Body** (Fossen): x forward, y starboard, z down; `ned_from_body` is
//!   MSS `Rzyx(φ, θ, ψ)`.
//!
//! Compass angles (heading, current direction) are clockwise from north
//! seen from above; heading 90° faces east (+x).

use glam::{DMat3, DQuat, DVec3};

/// `world_from_ned`: columns are the world images of north, east and down.
pub const WORLD_FROM_NED: DMat3 = DMat3::from_cols(
    DVec3::new(0.0, 0.0, -1.0),
    DVec3::new(1.0, 0.0, 0.0),
    DVec3::new(0.0, -1.0, 0.0),
);

/// A NED vector in world axes.
pub fn world_from_ned(v_ned: DVec3) -> DVec3 {
    WORLD_FROM_NED * v_ned
}

/// A world vector in NED axes.
pub fn ned_from_world(v_world: DVec3) -> DVec3 {
    WORLD_FROM_NED.transpose() * v_world
}

/// The world rotation of a body with zyx Euler angles (φ, θ, ψ):
/// `world_from_body = world_from_ned · Rzyx(φ, θ, ψ)`.
pub fn world_from_body_rotation(phi_rad: f64, theta_rad: f64, psi_rad: f64) -> DQuat {
    let ned_from_body = DQuat::from_euler(glam::EulerRot::ZYX, psi_rad, theta_rad, phi_rad);
    DQuat::from_mat3(&WORLD_FROM_NED) * ned_from_body
}

/// Euler angles (φ, θ, ψ) in radians of a world rotation; ψ in (−π, π].
pub fn euler_from_world_rotation(world_from_body: DQuat) -> (f64, f64, f64) {
    let ned_from_body =
        DMat3::from_quat(DQuat::from_mat3(&WORLD_FROM_NED).conjugate() * world_from_body);
    // Rzyx elements (row, col): R31 = −sin θ, R32 = cos θ sin φ, R33 = cos θ cos φ,
    // R21 = sin ψ cos θ, R11 = cos ψ cos θ. glam matrices are column-major.
    let r = |row: usize, col: usize| ned_from_body.col(col)[row];
    let phi = r(2, 1).atan2(r(2, 2));
    let theta = -r(2, 0).clamp(-1.0, 1.0).asin();
    let psi = r(1, 0).atan2(r(0, 0));
    (phi, theta, psi)
}

/// The horizontal world unit vector of a compass direction.
pub fn world_from_compass(compass_rad: f64) -> DVec3 {
    world_from_ned(DVec3::new(compass_rad.cos(), compass_rad.sin(), 0.0))
}

/// Compass heading in degrees [0, 360) of a yaw angle ψ in radians.
pub fn heading_deg_from_yaw(psi_rad: f64) -> f64 {
    psi_rad.to_degrees().rem_euclid(360.0)
}

/// Depth below sea level (positive down) of a world height y.
pub fn depth_from_world_y(y_m: f64) -> f64 {
    -y_m
}

/// 1 international knot in m/s (1852 m per hour).
pub const KNOT_MPS: f64 = 1852.0 / 3600.0;
