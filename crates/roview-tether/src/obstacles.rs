//! The structure the cable can touch: parry shapes at fixed poses, with the
//! few queries the cable needs.

use glam::Vec3;
use parry3d::bounding_volume::{Aabb, BoundingVolume};
use parry3d::math::Pose;
use parry3d::query::{self, Ray};
use parry3d::shape::{Capsule, SharedShape};

/// One fixed collider.
#[derive(Clone)]
pub struct Obstacle {
    /// World pose.
    pub pose: Pose,
    /// Shape (the same one the rigid-body world uses).
    pub shape: SharedShape,
    aabb: Aabb,
}

/// A contact between a cable segment and an obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentContact {
    /// Where along the segment, 0 at `a`, 1 at `b`.
    pub t: f32,
    /// Direction to move the segment out of the obstacle.
    pub push: Vec3,
    /// How far, m.
    pub depth: f32,
}

/// The set of obstacles.
#[derive(Clone, Default)]
pub struct Obstacles {
    items: Vec<Obstacle>,
}

fn aabb_of_points(a: Vec3, b: Vec3, margin: f32) -> Aabb {
    Aabb::new(
        a.min(b) - Vec3::splat(margin),
        a.max(b) + Vec3::splat(margin),
    )
}

impl Obstacles {
    /// No obstacles: open water.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a shape at a pose.
    pub fn push(&mut self, pose: Pose, shape: SharedShape) {
        let aabb = shape.compute_aabb(&pose);
        self.items.push(Obstacle { pose, shape, aabb });
    }

    /// The obstacles.
    pub fn iter(&self) -> impl Iterator<Item = &Obstacle> {
        self.items.iter()
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Indices of the obstacles whose bounds meet `aabb`.
    pub fn near(&self, aabb: &Aabb, out: &mut Vec<usize>) {
        out.clear();
        out.extend(
            self.items
                .iter()
                .enumerate()
                .filter(|(_, o)| o.aabb.intersects(aabb))
                .map(|(i, _)| i),
        );
    }

    /// True when the point lies inside any obstacle.
    pub fn contains_point(&self, p: Vec3) -> bool {
        let probe = aabb_of_points(p, p, 0.0);
        self.items
            .iter()
            .any(|o| o.aabb.intersects(&probe) && o.shape.contains_point(&o.pose, p))
    }

    /// The first surface a point meets moving from `from` to `to`, among
    /// `candidates`: the fraction of the way and the surface normal.
    pub fn sweep_point(&self, from: Vec3, to: Vec3, candidates: &[usize]) -> Option<(f32, Vec3)> {
        let d = to - from;
        if d.length_squared() < 1e-12 {
            return None;
        }
        let ray = Ray::new(from, d);
        let bounds = aabb_of_points(from, to, 0.0);
        let mut best: Option<(f32, Vec3)> = None;
        for &i in candidates {
            let o = &self.items[i];
            if !o.aabb.intersects(&bounds) {
                continue;
            }
            if let Some(hit) = o.shape.cast_ray_and_get_normal(&o.pose, &ray, 1.0, false)
                && best.is_none_or(|b| hit.time_of_impact < b.0)
            {
                best = Some((hit.time_of_impact, hit.normal));
            }
        }
        best
    }

    /// Moves a point of radius `radius` out of the candidates it is inside
    /// of or closer than `radius` to. Returns the corrected point and
    /// whether it touched anything.
    pub fn push_out(&self, mut p: Vec3, radius: f32, candidates: &[usize]) -> (Vec3, bool) {
        let mut touched = false;
        for &i in candidates {
            let o = &self.items[i];
            if !o.aabb.intersects(&aabb_of_points(p, p, radius)) {
                continue;
            }
            let proj = o.shape.project_point(&o.pose, p, false);
            let offset = p - proj.point;
            let dist = offset.length();
            if proj.is_inside {
                let n = if dist > 1e-9 { -offset / dist } else { Vec3::Y };
                p = proj.point + n * radius;
                touched = true;
            } else if dist < radius {
                let n = if dist > 1e-9 { offset / dist } else { Vec3::Y };
                p = proj.point + n * radius;
                touched = true;
            }
        }
        (p, touched)
    }

    /// The deepest contact of the capsule `a–b` of `radius` with the
    /// candidates, if it penetrates any.
    pub fn segment_contact(
        &self,
        a: Vec3,
        b: Vec3,
        radius: f32,
        candidates: &[usize],
    ) -> Option<SegmentContact> {
        let bounds = aabb_of_points(a, b, radius);
        let capsule = Capsule::new(a, b, radius);
        let ab = b - a;
        let len2 = ab.length_squared().max(1e-12);
        let mut best: Option<SegmentContact> = None;
        let ray = Ray::new(a, ab);
        for &i in candidates {
            let o = &self.items[i];
            // Only a segment whose axis passes through the solid needs the
            // full (GJK/EPA) contact: the node pass already keeps its ends
            // out, and a graze shallower than the cable radius is harmless.
            if !o.aabb.intersects(&bounds) || !o.shape.intersects_ray(&o.pose, &ray, 1.0) {
                continue;
            }
            let Ok(Some(c)) =
                query::contact(&Pose::IDENTITY, &capsule, &o.pose, o.shape.as_ref(), 0.0)
            else {
                continue;
            };
            if c.dist >= 0.0 {
                continue;
            }
            let depth = -c.dist;
            if best.is_none_or(|b| depth > b.depth) {
                let t = ((c.point1 - a).dot(ab) / len2).clamp(0.0, 1.0);
                best = Some(SegmentContact {
                    t,
                    push: -c.normal1,
                    depth,
                });
            }
        }
        best
    }

    /// Line of sight: true when the straight line `a–b` meets no obstacle.
    /// One probe of the reach measurement.
    pub fn segment_clear(&self, a: Vec3, b: Vec3) -> bool {
        let d = b - a;
        if d.length_squared() < 1e-12 {
            return true;
        }
        let ray = Ray::new(a, d);
        let bounds = aabb_of_points(a, b, 0.0);
        !self
            .items
            .iter()
            .any(|o| o.aabb.intersects(&bounds) && o.shape.intersects_ray(&o.pose, &ray, 1.0))
    }
}
