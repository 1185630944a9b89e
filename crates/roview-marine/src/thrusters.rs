//! The thrusters as a vehicle has them: a layout, its thrust configuration
//! matrix B (Fossen 2011, §11.2: τ = B f, each column a thruster's unit
//! force and its moment about the origin) and the allocation f = B⁺_W τ
//! (the weighted pseudo-inverse B⁺_W = W⁻¹ Bᵀ (B W⁻¹ Bᵀ)⁻¹, Fossen
//! §11.2.2), saturated per thruster.
//!
//! Both profiles fly a vectored frame like a BlueROV2 Heavy (Blue Robotics'
//! frame drawings; ArduSub's "vectored 6DOF" motor order): four horizontal
//! thrusters at the frame's corners turned 45° to the centre line, and
//! four vertical ones outboard. Losing one thruster then couples the axes
//! as it does on the real vehicle: the allocation still asks the lost one
//! for its share (the autopilot does not know), and what the other three
//! deliver leaves a moment and a side force.
//!
//! The per-thruster limits are the least that deliver every wrench of the
//! per-axis envelope (the paper's limits stay the healthy vehicle's
//! envelope exactly); the horizontal thrusters' line of action is taken in
//! the origin's plane here, its small height below the origin being the
//! vehicle model's own term (`VehicleParameters::horizontal_thrust_moments`).

use nalgebra::{Matrix6, SMatrix, SVector, Vector3, Vector6};

use crate::vehicle_parameters::VehicleParameters;

/// Thrusters on a vectored frame.
pub const THRUSTER_COUNT: usize = 8;

/// B, 6 × K.
pub type ConfigurationMatrix = SMatrix<f64, 6, THRUSTER_COUNT>;
/// One value per thruster.
pub type PerThruster = SVector<f64, THRUSTER_COUNT>;

/// Where a thruster sits and which way it pushes, in the body frame (x
/// forward, y starboard, z down), m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thruster {
    /// Its position from the body origin, m.
    pub position_m: Vector3<f64>,
    /// The unit direction of its positive thrust.
    pub direction: Vector3<f64>,
}

/// Whether a thruster is one of the horizontal (vectored) four.
pub fn is_horizontal(index: usize) -> bool {
    index < 4
}

/// The frame's thrusters, numbered 1–8 as ArduSub numbers a vectored
/// 6DOF frame: 1 front right, 2 front left, 3 rear right, 4 rear left
/// (horizontal, each turned 45° toward the centre line ahead, so all four
/// push forward together), 5–8 the verticals in the same order (positive
/// thrust up). Positions from the BlueROV2 Heavy: horizontals at
/// (±0.156, ±0.111) m, verticals at (±0.120, ±0.218) m.
pub fn vectored_frame() -> [Thruster; THRUSTER_COUNT] {
    let c = std::f64::consts::FRAC_1_SQRT_2;
    let h = |x: f64, y: f64, dy: f64| Thruster {
        position_m: Vector3::new(x, y, 0.0),
        direction: Vector3::new(c, dy * c, 0.0),
    };
    let v = |x: f64, y: f64| Thruster {
        position_m: Vector3::new(x, y, 0.0),
        direction: Vector3::new(0.0, 0.0, -1.0),
    };
    let (hx, hy, vx, vy) = (0.156, 0.111, 0.120, 0.218);
    [
        h(hx, hy, -1.0),
        h(hx, -hy, 1.0),
        h(-hx, hy, 1.0),
        h(-hx, -hy, -1.0),
        v(vx, vy),
        v(vx, -vy),
        v(-vx, vy),
        v(-vx, -vy),
    ]
}

/// A vehicle's thrusters and their allocation.
#[derive(Clone, Debug, PartialEq)]
pub struct ThrusterAllocation {
    b: ConfigurationMatrix,
    b_pinv: SMatrix<f64, THRUSTER_COUNT, 6>,
    max_forward_n: PerThruster,
    max_reverse_n: PerThruster,
}

impl ThrusterAllocation {
    /// The vectored frame, equally weighted, with the least per-thruster
    /// limits that deliver the vehicle's per-axis envelope.
    pub fn for_vehicle(vehicle: &VehicleParameters) -> Self {
        Self::new(&vectored_frame(), &PerThruster::repeat(1.0), vehicle)
    }

