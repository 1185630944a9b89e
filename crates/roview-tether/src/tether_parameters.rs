//! Tunables of the umbilical, with their defaults and why.

use serde::{Deserialize, Serialize};

/// The cable, the reel and the solver.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TetherParameters {
    /// Cable diameter, m: 7.6 mm, a common neutrally buoyant observation-ROV
    /// tether (Kevlar strength member, two twisted pairs).
    pub diameter_m: f32,
    /// Mass per metre, kg/m: 0.0470, 1% above the 0.0465 kg/m of sea water
    /// it displaces, so the cable is near-neutral and settles very slowly.
    pub linear_density_kgpm: f32,
    /// Axial stiffness EA, N: 1e5 N, so 100 N stretches it 0.1%. The XPBD
    /// compliance of a segment is `rest length / EA` (Macklin et al. 2016):
    /// stiffness independent of step and substep count.
    pub axial_stiffness_n: f32,
    /// Morison normal drag coefficient: 1.2, a cylinder in cross-flow
    /// (the value Stonefish's cable uses; anchors file).
    pub normal_drag_coefficient: f32,
    /// Tangential skin-friction coefficient: 0.01 (anchors file).
    pub tangential_drag_coefficient: f32,
    /// Target segment length, m: 0.5 m, fine enough to wrap a 0.3 m pile
    /// in six segments; the node count follows the paid-out length.
    pub segment_length_m: f32,
    /// Most segments the solver will use: 400 (200 m at 0.5 m); beyond it
    /// segments lengthen instead.
    pub max_segments: usize,
    /// Substeps per fixed step (Macklin et al. 2019, "Small Steps"): 16.
    pub substeps: usize,
    /// Length paid out at deployment, m: 40 m (paper section 5.2).
    pub deployed_m: f32,
    /// Reel capacity, m: 100 m (paper section 5.2).
    pub capacity_m: f32,
    /// Shortest length the reel keeps out, m: 2 m, from the reel to the
    /// water with the vehicle alongside.
    pub min_length_m: f32,
    /// Pay-out and reel-in rate, m/s: 0.5 m/s, a powered hand reel.
    pub reel_rate_mps: f32,
    /// A taut route detouring more than this fraction past the straight
    /// line is a snag: 0.15, i.e. 15% longer than straight, which a cable
    /// draped over a rounded edge stays under and one wrapped round a pile
    /// or a propeller exceeds.
    pub snag_detour_fraction: f32,
    /// Tension at which the strain output reads 1, N: 150 N, about twice
    /// the surge thrust, where a pilot must stop pulling.
    pub rated_tension_n: f32,
    /// Fraction per substep by which a node's velocity relaxes towards its
    /// neighbours' mean: 0.1. Damps node-to-node jitter of the discretised
    /// cable (a jacketed cable's internal friction) without touching its
    /// smooth motion.
    pub internal_damping: f32,
}

impl Default for TetherParameters {
    fn default() -> Self {
        Self {
            diameter_m: 0.0076,
            linear_density_kgpm: 0.0470,
            axial_stiffness_n: 1.0e5,
            normal_drag_coefficient: 1.2,
            tangential_drag_coefficient: 0.01,
            segment_length_m: 0.5,
            max_segments: 400,
            substeps: 16,
            deployed_m: 40.0,
            capacity_m: 100.0,
            min_length_m: 2.0,
            reel_rate_mps: 0.5,
            snag_detour_fraction: 0.15,
            rated_tension_n: 150.0,
            internal_damping: 0.1,
        }
    }
}

impl TetherParameters {
    /// Cross-section area, m².
    pub fn area_m2(&self) -> f32 {
        std::f32::consts::PI * 0.25 * self.diameter_m * self.diameter_m
    }

    /// Checks the values make a cable the solver can run.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("diameter_m", self.diameter_m),
            ("linear_density_kgpm", self.linear_density_kgpm),
            ("axial_stiffness_n", self.axial_stiffness_n),
            ("segment_length_m", self.segment_length_m),
            ("reel_rate_mps", self.reel_rate_mps),
            ("rated_tension_n", self.rated_tension_n),
            ("min_length_m", self.min_length_m),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be positive, got {v}"));
            }
        }
        if !(0.0..=0.5).contains(&self.internal_damping) {
            return Err(format!(
                "internal_damping must be in 0..=0.5, got {}",
                self.internal_damping
            ));
        }
        if self.substeps == 0 || self.max_segments < 2 {
            return Err("substeps must be at least 1 and max_segments at least 2".into());
        }
        if !(self.min_length_m <= self.deployed_m && self.deployed_m <= self.capacity_m) {
            return Err(format!(
                "need min_length_m ({}) <= deployed_m ({}) <= capacity_m ({})",
                self.min_length_m, self.deployed_m, self.capacity_m
            ));
        }
        Ok(())
    }
}
