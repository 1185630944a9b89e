//! How the strand's inextensible links are enforced each substep.
//!
//! The strand is a chain: link `j` joins nodes `j` and `j + 1`, so its
//! distance constraint `C_j = |x_{j+1} − x_j| − l_j` shares a node with
//! links `j − 1` and `j + 1` only. The XPBD step for all of them at once
//! (Macklin et al. 2016, eq. 9, with λ restarted each substep as in
//! Macklin et al. 2019) is the linear system
//!
//! ```text
//! (J W Jᵀ + α̃) Δλ = −C,     Δx = W Jᵀ Δλ,
//! ```
//!
//! and for a chain `J W Jᵀ` is tridiagonal: the diagonal is
//! `w_j + w_{j+1} + α̃_j`, the off-diagonal between links `j` and `j + 1`
//! is `−w_{j+1} n_j · n_{j+1}` (`n_j` the unit link direction, `w` the
//! inverse masses, zero at the fixed anchor and the kinematic vehicle
//! end). [`CableSolver::Direct`] solves it exactly in O(n) with the Thomas
//! algorithm (Press et al., *Numerical Recipes*, 3rd ed., §2.4 `tridag`):
//! this is the "fast projection" of Goldenthal et al. 2007 ("Efficient
//! simulation of inextensible cloth", one linearised Newton step of the
//! constraint projection per substep) specialised to a chain, and the
//! banded direct solve of Deul et al. 2018 ("Direct position-based solver
//! for stiff rods", which uses Baraff 1996's linear-time factorisation for
//! acyclic constraint graphs) without their bending and twist rows.
//!
//! A Gauss–Seidel sweep moves a correction one link per sweep, so a
//! 200-link cable needs hundreds of sweeps to pass a pull from the vehicle
//! to the anchor; one direct solve passes it the whole way in one pass.
//! The matrix is symmetric and diagonally dominant (each row's
//! off-diagonals sum to at most `w_j + w_{j+1}`, and α̃ > 0), so the
//! elimination needs no pivoting and is stable (Golub & Van Loan,
//! *Matrix Computations*, 4th ed., §4.3.5).

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The link solver: the cable's inextensibility, once per substep.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CableSolver {
    /// One Gauss–Seidel sweep over the links per substep, in alternating
    /// directions (Macklin et al. 2016): cheap per substep, but a pull
    /// travels one link per sweep, so a long cable needs many substeps to
    /// hold its length. The solver of logs recorded before the choice
    /// existed (16 substeps).
    GaussSeidel,
    /// All the links solved together each substep, a tridiagonal system in
    /// the links' multipliers solved directly (Thomas algorithm; see the
    /// module doc): inextensible in one pass at any cable length.
    #[default]
    Direct,
}

impl CableSolver {
    /// The solver a parameter set without a `solver` field was made with:
    /// every log and file from before the choice used Gauss–Seidel, and a
    /// replay must run the solver it was recorded with.
    pub(crate) fn recorded_before_the_choice() -> Self {
        Self::GaussSeidel
    }
}

/// The constants of one substep of the links: inverse mass of a free node
/// and the compliance `α̃ = (l / EA) / h²` of a link, the first (reel)
/// link apart because its length differs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinkConstants {
    pub inv_mass: f64,
    pub link_m: f64,
    pub first_link_m: f64,
    pub alpha_tilde: f64,
    pub alpha_tilde_first: f64,
}

impl LinkConstants {
    /// Rest length and compliance of link `j`.
    fn link(&self, j: usize) -> (f64, f64) {
        if j == 0 {
            (self.first_link_m, self.alpha_tilde_first)
        } else {
            (self.link_m, self.alpha_tilde)
        }
    }

    /// Inverse mass of node `i` of a strand whose last node is `last`: the
    /// anchor and the vehicle end are moved by nothing but themselves.
    fn weight(&self, i: usize, last: usize) -> f64 {
        if i == 0 || i == last {
            0.0
        } else {
            self.inv_mass
        }
    }
}

