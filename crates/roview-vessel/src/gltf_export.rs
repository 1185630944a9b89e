//! glTF 2.0 binary (`.glb`) export of a vessel, for any 3D viewer: y up,
//! design waterline at y = 0, the hull as its own closed mesh, each part a
//! mesh of its own. Vertices carry `POSITION`, `NORMAL` and the fouling
//! niche weight as the application attribute `_NICHE`.

use std::borrow::Cow;
use std::collections::BTreeMap;

use gltf::binary::{Glb, Header};
use gltf_json as json;
use json::validation::{Checked, USize64};

use crate::mesh::Mesh;
use crate::vessel::Vessel;

/// The vessel as GLB bytes.
pub fn to_glb(vessel: &Vessel) -> Result<Vec<u8>, String> {
    let mut root = json::Root {
        asset: json::Asset {
            copyright: None,
            extensions: None,
            extras: Default::default(),
            generator: Some(format!("ROView {}", env!("CARGO_PKG_VERSION"))),
            min_version: None,
            version: "2.0".into(),
        },
        ..Default::default()
    };
    let mut bin: Vec<u8> = Vec::new();
    let buffer = root.push(json::Buffer {
        byte_length: USize64(0),
        name: None,
        uri: None,
        extensions: None,
        extras: Default::default(),
    });
    let mut nodes = Vec::new();
    let hull_name = format!("Hull {}", vessel.description.hull_name);
    let meshes = std::iter::once((hull_name.as_str(), &vessel.hull))
        .chain(vessel.parts.iter().map(|p| (p.name.as_str(), &p.mesh)));
    for (name, mesh) in meshes {
        let m = push_mesh(&mut root, &mut bin, buffer, name, mesh);
        nodes.push(root.push(json::Node {
            mesh: Some(m),
            name: Some(name.to_string()),
            ..Default::default()
        }));
    }
    let scene = root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: Some(vessel.description.title.clone()),
        nodes,
    });
    root.scene = Some(scene);
    root.buffers[buffer.value()].byte_length = USize64(bin.len() as u64);
    let json = json::serialize::to_vec(&root).map_err(|e| e.to_string())?;
    let glb = Glb {
        header: Header {
            magic: *b"glTF",
            version: 2,
            length: 0,
        },
        json: Cow::Owned(json),
        bin: Some(Cow::Owned(bin)),
    };
    glb.to_vec().map_err(|e| e.to_string())
}

fn align(bin: &mut Vec<u8>) {
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
}

fn view(
    root: &mut json::Root,
    bin: &mut Vec<u8>,
    buffer: json::Index<json::Buffer>,
    bytes: &[u8],
    target: json::buffer::Target,
) -> json::Index<json::buffer::View> {
    align(bin);
    let offset = bin.len();
    bin.extend_from_slice(bytes);
    root.push(json::buffer::View {
        buffer,
        byte_length: USize64(bytes.len() as u64),
        byte_offset: Some(USize64(offset as u64)),
        byte_stride: None,
        name: None,
        target: Some(Checked::Valid(target)),
        extensions: None,
        extras: Default::default(),
    })
}

#[allow(clippy::too_many_arguments)]
fn accessor(
    root: &mut json::Root,
    view: json::Index<json::buffer::View>,
    count: usize,
    component: json::accessor::ComponentType,
    kind: json::accessor::Type,
    min: Option<json::Value>,
    max: Option<json::Value>,
) -> json::Index<json::Accessor> {
    root.push(json::Accessor {
        buffer_view: Some(view),
        byte_offset: Some(USize64(0)),
        count: USize64(count as u64),
        component_type: Checked::Valid(json::accessor::GenericComponentType(component)),
        extensions: None,
        extras: Default::default(),
        type_: Checked::Valid(kind),
        min,
        max,
        name: None,
        normalized: false,
        sparse: None,
    })
}

fn push_mesh(
    root: &mut json::Root,
    bin: &mut Vec<u8>,
    buffer: json::Index<json::Buffer>,
    name: &str,
    mesh: &Mesh,
) -> json::Index<json::Mesh> {
    use json::accessor::{ComponentType, Type};
    use json::buffer::Target;
    let f32_bytes = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let positions: Vec<f32> = mesh.positions.iter().flat_map(|p| p.to_array()).collect();
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for p in &mesh.positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let normals: Vec<f32> = mesh.normals().iter().flat_map(|n| n.to_array()).collect();
    let indices: Vec<u8> = mesh
        .triangles
        .iter()
        .flatten()
        .flat_map(|i| i.to_le_bytes())
        .collect();
    let n = mesh.positions.len();
    let v = view(
        root,
        bin,
        buffer,
        &f32_bytes(&positions),
        Target::ArrayBuffer,
    );
    let pos = accessor(
        root,
        v,
        n,
        ComponentType::F32,
        Type::Vec3,
        Some(json::serialize::to_value(lo).unwrap_or_default()),
        Some(json::serialize::to_value(hi).unwrap_or_default()),
    );
    let v = view(root, bin, buffer, &f32_bytes(&normals), Target::ArrayBuffer);
    let nor = accessor(root, v, n, ComponentType::F32, Type::Vec3, None, None);
    let v = view(
        root,
        bin,
        buffer,
        &f32_bytes(&mesh.niche),
        Target::ArrayBuffer,
    );
    let niche = accessor(root, v, n, ComponentType::F32, Type::Scalar, None, None);
    let v = view(root, bin, buffer, &indices, Target::ElementArrayBuffer);
    let idx = accessor(
        root,
        v,
        mesh.triangles.len() * 3,
        ComponentType::U32,
        Type::Scalar,
        None,
        None,
    );
    let mut attributes = BTreeMap::new();
    attributes.insert(Checked::Valid(json::mesh::Semantic::Positions), pos);
    attributes.insert(Checked::Valid(json::mesh::Semantic::Normals), nor);
    attributes.insert(
        Checked::Valid(json::mesh::Semantic::Extras("NICHE".into())),
        niche,
    );
    root.push(json::Mesh {
        extensions: None,
        extras: Default::default(),
        name: Some(name.to_string()),
        primitives: vec![json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: Default::default(),
            indices: Some(idx),
            material: None,
            mode: Checked::Valid(json::mesh::Mode::Triangles),
            targets: None,
        }],
        weights: None,
    })
}
