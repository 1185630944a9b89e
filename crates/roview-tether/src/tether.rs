//! The umbilical: a strand of point masses from a topside anchor to the
//! vehicle, solved with XPBD in substeps, swept against the obstacles.
//!
//! The state is `f64` world coordinates. In one 1/3840 s substep gravity,
//! buoyancy or a 0.1 kn current change a node's position by 1e-9–1e-7 m
//! more than its velocity carries it; `f32` resolves 4e-6 m at 48 m from
//! the origin and 6e-5 m at 600 m, so those changes round away and the
//! cable neither sags nor bows (measured: a 12 m cable over a 10 m span
//! sagged 0.24 m in 900 s against a 2.92 m catenary; a 1 kn current bowed
//! a cable at x = 48 m by 0.000 m). `f64` resolves 1e-13 m at 600 m, six
//! orders of magnitude below the smallest change, everywhere in the
//! ±600 m world. The obstacles stay `f32` (parry's): a contact's
//! correction is computed there and added to the `f64` node as a
//! difference, so precision is lost only in the contact itself.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::cable_solver::{CableSolver, DirectChainSolver, LinkConstants};
use crate::drape::{bounds, drape};
use crate::internal_damping::{ImplicitDamping, REFERENCE_SUBSTEP_S};
use crate::obstacles::Obstacles;
use crate::taut_route::{TautRoute, polyline_length_m};
use crate::tether_error::TetherError;
use crate::tether_parameters::TetherParameters;
use crate::{G_MPS2, RHO_KGPM3};

/// A cable near structure re-measures its full taut route every 12 fixed
/// steps (20 Hz at 240 Hz): the cable's shape changes slowly, and a full
/// measurement of a cable lying along structure costs a hundred triangle
/// tests or more. In between, the route's ends follow the anchor and the
/// vehicle as long as the triangles they sweep are clear.
const ROUTE_EVERY_STEPS: usize = 12;

/// Reach of the contact search beyond a node's radius and its travel, m:
/// 2 cm, so a node a substep's correction pushes along still meets its
/// planes.
const CONTACT_MARGIN_M: f64 = 0.02;

/// Most segment contact passes a step: 4, one every 4 of 16 substeps,
/// and never more often than every second substep (one pass a step at
/// the direct solver's 2). The pass is a capsule query per link; a cable
/// dragged round a pile at 1 m/s slid through it when the pass ran once
/// in 16 Gauss–Seidel substeps, and at every one of 16 it cost more than
/// the rest of the solver. At 2 substeps the two passes were a sixth of
/// the tethered sim step's instructions; one at the end of the step
/// holds every snag, wrap and accuracy test as two did (at the vehicle's
/// 1.5 m/s a node moves 6 mm a step, against piles 5 cm across and up).
const SEGMENT_CONTACT_PASSES: usize = 4;

/// Substeps between segment passes, at least (see
/// [`SEGMENT_CONTACT_PASSES`]).
const SEGMENT_CONTACT_MIN_EVERY: usize = 2;

/// One surface a node must stay outside of this step: `normal · p ≥ offset_m`.
#[derive(Clone, Copy, Debug)]
struct NodeContact {
    node: usize,
    normal: DVec3,
    offset_m: f64,
}

/// Smallest `w_a (1 − t) + w_b t` of a segment contact the solver resolves:
/// 0.04, i.e. a contact at least a fifth of the link from a fixed end
/// (both ends free it is at least 0.5).
const MIN_CONTACT_LEVER: f64 = 0.04;

/// What the cable needs to know about the water it hangs in.
pub trait Water {
    /// Velocity of the water at a world point (current, waves), m/s.
    fn velocity_mps(&self, p: DVec3) -> DVec3;
    /// True below the surface: buoyancy and drag act only there.
    fn is_submerged(&self, p: DVec3) -> bool;
}

/// Still water below sea level y = 0.
#[derive(Clone, Copy, Debug, Default)]
pub struct StillWater;

impl Water for StillWater {
    fn velocity_mps(&self, _p: DVec3) -> DVec3 {
        DVec3::ZERO
    }
    fn is_submerged(&self, p: DVec3) -> bool {
        p.y < 0.0
    }
}

