//! General-Arrangement components as geometry of their own, placed on the
//! hull by hand or by each category's rule.

use glam::Vec3;

use crate::hull_geometry::HullGeometry;
use crate::mesh::{Mesh, box_mesh, cylinder_mesh};
use crate::vessel_description::{Category, ComponentSpec, Placement, Side};

/// One placed instance of a component: its inspection point and geometry.
#[derive(Clone, Debug)]
pub struct Instance {
    /// Name (numbered when a rule places several).
    pub name: String,
    /// The inspection point, vessel frame, m.
    pub position_m: Vec3,
    /// Outward direction a camera inspects it from.
    pub normal: Vec3,
    /// Its own geometry (empty for hull points, which are the plating).
    pub mesh: Mesh,
}

/// Propeller diameter for the hull, m: 60% of the draft.
pub fn propeller_diameter_m(hull: &HullGeometry) -> f32 {
    0.6 * hull.form.draft_m
}

fn frame(normal: Vec3) -> [Vec3; 3] {
    // Box axes: along the hull (x, kept tangent), across, out of the plate.
    let along = (Vec3::X - normal * normal.x).normalize_or_zero();
    let across = normal.cross(along);
    [along, across, normal]
}

/// A plate-like fitting flush on the surface: half extents along, across
/// and out; sunk half its thickness so no gap shows.
fn flush_box(p: Vec3, n: Vec3, half: Vec3, niche: f32) -> Mesh {
    box_mesh(p + n * (0.5 * half.z), frame(n), half, niche)
}

fn side_sign(side: Side, k: usize) -> f32 {
    match side {
        Side::Port => -1.0,
        Side::Starboard | Side::Center => 1.0,
        Side::Both => {
            if k.is_multiple_of(2) {
                -1.0
            } else {
                1.0
            }
        }
    }
}

/// Evenly spread stations in [a, b] for `count` instances (pairs share a
/// station when placed on both sides).
fn spread(a: f32, b: f32, count: usize, side: Side) -> Vec<f32> {
    let slots = if side == Side::Both {
        count.div_ceil(2)
    } else {
        count
    };
    (0..count)
        .map(|k| {
            let slot = if side == Side::Both { k / 2 } else { k };
            if slots <= 1 {
                0.5 * (a + b)
            } else {
                a + (b - a) * slot as f32 / (slots - 1) as f32
            }
        })
        .collect()
}

fn name_of(spec: &ComponentSpec, k: usize, count: usize) -> String {
    if count > 1 {
        format!("{} {}", spec.name, k + 1)
    } else {
        spec.name.clone()
    }
}

/// The geometry of a component of `category` at an inspection point.
fn geometry(category: Category, hull: &HullGeometry, p: Vec3, n: Vec3) -> Mesh {
    let t = hull.form.draft_m;
    match category {
        Category::Hull => Mesh::default(),
        Category::Propulsion => {
            // Hub, four blades at 25° pitch, and the shaft into the stern.
            let d = propeller_diameter_m(hull);
            let mut m = cylinder_mesh(p, p + Vec3::X * (0.3 * d), 0.09 * d, 16, 1.0);
            for k in 0..4 {
                let a = std::f32::consts::FRAC_PI_2 * k as f32;
                let radial = Vec3::new(0.0, a.cos(), a.sin());
                let chord = Vec3::X.lerp(radial.cross(Vec3::X), 0.45).normalize();
                let thick = radial.cross(chord).normalize();
                let centre = p + Vec3::X * (0.15 * d) + radial * (0.27 * d);
                m.append(&box_mesh(
                    centre,
                    [radial, chord, thick],
                    Vec3::new(0.2 * d, 0.11 * d, 0.012 * d),
                    1.0,
                ));
            }
            let stern = -0.5 * hull.form.length_m + 0.05 * hull.form.length_m;
            m.append(&cylinder_mesh(
                p + Vec3::X * (0.3 * d),
                Vec3::new(stern, p.y, p.z),
                0.035 * d,
                12,
                0.9,
            ));
            m
        }
        Category::Rudder => {
            // A spade rudder: a thin foil blade on a stock up into the counter.
            let d = propeller_diameter_m(hull);
            let top = hull.keel_y(-0.5 * hull.form.length_m).min(-0.1 * t);
            let bottom = p.y - (top - p.y).abs().max(0.3 * d);
            let chord = 0.55 * d;
            let centre = Vec3::new(p.x, 0.5 * (top + bottom), p.z);
            let mut m = box_mesh(
                centre,
                [Vec3::X, Vec3::Y, Vec3::Z],
                Vec3::new(0.5 * chord, 0.5 * (top - bottom), 0.06 * chord),
                1.0,
            );
            m.append(&cylinder_mesh(
                Vec3::new(p.x + 0.15 * chord, top - 0.05, p.z),
                Vec3::new(p.x + 0.15 * chord, top + 0.6, p.z),
                0.05 * d,
                10,
                0.9,
            ));
            m
        }
        Category::Anode => flush_box(p, n, Vec3::new(0.35, 0.1, 0.08), 1.0),
        Category::SeaChest => {
            // Frame and bars of the grating, flush on the plating.
            let [al, ac, _] = frame(n);
            let (w, h) = (0.6, 0.4);
            let mut m = Mesh::default();
            for s in [-1.0f32, 1.0] {
                m.append(&box_mesh(
                    p + ac * (s * h) + n * 0.02,
                    [al, ac, n],
                    Vec3::new(w, 0.04, 0.03),
                    1.0,
                ));
                m.append(&box_mesh(
                    p + al * (s * w) + n * 0.02,
                    [al, ac, n],
                    Vec3::new(0.04, h, 0.03),
                    1.0,
                ));
            }
            for k in 0..5 {
                let off = -w + 2.0 * w * (k as f32 + 1.0) / 6.0;
                m.append(&box_mesh(
                    p + al * off + n * 0.02,
                    [al, ac, n],
                    Vec3::new(0.02, h, 0.025),
                    1.0,
                ));
            }
            m
        }
        Category::Thruster => {
            // The tunnel mouth's grille: a ring of bars round the opening.
            let r = (0.3 * t).min(0.9);
            let [al, ac, _] = frame(n);
            let mut m = Mesh::default();
            for k in 0..12 {
                let a = std::f32::consts::TAU * k as f32 / 12.0;
                let c = p + (al * a.cos() + ac * a.sin()) * r + n * 0.03;
                let tangent = -al * a.sin() + ac * a.cos();
                let radial = n.cross(tangent);
                m.append(&box_mesh(
                    c,
                    [tangent, radial, n],
                    Vec3::new(0.28 * r, 0.04, 0.035),
                    1.0,
                ));
            }
            for k in -2..=2 {
                let off = k as f32 * 0.35 * r;
                m.append(&box_mesh(
                    p + al * off + n * 0.03,
                    [al, ac, n],
                    Vec3::new(0.025, 0.9 * r, 0.03),
                    1.0,
                ));
            }
            m
        }
        Category::Sensor => cylinder_mesh(p + n * -0.02, p + n * 0.07, 0.15, 16, 0.7),
        Category::Marking => {
            // Draft marks: a column of thin painted bars every 0.2 m.
            let [al, ac, _] = frame(n);
            let mut m = Mesh::default();
            for k in -3..=3 {
                let c = p + ac * (k as f32 * 0.2) + n * 0.002;
                m.append(&box_mesh(c, [al, ac, n], Vec3::new(0.12, 0.05, 0.003), 0.0));
            }
            m
        }
    }
}

