//! Draws egui's tessellated meshes into a wgpu view: the HUD's, the
//! menus', the results'. egui's own wgpu painter keeps a manual-filtering
//! path and dithering behind uniform branches in its fragment shader; a
//! software rasteriser (lavapipe, the classroom machine without a GPU)
//! runs every branch under a lane mask, integer divisions and all, which
//! cost ~8 ms of a 1280×720 frame for panels a GPU draws in microseconds.
//! This painter's shader (`hud.wgsl`) is one bilinear tap times the vertex
//! colour, and the triangles egui fills with plain colour (its font
//! atlas's white texel at every corner: panels, bars, rules) go to a
//! second pipeline without the tap, which on lavapipe was half the HUD's
//! cost for the same pixels. Textures, clip rectangles and blending are
//! egui's contract: premultiplied sRGB-encoded colours,
//! `One, OneMinusSrcAlpha`.

use std::collections::HashMap;

use roview_render::layout;

/// Bytes per vertex: position (2 × f32, points), uv (2 × f32), colour
/// (4 × u8, premultiplied sRGB), as `egui::epaint::Vertex` lays them out.
const VERTEX_BYTES: u64 = 20;

/// One egui texture on the GPU.
struct HudTexture {
    texture: wgpu::Texture,
    group: wgpu::BindGroup,
}

/// A buffer kept between frames, grown (to a power of two) when a frame's
/// meshes need more: it is as large as the largest frame so far.
struct Kept {
    buffer: Option<wgpu::Buffer>,
    usage: wgpu::BufferUsages,
}

impl Kept {
    fn new(usage: wgpu::BufferUsages) -> Self {
        Self {
            buffer: None,
            usage: usage | wgpu::BufferUsages::COPY_DST,
        }
    }

    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) -> &wgpu::Buffer {
        let needed = (bytes.len() as u64).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        if self.buffer.as_ref().is_none_or(|b| b.size() < needed) {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("egui meshes"),
                size: needed.next_power_of_two().max(1024),
                usage: self.usage,
                mapped_at_creation: false,
            }));
        }
        let buffer = self.buffer.as_ref().expect("made above");
        let mut padded = bytes.to_vec();
        padded.resize(needed as usize, 0);
        queue.write_buffer(buffer, 0, &padded);
        buffer
    }
}

/// A run of a mesh's triangles in the frame's buffers and its clip, in
/// pixels; `solid`: every corner on the font atlas's white texel, so the
/// tap would read 1 (drawn without it).
struct Draw {
    texture: egui::TextureId,
    indices: std::ops::Range<u32>,
    base_vertex: i32,
    scissor: [u32; 4],
    solid: bool,
}

/// The painter for one target format.
pub struct EguiPainter {
    format: wgpu::TextureFormat,
    pipeline: wgpu::RenderPipeline,
    /// For the solid runs (`fs_hud_solid`).
    solid_pipeline: wgpu::RenderPipeline,
    /// Whether solid runs use it (tests compare with every run tapped).
    solid_fills: bool,
    screen: wgpu::Buffer,
    screen_group: wgpu::BindGroup,
    texture_layout: wgpu::BindGroupLayout,
    textures: HashMap<egui::TextureId, HudTexture>,
    vertices: Kept,
    indices: Kept,
}

