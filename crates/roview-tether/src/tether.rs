//! The umbilical: a strand of point masses from a topside anchor to the
//! vehicle, solved with XPBD in substeps, swept against the obstacles.

use glam::Vec3;
use parry3d::bounding_volume::Aabb;
use serde::{Deserialize, Serialize};

use crate::obstacles::Obstacles;
use crate::tether_parameters::TetherParameters;

/// Sea-water density, kg/m³ (paper section 2.2).
const RHO_KGPM3: f32 = 1025.0;
/// Standard gravity, m/s².
const G_MPS2: f32 = 9.81;
/// A cable near structure re-measures its full taut route every 12 fixed
/// steps (20 Hz at 240 Hz): the corners move slowly, and a full
/// measurement of a wrapped cable costs a few hundred probes. In between,
/// the route's ends follow the anchor and the vehicle.
const ROUTE_EVERY_STEPS: usize = 12;

/// What the cable needs to know about the water it hangs in.
pub trait Water {
    /// Velocity of the water at a world point (current, waves), m/s.
    fn velocity_mps(&self, p: Vec3) -> Vec3;
    /// True below the surface: buoyancy and drag act only there.
    fn is_submerged(&self, p: Vec3) -> bool;
}

/// Still water below sea level y = 0.
#[derive(Clone, Copy, Debug, Default)]
pub struct StillWater;

impl Water for StillWater {
    fn velocity_mps(&self, _p: Vec3) -> Vec3 {
        Vec3::ZERO
    }
    fn is_submerged(&self, p: Vec3) -> bool {
        p.y < 0.0
    }
}

/// A uniform current below sea level y = 0.
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformCurrent(pub Vec3);

impl Water for UniformCurrent {
    fn velocity_mps(&self, p: Vec3) -> Vec3 {
        if p.y < 0.0 { self.0 } else { Vec3::ZERO }
    }
    fn is_submerged(&self, p: Vec3) -> bool {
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
    /// The route detours well past the straight line, round structure: the
    /// reel cannot pay through it; the pilot must back out.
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
    pos: Vec<Vec3>,
    prev: Vec<Vec3>,
    vel: Vec<Vec3>,
    water: Vec<Vec3>,
    wet: Vec<bool>,
    candidates: Vec<usize>,
    deployed_m: f32,
    /// Rest length of every link but the first, m.
    link_m: f32,
    /// Rest length of the first link, at the reel, in (0, link_m·1.02]:
    /// paying out lengthens it until a node is born, reeling in shortens
    /// it until one is taken up, so the cable never jerks.
    first_link_m: f32,
    tension_n: f32,
    reach_force_n: f32,
    route: Vec<Vec3>,
    required_m: f32,
    straight_m: f32,
    probes: usize,
    state: TetherState,
    sweep_forward: bool,
    steps_since_route: usize,
}

impl Tether {
    /// A cable of `params.deployed_m` laid straight from `anchor` to
    /// `vehicle` (the spare length lies slack along it and settles). If the
    /// vehicle is farther than the deployed length, more is paid out, up to
    /// the reel's capacity.
    pub fn new(params: TetherParameters, anchor: Vec3, vehicle: Vec3) -> Result<Self, String> {
        params.validate()?;
        let straight = anchor.distance(vehicle);
        if straight > params.capacity_m {
            return Err(format!(
                "the vehicle is {straight:.1} m from the anchor, beyond the reel's {} m",
                params.capacity_m
            ));
        }
        let deployed = params.deployed_m.max(straight);
        let (n, link, first) = layout(&params, deployed);
        // Flaked along the chord with every link at its rest length, so the
        // first substeps need not unfold the cable: the first link runs
        // along the chord, the others advance an equal share of the rest
        // and step sideways, the side steps summing to zero (alternating
        // ±, with three at 120° first when their count is odd).
        let chord = vehicle - anchor;
        let dir = chord.try_normalize().unwrap_or(Vec3::NEG_Y);
        let p1 = anchor + dir * first.min(chord.length());
        let along = (vehicle - p1) / (n - 1) as f32;
        let s1 = dir.cross(Vec3::Y).try_normalize().unwrap_or(Vec3::X);
        let s2 = dir.cross(s1).try_normalize().unwrap_or(Vec3::Z);
        let step = (link * link - along.length_squared()).max(0.0).sqrt();
        let zigzag = n - 1;
        let mut pos = Vec::with_capacity(n + 1);
        pos.push(anchor);
        let mut p = p1;
        pos.push(p);
        for k in 0..zigzag {
            let side = if zigzag % 2 == 1 && k < 3 {
                let angle = std::f32::consts::TAU * k as f32 / 3.0;
                s1 * angle.cos() + s2 * angle.sin()
            } else {
                let j = if zigzag % 2 == 1 { k - 3 } else { k };
                if j % 2 == 0 { s1 } else { -s1 }
            };
            p += along + side * step;
            pos.push(p);
        }
        pos[n] = vehicle;
        let mut tether = Self {
            prev: pos.clone(),
            vel: vec![Vec3::ZERO; pos.len()],
            water: vec![Vec3::ZERO; pos.len()],
            wet: vec![true; pos.len()],
            candidates: Vec::new(),
            pos,
            deployed_m: deployed,
            link_m: link,
            first_link_m: first,
            tension_n: 0.0,
            reach_force_n: 0.0,
            route: vec![anchor, vehicle],
            required_m: straight,
            straight_m: straight,
            probes: 1,
            state: TetherState::Slack,
            sweep_forward: true,
            steps_since_route: 0,
            params,
        };
        tether.measure_reach(&Obstacles::new());
        Ok(tether)
    }