/// A uniform current below sea level y = 0.
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformCurrent(pub DVec3);

impl Water for UniformCurrent {
    fn velocity_mps(&self, p: DVec3) -> DVec3 {
        if p.y < 0.0 { self.0 } else { DVec3::ZERO }
    }
    fn is_submerged(&self, p: DVec3) -> bool {
        p.y < 0.0
    }
}

/// The umbilical's state as the HUD and telemetry name it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TetherState {
    /// Line to spare.
    #[default]
    Slack,
    /// A near-straight cable that has run out: the reel pays more if it
    /// has it, else the vehicle is held at the limit.
    ReachLimit,
    /// The route is wrapped round structure (turned through more than
    /// [`TetherParameters::snag_wrap_deg`]) or detours well past the
    /// straight line round it: the reel cannot pay through it; the pilot
    /// must back out.
    Snagged,
}

impl TetherState {
    /// The telemetry spelling.
    pub fn name(self) -> &'static str {
        match self {
            Self::Slack => "slack",
            Self::ReachLimit => "reach_limit",
            Self::Snagged => "snagged",
        }
    }
}

/// What the pilot asks of the reel this step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reel {
    /// Leave the reel alone (it still auto-pays at a reach limit).
    #[default]
    Hold,
    /// Pay out line.
    PayOut,
    /// Reel line in.
    ReelIn,
}

/// The cable. Node 0 is the topside anchor (fixed); the last node is the
/// vehicle's attachment, moved kinematically with the vehicle.
#[derive(Clone)]
pub struct Tether {
    params: TetherParameters,
    pos: Vec<DVec3>,
    prev: Vec<DVec3>,
    vel: Vec<DVec3>,
    water: Vec<DVec3>,
    wet: Vec<bool>,
    candidates: Vec<usize>,
    /// This step's contact planes.
    contacts: Vec<NodeContact>,
    /// Work space of the damping filter.
    scratch: Vec<DVec3>,
    /// Work space of [`CableSolver::Direct`].
    direct: DirectChainSolver,
    /// The damping filter as a rate, with [`CableSolver::Direct`].
    implicit_damping: ImplicitDamping,
    deployed_m: f64,
    /// Rest length of every link but the first, m.
    link_m: f64,
    /// Rest length of the first link, at the reel, in (0, link_m·1.02]:
    /// paying out lengthens it until a node is born, reeling in shortens
    /// it until one is taken up, so the cable never jerks.
    first_link_m: f64,
    tension_n: f64,
    reach_force_n: f64,
    route: TautRoute,
    probes: usize,
    state: TetherState,
    sweep_forward: bool,
    steps_since_route: usize,
}

impl Tether {
    /// A cable of `params.deployed_m` from `anchor` to `vehicle`, hanging
    /// in its catenary clear of `obstacles` (see [`crate::drape`]). If the
    /// vehicle is farther than the deployed length, more is paid out, up
    /// to the reel's capacity.
    pub fn new(
        params: TetherParameters,
        anchor: DVec3,
        vehicle: DVec3,
        obstacles: &Obstacles,
    ) -> Result<Self, TetherError> {
        params.validate()?;
        if !anchor.is_finite() {
            return Err(TetherError::NonFiniteEnd { end: "anchor" });
        }
        if !vehicle.is_finite() {
            return Err(TetherError::NonFiniteEnd { end: "vehicle end" });
        }
        let straight = anchor.distance(vehicle);
        if straight > params.capacity_m {
            return Err(TetherError::OutOfReach {
                distance_m: straight,
                capacity_m: params.capacity_m,
            });
        }
        let deployed = params.deployed_m.max(straight);
        let (n, link, first) = layout(&params, deployed);
        let mut links = vec![link; n];
        links[0] = first;
        let pos = drape(anchor, vehicle, &links, obstacles, 0.5 * params.diameter_m);
        // The reel's link takes its length as laid (within a millimetre of
        // the layout's), so no link starts stretched or slack.
        let first = pos[0].distance(pos[1]).clamp(0.02 * link, 1.02 * link);
        let deployed = first + (n - 1) as f64 * link;
        let mut tether = Self {
            prev: pos.clone(),
            vel: vec![DVec3::ZERO; pos.len()],
            water: vec![DVec3::ZERO; pos.len()],
            wet: vec![true; pos.len()],
            candidates: Vec::new(),
            contacts: Vec::new(),
            scratch: Vec::new(),
            direct: DirectChainSolver::default(),
            implicit_damping: ImplicitDamping::default(),
            pos,
            deployed_m: deployed,
            link_m: link,
            first_link_m: first,
            tension_n: 0.0,
            reach_force_n: 0.0,
            route: TautRoute::straight(anchor, vehicle),
            probes: 1,
            state: TetherState::Slack,
            sweep_forward: true,
            steps_since_route: 0,
            params,
        };
        tether.find_candidates(obstacles, CONTACT_MARGIN_M);
        tether.measure_reach(obstacles);
        Ok(tether)
    }