impl EguiPainter {
    /// A painter drawing into views of `format` (an sRGB format gets its
    /// colours decoded to linear first).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("hud"),
            source: wgpu::ShaderSource::Wgsl(include_str!("hud.wgsl").into()),
        });
        let screen_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("hud screen"),
            entries: &[layout::uniform_entry(0, wgpu::ShaderStages::VERTEX)],
        });
        let texture_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("hud texture"),
            entries: &[
                layout::texture_entry(0, wgpu::TextureViewDimension::D2, true),
                layout::sampler_entry(1),
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("hud"),
            bind_group_layouts: &[Some(&screen_layout), Some(&texture_layout)],
            immediate_size: 0,
        });
        let pipeline = hud_pipeline(device, &layout, (&module, "fs_hud"), format);
        let solid_pipeline = hud_pipeline(device, &layout, (&module, "fs_hud_solid"), format);
        let screen = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("hud screen"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let screen_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("hud screen"),
            layout: &screen_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: screen.as_entire_binding(),
            }],
        });
        Self {
            format,
            pipeline,
            solid_pipeline,
            solid_fills: true,
            screen,
            screen_group,
            texture_layout,
            textures: HashMap::new(),
            vertices: Kept::new(wgpu::BufferUsages::VERTEX),
            indices: Kept::new(wgpu::BufferUsages::INDEX),
        }
    }

    /// The format this painter draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Applies one of egui's texture changes: a whole new image, or a
    /// patch of one it already has (the font atlas growing).
    pub fn update_texture(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        id: egui::TextureId,
        delta: &egui::epaint::ImageDelta,
    ) {
        let egui::ImageData::Color(image) = &delta.image;
        let [w, h] = image.resolution().map(|s| s as u32);
        if w == 0 || h == 0 {
            return;
        }
        let origin = match delta.pos {
            None => {
                let texture = self.new_texture(device, (w, h), delta.options);
                self.textures.insert(id, texture);
                [0, 0]
            }
            Some(pos) => pos.map(|p| p as u32),
        };
        let Some(target) = self.textures.get(&id) else {
            tracing::warn!("egui patched texture {id:?}, which it never made");
            return;
        };
        let size = target.texture.size();
        if origin[0] + w > size.width || origin[1] + h > size.height {
            tracing::warn!("egui patch of {w}×{h} at {origin:?} overruns texture {id:?}");
            return;
        }
        let texels: Vec<u8> = image.pixels().iter().flat_map(|c| c.to_array()).collect();
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &target.texture,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: origin[0],
                    y: origin[1],
                    z: 0,
                },
                aspect: wgpu::TextureAspect::All,
            },
            &texels,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Forgets a texture egui no longer uses.
    pub fn free_texture(&mut self, id: &egui::TextureId) {
        self.textures.remove(id);
    }

    fn new_texture(
        &self,
        device: &wgpu::Device,
        (width, height): (u32, u32),
        options: egui::TextureOptions,
    ) -> HudTexture {
        // egui's texels are sRGB-encoded and multiplied as they are.
        let texture = layout::texture_2d(
            device,
            "egui",
            (width, height),
            (wgpu::TextureFormat::Rgba8Unorm, &[]),
            wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        );
        let filter = |f: egui::TextureFilter| match f {
            egui::TextureFilter::Nearest => wgpu::FilterMode::Nearest,
            egui::TextureFilter::Linear => wgpu::FilterMode::Linear,
        };
        let wrap = match options.wrap_mode {
            egui::TextureWrapMode::ClampToEdge => wgpu::AddressMode::ClampToEdge,
            egui::TextureWrapMode::Repeat => wgpu::AddressMode::Repeat,
            egui::TextureWrapMode::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
        };
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("egui"),
            address_mode_u: wrap,
            address_mode_v: wrap,
            mag_filter: filter(options.magnification),
            min_filter: filter(options.minification),
            ..Default::default()
        });
        let view = texture.create_view(&Default::default());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("egui"),
            layout: &self.texture_layout,
            entries: &[
                layout::bind_view(0, &view),
                layout::bind_sampler(1, &sampler),
            ],
        });
        HudTexture { texture, group }
    }

    /// Draws `primitives` (egui's tessellation at `pixels_per_point`) over
    /// `view`, `width × height` pixels, keeping what is under them, into
    /// `encoder` (the frame's: the caller submits).
    pub fn paint(
        &mut self,
        (device, queue, encoder): (&wgpu::Device, &wgpu::Queue, &mut wgpu::CommandEncoder),
        view: &wgpu::TextureView,
        (width, height): (u32, u32),
        pixels_per_point: f32,
        primitives: &[egui::ClippedPrimitive],
    ) {
        let (vertex_bytes, index_bytes, draws) =
            pack(primitives, pixels_per_point, (width, height));
        let points = [
            width as f32 / pixels_per_point,
            height as f32 / pixels_per_point,
            0.0,
            0.0,
        ];
        let points: Vec<u8> = points.iter().flat_map(|v| v.to_le_bytes()).collect();
        queue.write_buffer(&self.screen, 0, &points);
        if !draws.is_empty() {
            let vertices = self.vertices.write(device, queue, &vertex_bytes);
            let indices = self.indices.write(device, queue, &index_bytes);
            let mut pass = overlay_pass(encoder, view);
            pass.set_bind_group(0, &self.screen_group, &[]);
            pass.set_vertex_buffer(0, vertices.slice(..));
            pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
            let mut solid_now = None;
            for d in &draws {
                let Some(texture) = self.textures.get(&d.texture) else {
                    continue;
                };
                let solid = d.solid && self.solid_fills;
                if solid_now != Some(solid) {
                    pass.set_pipeline(if solid {
                        &self.solid_pipeline
                    } else {
                        &self.pipeline
                    });
                    solid_now = Some(solid);
                }
                let [x, y, w, h] = d.scissor;
                pass.set_scissor_rect(x, y, w, h);
                pass.set_bind_group(1, &texture.group, &[]);
                pass.draw_indexed(d.indices.clone(), d.base_vertex, 0..1);
            }
        }
    }
}

