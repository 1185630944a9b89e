//! Render meshes from the vessel crate's geometry: the harbour, the vessel
//! and its fittings, with the materials they are made of.

use std::sync::Arc;

use glam::Vec3;
use roview_vessel::{Category, Harbour, HarbourPart, Mesh};

use crate::scene::{Material, RenderMesh};

fn render_mesh(mesh: &Mesh, material: Material) -> Arc<RenderMesh> {
    Arc::new(RenderMesh {
        normals: mesh.normals(),
        positions: mesh.positions.clone(),
        niche: mesh.niche.clone(),
        triangles: mesh.triangles.clone(),
        material,
    })
}

/// Every mesh of the harbour: seabed, quay, pier, piles, fenders, the hull
/// and the vessel's parts (the same geometry the colliders are).
pub fn harbour_meshes(harbour: &Harbour) -> Vec<Arc<RenderMesh>> {
    let mut out = Vec::new();
    for (part, mesh) in &harbour.structures {
        let material = match part {
            HarbourPart::Seabed => Material::Sand,
            HarbourPart::Fender => Material::Rubber,
            _ => Material::Concrete,
        };
        out.push(render_mesh(mesh, material));
    }
    let vessel = &harbour.vessel;
    out.push(render_mesh(&vessel.hull, Material::PaintedSteel));
    for p in &vessel.parts {
        let material = match p.category {
            Category::Hull => Material::PaintedSteel,
            Category::Marking => Material::WhitePaint,
            _ => Material::Fitting,
        };
        out.push(render_mesh(&p.mesh, material));
    }
    out
}

/// A flat seabed square of half-size `half_m` at `depth_m`, for open water.
pub fn flat_seabed(depth_m: f32, half_m: f32) -> Arc<RenderMesh> {
    let y = -depth_m;
    Arc::new(RenderMesh {
        positions: vec![
            Vec3::new(-half_m, y, -half_m),
            Vec3::new(half_m, y, -half_m),
            Vec3::new(half_m, y, half_m),
            Vec3::new(-half_m, y, half_m),
        ],
        normals: vec![Vec3::Y; 4],
        niche: vec![0.0; 4],
        triangles: vec![[0, 2, 1], [0, 3, 2]],
        material: Material::Sand,
    })
}