    /// The parameters in use.
    pub fn parameters(&self) -> &TetherParameters {
        &self.params
    }

    /// Node positions, anchor first, world frame, m.
    pub fn nodes(&self) -> &[DVec3] {
        &self.pos
    }

    /// The topside anchor.
    pub fn anchor(&self) -> DVec3 {
        self.pos[0]
    }

    /// Length paid out, m.
    pub fn deployed_m(&self) -> f64 {
        self.deployed_m
    }

    /// Fraction of the reel's capacity paid out.
    pub fn reel_fraction(&self) -> f64 {
        self.deployed_m / self.params.capacity_m
    }

    /// Length needed to reach the vehicle along the taut route, m: never
    /// below the straight distance, never above the cable's own length.
    pub fn required_m(&self) -> f64 {
        self.route.length_m
    }

    /// Straight anchor–vehicle distance, m.
    pub fn straight_m(&self) -> f64 {
        self.pos[0].distance(self.pos[self.pos.len() - 1])
    }

    /// The taut route: anchor, the corners it wraps, the vehicle.
    pub fn route(&self) -> &[DVec3] {
        &self.route.points
    }

    /// How far the taut route turns round what it touches, deg (360° for
    /// one full wrap round a pile).
    pub fn wrap_deg(&self) -> f64 {
        self.route.wrap_rad.to_degrees()
    }

    /// Tests the last step spent on the route: 1 in open water, two while
    /// the ends follow a measured route, more when it is measured.
    pub fn probes(&self) -> usize {
        self.probes
    }

    /// Slack, reach limit or snagged.
    pub fn state(&self) -> TetherState {
        self.state
    }

    /// Tension at the vehicle, N: the XPBD multiplier of the last segment
    /// averaged over the substeps (`f = λ / h²`), plus the reach limit's
    /// constraint force when it holds the vehicle.
    pub fn tension_n(&self) -> f64 {
        self.tension_n + self.reach_force_n
    }

    /// Tension normalised by the rated tension, 0..1.
    pub fn strain(&self) -> f64 {
        (self.tension_n() / self.params.rated_tension_n).clamp(0.0, 1.0)
    }

    /// Sum of the segment lengths, m.
    pub fn total_length_m(&self) -> f64 {
        polyline_length_m(&self.pos)
    }

    /// True when every node, the tension and the route are finite: the sim
    /// stops with a non-finite error otherwise.
    pub fn is_finite(&self) -> bool {
        self.tension_n.is_finite()
            && self.reach_force_n.is_finite()
            && self.route.length_m.is_finite()
            && self.pos.iter().all(|p| p.is_finite())
    }

    /// The cable's pull on the vehicle, world frame, N: the tension along
    /// the last segment, capped at twice the rated tension (beyond it the
    /// reach limit holds the vehicle kinematically).
    pub fn load_on_vehicle_n(&self) -> DVec3 {
        let n = self.pos.len();
        let dir = (self.pos[n - 2] - self.pos[n - 1]).normalize_or_zero();
        dir * self.tension_n.min(2.0 * self.params.rated_tension_n)
    }

