//! Triangle meshes as the vessel crate builds them: positions and the
//! per-vertex attributes the renderer's fouling shader needs.

use glam::Vec3;

/// An indexed triangle mesh, counter-clockwise seen from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, m, in the frame the mesh was built in.
    pub positions: Vec<Vec3>,
    /// Per-vertex niche weight in 0..1: where fouling concentrates (weld
    /// seams, edges, gratings, propeller, rudder, anodes, bilge keels).
    pub niche: Vec<f32>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// Adds a vertex and returns its index.
    pub fn vertex(&mut self, p: Vec3, niche: f32) -> u32 {
        self.positions.push(p);
        self.niche.push(niche.clamp(0.0, 1.0));
        (self.positions.len() - 1) as u32
    }

    /// Appends another mesh.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.niche.extend_from_slice(&other.niche);
        self.triangles.extend(
            other
                .triangles
                .iter()
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }

    /// Height of each vertex above the design waterline (y = 0 of the
    /// vessel frame), m: the boot-top and keel-ward intensification of
    /// fouling key on it.
    pub fn waterline_height(&self) -> Vec<f32> {
        self.positions.iter().map(|p| p.y).collect()
    }

    /// Area-weighted vertex normals.
    pub fn normals(&self) -> Vec<Vec3> {
        let mut n = vec![Vec3::ZERO; self.positions.len()];
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            let face = (b - a).cross(c - a);
            for &i in t {
                n[i as usize] += face;
            }
        }
        n.into_iter().map(|v| v.normalize_or_zero()).collect()
    }

    /// Enclosed volume (divergence theorem), m³; positive when the mesh is
    /// closed and wound outward.
    pub fn volume(&self) -> f32 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// True when every edge is shared by exactly two triangles that use it
    /// in opposite directions: closed (watertight) and consistently wound.
    pub fn is_closed_and_consistent(&self) -> bool {
        let mut edges: Vec<(u32, u32)> = Vec::with_capacity(self.triangles.len() * 3);
        for t in &self.triangles {
            for k in 0..3 {
                edges.push((t[k], t[(k + 1) % 3]));
            }
        }
        edges.sort_unstable();
        if edges.windows(2).any(|w| w[0] == w[1]) {
            return false; // an edge used twice in the same direction
        }
        edges
            .iter()
            .all(|&(a, b)| edges.binary_search(&(b, a)).is_ok())
    }

    /// The mesh moved by `offset`.
    pub fn translated(mut self, offset: Vec3) -> Self {
        for p in &mut self.positions {
            *p += offset;
        }
        self
    }
}

/// A closed box, centre `c`, half extents `h` along the given unit axes.
pub fn box_mesh(c: Vec3, axes: [Vec3; 3], h: Vec3, niche: f32) -> Mesh {
    let mut m = Mesh::default();
    for i in 0..8 {
        let s = |bit: usize| if i & bit != 0 { 1.0 } else { -1.0 };
        m.vertex(
            c + axes[0] * (h.x * s(1)) + axes[1] * (h.y * s(2)) + axes[2] * (h.z * s(4)),
            niche,
        );
    }
    // Faces of the unit cube, outward for a right-handed axis triple.
    let faces = [
        [0, 4, 6, 2],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 2, 3, 1],
        [4, 5, 7, 6],
    ];
    for f in faces {
        m.triangles.push([f[0], f[1], f[2]]);
        m.triangles.push([f[0], f[2], f[3]]);
    }
    if axes[0].cross(axes[1]).dot(axes[2]) < 0.0 {
        for t in &mut m.triangles {
            t.swap(1, 2);
        }
    }
    m
}

/// A closed cylinder from `a` to `b` of radius `r` with `segments` sides.
pub fn cylinder_mesh(a: Vec3, b: Vec3, r: f32, segments: usize, niche: f32) -> Mesh {
    let axis = (b - a).normalize_or_zero();
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    let mut m = Mesh::default();
    for end in [a, b] {
        for k in 0..segments {
            let t = std::f32::consts::TAU * k as f32 / segments as f32;
            m.vertex(end + (u * t.cos() + v * t.sin()) * r, niche);
        }
    }
    let ca = m.vertex(a, niche);
    let cb = m.vertex(b, niche);
    let n = segments as u32;
    for k in 0..n {
        let k1 = (k + 1) % n;
        m.triangles.push([k, k1, n + k1]);
        m.triangles.push([k, n + k1, n + k]);
        m.triangles.push([ca, k1, k]);
        m.triangles.push([cb, n + k, n + k1]);
    }
    m
}