/// Places a component spec on the hull, one instance per `count`.
pub fn place(spec: &ComponentSpec, hull: &HullGeometry) -> Vec<Instance> {
    let f = &hull.form;
    let (l, b, t) = (f.length_m, f.beam_m, f.draft_m);
    let keel = |x: f32| hull.keel_y(x);
    let mut out = Vec::new();
    match &spec.placement {
        Placement::At(p) => {
            let p = Vec3::from_array(*p);
            let normal = if p.x < -0.5 * l {
                Vec3::Z * if p.z < 0.0 { -1.0 } else { 1.0 }
            } else if p.y <= keel(p.x) + 0.05 {
                Vec3::NEG_Y
            } else {
                hull.side_point(p.x, p.y, if p.z < 0.0 { -1.0 } else { 1.0 })
                    .1
            };
            out.push(Instance {
                name: spec.name.clone(),
                position_m: p,
                normal,
                mesh: geometry(spec.category, hull, p, normal),
            });
        }
        Placement::Auto { count, side } => {
            let count = *count;
            for k in 0..count {
                let s = side_sign(*side, k);
                let (p, n) = match spec.category {
                    Category::Hull => {
                        let x = spread(-0.3 * l, 0.3 * l, count, *side)[k];
                        hull.side_point(x, -0.45 * t, s)
                    }
                    Category::Propulsion | Category::Rudder => {
                        let d = propeller_diameter_m(hull);
                        let z = match (count, side) {
                            (1, _) | (_, Side::Center) => 0.0,
                            _ => s * 0.25 * b,
                        };
                        let x = -0.5 * l
                            - if spec.category == Category::Propulsion {
                                0.45 * d
                            } else {
                                1.3 * d
                            };
                        // Inspected from abeam, outboard: the rudder stands
                        // right behind its propeller.
                        let out = if z < 0.0 { -1.0 } else { 1.0 };
                        (Vec3::new(x, -0.62 * t, z), Vec3::Z * out)
                    }
                    Category::Anode => {
                        let x = spread(-0.3 * l, 0.25 * l, count, *side)[k];
                        let y = keel(x) + 0.6 * f.bilge_radius_m;
                        hull.side_point(x, y, s)
                    }
                    Category::SeaChest => {
                        let x = spread(-0.2 * l, -0.05 * l, count, *side)[k];
                        hull.side_point(x, 0.5 * (keel(x) + f.bilge_radius_m) - 0.05 * t, s)
                    }
                    Category::Thruster => {
                        let x = spread(0.34 * l, 0.4 * l, count, *side)[k];
                        hull.side_point(x, -0.5 * t, s)
                    }
                    Category::Sensor => {
                        let x = spread(0.1 * l, 0.25 * l, count, *side)[k];
                        hull.bottom_point(x, s * 0.08 * b)
                    }
                    Category::Marking => {
                        // Draft marks at the bow, then the stern, along
                        // the waterline.
                        let x = if k % 2 == 0 { 0.42 * l } else { -0.42 * l };
                        hull.side_point(x, -0.15 * t, s)
                    }
                };
                out.push(Instance {
                    name: name_of(spec, k, count),
                    position_m: p,
                    normal: n,
                    mesh: geometry(spec.category, hull, p, n),
                });
            }
        }
    }
    out
}