    /// True when the route needs all the line that is out.
    pub fn is_taut(&self) -> bool {
        self.required_m() >= self.deployed_m - (0.002 * self.deployed_m).max(0.02)
    }

    /// The hard reach limit on a proposed vehicle velocity (world frame):
    /// at the limit the outward component along the last route segment is
    /// cancelled, lateral and inward motion stay free, and any overshoot is
    /// taken back. The force that takes (the vehicle's effective mass in
    /// that direction, `mass_along_kg(direction)`, × cancelled speed / dt)
    /// is the limit's constraint multiplier: it adds to the cable tension
    /// in [`Tether::tension_n`], so the strain reads the pilot's pull.
    pub fn constrain_velocity(
        &mut self,
        vehicle: DVec3,
        velocity: DVec3,
        mass_along_kg: &dyn Fn(DVec3) -> f64,
        dt_s: f64,
    ) -> DVec3 {
        if !self.is_taut() {
            self.filter_reach_force(0.0, dt_s);
            return velocity;
        }
        let points = &self.route.points;
        let from = points[points.len() - 2];
        let out = (vehicle - from).normalize_or_zero();
        let mut v = velocity;
        let outward = v.dot(out);
        if outward > 0.0 {
            v -= out * outward;
        }
        let excess = self.required_m() - self.deployed_m;
        if excess > 0.0 {
            v -= out * (excess / dt_s).min(1.0);
        }
        let force = mass_along_kg(out) * (velocity - v).dot(out).max(0.0) / dt_s;
        self.filter_reach_force(force, dt_s);
        v
    }

    /// The hard limit stops the vehicle within one step, so its force is an
    /// impulse; the strain reads it through a 0.2 s low-pass, the time a
    /// real tether's stretch spreads a snatch over.
    fn filter_reach_force(&mut self, force_n: f64, dt_s: f64) {
        const TIME_CONSTANT_S: f64 = 0.2;
        let alpha = 1.0 - (-dt_s / TIME_CONSTANT_S).exp();
        self.reach_force_n += alpha * (force_n - self.reach_force_n);
    }

    /// Follows a change of the paid-out length at the reel end: the first
    /// link takes it up, a node is born when it passes a full link and
    /// taken in when it falls under 2% of one.
    fn resize(&mut self) {
        let link = self
            .params
            .segment_length_m
            .max(self.deployed_m / self.params.max_segments as f64);
        self.link_m = link;
        let mut first = self.deployed_m - (self.pos.len() - 2) as f64 * link;
        while first > 1.02 * link {
            first -= link;
            let d = self.pos[1] - self.pos[0];
            let at = self.pos[0] + d * (first / d.length().max(1e-6)).min(1.0);
            self.pos.insert(1, at);
            self.prev.insert(1, at);
            self.vel.insert(1, self.vel[1]);
            self.water.insert(1, self.water[1]);
            self.wet.insert(1, self.wet[1]);
        }
        while first < 0.02 * link && self.pos.len() > 3 {
            first += link;
            for list in [
                &mut self.pos,
                &mut self.prev,
                &mut self.vel,
                &mut self.water,
            ] {
                list.remove(1);
            }
            self.wet.remove(1);
        }
        self.first_link_m = first.max(1e-3);
    }