    /// A layout with weights `w` (a larger weight asks less of that
    /// thruster). A layout whose B has no full row rank has no allocation;
    /// the shipped one does (tested).
    pub fn new(
        layout: &[Thruster; THRUSTER_COUNT],
        w: &PerThruster,
        vehicle: &VehicleParameters,
    ) -> Self {
        let mut b = ConfigurationMatrix::zeros();
        for (i, t) in layout.iter().enumerate() {
            let moment = t.position_m.cross(&t.direction);
            for k in 0..3 {
                b[(k, i)] = t.direction[k];
                b[(k + 3, i)] = moment[k];
            }
        }
        let w_inv =
            SMatrix::<f64, THRUSTER_COUNT, THRUSTER_COUNT>::from_diagonal(&w.map(|x| 1.0 / x));
        let gram: Matrix6<f64> = b * w_inv * b.transpose();
        let gram_inv = gram.try_inverse().unwrap_or_else(Matrix6::zeros);
        let b_pinv = w_inv * b.transpose() * gram_inv;
        // The most each thruster is asked over the envelope's box: the
        // allocation is linear, so the worst corner takes each axis at
        // whichever end pushes the thruster hardest.
        let (p, n) = (vehicle.thrust_max_positive, vehicle.thrust_max_negative);
        let mut max_forward_n = PerThruster::zeros();
        let mut max_reverse_n = PerThruster::zeros();
        for i in 0..THRUSTER_COUNT {
            for j in 0..6 {
                let a = b_pinv[(i, j)];
                max_forward_n[i] += (a * p[j]).max(-a * n[j]);
                max_reverse_n[i] += (-a * p[j]).max(a * n[j]);
            }
        }
        Self {
            b,
            b_pinv,
            max_forward_n,
            max_reverse_n,
        }
    }

    /// B.
    pub fn configuration(&self) -> &ConfigurationMatrix {
        &self.b
    }

    /// The thrust each thruster is asked for `tau`, saturated at its
    /// limits, N.
    pub fn allocate(&self, tau: &Vector6<f64>) -> PerThruster {
        let f = self.b_pinv * tau;
        PerThruster::from_fn(|i, _| f[i].clamp(-self.max_reverse_n[i], self.max_forward_n[i]))
    }

    /// The wrench thruster forces `f` make, τ = B f.
    pub fn wrench(&self, f: &PerThruster) -> Vector6<f64> {
        self.b * f
    }

    /// What thrusters of health `health` (1 sound, 0 lost, between a
    /// fouled or weak one) deliver when asked for `tau`: the forces and
    /// their wrench.
    pub fn deliver(&self, tau: &Vector6<f64>, health: &PerThruster) -> (PerThruster, Vector6<f64>) {
        let f = self.allocate(tau).component_mul(health);
        (f, self.wrench(&f))
    }

