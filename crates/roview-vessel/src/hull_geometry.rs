//! A parametric lines plan: waterplane and section shapes from principal
//! dimensions, fitted to the block coefficient, lofted into a closed mesh.

use glam::Vec3;

use crate::mesh::Mesh;
use crate::vessel_description::{Bow, HullForm, Stern};

/// Stations along the hull (cosine-clustered toward bow and stern).
const STATIONS: usize = 72;
/// Heights per side of a section, keel to deck edge.
const SECTION_POINTS: usize = 22;
/// The narrowest half-breadth at the stem, as a fraction of the beam (a
/// stem bar, and no degenerate triangles).
const STEM_FRACTION: f32 = 0.01;

/// The fitted hull: half-breadth as a function of station and height.
#[derive(Clone, Debug)]
pub struct HullGeometry {
    /// The form it was built from.
    pub form: HullForm,
    /// Fullness exponent of the waterplane ends, fitted to the block
    /// coefficient by bisection.
    pub fullness: f32,
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl HullGeometry {
    /// Fits the form: the fullness exponent whose displaced volume at the
    /// design draft is `L B T C_b`.
    pub fn fit(form: &HullForm) -> Self {
        let target = form.length_m * form.beam_m * form.draft_m * form.block_coefficient;
        let (mut lo, mut hi) = (0.25f32, 40.0f32);
        for _ in 0..40 {
            let mid = (lo * hi).sqrt();
            let v = Self {
                form: form.clone(),
                fullness: mid,
            }
            .displaced_volume_m3();
            if v < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Self {
            form: form.clone(),
            fullness: (lo * hi).sqrt(),
        }
    }

    fn xi(&self, x: f32) -> f32 {
        2.0 * x / self.form.length_m
    }

    /// Waterplane half-breadth fraction a(ξ) of the half beam.
    fn waterplane(&self, xi: f32) -> f32 {
        // The fullness exponent shapes the ends; below 2 the parallel
        // midbody shortens too, so fine hulls (C_b ≈ 0.45) are reachable.
        let e = self.fullness;
        let midbody = (0.5 * e).min(1.0);
        let (aft_end, fore_start) = (-0.35 * midbody, 0.15 * midbody);
        let a = if xi > fore_start {
            let u = ((xi - fore_start) / (1.0 - fore_start)).clamp(0.0, 1.0);
            1.0 - u.powf(e)
        } else if xi < aft_end {
            let u = ((aft_end - xi) / (1.0 + aft_end)).clamp(0.0, 1.0);
            let end = match self.form.stern {
                Stern::Transom => 0.7,
                Stern::Cruiser => 0.0,
            };
            1.0 - (1.0 - end) * u.powf(e)
        } else {
            1.0
        };
        a.max(STEM_FRACTION)
    }

    /// Height of the keel (bottom) at station x, vessel frame, m: full
    /// draft amidships, rising aft into the propeller aperture under the
    /// counter, and at the forefoot of a raked bow.
    pub fn keel_y(&self, x: f32) -> f32 {
        let t = self.form.draft_m;
        let xi = self.xi(x);
        let aft = smoothstep(-0.72, -1.0, xi) * 0.72 * t;
        let fore = match self.form.bow {
            Bow::Raked => smoothstep(0.8, 1.0, xi) * 0.75 * t,
            Bow::Bulbous => smoothstep(0.97, 1.0, xi) * 0.3 * t,
        };
        -t + aft + fore
    }

    /// Height of the deck edge, m.
    pub fn deck_y(&self) -> f32 {
        self.form.depth_m - self.form.draft_m
    }

    /// Half-breadth of the hull at station x and height y, m (0 below the
    /// keel or above the deck).
    pub fn half_breadth(&self, x: f32, y: f32) -> f32 {
        let f = &self.form;
        let xi = self.xi(x);
        let keel = self.keel_y(x);
        if y < keel - 1e-6 || y > self.deck_y() + 1e-6 {
            return 0.0;
        }
        let a = self.waterplane(xi);
        let w = 0.5 * f.beam_m * a;
        let h = y - keel;
        let local_draft = (-keel).max(0.1);
        // Turn of the bilge: a flat bottom meeting the side in a radius.
        let r = f
            .bilge_radius_m
            .min(w * 0.95)
            .min(local_draft * 0.95)
            .max(1e-3);
        let mut hb = if h >= r {
            w
        } else {
            w - r + (r * r - (r - h) * (r - h)).max(0.0).sqrt()
        };
        // Fine ends: sections turn to a V below the waterline as the
        // waterplane narrows.
        let v = 1.6 * (1.0 - a).powi(2);
        if y < 0.0 && v > 0.0 {
            hb *= (h / local_draft).clamp(0.0, 1.0).powf(v);
        }
        // Flare above the waterline toward the bow.
        if y > 0.0 && xi > 0.0 {
            let freeboard = self.deck_y().max(0.1);
            hb += 0.12 * f.beam_m * 0.5 * (1.0 - a) * xi * (y / freeboard);
            hb = hb.min(0.5 * f.beam_m);
        }
        // A bulb at the forefoot.
        if f.bow == Bow::Bulbous && xi > 0.75 {
            let yc = -0.6 * f.draft_m;
            let rb = 0.3 * f.draft_m;
            let d = ((y - yc) / rb).clamp(-1.0, 1.0);
            let bulb = 0.1 * f.beam_m * (1.0 - d * d).max(0.0).sqrt() * smoothstep(0.75, 0.9, xi);
            hb = hb.max(bulb);
        }
        hb.max(STEM_FRACTION * 0.5 * f.beam_m)
    }

    /// Station positions x, aft to fore.
    pub fn stations_x(&self) -> Vec<f32> {
        self.stations()
    }

    /// Station positions x, cosine-clustered toward the ends.
    fn stations(&self) -> Vec<f32> {
        (0..=STATIONS)
            .map(|i| {
                let s = i as f32 / STATIONS as f32;
                -0.5 * self.form.length_m * (std::f32::consts::PI * s).cos()
            })
            .collect()
    }

    /// The heights of a section's points, keel to deck, clustered at the
    /// bilge.
    fn section_heights(&self, x: f32) -> Vec<f32> {
        let keel = self.keel_y(x);
        let deck = self.deck_y();
        (0..=SECTION_POINTS)
            .map(|j| keel + (deck - keel) * (j as f32 / SECTION_POINTS as f32).powf(1.6))
            .collect()
    }

    /// Displaced volume below the design waterline (y = 0), m³, from the
    /// lofted sections (trapezoids in height and along the length).
    pub fn displaced_volume_m3(&self) -> f32 {
        let xs = self.stations();
        let area = |x: f32| {
            let keel = self.keel_y(x);
            if keel >= 0.0 {
                return 0.0;
            }
            let n = 48;
            let mut a = 0.0;
            for j in 0..n {
                let y0 = keel + (0.0 - keel) * j as f32 / n as f32;
                let y1 = keel + (0.0 - keel) * (j + 1) as f32 / n as f32;
                a += (self.half_breadth(x, y0) + self.half_breadth(x, y1)) * (y1 - y0);
            }
            a
        };
        xs.windows(2)
            .map(|w| 0.5 * (area(w[0]) + area(w[1])) * (w[1] - w[0]))
            .sum()
    }

    /// The hull as one closed mesh: each station a ring from the keel up
    /// the starboard side, across the deck and down the port side, rings
    /// joined by quads, the transom and the stem closed by fans. The niche
    /// weight marks weld seams (every tenth of the length and at the turn
    /// of the bilge), the keel, the stem and the transom edge.
    pub fn mesh(&self) -> Mesh {
        let xs = self.stations();
        let seam_spacing = self.form.length_m / 10.0;
        let mut m = Mesh::default();
        let ring_len = 1 + 2 * (SECTION_POINTS + 1);
        for (i, &x) in xs.iter().enumerate() {
            let ys = self.section_heights(x);
            let d_seam = ((x / seam_spacing).fract().abs())
                .min(1.0 - (x / seam_spacing).fract().abs())
                * seam_spacing;
            let seam = (-(d_seam / 0.15).powi(2)).exp();
            let end = if i == 0 || i == xs.len() - 1 {
                0.8
            } else {
                0.0
            };
            let keel = self.keel_y(x);
            m.vertex(Vec3::new(x, keel, 0.0), 0.5f32.max(seam).max(end));
            let bilge_top = keel + self.form.bilge_radius_m;
            let mut side = Vec::with_capacity(SECTION_POINTS + 1);
            for &y in &ys {
                let hb = self.half_breadth(x, y);
                let bilge =
                    (-((y - bilge_top) / (0.6 * self.form.bilge_radius_m)).powi(2)).exp() * 0.6;
                side.push((hb, y, seam.max(bilge).max(end)));
            }
            for &(hb, y, n) in &side {
                m.vertex(Vec3::new(x, y, hb), n);
            }
            for &(hb, y, n) in side.iter().rev() {
                m.vertex(Vec3::new(x, y, -hb), n);
            }
        }
        let rl = ring_len as u32;
        for i in 0..(xs.len() - 1) as u32 {
            let (a, b) = (i * rl, (i + 1) * rl);
            for k in 0..rl {
                let k1 = (k + 1) % rl;
                m.triangles.push([a + k, b + k, b + k1]);
                m.triangles.push([a + k, b + k1, a + k1]);
            }
        }
        for (ring, flip) in [(0u32, false), ((xs.len() - 1) as u32, true)] {
            let base = ring * rl;
            let centre = (0..rl)
                .map(|k| m.positions[(base + k) as usize])
                .sum::<Vec3>()
                / rl as f32;
            let c = m.vertex(centre, 0.8);
            for k in 0..rl {
                let k1 = (k + 1) % rl;
                m.triangles.push(if flip {
                    [c, base + k1, base + k]
                } else {
                    [c, base + k, base + k1]
                });
            }
        }
        if m.volume() < 0.0 {
            for t in &mut m.triangles {
                t.swap(1, 2);
            }
        }
        m
    }

    /// A point on the hull surface at station x and height y on one side
    /// (`side` = +1 starboard, −1 port), with its outward normal.
    pub fn side_point(&self, x: f32, y: f32, side: f32) -> (Vec3, Vec3) {
        let e = 1e-2;
        let hb = self.half_breadth(x, y);
        let dx = (self.half_breadth(x + e, y) - self.half_breadth(x - e, y)) / (2.0 * e);
        let dy = (self.half_breadth(x, y + e) - self.half_breadth(x, (y - e).max(self.keel_y(x))))
            / (2.0 * e);
        let normal = Vec3::new(-dx, -dy, 1.0).normalize() * Vec3::new(1.0, 1.0, side);
        (Vec3::new(x, y, side * hb), normal)
    }

    /// A point on the flat of the bottom at station x, offset z from the
    /// centreline, with its (downward) normal.
    pub fn bottom_point(&self, x: f32, z: f32) -> (Vec3, Vec3) {
        (Vec3::new(x, self.keel_y(x), z), Vec3::NEG_Y)
    }
}
