//! The daylight field (`shaders/daylight.wgsl`): the share of the
//! downwelling daylight that reaches each point of the water round the
//! camera past the structure in it, on a grid of `FIELD_CELLS`² cells over
//! `FIELD_SIDE_M` and `FIELD_LAYERS` depths down to `FIELD_DEPTH_M`. The
//! scene pass shades the surfaces' daylight with it and the beam pass the
//! veil along each view ray (under a hull the water itself is in shade:
//! README, notes). It is baked only when the structure that shades or
//! the field's place changes (the place snaps to `FIELD_SNAP_M`), so a
//! moving camera pays for it once every few tens of metres; the vehicle
//! and its umbilical, rebuilt every frame, do not shade.
//!
//! A pass is a unit (STYLE.md): this module owns the bake's three
//! pipelines (occluders, layers, pairs), its uniform, targets and bind
//! groups.

use glam::Vec3;

use crate::layout::{bind_view, fullscreen_pipeline, texture_entry, uniform_entry};
use crate::resources::{GpuMesh, Vertex, uniform_buffer};

/// Cells per side of the field (scene.wgsl's `FIELD_CELLS`).
pub(crate) const FIELD_CELLS: u32 = 128;
/// Depth layers of the field (scene.wgsl's `FIELD_LAYERS`).
pub(crate) const FIELD_LAYERS: u32 = 16;
/// The field's side, m: 0.75 m cells, the scale of a hull's shadow edge
/// a metre or two below it.
pub(crate) const FIELD_SIDE_M: f32 = 96.0;
/// The field's depth span below the sea, m: a dredged berth is 8–15 m.
pub(crate) const FIELD_DEPTH_M: f32 = 15.0;
/// The grid the field's place snaps to, m: the camera stays at least
/// (side − snap) / 2 = 40 m inside it.
pub(crate) const FIELD_SNAP_M: f32 = 16.0;
/// The occluder map's size, px (0.19 m texels over the field).
const OCCLUDER_PX: u32 = 512;
const OCCLUDER_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg16Float;
/// The bake's atlas of layers: each layer's share.
const LAYERS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R8Unorm;
/// The field the scene samples: red a layer's share, green the next
/// layer's, so the scene's one tap reads both layers it blends (a texture
/// tap costs a software rasteriser as much as a few noise lattices).
const FIELD_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg8Unorm;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct BakeUniform {
    view_proj: [[f32; 4]; 4],
    field: [f32; 4],
    info: [f32; 4],
}

/// The bake's pipelines and layouts, built with the renderer's others.
pub(crate) struct DaylightPipelines {
    occluder: wgpu::RenderPipeline,
    bake: wgpu::RenderPipeline,
    pair: wgpu::RenderPipeline,
    uniform_layout: wgpu::BindGroupLayout,
    occluder_layout: wgpu::BindGroupLayout,
    /// The scene's bilinear, clamped sampler of the field.
    pub sampler: wgpu::Sampler,
}

