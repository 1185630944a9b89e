//! The cable's internal damping as a rate, the same whatever the substep.
//!
//! The filter of [`crate::tether`] nudges each node's velocity by the
//! fourth difference of the velocities along the strand, `v −= (d/8) F v`
//! once per substep, F the biharmonic operator. That is an explicit Euler
//! step of `dv/dt = −(d / 8 h_ref) F v`, so its strength per second grows
//! with the substep count, and it is stable only for `d ≤ 0.5`. The cable
//! was tuned (and its wrap round a thin pile measured) at
//! `h_ref` = 1/3840 s, 16 substeps at 240 Hz; with 2 substeps the same
//! `d` damped an eighth as much a second and a full circle round a 5 cm
//! pile read 20° less wrap. This module takes the same rate in one
//! implicit (backward Euler) step of any length h:
//!
//! ```text
//! (I + c F) v_new = v,   c = d h / (8 h_ref),
//! ```
//!
//! unconditionally stable, and equal to the explicit filter to first order
//! in c. With the anchor's and the vehicle end's velocities given and the
//! second difference held at zero at both ends (as the explicit filter
//! holds it), `F v = T (T v + g)` on the free nodes, T the tridiagonal
//! `[1, −2, 1]` and g the two end velocities, so `I + c T²` is a
//! symmetric positive definite pentadiagonal matrix, factored once a step
//! as L D Lᵀ (Golub & Van Loan, *Matrix Computations*, 4th ed., §4.3.6,
//! banded LDLᵀ) and solved per substep for the three components in O(n).

use glam::DVec3;

/// The reference substep the damping fraction is defined at, s: 1/3840,
/// 16 substeps at 240 Hz, where the cable's damping was tuned.
pub const REFERENCE_SUBSTEP_S: f64 = 1.0 / 3840.0;

/// The factored `I + c T²` of one step, and its work space.
#[derive(Clone, Debug, Default)]
pub(crate) struct ImplicitDamping {
    /// Free nodes the factorisation is for, and its c.
    free: usize,
    c: f64,
    /// D of L D Lᵀ, and its reciprocals (the solve multiplies).
    d: Vec<f64>,
    inv_d: Vec<f64>,
    /// L's first and second subdiagonals: `l1[i]` = L(i+1, i),
    /// `l2[i]` = L(i+2, i).
    l1: Vec<f64>,
    l2: Vec<f64>,
    /// Right-hand side, then the solution.
    x: Vec<DVec3>,
}

impl ImplicitDamping {
    /// Factors `I + c T²` for `free` free nodes, unless it already is.
    pub(crate) fn factor(&mut self, free: usize, c: f64) {
        if self.free == free && self.c == c && self.d.len() == free {
            return;
        }
        self.free = free;
        self.c = c;
        self.d.clear();
        self.inv_d.clear();
        self.l1.clear();
        self.l2.clear();
        let m = free;
        // T² entries: diagonal 4 + one for each neighbour inside the
        // strand, first off-diagonal −4, second 1.
        let diagonal = |i: usize| {
            1.0 + c * (4.0 + f64::from(u8::from(i > 0)) + f64::from(u8::from(i + 1 < m)))
        };
        for i in 0..m {
            let l1_prev = if i >= 1 { self.l1[i - 1] } else { 0.0 };
            let d_prev = if i >= 1 { self.d[i - 1] } else { 0.0 };
            let l2_prev2 = if i >= 2 { self.l2[i - 2] } else { 0.0 };
            let d_prev2 = if i >= 2 { self.d[i - 2] } else { 0.0 };
            let l2_prev = if i >= 1 { self.l2[i - 1] } else { 0.0 };
            let d_i = diagonal(i) - l1_prev * l1_prev * d_prev - l2_prev2 * l2_prev2 * d_prev2;
            let b = if i + 1 < m { -4.0 * c } else { 0.0 };
            let e = if i + 2 < m { c } else { 0.0 };
            let inv = 1.0 / d_i;
            self.d.push(d_i);
            self.inv_d.push(inv);
            self.l1.push((b - l2_prev * l1_prev * d_prev) * inv);
            self.l2.push(e * inv);
        }
    }