    /// Advances the cable by one fixed step: reel, then `substeps` XPBD
    /// substeps with the vehicle end moving to `vehicle`, then the reach
    /// measurement.
    pub fn step(
        &mut self,
        dt_s: f64,
        vehicle: DVec3,
        reel: Reel,
        obstacles: &Obstacles,
        water: &dyn Water,
    ) {
        self.run_reel(dt_s, reel);
        let last = self.pos.len() - 1;
        for i in 0..=last {
            self.water[i] = water.velocity_mps(self.pos[i]);
            self.wet[i] = water.is_submerged(self.pos[i]);
        }
        let n_sub = self.params.substeps;
        let h = dt_s / n_sub as f64;
        let end_from = self.pos[last];
        // The vehicle end moves at the vehicle's speed: its neighbour's
        // damping relaxes towards that, not towards a stale zero.
        self.vel[last] = (vehicle - end_from) / dt_s;
        self.vel[0] = DVec3::ZERO;
        let coefficients = Coefficients::of(&self.params, self.link_m, self.first_link_m, h);
        self.find_contacts(obstacles, dt_s, coefficients.radius_m);
        let mut tension_sum = 0.0;
        let segment_every = (n_sub / SEGMENT_CONTACT_PASSES).max(SEGMENT_CONTACT_MIN_EVERY);
        if self.params.solver == CableSolver::Direct && last >= 2 {
            let c = self.params.internal_damping * h / (8.0 * REFERENCE_SUBSTEP_S);
            self.implicit_damping.factor(last - 1, c);
        }
        for s in 0..n_sub {
            self.predict(&coefficients, h);
            self.prev[last] = self.pos[last];
            self.pos[last] = end_from.lerp(vehicle, (s + 1) as f64 / n_sub as f64);
            tension_sum += self.solve_links(&coefficients) / (h * h);
            self.enforce_contacts();
            if (s + 1) % segment_every == 0 || s + 1 == n_sub {
                self.collide_segments(obstacles, coefficients.radius_m);
            }
            let inv_h = 1.0 / h;
            for i in 1..last {
                self.vel[i] = (self.pos[i] - self.prev[i]) * inv_h;
            }
            match self.params.solver {
                // As the logs recorded with it ran: explicit, per substep.
                CableSolver::GaussSeidel => self.damp_internal(),
                CableSolver::Direct if last >= 2 && self.params.internal_damping > 0.0 => {
                    self.implicit_damping.apply(&mut self.vel);
                }
                CableSolver::Direct => {}
            }
        }
        self.tension_n = tension_sum / n_sub as f64;
        self.measure_reach(obstacles);
    }

    /// Forces, then the prediction: weight and buoyancy, and Morison drag
    /// on the velocity through the water, split along and across the
    /// local tangent; implicit in the velocity, so stable for any substep.
    fn predict(&mut self, k: &Coefficients, h: f64) {
        let last = self.pos.len() - 1;
        // Per unit speed: the implicit drag's factor is 1 / (1 + a |v|).
        let (a_normal, a_tangential) = (
            h * k.normal_drag * k.inv_mass,
            h * k.tangential_drag * k.inv_mass,
        );
        for i in 1..last {
            let weight = if self.wet[i] {
                k.wet_weight_n
            } else {
                k.dry_weight_n
            };
            let mut v = self.vel[i] - DVec3::Y * (weight * k.inv_mass * h);
            if self.wet[i] {
                // The component along the chord to the neighbours, by the
                // chord itself (no normalising: one division, no root).
                let chord = self.pos[i + 1] - self.pos[i - 1];
                let chord_sq = chord.length_squared();
                let rel = v - self.water[i];
                let vt = if chord_sq > 0.0 {
                    chord * (rel.dot(chord) / chord_sq)
                } else {
                    DVec3::ZERO
                };
                let vn = rel - vt;
                let vn = vn * (1.0 / (1.0 + a_normal * vn.length()));
                let vt = vt * (1.0 / (1.0 + a_tangential * vt.length()));
                v = self.water[i] + vn + vt;
            }
            self.vel[i] = v;
            self.prev[i] = self.pos[i];
            self.pos[i] += v * h;
        }
    }

    /// Inextensible distance constraints between neighbours (a chain of
    /// links that bends freely at the nodes) by the chosen
    /// [`CableSolver`]; λ restarts each substep (small steps). Returns the
    /// last link's stretching multiplier, −λ ≥ 0.
    fn solve_links(&mut self, k: &Coefficients) -> f64 {
        let last_lambda = match self.params.solver {
            CableSolver::GaussSeidel => self.sweep_links(k),
            CableSolver::Direct => self.direct.solve(&mut self.pos, &k.links),
        };
        // λ < 0 stretches; a compressed last link carries no tension.
        (-last_lambda).max(0.0)
    }