impl DaylightPipelines {
    pub fn new(device: &wgpu::Device, source: &str) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("daylight.wgsl"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("daylight bake"),
            entries: &[uniform_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT)],
        });
        let occluder_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("daylight occluders"),
            entries: &[texture_entry(0, wgpu::TextureViewDimension::D2, false)],
        });
        let layout = |label, groups: &[Option<&wgpu::BindGroupLayout>]| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: groups,
                immediate_size: 0,
            })
        };
        let occluder_pipeline_layout = layout("daylight occluders", &[Some(&uniform_layout)]);
        let bake_layout = layout(
            "daylight bake",
            &[Some(&uniform_layout), Some(&occluder_layout)],
        );
        let min_blend = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Min,
        };
        let occluder = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("daylight occluders"),
            layout: Some(&occluder_pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_occluder"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &[wgpu::VertexAttribute {
                        format: wgpu::VertexFormat::Float32x3,
                        offset: 0,
                        shader_location: 0,
                    }],
                })],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_occluder"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: OCCLUDER_FORMAT,
                    blend: Some(wgpu::BlendState {
                        color: min_blend,
                        alpha: min_blend,
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        // Full-screen passes over the atlas: the bake and the pairing.
        let atlas_pass = |label, fs, format: wgpu::TextureFormat| {
            fullscreen_pipeline(
                device,
                (label, &bake_layout),
                (&module, "vs_bake", fs),
                &[],
                format.into(),
            )
        };
        let bake = atlas_pass("daylight bake", "fs_bake", LAYERS_FORMAT);
        let pair = atlas_pass("daylight pairs", "fs_pair", FIELD_FORMAT);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("daylight field"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Self {
            occluder,
            bake,
            pair,
            uniform_layout,
            occluder_layout,
            sampler,
        }
    }
}

/// What a field was baked for: the shading meshes (by address), its
/// snapped place and the sea level.
#[derive(Clone, Debug, PartialEq, Eq)]
struct FieldKey {
    meshes: Vec<usize>,
    origin: [i32; 2],
    sea_mm: i32,
}

/// The field's textures and what they hold.
pub(crate) struct DaylightField {
    uniform: wgpu::Buffer,
    uniform_bind: wgpu::BindGroup,
    occluders: wgpu::TextureView,
    occluders_bind: wgpu::BindGroup,
    layers: wgpu::TextureView,
    layers_bind: wgpu::BindGroup,
    field: wgpu::TextureView,
    baked: Option<FieldKey>,
    /// Bakes so far (tests).
    bakes: u64,
}

impl DaylightField {
    pub fn new(device: &wgpu::Device, p: &DaylightPipelines) -> Self {
        let uniform = uniform_buffer(device, "daylight bake", std::mem::size_of::<BakeUniform>());
        let uniform_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("daylight bake"),
            layout: &p.uniform_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }],
        });
        let texture = |label, width, height, format| {
            // Copied out only by the tests.
            let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC;
            crate::layout::texture_2d(device, label, (width, height), (format, &[]), usage)
                .create_view(&Default::default())
        };
        let occluders = texture(
            "daylight occluders",
            OCCLUDER_PX,
            OCCLUDER_PX,
            OCCLUDER_FORMAT,
        );
        let occluders_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("daylight occluders"),
            layout: &p.occluder_layout,
            entries: &[bind_view(0, &occluders)],
        });
        let atlas = |label, format| texture(label, FIELD_CELLS * FIELD_LAYERS, FIELD_CELLS, format);
        let layers = atlas("daylight layers", LAYERS_FORMAT);
        let layers_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("daylight layers"),
            layout: &p.occluder_layout,
            entries: &[bind_view(0, &layers)],
        });
        let field = atlas("daylight field", FIELD_FORMAT);
        Self {
            uniform,
            uniform_bind,
            occluders,
            occluders_bind,
            layers,
            layers_bind,
            field,
            baked: None,
            bakes: 0,
        }
    }

    /// The field's texture, for the scene's lamps bind group.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.field
    }

    /// The field's place round a camera: origin x, z, side and depth
    /// span, m (the frame uniform's `field`).
    pub fn placement(camera: Vec3) -> [f32; 4] {
        let snap = |v: f32| (v / FIELD_SNAP_M).round() * FIELD_SNAP_M - 0.5 * FIELD_SIDE_M;
        [snap(camera.x), snap(camera.z), FIELD_SIDE_M, FIELD_DEPTH_M]
    }

    /// Whether a mesh shades the field placed at `at`: structure (not the
    /// seabed or the vehicle) reaching under the sea and over the field.
    pub fn shades(mesh: &GpuMesh, at: [f32; 4], sea_level_y: f32) -> bool {
        mesh.material.shades_daylight()
            && mesh.min.y < sea_level_y
            && mesh.max.x >= at[0]
            && mesh.min.x <= at[0] + at[2]
            && mesh.max.z >= at[1]
            && mesh.min.z <= at[1] + at[2]
    }

    /// Bakes the field for these shading meshes (address, mesh) at `at`
    /// unless it holds them already. Returns whether it baked.
    pub fn update(
        &mut self,
        p: &DaylightPipelines,
        (queue, encoder): (&wgpu::Queue, &mut wgpu::CommandEncoder),
        shading: &[(usize, &GpuMesh)],
        at: [f32; 4],
        sea_level_y: f32,
    ) -> bool {
        let mut meshes: Vec<usize> = shading.iter().map(|(k, _)| *k).collect();
        meshes.sort_unstable();
        let key = FieldKey {
            meshes,
            origin: [at[0].round() as i32, at[1].round() as i32],
            sea_mm: (sea_level_y * 1000.0).round() as i32,
        };
        if self.baked.as_ref() == Some(&key) {
            return false;
        }
        let side = at[2];
        // Orthographic, straight down: x to clip x, z to clip −y (texture
        // rows run with z), any height to depth 0.5.
        let view_proj = [
            [2.0 / side, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, -2.0 / side, 0.0, 0.0],
            [
                -2.0 * at[0] / side - 1.0,
                1.0 + 2.0 * at[1] / side,
                0.5,
                1.0,
            ],
        ];
        let uniform = BakeUniform {
            view_proj,
            field: at,
            info: [sea_level_y, FIELD_CELLS as f32, FIELD_LAYERS as f32, 0.0],
        };
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&uniform));
        encoder.push_debug_group("daylight field");
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("daylight occluders"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.occluders,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        // No structure: the lowest surface far above, the
                        // highest far below.
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: 1e4,
                            g: 1e4,
                            b: 0.0,
                            a: 0.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&p.occluder);
            pass.set_bind_group(0, &self.uniform_bind, &[]);
            for (_, m) in shading {
                pass.set_vertex_buffer(0, m.vertices.slice(..));
                pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..m.index_count, 0, 0..1);
            }
        }
        for (label, pipeline, target, input) in [
            ("daylight bake", &p.bake, &self.layers, &self.occluders_bind),
            ("daylight pairs", &p.pair, &self.field, &self.layers_bind),
        ] {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(label),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.uniform_bind, &[]);
            pass.set_bind_group(1, input, &[]);
            pass.draw(0..3, 0..1);
        }
        encoder.pop_debug_group();
        self.baked = Some(key);
        self.bakes += 1;
        true
    }

    /// Bakes so far.
    #[cfg(test)]
    pub fn bakes(&self) -> u64 {
        self.bakes
    }

    /// Forgets what the field was baked for, so the next frame bakes it
    /// again (after `Renderer::warm_up`'s bake, made only to compile).
    pub fn forget(&mut self) {
        self.baked = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::resources::Readback;
    use crate::{Material, RenderScene, Renderer};

    /// An 8-bit atlas's texels, `channels` bytes each, row after row.
    fn texels(renderer: &Renderer, view: &wgpu::TextureView, channels: u32) -> Vec<u8> {
        let mut encoder = renderer.device.create_command_encoder(&Default::default());
        let out = Readback::encode(&renderer.device, &mut encoder, view.texture(), channels);
        renderer.queue.submit([encoder.finish()]);
        out.map_wait(&renderer.device, None).unwrap();
        out.rows().unwrap()
    }

    /// The field the scene samples holds, in each texel, its layer's share
    /// as the bake left it and the next layer's (the last layer its own),
    /// so one bilinear tap blends two layers exactly as two taps did.
    #[test]
    fn each_texel_of_the_field_pairs_its_layer_with_the_next() {
        let renderer = match Renderer::new_headless() {
            Ok(r) => r,
            Err(e) => {
                eprintln!("skipped: {e}");
                return;
            }
        };
        // Piles from the surface down to each depth between two layers in
        // turn (0.5 m, 1.5 m, … below the sea): every pair of
        // neighbouring layers differs somewhere, under one of them.
        let mut s = RenderScene::open_water(15.0);
        s.meshes = (0..FIELD_LAYERS)
            .map(|i| {
                let bottom = -(i as f32) * FIELD_DEPTH_M / (FIELD_LAYERS - 1) as f32 - 0.5;
                crate::scene::box_render_mesh(
                    Vec3::new(-46.0 + 3.0 * i as f32, 0.5 * (1.0 + bottom), 0.0),
                    Vec3::new(0.5, 0.5 * (1.0 - bottom), 0.5),
                    Material::Concrete,
                )
            })
            .collect();
        s.camera.position = Vec3::new(-25.0, -2.0, 0.0);
        renderer.render_display(&s, 64, 36).unwrap();
        let res = renderer.res.lock().unwrap();
        let field = res.daylight.as_ref().expect("a field baked for the wall");
        let layers = texels(&renderer, &field.layers, 1);
        let pairs = texels(&renderer, &field.field, 2);
        let (cells, width) = (FIELD_CELLS as usize, (FIELD_CELLS * FIELD_LAYERS) as usize);
        assert_eq!(layers.len(), width * cells);
        assert_eq!(pairs.len(), 2 * width * cells);
        let mut differ = vec![0usize; FIELD_LAYERS as usize];
        for z in 0..cells {
            for x in 0..width {
                let at = z * width + x;
                let layer = x / cells;
                let next = if layer + 1 < FIELD_LAYERS as usize {
                    at + cells
                } else {
                    at
                };
                assert_eq!(pairs[2 * at], layers[at], "red at texel ({x}, {z})");
                assert_eq!(pairs[2 * at + 1], layers[next], "green at texel ({x}, {z})");
                differ[layer] += usize::from(layers[at] != layers[next]);
            }
        }
        // Each layer but the last differs from the next somewhere, so a
        // pairing off by a layer anywhere fails above.
        assert_eq!(differ.pop(), Some(0));
        assert!(
            differ.iter().all(|&n| n > 0),
            "texels differing from the next layer: {differ:?}"
        );
    }
}