    /// Replaces the free nodes' velocities `vel[1..last]` by the damped
    /// ones, with `vel[0]` and `vel[last]` the ends' given velocities.
    pub(crate) fn apply(&mut self, vel: &mut [DVec3]) {
        let last = vel.len() - 1;
        let m = self.free;
        debug_assert_eq!(m + 1, last, "factored for another strand");
        let c = self.c;
        let (v0, vn) = (vel[0], vel[last]);
        // g: the ends enter the first and last free nodes' second
        // differences; T g moves to the right-hand side as −c T g.
        let g = |i: usize| {
            let mut s = DVec3::ZERO;
            if i == 0 {
                s += v0;
            }
            if i + 1 == m {
                s += vn;
            }
            s
        };
        // T g is zero but within a node of the ends.
        self.x.clear();
        self.x.extend_from_slice(&vel[1..last]);
        for i in [0, 1, m.saturating_sub(2), m.saturating_sub(1)] {
            if i >= m {
                continue;
            }
            let mut t_g = -2.0 * g(i);
            if i >= 1 {
                t_g += g(i - 1);
            }
            if i + 1 < m {
                t_g += g(i + 1);
            }
            self.x[i] = vel[i + 1] - c * t_g;
        }
        // L y = r, then D z = y, then Lᵀ x = z.
        for i in 0..m {
            let mut y = self.x[i];
            if i >= 1 {
                y -= self.l1[i - 1] * self.x[i - 1];
            }
            if i >= 2 {
                y -= self.l2[i - 2] * self.x[i - 2];
            }
            self.x[i] = y;
        }
        for i in (0..m).rev() {
            let mut x = self.x[i] * self.inv_d[i];
            if i + 1 < m {
                x -= self.l1[i] * self.x[i + 1];
            }
            if i + 2 < m {
                x -= self.l2[i] * self.x[i + 2];
            }
            self.x[i] = x;
        }
        vel[1..last].copy_from_slice(&self.x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `F v` as the explicit filter computes it.
    fn biharmonic(vel: &[DVec3]) -> Vec<DVec3> {
        let last = vel.len() - 1;
        let mut second = vec![DVec3::ZERO; vel.len()];
        for i in 1..last {
            second[i] = vel[i - 1] - 2.0 * vel[i] + vel[i + 1];
        }
        let mut fourth = vec![DVec3::ZERO; vel.len()];
        for i in 1..last {
            fourth[i] = second[i - 1] - 2.0 * second[i] + second[i + 1];
        }
        fourth
    }

    /// The solve inverts `I + c F` exactly, with F the explicit filter's
    /// operator and its end conditions, for short and long strands.
    #[test]
    fn the_solve_inverts_the_explicit_filters_operator() {
        for nodes in [3usize, 4, 5, 6, 41] {
            let vel: Vec<DVec3> = (0..nodes)
                .map(|i| {
                    let s = i as f64;
                    DVec3::new((1.7 * s).sin(), (0.3 * s).cos(), 0.1 * s)
                })
                .collect();
            let c = 0.37;
            let mut damped = vel.clone();
            let mut damping = ImplicitDamping::default();
            damping.factor(nodes - 2, c);
            damping.apply(&mut damped);
            assert_eq!(damped[0], vel[0]);
            assert_eq!(damped[nodes - 1], vel[nodes - 1]);
            let f = biharmonic(&damped);
            for i in 1..nodes - 1 {
                let back = damped[i] + c * f[i];
                assert!(
                    back.distance(vel[i]) < 1e-12,
                    "{nodes} nodes, node {i}: {back} vs {}",
                    vel[i]
                );
            }
        }
    }

    /// A node-to-node zig-zag is damped hard and a smooth mode hardly at
    /// all, at a rate set by time, not by how the time is cut: one step of
    /// 8 h_ref damps a mode as eight steps of h_ref do, to within a few
    /// percent of the damping.
    #[test]
    fn the_rate_does_not_depend_on_the_substep() {
        let nodes = 81;
        let d = 0.1;
        let smooth = |i: usize| DVec3::X * (std::f64::consts::PI * 3.0 * i as f64 / 80.0).sin();
        let zigzag = |i: usize| DVec3::X * if i.is_multiple_of(2) { -1.0 } else { 1.0 };
        for (name, mode, lo, hi) in [
            ("smooth", &smooth as &dyn Fn(usize) -> DVec3, 0.999, 1.0),
            ("zig-zag", &zigzag as &dyn Fn(usize) -> DVec3, 0.0, 0.5),
        ] {
            let start: Vec<DVec3> = (0..nodes).map(mode).collect();
            let amplitude = |v: &[DVec3]| v[41].x.abs().max(v[40].x.abs());
            let mut fine = start.clone();
            let mut damping = ImplicitDamping::default();
            let fine_c = d * REFERENCE_SUBSTEP_S / (8.0 * REFERENCE_SUBSTEP_S);
            damping.factor(nodes - 2, fine_c);
            for _ in 0..8 {
                damping.apply(&mut fine);
            }
            let mut coarse = start.clone();
            damping.factor(nodes - 2, 8.0 * fine_c);
            damping.apply(&mut coarse);
            let (fine_left, coarse_left) = (
                amplitude(&fine) / amplitude(&start),
                amplitude(&coarse) / amplitude(&start),
            );
            assert!(
                (lo..=hi).contains(&fine_left),
                "{name}: {fine_left} of the mode left after 8 h_ref"
            );
            let lost = (1.0 - fine_left).max(1e-9);
            assert!(
                ((1.0 - coarse_left) - lost).abs() < 0.3 * lost.max(0.01),
                "{name}: one long step left {coarse_left}, eight short {fine_left}"
            );
        }
    }
}