/// Work space of the direct solve, kept between substeps so a step
/// allocates nothing once the cable's node count has been seen.
#[derive(Clone, Debug, Default)]
pub(crate) struct DirectChainSolver {
    /// Unit direction of each link at the predicted positions.
    normal: Vec<DVec3>,
    /// Right-hand side, then (in place) the eliminated one, then Δλ.
    rhs: Vec<f64>,
    /// The eliminated super-diagonal `c'_j` of the Thomas algorithm.
    upper: Vec<f64>,
}

impl DirectChainSolver {
    /// Projects the strand `pos` (anchor first, both ends fixed) onto its
    /// link lengths with one direct solve of the linearised XPBD system.
    /// Returns the last link's multiplier Δλ (negative when it stretches).
    pub(crate) fn solve(&mut self, pos: &mut [DVec3], k: &LinkConstants) -> f64 {
        let links = pos.len() - 1;
        let last = links;
        self.normal.clear();
        self.rhs.clear();
        self.upper.clear();
        for j in 0..links {
            let d = pos[j + 1] - pos[j];
            let len = d.length();
            // A link of no length has no direction: its row is left with
            // no coupling and no error, so it takes no correction.
            if len < 1e-12 {
                self.normal.push(DVec3::ZERO);
                self.rhs.push(0.0);
            } else {
                self.normal.push(d * (1.0 / len));
                self.rhs.push(-(len - k.link(j).0));
            }
        }
        // Forward elimination (Thomas). Row j: sub = off_{j−1}, diagonal
        // b_j, super = off_j, with off_j = −w_{j+1} n_j · n_{j+1}.
        let mut prev_upper = 0.0;
        let mut prev_rhs = 0.0;
        let mut prev_off = 0.0;
        for j in 0..links {
            let (_, alpha) = k.link(j);
            let diagonal = k.weight(j, last) + k.weight(j + 1, last) + alpha;
            let pivot = diagonal - prev_off * prev_upper;
            let off = if j + 1 < links {
                -k.weight(j + 1, last) * self.normal[j].dot(self.normal[j + 1])
            } else {
                0.0
            };
            let inv_pivot = 1.0 / pivot;
            let upper = off * inv_pivot;
            let rhs = (self.rhs[j] - prev_off * prev_rhs) * inv_pivot;
            self.upper.push(upper);
            self.rhs[j] = rhs;
            (prev_upper, prev_rhs, prev_off) = (upper, rhs, off);
        }
        // Back substitution, applying each link's Δλ as it is found: the
        // normals were taken before any node moved, so the order of the
        // updates does not change the result.
        let mut next_lambda = 0.0;
        for j in (0..links).rev() {
            let lambda = self.rhs[j] - self.upper[j] * next_lambda;
            let n = self.normal[j];
            pos[j] -= n * (k.weight(j, last) * lambda);
            pos[j + 1] += n * (k.weight(j + 1, last) * lambda);
            next_lambda = lambda;
            self.rhs[j] = lambda;
        }
        self.rhs[links - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn constants(alpha_tilde: f64) -> LinkConstants {
        LinkConstants {
            inv_mass: 20.0,
            link_m: 0.5,
            first_link_m: 0.3,
            alpha_tilde,
            alpha_tilde_first: alpha_tilde * 0.6,
        }
    }

    /// The multipliers solve the tridiagonal system exactly: checked
    /// against the same system assembled densely and solved by Gaussian
    /// elimination, on a crumpled strand.
    #[test]
    fn the_thomas_solve_matches_a_dense_solve() {
        let mut pos: Vec<DVec3> = (0..9)
            .map(|i| {
                let s = i as f64;
                DVec3::new(0.45 * s, 0.2 * (1.3 * s).sin(), 0.1 * (0.7 * s).cos())
            })
            .collect();
        let k = constants(0.7);
        let links = pos.len() - 1;
        let last = links;
        let normal: Vec<DVec3> = pos.windows(2).map(|w| (w[1] - w[0]).normalize()).collect();
        let mut a = vec![vec![0.0; links + 1]; links];
        for j in 0..links {
            let (rest, alpha) = k.link(j);
            a[j][j] = k.weight(j, last) + k.weight(j + 1, last) + alpha;
            if j + 1 < links {
                let off = -k.weight(j + 1, last) * normal[j].dot(normal[j + 1]);
                a[j][j + 1] = off;
                a[j + 1][j] = off;
            }
            a[j][links] = -(pos[j].distance(pos[j + 1]) - rest);
        }
        for col in 0..links {
            for row in col + 1..links {
                let f = a[row][col] / a[col][col];
                let pivot_row = a[col].clone();
                for (x, p) in a[row].iter_mut().zip(&pivot_row).skip(col) {
                    *x -= f * p;
                }
            }
        }
        let mut dense = vec![0.0; links];
        for row in (0..links).rev() {
            let known: f64 = (row + 1..links).map(|c| a[row][c] * dense[c]).sum();
            dense[row] = (a[row][links] - known) / a[row][row];
        }
        let mut solver = DirectChainSolver::default();
        let last_lambda = solver.solve(&mut pos, &k);
        for (j, want) in dense.iter().enumerate() {
            assert!(
                (solver.rhs[j] - want).abs() < 1e-12 * want.abs().max(1.0),
                "link {j}: {} vs {want}",
                solver.rhs[j]
            );
        }
        assert_eq!(last_lambda, solver.rhs[links - 1]);
    }

    /// A straight strand stretched between its fixed ends shares the
    /// stretch evenly: every link carries the same multiplier, the one a
    /// spring chain of compliance α̃ per link holds (−excess / Σα̃), and no
    /// free node moves along the line more than the stretch it takes up.
    #[test]
    fn a_stretched_straight_strand_carries_one_tension_throughout() {
        let alpha = 0.5;
        let k = LinkConstants {
            first_link_m: 0.5,
            alpha_tilde_first: alpha,
            ..constants(alpha)
        };
        let excess_m = 0.01;
        let links = 20;
        let stretch = 1.0 + excess_m / (0.5 * links as f64);
        let mut pos: Vec<DVec3> = (0..=links)
            .map(|i| DVec3::X * (0.5 * i as f64 * stretch))
            .collect();
        let mut solver = DirectChainSolver::default();
        solver.solve(&mut pos, &k);
        let want = -excess_m / (links as f64 * alpha);
        for j in 0..links {
            assert!(
                (solver.rhs[j] - want).abs() < 1e-9,
                "link {j}: λ {} vs {want}",
                solver.rhs[j]
            );
        }
    }

    /// A slack strand whose links are each up to 2% off their rest length
    /// (a curled strand between fixed ends, so the lengths can all be
    /// met) is made inextensible in one pass: the error falls to second
    /// order in the correction.
    #[test]
    fn one_pass_restores_every_link_length() {
        let k = LinkConstants {
            first_link_m: 0.5,
            ..constants(1e-6)
        };
        let mut pos = vec![DVec3::ZERO];
        for j in 0..40 {
            let s = j as f64;
            let along = DVec3::new(0.3, (0.4 * s).sin(), (0.4 * s).cos()).normalize();
            let length = 0.5 * (1.0 + 0.02 * (1.7 * s).sin());
            let next = pos[j] + along * length;
            pos.push(next);
        }
        let error = |pos: &[DVec3]| {
            pos.windows(2)
                .enumerate()
                .map(|(j, w)| (w[0].distance(w[1]) - k.link(j).0).abs())
                .fold(0.0, f64::max)
        };
        let before = error(&pos);
        DirectChainSolver::default().solve(&mut pos, &k);
        let after = error(&pos);
        assert!(before > 0.009, "{before}");
        assert!(after < 1e-2 * before, "{before} m → {after} m");
    }
}