    /// One Gauss–Seidel sweep over the links in alternating directions
    /// (Macklin et al. 2016). Returns the last link's multiplier.
    fn sweep_links(&mut self, k: &Coefficients) -> f64 {
        let last = self.pos.len() - 1;
        let mut last_lambda = 0.0;
        for step in 0..last {
            let j = if self.sweep_forward {
                step
            } else {
                last - 1 - step
            };
            let wa = if j == 0 { 0.0 } else { k.inv_mass };
            let wb = if j + 1 == last { 0.0 } else { k.inv_mass };
            let d = self.pos[j + 1] - self.pos[j];
            let len = d.length();
            if len < 1e-12 {
                continue;
            }
            let (rest, alpha) = if j == 0 {
                (self.first_link_m, k.alpha_tilde_first)
            } else {
                (self.link_m, k.alpha_tilde)
            };
            let dl = -(len - rest) / (wa + wb + alpha);
            let n = d / len;
            self.pos[j] -= n * (wa * dl);
            self.pos[j + 1] += n * (wb * dl);
            if j + 1 == last {
                last_lambda = dl;
            }
        }
        self.sweep_forward = !self.sweep_forward;
        last_lambda
    }

    /// Internal damping of the cable's node-scale modes, which a
    /// discretised cable has and a real jacketed cable does not: each
    /// node's velocity is nudged by the fourth difference of the
    /// velocities along the strand (a biharmonic filter). A zig-zag from
    /// node to node loses `2 · internal_damping` of its speed a substep,
    /// while a mode spanning n links loses only ~(π/n)⁴ of that, so the
    /// cable's smooth motion (its sag, its bow in a current, its drag) is
    /// left alone. (A second difference, tried first, damped a 24-link
    /// cable's sag at 3 /s and held a 1% heavy cable 7% short of its
    /// catenary after 300 s.) This explicit form is Gauss–Seidel's; the
    /// direct solver takes the same rate per second, implicitly
    /// ([`crate::internal_damping`]).
    fn damp_internal(&mut self) {
        let damping = self.params.internal_damping;
        let last = self.pos.len() - 1;
        if damping <= 0.0 || last < 2 {
            return;
        }
        let second = &mut self.scratch;
        second.clear();
        second.push(DVec3::ZERO);
        for i in 1..last {
            second.push(self.vel[i - 1] - 2.0 * self.vel[i] + self.vel[i + 1]);
        }
        second.push(DVec3::ZERO);
        for i in 1..last {
            let fourth = second[i - 1] - 2.0 * second[i] + second[i + 1];
            self.vel[i] -= fourth * (damping / 8.0);
        }
    }

    fn run_reel(&mut self, dt_s: f64, reel: Reel) {
        let p = &self.params;
        let mut rate = match reel {
            Reel::Hold => 0.0,
            Reel::PayOut => p.reel_rate_mps,
            Reel::ReelIn => -p.reel_rate_mps,
        };
        // A near-straight cable that has run out pays itself out.
        if reel == Reel::Hold && self.state == TetherState::ReachLimit {
            rate = p.reel_rate_mps;
        }
        // Nothing pays through a snag.
        if self.state == TetherState::Snagged && rate > 0.0 {
            rate = 0.0;
        }
        let deployed = (self.deployed_m + rate * dt_s).clamp(p.min_length_m, p.capacity_m);
        if deployed != self.deployed_m {
            self.deployed_m = deployed;
            self.resize();
        }
    }

    /// The obstacles whose bounds meet the cable's box grown by `margin_m`
    /// and its radius.
    fn find_candidates(&mut self, obstacles: &Obstacles, margin_m: f64) {
        if obstacles.is_empty() {
            self.candidates.clear();
            return;
        }
        let swept = bounds(&self.pos, margin_m + 0.5 * self.params.diameter_m);
        let mut candidates = std::mem::take(&mut self.candidates);
        obstacles.near(&swept, &mut candidates);
        self.candidates = candidates;
    }

