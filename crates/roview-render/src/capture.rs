//! Asynchronous, double-buffered readback of offscreen frames: the mirror
//! camera the instructor's stream shows, and HUD-free snapshots. A request
//! renders into a free slot (or resamples a frame already drawn, the
//! window's before its HUD, where it shows the same camera) and maps it in
//! the background; `poll` never waits, and hands over the newest finished
//! frame. With both slots still
//! in flight a request is skipped: latest-frame semantics, the caller's
//! loop is never stalled by the GPU or the readback.

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

use crate::layout::{bind_sampler, bind_view, sampler_entry, texture_2d, texture_entry};
use crate::passes::PostTo;
use crate::renderer::{RenderError, Renderer};
use crate::resources::Readback;
use crate::scene::RenderScene;

/// The resampling pass (`shaders/resample.wgsl`, standalone).
const RESAMPLE_WGSL: &str = include_str!("../../../shaders/resample.wgsl");

const PENDING: u8 = 0;
const MAPPED: u8 = 1;
const FAILED: u8 = 2;

/// A frame the capture read back.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CapturedFrame {
    /// The caller's tag of the request (a frame or step number).
    pub tag: u64,
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// 8-bit sRGB RGBA after post, row-major from the top.
    pub rgba: Vec<u8>,
}

struct Slot {
    readback: Readback,
    width: u32,
    height: u32,
    /// What a copied frame (`request_copy`) is resampled into, made on
    /// first use: its format and texture.
    resampled: Option<(wgpu::TextureFormat, wgpu::Texture)>,
    /// The request in flight in this slot: its tag and map state.
    in_flight: Option<(u64, Arc<AtomicU8>)>,
}

/// Two readback slots for one offscreen camera.
#[derive(Default)]
pub struct Capture {
    slots: Vec<Slot>,
    resampler: Option<Resampler>,
}

/// Slots in the ring: one being mapped while the next renders.
const SLOTS: usize = 2;

impl Capture {
    /// An idle capture.
    pub fn new() -> Self {
        Self::default()
    }

    /// Renders `scene` at `width × height` (the product's display path:
    /// the quality's render scale, post) into a free slot and starts its
    /// readback. Returns `false`, doing nothing, when both slots are still
    /// in flight.
    pub fn request(
        &mut self,
        renderer: &Renderer,
        scene: &RenderScene,
        width: u32,
        height: u32,
        tag: u64,
    ) -> Result<bool, RenderError> {
        let device = &renderer.device;
        let Some(index) = self.free_slot(device, (width, height)) else {
            return Ok(false);
        };
        let slot = &mut self.slots[index];
        let mut res = renderer.res.lock().unwrap_or_else(|p| p.into_inner());
        let key = renderer.display_key(scene, width, height);
        let mut encoder = device.create_command_encoder(&Default::default());
        renderer.encode(&mut res, &mut encoder, scene, key, PostTo::Offscreen, false);
        slot.readback
            .copy_from(&mut encoder, &res.targets(key).display);
        // Submitted before the lock is let go: the frame's uniforms were
        // written to the renderer's one set of buffers, which the next
        // render call rewrites.
        renderer.queue.submit([encoder.finish()]);
        drop(res);
        slot.in_flight = Some((tag, Arc::new(AtomicU8::new(PENDING))));
        slot.start_map();
        Ok(true)
    }

    /// Resamples `frame`, a finished frame of the product's display path
    /// (a window's, before its HUD is drawn; it must allow
    /// `TEXTURE_BINDING`), to `width × height` into a free slot and
    /// starts its readback: the mirror camera without drawing the scene
    /// again, where it sees what the window shows. Encoded and submitted
    /// at once, so whatever is drawn into `frame` after this call is not
    /// in it. Returns `false`, doing nothing, when both slots are still in
    /// flight.
    pub fn request_copy(
        &mut self,
        renderer: &Renderer,
        frame: &wgpu::Texture,
        size: (u32, u32),
        tag: u64,
    ) -> Result<bool, RenderError> {
        let mut encoder = renderer.device.create_command_encoder(&Default::default());
        let Some(slot) = self.encode_copy(renderer, &mut encoder, frame, size, tag)? else {
            return Ok(false);
        };
        renderer.queue.submit([encoder.finish()]);
        self.start_copy(slot);
        Ok(true)
    }

    /// The same into `encoder`, taking whatever `frame` holds at that
    /// point of it: returns the slot, in flight from now, for
    /// `start_copy` once the encoder is submitted (`None` when both slots
    /// are busy).
    pub fn encode_copy(
        &mut self,
        renderer: &Renderer,
        encoder: &mut wgpu::CommandEncoder,
        frame: &wgpu::Texture,
        (width, height): (u32, u32),
        tag: u64,
    ) -> Result<Option<usize>, RenderError> {
        let device = &renderer.device;
        let Some(index) = self.free_slot(device, (width, height)) else {
            return Ok(None);
        };
        // The frame's own encoding: sRGB frames are filtered in linear
        // light and encoded again on store; a plain 8-bit one is copied as
        // it is.
        let format = if frame.format().is_srgb() {
            wgpu::TextureFormat::Rgba8UnormSrgb
        } else {
            wgpu::TextureFormat::Rgba8Unorm
        };
        let resampler = self.resampler.get_or_insert_with(|| Resampler::new(device));
        let slot = &mut self.slots[index];
        let target = match &slot.resampled {
            Some((f, t)) if *f == format && t.size() == frame_size(width, height) => t,
            _ => {
                let t = texture_2d(
                    device,
                    "mirror copy",
                    (width, height),
                    (format, &[]),
                    wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                );
                &slot.resampled.insert((format, t)).1
            }
        };
        resampler.encode(renderer, encoder, frame, target);
        slot.readback.copy_from(encoder, target);
        slot.in_flight = Some((tag, Arc::new(AtomicU8::new(PENDING))));
        Ok(Some(index))
    }