    /// The parameters in use.
    pub fn parameters(&self) -> &TetherParameters {
        &self.params
    }

    /// Node positions, anchor first.
    pub fn nodes(&self) -> &[Vec3] {
        &self.pos
    }

    /// The topside anchor.
    pub fn anchor(&self) -> Vec3 {
        self.pos[0]
    }

    /// Length paid out, m.
    pub fn deployed_m(&self) -> f32 {
        self.deployed_m
    }

    /// Fraction of the reel's capacity paid out.
    pub fn reel_fraction(&self) -> f32 {
        self.deployed_m / self.params.capacity_m
    }

    /// Length needed to reach the vehicle along the taut route, m.
    pub fn required_m(&self) -> f32 {
        self.required_m
    }

    /// Straight anchor–vehicle distance, m.
    pub fn straight_m(&self) -> f32 {
        self.straight_m
    }

    /// The taut route: anchor, the corners it wraps, the vehicle.
    pub fn route(&self) -> &[Vec3] {
        &self.route
    }

    /// Line-of-sight probes the last full reach measurement spent (near
    /// structure one runs every 12 steps; between them the corners are kept).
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
    pub fn tension_n(&self) -> f32 {
        self.tension_n + self.reach_force_n
    }

    /// Tension normalised by the rated tension, 0..1.
    pub fn strain(&self) -> f32 {
        (self.tension_n() / self.params.rated_tension_n).clamp(0.0, 1.0)
    }

    /// Sum of the segment lengths, m.
    pub fn total_length_m(&self) -> f32 {
        self.pos.windows(2).map(|w| w[0].distance(w[1])).sum()
    }

    /// The cable's pull on the vehicle, world frame, N: the tension along
    /// the last segment, capped at twice the rated tension (beyond it the
    /// reach limit holds the vehicle kinematically).
    pub fn load_on_vehicle_n(&self) -> Vec3 {
        let n = self.pos.len();
        let dir = (self.pos[n - 2] - self.pos[n - 1]).normalize_or_zero();
        dir * self.tension_n.min(2.0 * self.params.rated_tension_n)
    }

    /// True when the route needs all the line that is out.
    pub fn is_taut(&self) -> bool {
        self.required_m >= self.deployed_m - (0.002 * self.deployed_m).max(0.02)
    }

    /// The hard reach limit on a proposed vehicle velocity (world frame):
    /// at the limit the outward component along the last route segment is
    /// cancelled, lateral and inward motion stay free, and any overshoot is
    /// taken back. The force that takes (mass × cancelled speed / dt) is
    /// the limit's constraint multiplier: it adds to the cable tension in
    /// [`Tether::tension_n`], so the strain reads the pilot's pull.
    pub fn constrain_velocity(
        &mut self,
        vehicle: Vec3,
        velocity: Vec3,
        vehicle_mass_kg: f32,
        dt_s: f32,
    ) -> Vec3 {
        if !self.is_taut() {
            self.filter_reach_force(0.0, dt_s);
            return velocity;
        }
        let from = self.route[self.route.len() - 2];
        let out = (vehicle - from).normalize_or_zero();
        let mut v = velocity;
        let outward = v.dot(out);
        if outward > 0.0 {
            v -= out * outward;
        }
        let excess = self.required_m - self.deployed_m;
        if excess > 0.0 {
            v -= out * (excess / dt_s).min(1.0);
        }
        let force = vehicle_mass_kg * (velocity - v).dot(out).max(0.0) / dt_s;
        self.filter_reach_force(force, dt_s);
        v
    }