/// A render pass over `view` that keeps what is drawn there already.
fn overlay_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("egui"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            resolve_target: None,
            depth_slice: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Load,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// The frame's meshes as vertex and index bytes, and a draw for each mesh
/// whose clip rectangle leaves some pixels (egui's paint callbacks, which
/// the product's UI does not use, are skipped).
fn pack(
    primitives: &[egui::ClippedPrimitive],
    pixels_per_point: f32,
    size: (u32, u32),
) -> (Vec<u8>, Vec<u8>, Vec<Draw>) {
    let (mut vertices, mut indices, mut draws) = (Vec::new(), Vec::new(), Vec::new());
    let (mut vertex_count, mut index_count) = (0u32, 0u32);
    for p in primitives {
        let egui::epaint::Primitive::Mesh(mesh) = &p.primitive else {
            continue;
        };
        let Some(scissor) = scissor_px(p.clip_rect, pixels_per_point, size) else {
            continue;
        };
        if mesh.indices.is_empty() {
            continue;
        }
        for v in &mesh.vertices {
            for f in [v.pos.x, v.pos.y, v.uv.x, v.uv.y] {
                vertices.extend_from_slice(&f.to_le_bytes());
            }
            vertices.extend_from_slice(&v.color.to_array());
        }
        for i in &mesh.indices {
            indices.extend_from_slice(&i.to_le_bytes());
        }
        let font = mesh.texture_id == egui::TextureId::default();
        for (run, solid) in solid_runs(mesh, font) {
            draws.push(Draw {
                texture: mesh.texture_id,
                indices: index_count + run.start..index_count + run.end,
                base_vertex: vertex_count as i32,
                scissor,
                solid,
            });
        }
        index_count += mesh.indices.len() as u32;
        vertex_count += mesh.vertices.len() as u32;
    }
    (vertices, indices, draws)
}

/// A mesh's index runs in paint order, each solid (every corner of every
/// triangle on the font atlas's white texel, `epaint::WHITE_UV`, where
/// the atlas is the mesh's texture) or not.
fn solid_runs(mesh: &egui::Mesh, font: bool) -> Vec<(std::ops::Range<u32>, bool)> {
    let white = |i: &u32| {
        mesh.vertices
            .get(*i as usize)
            .is_some_and(|v| v.uv == egui::epaint::WHITE_UV)
    };
    let mut runs: Vec<(std::ops::Range<u32>, bool)> = Vec::new();
    for (k, t) in mesh.indices.chunks(3).enumerate() {
        let solid = font && t.iter().all(white);
        let at = 3 * k as u32;
        let end = at + t.len() as u32;
        match runs.last_mut() {
            Some((run, s)) if *s == solid => run.end = end,
            _ => runs.push((at..end, solid)),
        }
    }
    runs
}

/// A clip rectangle in points as a scissor in pixels inside the target
/// (x, y, width, height), or `None` when nothing of it is on the target.
fn scissor_px(clip: egui::Rect, pixels_per_point: f32, (w, h): (u32, u32)) -> Option<[u32; 4]> {
    let px = |v: f32, limit: u32| (v * pixels_per_point).round().clamp(0.0, limit as f32) as u32;
    let (x0, y0) = (px(clip.min.x, w), px(clip.min.y, h));
    let (x1, y1) = (px(clip.max.x, w), px(clip.max.y, h));
    (x1 > x0 && y1 > y0).then(|| [x0, y0, x1 - x0, y1 - y0])
}

fn hud_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    (module, fs): (&wgpu::ShaderModule, &str),
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let attributes = wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Unorm8x4];
    let constants = [("LINEAR_TARGET", if format.is_srgb() { 1.0 } else { 0.0 })];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("hud"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_hud"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: VERTEX_BYTES,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
        },
        // Both windings: egui's meshes are not wound consistently.
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fs),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &constants,
                ..Default::default()
            },
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIZE: (u32, u32) = (256, 144);

    #[test]
    fn scissors_are_clipped_to_the_target_in_pixels() {
        let rect =
            |x0, y0, x1, y1| egui::Rect::from_min_max(egui::pos2(x0, y0), egui::pos2(x1, y1));
        // Half off the left and bottom edges, at 2 pixels a point.
        assert_eq!(
            scissor_px(rect(-10.0, 60.0, 20.0, 100.0), 2.0, SIZE),
            Some([0, 120, 40, 24])
        );
        assert_eq!(scissor_px(rect(300.0, 0.0, 400.0, 10.0), 1.0, SIZE), None);
        assert_eq!(scissor_px(rect(5.0, 5.0, 5.0, 50.0), 1.0, SIZE), None);
    }

    /// Two frames of a HUD-like UI (panels, text, a bar, a translucent
    /// fill): the second frame's tessellation and every texture change.
    fn ui_frames() -> (
        Vec<egui::ClippedPrimitive>,
        Vec<egui::epaint::textures::TexturesDelta>,
    ) {
        let ctx = egui::Context::default();
        crate::game::egui_layer::install_fonts(&ctx);
        crate::game::hud::style(&ctx);
        let input = || egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(SIZE.0 as f32, SIZE.1 as f32),
            )),
            ..Default::default()
        };
        let mut deltas = Vec::new();
        let mut last = None;
        for _ in 0..2 {
            let mut output = ctx.run_pass(input(), |ctx| {
                egui::Area::new(egui::Id::unique("readouts"))
                    .fixed_pos(egui::pos2(8.0, 8.0))
                    .show(ctx, |ui| {
                        egui::Frame::popup(ui.style()).show(ui, |ui| {
                            ui.label("Heading 090°");
                            ui.label(egui::RichText::new("Depth 2.1 m").monospace());
                            ui.add(egui::ProgressBar::new(0.4).text("reel"));
                        });
                    });
                egui::Area::new(egui::Id::unique("cue"))
                    .fixed_pos(egui::pos2(120.0, 90.0))
                    .show(ctx, |ui| {
                        let painter = ui.painter();
                        painter.rect_filled(
                            egui::Rect::from_min_size(
                                egui::pos2(120.0, 90.0),
                                egui::vec2(100.0, 40.0),
                            ),
                            6.0,
                            egui::Color32::from_rgba_unmultiplied(200, 40, 30, 120),
                        );
                        ui.label(egui::RichText::new("You have control").size(18.0));
                    });
            });
            deltas.push(std::mem::take(&mut output.textures_delta));
            last = Some(ctx.tessellate(output.shapes, output.pixels_per_point));
        }
        (last.expect("two frames"), deltas)
    }

    fn target(device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::Texture {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        layout::texture_2d(device, "target", SIZE, (format, &[]), usage)
    }

    /// Clears `texture` to a blue-green like the water's, runs `paint` on
    /// it, and reads it back (RGBA8, tightly packed: 256 px rows are
    /// already 256-byte aligned).
    fn painted(
        (device, queue): (&wgpu::Device, &wgpu::Queue),
        texture: &wgpu::Texture,
        paint: impl FnOnce(&mut wgpu::CommandEncoder, &wgpu::TextureView),
    ) -> Vec<u8> {
        let view = texture.create_view(&Default::default());
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: None,
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                resolve_target: None,
                depth_slice: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: 0.08,
                        g: 0.3,
                        b: 0.25,
                        a: 1.0,
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        queue.submit([encoder.finish()]);
        let mut encoder = device.create_command_encoder(&Default::default());
        paint(&mut encoder, &view);
        queue.submit([encoder.finish()]);
        let bytes = u64::from(SIZE.0 * SIZE.1 * 4);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: bytes,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(SIZE.0 * 4),
                    rows_per_image: Some(SIZE.1),
                },
            },
            texture.size(),
        );
        queue.submit([encoder.finish()]);
        buffer
            .slice(..)
            .map_async(wgpu::MapMode::Read, |r| r.expect("mapped"));
        device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .expect("the device finishes");
        buffer
            .slice(..)
            .get_mapped_range()
            .expect("mapped")
            .to_vec()
    }

    /// The plain fills drawn without the texture tap give the picture the
    /// tap gives, bit for bit (the white texel reads exactly 1), and they
    /// are most of the UI's triangles; the runs keep egui's paint order
    /// and cover every index once.
    #[test]
    fn plain_fills_drawn_without_the_tap_are_the_same_picture() {
        let renderer = roview_render::Renderer::new_headless().expect("an adapter");
        let gpu = renderer.device();
        let (device, queue) = gpu;
        let (primitives, deltas) = ui_frames();
        let mut pictures = Vec::new();
        for format in [
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureFormat::Rgba8UnormSrgb,
        ] {
            let draw = |solid_fills: bool| {
                painted(gpu, &target(device, format), |encoder, view| {
                    let mut p = EguiPainter::new(device, format);
                    p.solid_fills = solid_fills;
                    for d in &deltas {
                        for (id, set) in &d.set {
                            for delta in set {
                                p.update_texture(device, queue, *id, delta);
                            }
                        }
                    }
                    p.paint((device, queue, encoder), view, SIZE, 1.0, &primitives);
                })
            };
            pictures.push((format, draw(true), draw(false)));
        }
        deltas.into_iter().for_each(|mut d| d.clear());
        for (format, without_tap, with_tap) in pictures {
            assert!(without_tap == with_tap, "{format:?}: the pictures differ");
        }
        let (mut solid, mut all) = (0, 0);
        for p in &primitives {
            let egui::epaint::Primitive::Mesh(mesh) = &p.primitive else {
                continue;
            };
            let runs = solid_runs(mesh, mesh.texture_id == egui::TextureId::default());
            let mut at = 0;
            for (run, is_solid) in &runs {
                assert_eq!(run.start, at, "runs in order, without gaps");
                at = run.end;
                all += run.len();
                if *is_solid {
                    solid += run.len();
                }
            }
            assert_eq!(at as usize, mesh.indices.len());
        }
        assert!(solid * 2 > all, "plain fills {solid} of {all} indices");
    }

    /// The product's painter against egui's own (dithering off, so both
    /// are deterministic) on the same UI, into an 8-bit target and into an
    /// sRGB one: the same picture within a grey level or two, and the UI
    /// really drawn (a painter that drew nothing would match nothing).
    #[test]
    fn draws_what_eguis_own_painter_draws() {
        let renderer = match roview_render::Renderer::new_headless() {
            Ok(r) => r,
            Err(e) => panic!("no adapter for the painter test: {e}"),
        };
        let gpu = renderer.device();
        let (device, queue) = gpu;
        let (primitives, deltas) = ui_frames();
        let deltas = deltas;
        let ppp = 1.0;
        for format in [
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureFormat::Rgba8UnormSrgb,
        ] {
            let ours = painted(gpu, &target(device, format), |encoder, view| {
                let mut p = EguiPainter::new(device, format);
                for d in &deltas {
                    for (id, set) in &d.set {
                        for delta in set {
                            p.update_texture(device, queue, *id, delta);
                        }
                    }
                }
                p.paint((device, queue, encoder), view, SIZE, ppp, &primitives);
            });
            let reference = painted(gpu, &target(device, format), |encoder, view| {
                let options = egui_wgpu::RendererOptions {
                    dithering: false,
                    ..Default::default()
                };
                let mut r = egui_wgpu::Renderer::new(device, format, options);
                for d in &deltas {
                    for (id, set) in &d.set {
                        for delta in set {
                            r.update_texture(device, queue, *id, delta);
                        }
                    }
                }
                let screen = egui_wgpu::ScreenDescriptor {
                    size_in_pixels: [SIZE.0, SIZE.1],
                    pixels_per_point: ppp,
                };
                // egui's own buffers' commands go before the frame's.
                let extra = r.update_buffers(device, queue, encoder, &primitives, &screen);
                queue.submit(extra);
                let pass = overlay_pass(encoder, view);
                r.render(&mut pass.forget_lifetime(), &primitives, &screen);
            });
            let background = painted(gpu, &target(device, format), |_, _| {});
            let worst = ours
                .iter()
                .zip(&reference)
                .map(|(a, b)| a.abs_diff(*b))
                .max()
                .unwrap_or(0);
            let changed = ours
                .chunks_exact(4)
                .zip(background.chunks_exact(4))
                .filter(|(a, b)| a != b)
                .count();
            let share = changed as f64 / f64::from(SIZE.0 * SIZE.1);
            assert!(
                worst <= 2,
                "{format:?}: differs from egui's painter by {worst} levels"
            );
            assert!(
                share > 0.1,
                "{format:?}: only {share:.3} of the pixels show the UI"
            );
        }
        deltas.into_iter().for_each(|mut d| d.clear());
    }
}