    /// The surfaces each node may meet this step, as planes it must stay
    /// a radius outside of (see [`Obstacles::surfaces_near`]): found once a
    /// step within twice the node's last step of travel plus 2 cm, then
    /// enforced in every substep at the cost of a dot product. Querying
    /// the structure in every substep instead cost 3× the whole solver for
    /// a cable lying on a seabed mesh.
    fn find_contacts(&mut self, obstacles: &Obstacles, dt_s: f64, radius_m: f64) {
        self.contacts.clear();
        let max_speed = self.vel.iter().map(|v| v.length()).fold(0.0, f64::max);
        self.find_candidates(obstacles, 2.0 * max_speed * dt_s + CONTACT_MARGIN_M);
        if self.candidates.is_empty() {
            return;
        }
        let last = self.pos.len() - 1;
        for i in 1..last {
            let reach = radius_m + 2.0 * self.vel[i].length() * dt_s + CONTACT_MARGIN_M;
            let contacts = &mut self.contacts;
            obstacles.surfaces_near(
                self.pos[i].as_vec3(),
                reach as f32,
                &self.candidates,
                |point, normal| {
                    let normal = normal.as_dvec3();
                    contacts.push(NodeContact {
                        node: i,
                        normal,
                        offset_m: normal.dot(point.as_dvec3()) + radius_m,
                    });
                },
            );
        }
    }

    /// Keeps each node on the outer side of its contact planes.
    fn enforce_contacts(&mut self) {
        for c in &self.contacts {
            let p = &mut self.pos[c.node];
            let inside = c.offset_m - c.normal.dot(*p);
            if inside > 0.0 {
                *p += c.normal * inside;
            }
        }
    }

    /// Segments against structure, [`SEGMENT_CONTACT_PASSES`] times a
    /// step at most and after the last substep.
    fn collide_segments(&mut self, obstacles: &Obstacles, radius_m: f64) {
        if self.candidates.is_empty() {
            return;
        }
        let candidates = std::mem::take(&mut self.candidates);
        let last = self.pos.len() - 1;
        let r = radius_m as f32;
        // Segments, so the cable between two nodes never cuts through a
        // pile or an edge; the correction is shared by the two ends in
        // proportion to where the contact lies.
        for j in 0..last {
            let Some(c) = obstacles.segment_contact(
                self.pos[j].as_vec3(),
                self.pos[j + 1].as_vec3(),
                r,
                &candidates,
            ) else {
                continue;
            };
            let t = f64::from(c.t);
            let wa = if j == 0 { 0.0 } else { 1.0 - t };
            let wb = if j + 1 == last { 0.0 } else { t };
            // With one end fixed the free end must move depth / t to take
            // back a contact at t, which grows without bound as the
            // contact nears the fixed end (an anchor set on a quay's edge
            // touches it at t ≈ 0): such contacts are left to the node
            // pass, never resolved by a lever that long.
            let denom = wa * (1.0 - t) + wb * t;
            if denom < MIN_CONTACT_LEVER {
                continue;
            }
            let push = c.push.as_dvec3() * (f64::from(c.depth) / denom);
            self.pos[j] += push * wa;
            self.pos[j + 1] += push * wb;
        }
        self.candidates = candidates;
    }

    /// Measures the taut route (see [`crate::taut_route`]): one probe in
    /// open water; near structure a full measurement every
    /// [`ROUTE_EVERY_STEPS`] steps, and in between the route's ends follow
    /// the anchor and the vehicle while the triangles they sweep are clear.
    fn measure_reach(&mut self, obstacles: &Obstacles) {
        let last = self.pos.len() - 1;
        let (anchor, vehicle) = (self.pos[0], self.pos[last]);
        let polyline = polyline_length_m(&self.pos);
        if self.candidates.is_empty() {
            self.route = TautRoute::straight(anchor, vehicle);
            self.route.finish(polyline);
            self.probes = 1;
        } else if self.steps_since_route + 1 < ROUTE_EVERY_STEPS
            && self.route.follow_ends(
                anchor,
                vehicle,
                obstacles,
                &self.candidates,
                self.route_margin_m(),
            )
        {
            self.steps_since_route += 1;
            self.route.finish(polyline);
            self.probes = self.route.probes;
        } else {
            self.steps_since_route = 0;
            self.route = TautRoute::measure(
                &self.pos,
                obstacles,
                &self.candidates,
                self.route_margin_m(),
            );
            self.probes = self.route.probes.max(1);
        }
        self.classify();
    }