    /// The share of a surge force `surge_n` that thrusters of health
    /// `health` deliver once the yaw loop has balanced the moment their
    /// loss leaves (the heading held: the yaw command found by bisection
    /// within the yaw axis's ±limit `yaw_limit_nm`). 1 for a sound vehicle;
    /// 2/3 with one horizontal thruster lost (by hand: the three left, and
    /// the yaw command that cancels their moment takes a twelfth back).
    pub fn surge_share_with_heading_held(
        &self,
        health: &PerThruster,
        surge_n: f64,
        yaw_limit_nm: f64,
    ) -> f64 {
        let wrench = |n: f64| {
            self.deliver(&Vector6::new(surge_n, 0.0, 0.0, 0.0, 0.0, n), health)
                .1
        };
        let (mut lo, mut hi) = (-yaw_limit_nm, yaw_limit_nm);
        let rising = wrench(hi)[5] > wrench(lo)[5];
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if (wrench(mid)[5] > 0.0) == rising {
                hi = mid
            } else {
                lo = mid
            }
        }
        wrench(0.5 * (lo + hi))[0] / surge_n
    }

    /// Per-thruster limits forward and reverse, N.
    pub fn limits_n(&self) -> (&PerThruster, &PerThruster) {
        (&self.max_forward_n, &self.max_reverse_n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn alloc() -> ThrusterAllocation {
        ThrusterAllocation::for_vehicle(&VehicleParameters::roview())
    }

    #[test]
    fn every_corner_of_the_healthy_envelope_is_delivered_exactly() {
        let a = alloc();
        let v = VehicleParameters::roview();
        for corner in 0..64u32 {
            let tau = Vector6::from_fn(|j, _| {
                if corner & (1 << j) != 0 {
                    v.thrust_max_positive[j]
                } else {
                    -v.thrust_max_negative[j]
                }
            });
            let (_, got) = a.deliver(&tau, &PerThruster::repeat(1.0));
            assert!(
                (got - tau).amax() < 1e-9,
                "corner {corner}: {got} for {tau}"
            );
        }
    }

    #[test]
    fn surge_shares_the_four_horizontals_and_leaves_the_verticals_idle() {
        let a = alloc();
        let f = a.allocate(&Vector6::new(80.0, 0.0, 0.0, 0.0, 0.0, 0.0));
        let each = 80.0 / (4.0 * std::f64::consts::FRAC_1_SQRT_2);
        for i in 0..4 {
            assert!((f[i] - each).abs() < 1e-9, "thruster {}: {}", i + 1, f[i]);
        }
        for i in 4..8 {
            assert!(f[i].abs() < 1e-9);
        }
    }

    /// Thruster 1 (front right) lost under full surge: the other three
    /// deliver three quarters of the surge force, and their unbalanced
    /// shares leave a yaw moment and a side force of their own (by hand:
    /// each horizontal pushes X/(4 cos 45°); thrusters 2 and 4 turn the
    /// bow to port, 3 to starboard… the sum is one thruster's worth).
    #[test]
    fn a_lost_front_right_thruster_couples_surge_into_yaw_and_sway() {
        let a = alloc();
        let mut health = PerThruster::repeat(1.0);
        health[0] = 0.0;
        let x = 80.0;
        let (f, tau) = a.deliver(&Vector6::new(x, 0.0, 0.0, 0.0, 0.0, 0.0), &health);
        assert_eq!(f[0], 0.0);
        assert!((tau[0] - 0.75 * x).abs() < 1e-9, "surge {}", tau[0]);
        let one = x / 4.0 / std::f64::consts::FRAC_1_SQRT_2;
        // Thruster 1 would have pushed to port (−y) and turned the bow to
        // port (−N) about the origin: without it, the opposite remains.
        let t1 = vectored_frame()[0];
        let moment = t1.position_m.cross(&t1.direction);
        assert!(
            (tau[1] + one * t1.direction.y).abs() < 1e-9,
            "sway {}",
            tau[1]
        );
        assert!((tau[5] + one * moment.z).abs() < 1e-9, "yaw {}", tau[5]);
        assert!(tau[5] > 0.0 && tau[1] > 0.0, "{tau}");
    }

    #[test]
    fn with_the_heading_held_one_lost_horizontal_leaves_two_thirds_of_the_surge() {
        let a = alloc();
        for lost in 0..4 {
            let mut health = PerThruster::repeat(1.0);
            health[lost] = 0.0;
            let share = a.surge_share_with_heading_held(&health, 50.0, 20.0);
            assert!(
                (share - 2.0 / 3.0).abs() < 1e-9,
                "thruster {}: {share}",
                lost + 1
            );
        }
        let sound = a.surge_share_with_heading_held(&PerThruster::repeat(1.0), 50.0, 20.0);
        assert!((sound - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_weak_thruster_delivers_its_share_of_what_it_is_asked() {
        let a = alloc();
        let mut health = PerThruster::repeat(1.0);
        health[6] = 0.5;
        let tau = Vector6::new(0.0, 0.0, -100.0, 0.0, 0.0, 0.0);
        let (f, got) = a.deliver(&tau, &health);
        let asked = a.allocate(&tau);
        assert!((f[6] - 0.5 * asked[6]).abs() < 1e-12);
        assert!((got[2] - (-100.0 + 0.5 * asked[6])).abs() < 1e-9, "{got}");
        // Heave now pitches and rolls: the rear-right vertical is short.
        assert!(got[3].abs() > 1.0 && got[4].abs() > 1.0, "{got}");
    }

    #[test]
    fn thrusters_are_saturated_at_their_limits() {
        let a = alloc();
        let f = a.allocate(&Vector6::new(1e4, 0.0, 0.0, 0.0, 0.0, 0.0));
        let (fwd, _) = a.limits_n();
        for i in 0..4 {
            assert_eq!(f[i], fwd[i]);
        }
    }
}