    /// The hard limit stops the vehicle within one step, so its force is an
    /// impulse; the strain reads it through a 0.2 s low-pass, the time a
    /// real tether's stretch spreads a snatch over.
    fn filter_reach_force(&mut self, force_n: f32, dt_s: f32) {
        const TIME_CONSTANT_S: f32 = 0.2;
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
            .max(self.deployed_m / self.params.max_segments as f32);
        self.link_m = link;
        let mut first = self.deployed_m - (self.pos.len() - 2) as f32 * link;
        while first > 1.02 * link {
            first -= link;
            let d = self.pos[1] - self.pos[0];
            let at = self.pos[0] + d * (first / d.length().max(1e-6)).min(1.0);
            self.pos.insert(1, at);
            self.prev.insert(1, at);
            self.vel.insert(1, Vec3::ZERO);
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
        dt_s: f32,
        vehicle: Vec3,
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
        let p = &self.params;
        let n_sub = p.substeps;
        let h = dt_s / n_sub as f32;
        let radius = 0.5 * p.diameter_m;
        let area = p.area_m2();
        let link = self.link_m;
        let node_mass = (p.linear_density_kgpm + RHO_KGPM3 * area) * link;
        let inv_mass = 1.0 / node_mass;
        let wet_weight = (p.linear_density_kgpm - RHO_KGPM3 * area) * G_MPS2 * link;
        let dry_weight = p.linear_density_kgpm * G_MPS2 * link;
        let kn = 0.5 * RHO_KGPM3 * p.normal_drag_coefficient * p.diameter_m * link;
        let kt = 0.5
            * RHO_KGPM3
            * p.tangential_drag_coefficient
            * std::f32::consts::PI
            * p.diameter_m
            * link;
        // XPBD compliance α = rest / EA per link, α̃ = α / h².
        let alpha_tilde = link / p.axial_stiffness_n / (h * h);
        let alpha_tilde_first = self.first_link_m / p.axial_stiffness_n / (h * h);
        let damping = p.internal_damping;
        let end_from = self.pos[last];
        let mut tension_sum = 0.0;

        for s in 0..n_sub {
            // Forces, then the prediction.
            for i in 1..last {
                let weight = if self.wet[i] { wet_weight } else { dry_weight };
                let mut v = self.vel[i] - Vec3::Y * (weight * inv_mass * h);
                if self.wet[i] {
                    // Morison drag on the velocity through the water, split
                    // along and across the local tangent; implicit in the
                    // velocity, so stable for any substep.
                    let tangent = (self.pos[i + 1] - self.pos[i - 1]).normalize_or_zero();
                    let rel = v - self.water[i];
                    let vt = tangent * rel.dot(tangent);
                    let vn = rel - vt;
                    let vn = vn / (1.0 + h * kn * vn.length() * inv_mass);
                    let vt = vt / (1.0 + h * kt * vt.length() * inv_mass);
                    v = self.water[i] + vn + vt;
                }
                self.vel[i] = v;
                self.prev[i] = self.pos[i];
                self.pos[i] += v * h;
            }
            self.prev[last] = self.pos[last];
            self.pos[last] = end_from.lerp(vehicle, (s + 1) as f32 / n_sub as f32);

            // Inextensible distance constraints between neighbours (a chain
            // of links that bends freely at the nodes), one Gauss-Seidel
            // sweep per substep in alternating directions; λ restarts each
            // substep (small steps).
            let mut last_lambda = 0.0;
            let segments = last;
            for k in 0..segments {
                let j = if self.sweep_forward {
                    k
                } else {
                    segments - 1 - k
                };
                let (wa, wb) = (
                    if j == 0 { 0.0 } else { inv_mass },
                    if j + 1 == last { 0.0 } else { inv_mass },
                );
                let d = self.pos[j + 1] - self.pos[j];
                let len = d.length();
                let (rest, alpha) = if j == 0 {
                    (self.first_link_m, alpha_tilde_first)
                } else {
                    (link, alpha_tilde)
                };
                let c = len - rest;
                if len < 1e-9 {
                    continue;
                }
                let dl = -c / (wa + wb + alpha);
                let n = d / len;
                self.pos[j] -= n * (wa * dl);
                self.pos[j + 1] += n * (wb * dl);
                if j + 1 == last {
                    last_lambda = dl;
                }
            }
            self.sweep_forward = !self.sweep_forward;
            // λ < 0 stretches; a compressed last link carries no tension.
            tension_sum += (-last_lambda).max(0.0) / (h * h);

            self.collide(obstacles, radius, inv_mass);
            for i in 1..last {
                self.vel[i] = (self.pos[i] - self.prev[i]) / h;
            }
            // Internal damping: relax each node's velocity towards its
            // neighbours' mean. It damps the node-scale modes a discretised
            // cable has and a real jacketed cable does not, and leaves the
            // cable's smooth motion (and its drag) alone.
            if damping > 0.0 {
                let mut left = self.vel[0];
                for i in 1..last {
                    let here = self.vel[i];
                    let right = self.vel[i + 1];
                    self.vel[i] += (0.5 * (left + right) - here) * damping;
                    left = here;
                }
            }
        }
        self.tension_n = tension_sum / n_sub as f32;
        self.measure_reach(obstacles);
    }

    fn run_reel(&mut self, dt_s: f32, reel: Reel) {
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

    fn collide(&mut self, obstacles: &Obstacles, radius: f32, inv_mass: f32) {
        if obstacles.is_empty() {
            self.candidates.clear();
            return;
        }
        let (mut lo, mut hi) = (self.pos[0], self.pos[0]);
        for (p, q) in self.pos.iter().zip(&self.prev) {
            lo = lo.min(*p).min(*q);
            hi = hi.max(*p).max(*q);
        }
        let margin = Vec3::splat(radius + 0.01);
        let mut candidates = std::mem::take(&mut self.candidates);
        obstacles.near(&Aabb::new(lo - margin, hi + margin), &mut candidates);
        if !candidates.is_empty() {
            let last = self.pos.len() - 1;
            for i in 1..last {
                // Swept first, so a node never tunnels through a thin plate.
                if let Some((t, normal)) =
                    obstacles.sweep_point(self.prev[i], self.pos[i], &candidates)
                {
                    self.pos[i] = self.prev[i].lerp(self.pos[i], t) + normal * radius;
                }
                self.pos[i] = obstacles.push_out(self.pos[i], radius, &candidates).0;
            }
            // Segments, so the cable between two nodes never cuts through a
            // pile or an edge; the correction is shared by the two ends in
            // proportion to where the contact lies.
            for j in 0..last {
                let Some(c) =
                    obstacles.segment_contact(self.pos[j], self.pos[j + 1], radius, &candidates)
                else {
                    continue;
                };
                let wa = if j == 0 { 0.0 } else { inv_mass * (1.0 - c.t) };
                let wb = if j + 1 == last { 0.0 } else { inv_mass * c.t };
                let denom = wa * (1.0 - c.t) + wb * c.t;
                if denom <= 0.0 {
                    continue;
                }
                let delta = c.depth / denom;
                self.pos[j] += c.push * (delta * wa);
                self.pos[j + 1] += c.push * (delta * wb);
            }
        }
        self.candidates = candidates;
    }

    /// String-pulls the taut route from the anchor to the vehicle. A cable
    /// with no structure near it and a clear line of sight costs one probe.
    /// Near structure (a loop round a pile can leave the straight line
    /// clear behind the vehicle), it walks the cable's nodes keeping as
    /// corners those where the line of sight breaks, then pulls each corner
    /// towards its neighbours' chord as far as the lines of sight allow,
    /// splits the corners once and pulls again, so the route hugs what it
    /// wraps (a wrapped pile costs its circumference within a few percent).
    fn measure_reach(&mut self, obstacles: &Obstacles) {
        let last = self.pos.len() - 1;
        let (anchor, vehicle) = (self.pos[0], self.pos[last]);
        self.straight_m = anchor.distance(vehicle);
        let near = !self.candidates.is_empty();
        if near && self.route.len() > 2 && self.steps_since_route + 1 < ROUTE_EVERY_STEPS {
            // Between full measurements the corners stay; the ends follow.
            self.steps_since_route += 1;
            self.route[0] = anchor;
            let n = self.route.len();
            self.route[n - 1] = vehicle;
            self.classify();
            return;
        }
        self.steps_since_route = 0;
        self.route.clear();
        self.route.push(anchor);
        self.probes = 0;
        let open = !near && {
            self.probes += 1;
            obstacles.segment_clear(anchor, vehicle)
        };
        if !open {
            let mut corner = anchor;
            for k in 1..last {
                self.probes += 1;
                if !obstacles.segment_clear(corner, self.pos[k + 1]) {
                    corner = self.pos[k];
                    self.route.push(corner);
                }
            }
        }
        self.route.push(vehicle);
        if self.route.len() > 2 {
            self.tighten_route(obstacles);
            let mut split = Vec::with_capacity(2 * self.route.len());
            split.push(self.route[0]);
            for w in self.route.windows(3) {
                split.push(w[0].lerp(w[1], 0.75));
                split.push(w[1].lerp(w[2], 0.25));
            }
            split.push(vehicle);
            self.route = split;
            self.tighten_route(obstacles);
        }
        self.classify();
    }

    /// The routed length and the state it implies.
    fn classify(&mut self) {
        self.required_m = self.route.windows(2).map(|w| w[0].distance(w[1])).sum();
        let detour = self.required_m / self.straight_m.max(1e-3) - 1.0;
        let wrapped = self.route.len() > 2;
        let f = self.params.snag_detour_fraction;
        let snagged =
            wrapped && (detour > f || (self.state == TetherState::Snagged && detour > 0.5 * f));
        // A reach limit holds until the reel has paid half a metre (or 2%)
        // of slack past the pull, as a reel hand would, so auto-pay runs at
        // the reel's rate instead of stuttering step by step.
        let keep_paying = self.state == TetherState::ReachLimit
            && self.required_m >= self.deployed_m - (0.02 * self.deployed_m).max(0.5);
        self.state = if snagged {
            TetherState::Snagged
        } else if self.is_taut() || keep_paying {
            TetherState::ReachLimit
        } else {
            TetherState::Slack
        };
    }

    /// Pulls each interior corner of the route tight: it slides along its
    /// edge towards the next corner as far as the line of sight from the
    /// previous one allows, then back along the other edge, twice, by
    /// bisection. Each slide only shortens the route, and a corner ends on
    /// the silhouette of what it wraps. Corners that are not needed go.
    fn tighten_route(&mut self, obstacles: &Obstacles) {
        const BISECTIONS: usize = 6;
        const ROUNDS: usize = 2;
        let mut i = 1;
        while i + 1 < self.route.len() {
            let (a, b) = (self.route[i - 1], self.route[i + 1]);
            self.probes += 1;
            if obstacles.segment_clear(a, b) {
                self.route.remove(i);
                continue;
            }
            let mut c = self.route[i];
            for _ in 0..ROUNDS {
                // Towards b, keeping a in sight; then towards a, keeping b.
                for (from, to) in [(a, b), (b, a)] {
                    let toward = to - c;
                    let (mut lo, mut hi) = (0.0f32, 1.0f32);
                    for _ in 0..BISECTIONS {
                        let mid = 0.5 * (lo + hi);
                        self.probes += 1;
                        if obstacles.segment_clear(from, c + toward * mid) {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    c += toward * lo;
                }
            }
            self.route[i] = c;
            i += 1;
        }
    }
}

/// Links, link length and first-link length for a paid-out length: links
/// of the parameter's length (longer only past `max_segments`), the
/// remainder in the first.
fn layout(params: &TetherParameters, length_m: f32) -> (usize, f32, f32) {
    let link = params
        .segment_length_m
        .max(length_m / params.max_segments as f32);
    let mut n = ((length_m / link).ceil() as usize).max(2);
    let mut first = length_m - (n - 1) as f32 * link;
    if first < 0.02 * link && n > 2 {
        n -= 1;
        first += link;
    }
    (n, link, first.max(1e-3))
}