    /// How far the taut route keeps off structure, m: half the cable's
    /// radius. The nodes keep a full radius off, so a route through them
    /// is clear, and a tightened route runs within a radius of where the
    /// cable's centreline would lie against what it wraps.
    fn route_margin_m(&self) -> f64 {
        0.25 * self.params.diameter_m
    }

    /// The state the route implies.
    fn classify(&mut self) {
        let required = self.required_m();
        let detour = required / self.straight_m().max(1e-3) - 1.0;
        let wrap = self.route.wrap_rad;
        let wrapped = self.route.points.len() > 2;
        let f = self.params.snag_detour_fraction;
        let w = self.params.snag_wrap_deg.to_radians();
        // Once snagged, the snag holds until the wrap or the detour has
        // come down to half its threshold, so it does not flicker.
        let held = self.state == TetherState::Snagged;
        let (f, w) = if held { (0.5 * f, 0.5 * w) } else { (f, w) };
        let snagged = wrapped && (detour > f || wrap > w);
        // A reach limit holds until the reel has paid half a metre (or 2%)
        // of slack past the pull, as a reel hand would, so auto-pay runs at
        // the reel's rate instead of stuttering step by step.
        let keep_paying = self.state == TetherState::ReachLimit
            && required >= self.deployed_m - (0.02 * self.deployed_m).max(0.5);
        self.state = if snagged {
            TetherState::Snagged
        } else if self.is_taut() || keep_paying {
            TetherState::ReachLimit
        } else {
            TetherState::Slack
        };
    }
}

/// The per-step constants of the solver for one link length and substep.
struct Coefficients {
    radius_m: f64,
    inv_mass: f64,
    wet_weight_n: f64,
    dry_weight_n: f64,
    normal_drag: f64,
    tangential_drag: f64,
    alpha_tilde: f64,
    alpha_tilde_first: f64,
    links: LinkConstants,
}

impl Coefficients {
    fn of(p: &TetherParameters, link_m: f64, first_link_m: f64, h: f64) -> Self {
        let area = p.area_m2();
        // A node carries its link's mass and the water it displaces moving
        // broadside (added mass of a cylinder, ρA per metre).
        let node_mass = (p.linear_density_kgpm + RHO_KGPM3 * area) * link_m;
        // XPBD compliance α = rest / EA per link, α̃ = α / h².
        let alpha_tilde = link_m / p.axial_stiffness_n / (h * h);
        let alpha_tilde_first = first_link_m / p.axial_stiffness_n / (h * h);
        Self {
            radius_m: 0.5 * p.diameter_m,
            inv_mass: 1.0 / node_mass,
            wet_weight_n: p.wet_weight_npm() * link_m,
            dry_weight_n: p.linear_density_kgpm * G_MPS2 * link_m,
            normal_drag: 0.5 * RHO_KGPM3 * p.normal_drag_coefficient * p.diameter_m * link_m,
            tangential_drag: 0.5
                * RHO_KGPM3
                * p.tangential_drag_coefficient
                * std::f64::consts::PI
                * p.diameter_m
                * link_m,
            alpha_tilde,
            alpha_tilde_first,
            links: LinkConstants {
                inv_mass: 1.0 / node_mass,
                link_m,
                first_link_m,
                alpha_tilde,
                alpha_tilde_first,
            },
        }
    }
}

/// Links, link length and first-link length for a paid-out length: links
/// of the parameter's length (longer only past `max_segments`), the
/// remainder in the first.
fn layout(params: &TetherParameters, length_m: f64) -> (usize, f64, f64) {
    let link = params
        .segment_length_m
        .max(length_m / params.max_segments as f64);
    let mut n = ((length_m / link).ceil() as usize).max(2);
    let mut first = length_m - (n - 1) as f64 * link;
    if first < 0.02 * link && n > 2 {
        n -= 1;
        first += link;
    }
    (n, link, first.max(1e-3))
}
