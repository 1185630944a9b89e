//! A coarse free-space grid of the water round the hull, for the
//! autopilot's routes: which cells a vehicle may pass through, shortest
//! paths between them (A* and Dijkstra over 26 neighbours), and
//! string-pulling of a grid path into a few straight legs.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::Vec3;

use crate::Occluders;

/// Free cells of a box of water.
pub struct NavGrid {
    origin_m: Vec3,
    cell_m: f32,
    dims: [usize; 3],
    free: Vec<bool>,
}

/// A heap entry ordered by smallest cost first.
#[derive(Clone, Copy, PartialEq)]
struct Open {
    cost: f32,
    cell: usize,
}

impl Eq for Open {}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Reversed for a min-heap; ties broken by cell so the order, and
        // with it every route, is deterministic.
        other
            .cost
            .total_cmp(&self.cost)
            .then_with(|| other.cell.cmp(&self.cell))
    }
}

impl NavGrid {
    /// The cells of `[lo, hi]` whose centre is at least `clearance_m` from
    /// every collider.
    pub fn build(occluders: &Occluders, lo: Vec3, hi: Vec3, cell_m: f32, clearance_m: f32) -> Self {
        let span = (hi - lo).max(Vec3::splat(cell_m));
        let dims = [
            (span.x / cell_m).ceil() as usize,
            (span.y / cell_m).ceil() as usize,
            (span.z / cell_m).ceil() as usize,
        ];
        let mut grid = Self {
            origin_m: lo,
            cell_m,
            dims,
            free: Vec::new(),
        };
        let count = dims[0] * dims[1] * dims[2];
        grid.free = (0..count)
            .map(|i| occluders.clearance_m(grid.centre(i), clearance_m) >= clearance_m)
            .collect();
        grid
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.free.len()
    }

    /// Whether the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.free.is_empty()
    }

    /// Whether cell `i` is free.
    pub fn is_free(&self, i: usize) -> bool {
        self.free.get(i).copied().unwrap_or(false)
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    fn coords(&self, i: usize) -> [usize; 3] {
        let x = i % self.dims[0];
        let y = (i / self.dims[0]) % self.dims[1];
        let z = i / (self.dims[0] * self.dims[1]);
        [x, y, z]
    }

    /// Centre of cell `i`, world, m.
    pub fn centre(&self, i: usize) -> Vec3 {
        let [x, y, z] = self.coords(i);
        self.origin_m + (Vec3::new(x as f32, y as f32, z as f32) + 0.5) * self.cell_m
    }

    /// The free cell nearest `p` whose centre `reachable` accepts (a clear
    /// straight line from `p`), searching a few cells out.
    pub fn nearest_free(&self, p: Vec3, reachable: impl Fn(Vec3) -> bool) -> Option<usize> {
        let rel = (p - self.origin_m) / self.cell_m;
        let mut best: Option<(f32, usize)> = None;
        const REACH: i64 = 3;
        for dz in -REACH..=REACH {
            for dy in -REACH..=REACH {
                for dx in -REACH..=REACH {
                    let c = [
                        rel.x.floor() as i64 + dx,
                        rel.y.floor() as i64 + dy,
                        rel.z.floor() as i64 + dz,
                    ];
                    let Some(i) = self.checked_index(c) else {
                        continue;
                    };
                    if !self.free[i] {
                        continue;
                    }
                    let d = self.centre(i).distance(p);
                    if best.is_none_or(|(b, _)| d < b) && reachable(self.centre(i)) {
                        best = Some((d, i));
                    }
                }
            }
        }
        best.map(|(_, i)| i)
    }

    fn checked_index(&self, c: [i64; 3]) -> Option<usize> {
        let inside = c
            .iter()
            .zip(self.dims)
            .all(|(&v, d)| v >= 0 && (v as usize) < d);
        inside.then(|| self.index([c[0] as usize, c[1] as usize, c[2] as usize]))
    }

    fn neighbours(&self, i: usize) -> impl Iterator<Item = (usize, f32)> + '_ {
        let [x, y, z] = self.coords(i);
        let cell = self.cell_m;
        (-1i64..=1).flat_map(move |dz| {
            (-1i64..=1).flat_map(move |dy| {
                (-1i64..=1).filter_map(move |dx| {
                    if dx == 0 && dy == 0 && dz == 0 {
                        return None;
                    }
                    let j = self.checked_index([x as i64 + dx, y as i64 + dy, z as i64 + dz])?;
                    let steps = (dx * dx + dy * dy + dz * dz) as f32;
                    self.free[j].then(|| (j, cell * steps.sqrt()))
                })
            })
        })
    }

    /// Path length from `from` to every cell through free cells, m
    /// (infinite where unreachable).
    pub fn distances_from(&self, from: usize) -> Vec<f32> {
        let mut dist = vec![f32::INFINITY; self.free.len()];
        let mut heap = BinaryHeap::new();
        dist[from] = 0.0;
        heap.push(Open {
            cost: 0.0,
            cell: from,
        });
        while let Some(Open { cost, cell }) = heap.pop() {
            if cost > dist[cell] {
                continue;
            }
            for (j, step) in self.neighbours(cell) {
                let c = cost + step;
                if c < dist[j] {
                    dist[j] = c;
                    heap.push(Open { cost: c, cell: j });
                }
            }
        }
        dist
    }

    /// The cells of a shortest free path from `from` to `to`, both
    /// included; `None` when they are not connected.
    pub fn path(&self, from: usize, to: usize) -> Option<Vec<usize>> {
        let goal = self.centre(to);
        let mut cost = vec![f32::INFINITY; self.free.len()];
        let mut came = vec![usize::MAX; self.free.len()];
        let mut heap = BinaryHeap::new();
        cost[from] = 0.0;
        heap.push(Open {
            cost: self.centre(from).distance(goal),
            cell: from,
        });
        while let Some(Open { cell, .. }) = heap.pop() {
            if cell == to {
                let mut path = vec![to];
                let mut at = to;
                while at != from {
                    at = came[at];
                    path.push(at);
                }
                path.reverse();
                return Some(path);
            }
            for (j, step) in self.neighbours(cell) {
                let c = cost[cell] + step;
                if c < cost[j] {
                    cost[j] = c;
                    came[j] = cell;
                    heap.push(Open {
                        cost: c + self.centre(j).distance(goal),
                        cell: j,
                    });
                }
            }
        }
        None
    }
}

/// Whether the straight segment `a`–`b` keeps `clearance_m` from every
/// collider (sampled every 0.2 m).
pub fn segment_clear(occluders: &Occluders, a: Vec3, b: Vec3, clearance_m: f32) -> bool {
    let samples = (a.distance(b) / 0.2).ceil().max(1.0) as usize;
    (0..=samples).all(|k| {
        let p = a.lerp(b, k as f32 / samples as f32);
        occluders.clearance_m(p, clearance_m) >= clearance_m
    })
}

/// String-pulls `points` into a few straight legs that keep
/// `clearance_m`: from each kept point, on to the last of the following
/// points that are all in clear line of sight from it.
pub fn smooth(occluders: &Occluders, points: &[Vec3], clearance_m: f32) -> Vec<Vec3> {
    let Some(&first) = points.first() else {
        return Vec::new();
    };
    let mut out = vec![first];
    let mut at = 0;
    while at + 1 < points.len() {
        let mut next = at + 1;
        while next + 1 < points.len()
            && segment_clear(occluders, points[at], points[next + 1], clearance_m)
        {
            next += 1;
        }
        out.push(points[next]);
        at = next;
    }
    out
}