    /// Starts mapping the readback of `slot` (from `encode_copy`, its
    /// encoder submitted).
    pub fn start_copy(&mut self, slot: usize) {
        if let Some(s) = self.slots.get_mut(slot) {
            s.start_map();
        }
    }

    /// A slot with nothing in flight, its readback sized for `size`; the
    /// second is made on first need. `None` when both are busy.
    fn free_slot(&mut self, device: &wgpu::Device, (width, height): (u32, u32)) -> Option<usize> {
        let free = self.slots.iter().position(|s| s.in_flight.is_none());
        let index = match free {
            Some(i) => i,
            None if self.slots.len() < SLOTS => {
                self.slots.push(Slot {
                    readback: Readback::new(device, width, height, 4),
                    width,
                    height,
                    resampled: None,
                    in_flight: None,
                });
                self.slots.len() - 1
            }
            None => return None,
        };
        let slot = &mut self.slots[index];
        if (slot.width, slot.height) != (width, height) {
            slot.readback = Readback::new(device, width, height, 4);
            (slot.width, slot.height) = (width, height);
        }
        Some(index)
    }

    /// The newest frame whose readback has finished, without waiting;
    /// older finished ones are dropped.
    pub fn poll(&mut self, renderer: &Renderer) -> Result<Option<CapturedFrame>, RenderError> {
        renderer
            .device
            .poll(wgpu::PollType::Poll)
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        self.collect()
    }

    /// Waits for every request in flight and returns the newest frame (the
    /// end of a headless run).
    pub fn wait(&mut self, renderer: &Renderer) -> Result<Option<CapturedFrame>, RenderError> {
        renderer
            .device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        self.collect()
    }

    /// Requests in flight now.
    pub fn in_flight(&self) -> usize {
        self.slots.iter().filter(|s| s.in_flight.is_some()).count()
    }

    fn collect(&mut self) -> Result<Option<CapturedFrame>, RenderError> {
        let mut newest: Option<CapturedFrame> = None;
        let mut failure = None;
        for slot in &mut self.slots {
            let Some((tag, state)) = &slot.in_flight else {
                continue;
            };
            match state.load(Ordering::Acquire) {
                PENDING => continue,
                MAPPED => {
                    let rows = slot.readback.rows().map_err(RenderError::Readback);
                    slot.readback.buffer.unmap();
                    match rows {
                        Ok(rgba) if newest.as_ref().is_none_or(|n| n.tag < *tag) => {
                            newest = Some(CapturedFrame {
                                tag: *tag,
                                width: slot.width,
                                height: slot.height,
                                rgba,
                            });
                        }
                        Ok(_) => {}
                        Err(e) => failure = Some(e),
                    }
                }
                _ => failure = Some(RenderError::Readback("mapping failed".into())),
            }
            slot.in_flight = None;
        }
        match (newest, failure) {
            (Some(frame), _) => Ok(Some(frame)),
            (None, Some(e)) => Err(e),
            (None, None) => Ok(None),
        }
    }
}

impl Slot {
    /// Starts mapping the slot's readback (submitted already, in flight
    /// since it was encoded).
    fn start_map(&mut self) {
        let Some((_, state)) = &self.in_flight else {
            return;
        };
        let signal = state.clone();
        self.readback
            .buffer
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |result| {
                let v = if result.is_ok() { MAPPED } else { FAILED };
                signal.store(v, Ordering::Release);
            });
    }
}

fn frame_size(width: u32, height: u32) -> wgpu::Extent3d {
    wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    }
}

/// The resampling pass of `request_copy` (`shaders/resample.wgsl`): its
/// layout and a pipeline per target format, made on first use.
struct Resampler {
    module: wgpu::ShaderModule,
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    pipelines: Vec<(wgpu::TextureFormat, wgpu::RenderPipeline)>,
}

impl Resampler {
    fn new(device: &wgpu::Device) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("resample.wgsl"),
            source: wgpu::ShaderSource::Wgsl(RESAMPLE_WGSL.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("resample"),
            entries: &[
                texture_entry(0, wgpu::TextureViewDimension::D2, true),
                sampler_entry(1),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("resample"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        Self {
            module,
            layout,
            pipeline_layout,
            pipelines: Vec::new(),
        }
    }

    /// Encodes `frame` resampled over the whole of `target`.
    fn encode(
        &mut self,
        renderer: &Renderer,
        encoder: &mut wgpu::CommandEncoder,
        frame: &wgpu::Texture,
        target: &wgpu::Texture,
    ) {
        let device = &renderer.device;
        let format = target.format();
        if !self.pipelines.iter().any(|(f, _)| *f == format) {
            let pipeline = self.pipeline(device, format);
            self.pipelines.push((format, pipeline));
        }
        let Some((_, pipeline)) = self.pipelines.iter().find(|(f, _)| *f == format) else {
            return;
        };
        let source = frame.create_view(&Default::default());
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("resample"),
            layout: &self.layout,
            entries: &[
                bind_view(0, &source),
                bind_sampler(1, &renderer.linear_sampler),
            ],
        });
        let view = target.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("resample"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.draw(0..3, 0..1);
    }

    fn pipeline(&self, device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("resample"),
            layout: Some(&self.pipeline_layout),
            vertex: wgpu::VertexState {
                module: &self.module,
                entry_point: Some("vs_resample"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &self.module,
                entry_point: Some("fs_resample"),
                compilation_options: Default::default(),
                targets: &[Some(format.into())],
            }),
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        })
    }
}
