//! The renderer on a window: adapter chosen for the window's surface, and
//! one of two outputs. On a GPU, a swapchain in an sRGB format where the
//! surface has one, post writing straight into its texture. On a CPU
//! adapter, where the binary offers a `FrameSink` (a window system's
//! shared-memory image), the frame is drawn into one of two offscreen
//! textures by the same passes, read back and handed over as pixels while
//! the next is drawn (`present_pixels`): a software
//! driver's own swapchain may copy every frame through the display
//! connection (lavapipe on an X server without DRI3 pushes each frame
//! down the socket, 15–20 ms at 1280×720), where a frame read back and
//! put through shared memory costs a few. Either way `present_mirrored`
//! can hand a `Capture` a copy of the frame between the scene and the
//! overlay (the stream's picture where the window shows its camera:
//! `frame_serves_copy`). Takes any `wgpu::SurfaceTarget` (the binary gives
//! it a winit window); this crate knows no windowing.

use crate::capture::Capture;
use crate::passes::DisplayFrame;
use crate::renderer::{RenderError, Renderer};
use crate::resources::{Readback, texture_2d};
use crate::scene::RenderScene;

/// What drawing a frame came to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Presented {
    /// The frame was presented.
    Shown {
        /// Meshes drawn.
        meshes_drawn: usize,
    },
    /// The surface had no texture to give (occluded, timeout, outdated and
    /// now reconfigured): the frame was skipped.
    Skipped,
}

/// Something drawn over the scene in the same frame (the HUD): gets the
/// device, the queue, the frame's command encoder (it records its passes
/// there and does not submit: a frame is one submission), a view of the
/// frame's texture, its format (the non-sRGB twin of an sRGB texture, for
/// UI that encodes its own gamma) and size.
pub type Overlay<'a> = dyn FnMut(
        &wgpu::Device,
        &wgpu::Queue,
        &mut wgpu::CommandEncoder,
        &wgpu::TextureView,
        wgpu::TextureFormat,
        (u32, u32),
    ) + 'a;

/// A frame for another camera to take from the window's own, after the
/// scene and before the overlay (`Capture::request_copy`): the mirror
/// camera of the instructor's stream, where it sees what the window shows,
/// without drawing the scene twice.
pub struct MirrorCopy<'a> {
    /// The capture the copy goes into.
    pub capture: &'a mut Capture,
    /// Its size, px.
    pub size: (u32, u32),
    /// The caller's tag of the frame.
    pub tag: u64,
}

/// A mirror copy encoded into a frame, started (its buffer mapped) once
/// the frame is submitted.
struct EncodedCopy<'a> {
    capture: &'a mut Capture,
    slot: usize,
}

impl EncodedCopy<'_> {
    fn start(self) {
        self.capture.start_copy(self.slot);
    }
}

/// Whether a window's frame of `window_px` can be a `MirrorCopy` of
/// `copy_px`: the same shape (within 1%, so nothing is stretched or
/// cropped) and at least as large (a copy is never enlarged, which would
/// blur what a camera drawn at the copy's size shows sharp).
pub fn frame_serves_copy(window_px: (u32, u32), copy_px: (u32, u32)) -> bool {
    let aspect = |(w, h): (u32, u32)| f64::from(w) / f64::from(h.max(1));
    (aspect(window_px) / aspect(copy_px) - 1.0).abs() < 0.01
        && window_px.0 >= copy_px.0
        && window_px.1 >= copy_px.1
}

/// Puts finished frames on a window as pixels (for CPU adapters; see the
/// module's doc).
pub trait FrameSink {
    /// Shows one frame: `height` rows `stride_px` pixels apart of 8-bit
    /// sRGB BGRA (X's 24-bit TrueColor order in memory), of which the
    /// first `width` a row are the picture. Returns once the pixels are
    /// copied out (the rows are the renderer's mapped buffer).
    fn show(&mut self, bgra: &[u8], stride_px: u32, size: (u32, u32)) -> Result<(), String>;
}

/// The format of the frames a `FrameSink` gets.
const PIXELS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Bgra8UnormSrgb;

/// Where a window's frames go.
enum Output {
    /// The window's own swapchain.
    Surface {
        surface: wgpu::Surface<'static>,
        config: wgpu::SurfaceConfiguration,
    },
    /// Offscreen textures read back and handed to a sink, two in turn: a
    /// frame is read back and shown while the next one is drawn.
    Pixels {
        sink: Box<dyn FrameSink>,
        slots: [PixelSlot; 2],
        /// The slot drawn last and not yet shown, and its submission.
        pending: Option<(usize, wgpu::SubmissionIndex)>,
    },
}

/// One frame's offscreen texture and the buffer it is read back through
/// (kept: one of each a window size).
struct PixelSlot {
    texture: wgpu::Texture,
    readback: Readback,
}

impl PixelSlot {
    fn new(device: &wgpu::Device, (w, h): (u32, u32)) -> Self {
        let texture = texture_2d(
            device,
            "window pixels",
            (w, h),
            (PIXELS_FORMAT, &[PIXELS_FORMAT.remove_srgb_suffix()]),
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        Self {
            texture,
            readback: Readback::new(device, w, h, 4),
        }
    }
}

fn pixel_slots(device: &wgpu::Device, size: (u32, u32)) -> [PixelSlot; 2] {
    [PixelSlot::new(device, size), PixelSlot::new(device, size)]
}

/// A renderer presenting to a window.
pub struct WindowRenderer {
    /// The renderer (offscreen captures share its device and caches).
    pub renderer: Renderer,
    output: Output,
    size: (u32, u32),
    /// Read the next presented frame back (`read_next_frame`).
    read_next: bool,
    read: Option<DisplayFrame>,
}

impl WindowRenderer {
    /// Sets up the device on an adapter that can present to `target`, at
    /// `width × height` px, presenting through the window's swapchain.
    pub fn new(
        target: impl Into<wgpu::SurfaceTarget<'static>>,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        Self::with_pixel_sink(target, width, height, || None)
    }

    /// The same, but where the adapter turns out to be a CPU one and
    /// `pixel_sink` gives a sink, frames go to the sink as pixels instead
    /// of through the swapchain (see the module's doc). `pixel_sink` is
    /// called only for a CPU adapter.
    pub fn with_pixel_sink(
        target: impl Into<wgpu::SurfaceTarget<'static>>,
        width: u32,
        height: u32,
        pixel_sink: impl FnOnce() -> Option<Box<dyn FrameSink>>,
    ) -> Result<Self, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if std::env::var_os("WGPU_BACKEND").is_none() {
            desc.backends = wgpu::Backends::PRIMARY;
        }
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(target)
            .map_err(|e| RenderError::NoAdapter(format!("cannot make a window surface: {e}")))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface: Some(&surface),
            force_fallback_adapter: false,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let renderer = Renderer::from_adapter(&adapter)?;
        let size = (width.max(1), height.max(1));
        let sink = (adapter.get_info().device_type == wgpu::DeviceType::Cpu)
            .then(pixel_sink)
            .flatten();
        let output = match sink {
            Some(sink) => Output::Pixels {
                sink,
                slots: pixel_slots(&renderer.device, size),
                pending: None,
            },
            None => {
                let config = surface_config(&surface, &adapter, &renderer.device, size)?;
                Output::Surface { surface, config }
            }
        };
        Ok(Self {
            renderer,
            output,
            size,
            read_next: false,
            read: None,
        })
    }

    /// Frames to `sink` as pixels without a window (a front end that
    /// shows them itself, tests): the CPU adapter's path on any adapter,
    /// `width × height` px.
    pub fn with_sink_only(
        renderer: Renderer,
        width: u32,
        height: u32,
        sink: Box<dyn FrameSink>,
    ) -> Self {
        let size = (width.max(1), height.max(1));
        let output = Output::Pixels {
            slots: pixel_slots(&renderer.device, size),
            sink,
            pending: None,
        };
        Self {
            renderer,
            output,
            size,
            read_next: false,
            read: None,
        }
    }

    /// The frame's size, px.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The format the frame is drawn in (the swapchain's, or the pixels').
    pub fn format(&self) -> wgpu::TextureFormat {
        match &self.output {
            Output::Surface { config, .. } => config.format,
            Output::Pixels { .. } => PIXELS_FORMAT,
        }
    }

    /// Whether a `MirrorCopy` can be taken of the window's frames (their
    /// textures can be sampled: always where they go out as pixels; where
    /// the swapchain allows it otherwise).
    pub fn can_copy_frames(&self) -> bool {
        match &self.output {
            Output::Surface { config, .. } => {
                config.usage.contains(wgpu::TextureUsages::TEXTURE_BINDING)
            }
            Output::Pixels { .. } => true,
        }
    }

    /// Whether frames reach the window as pixels through a `FrameSink`.
    pub fn presents_pixels(&self) -> bool {
        matches!(self.output, Output::Pixels { .. })
    }

    /// Vertical sync on (frames wait for the display) or off (as fast as
    /// the device draws, where the surface allows it). Frames handed over
    /// as pixels are shown as they come: a window system's image has no
    /// vsync.
    pub fn set_vsync(&mut self, on: bool) {
        let mode = if on {
            wgpu::PresentMode::AutoVsync
        } else {
            wgpu::PresentMode::AutoNoVsync
        };
        if let Output::Surface { surface, config } = &mut self.output
            && config.present_mode != mode
        {
            config.present_mode = mode;
            surface.configure(&self.renderer.device, config);
        }
    }

    /// Follows the window's new size (zero sizes, a minimised window, are
    /// ignored).
    pub fn resize(&mut self, width: u32, height: u32) {
        if width == 0 || height == 0 || (width, height) == self.size() {
            return;
        }
        self.size = (width, height);
        match &mut self.output {
            Output::Surface { surface, config } => {
                config.width = width;
                config.height = height;
                surface.configure(&self.renderer.device, config);
            }
            Output::Pixels { slots, pending, .. } => {
                *slots = pixel_slots(&self.renderer.device, self.size);
                *pending = None;
            }
        }
    }

    /// Draws the scene (and the overlay over it) into the next frame and
    /// presents it.
    pub fn present(
        &mut self,
        scene: &RenderScene,
        overlay: Option<&mut Overlay<'_>>,
    ) -> Result<Presented, RenderError> {
        self.present_mirrored(scene, overlay, None)
    }

    /// The same, and `mirror` taken from the frame before the overlay
    /// (ignored where `can_copy_frames` is false).
    pub fn present_mirrored(
        &mut self,
        scene: &RenderScene,
        overlay: Option<&mut Overlay<'_>>,
        mirror: Option<MirrorCopy<'_>>,
    ) -> Result<Presented, RenderError> {
        let mirror = mirror.filter(|_| self.can_copy_frames());
        match &self.output {
            Output::Surface { .. } => self.present_to_surface(scene, overlay, mirror),
            Output::Pixels { .. } => self.present_pixels(scene, overlay, mirror),
        }
    }

    fn present_to_surface(
        &mut self,
        scene: &RenderScene,
        overlay: Option<&mut Overlay<'_>>,
        mirror: Option<MirrorCopy<'_>>,
    ) -> Result<Presented, RenderError> {
        let Output::Surface { surface, config } = &self.output else {
            unreachable!("called for the swapchain only");
        };
        let texture = match surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                surface.configure(&self.renderer.device, config);
                return Ok(Presented::Skipped);
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(Presented::Skipped);
            }
            other => {
                return Err(RenderError::Device(format!(
                    "the window surface failed: {other:?}"
                )));
            }
        };
        let overlay_format = config.view_formats.first().copied();
        let (encoder, meshes_drawn, copy) =
            self.draw(scene, (overlay, mirror), &texture.texture, overlay_format)?;
        self.submit(encoder, copy);
        if std::mem::take(&mut self.read_next) {
            self.read = Some(self.read_back(&texture.texture, meshes_drawn)?);
        }
        self.renderer.queue.present(texture);
        Ok(Presented::Shown { meshes_drawn })
    }

    /// Pixels, one frame behind: the frame is drawn, its copy into its
    /// slot's buffer encoded after it, all in one submission, and the frame
    /// drawn at the last call is shown meanwhile. A CPU adapter runs a
    /// submission on its own threads while the caller goes on, but starts a
    /// second only once the first is done (the queue's submissions wait on
    /// each other); so with the overlay and the copy in submissions of
    /// their own, each frame waited for its whole rasterisation and the
    /// next frame's sim, layout and the put ran with the rasteriser idle.
    /// The cost is one swapchain image's worth of latency. A frame asked
    /// for (`read_next_frame`) is shown at once, so it is the one the
    /// window holds when the call returns.
    fn present_pixels(
        &mut self,
        scene: &RenderScene,
        overlay: Option<&mut Overlay<'_>>,
        mirror: Option<MirrorCopy<'_>>,
    ) -> Result<Presented, RenderError> {
        let Output::Pixels { slots, pending, .. } = &mut self.output else {
            unreachable!("called for pixels only");
        };
        let earlier = pending.take();
        let now = earlier.as_ref().map_or(0, |(i, _)| 1 - i);
        let (texture, readback) = (slots[now].texture.clone(), slots[now].readback.clone());
        let (mut encoder, meshes_drawn, copy) = self.draw(
            scene,
            (overlay, mirror),
            &texture,
            Some(PIXELS_FORMAT.remove_srgb_suffix()),
        )?;
        readback.copy_from(&mut encoder, &texture);
        let submitted = self.submit(encoder, copy);
        if let Some((i, at)) = earlier {
            self.show_slot(i, at, false, meshes_drawn)?;
        }
        if std::mem::take(&mut self.read_next) {
            self.show_slot(now, submitted, true, meshes_drawn)?;
        } else if let Output::Pixels { pending, .. } = &mut self.output {
            *pending = Some((now, submitted));
        }
        Ok(Presented::Shown { meshes_drawn })
    }

    /// Maps slot `i`'s buffer once submission `at` is done, hands its rows
    /// to the sink (and keeps a copy where `read`), and unmaps it.
    fn show_slot(
        &mut self,
        i: usize,
        at: wgpu::SubmissionIndex,
        read: bool,
        meshes_drawn: usize,
    ) -> Result<(), RenderError> {
        let Output::Pixels { sink, slots, .. } = &mut self.output else {
            unreachable!("called for pixels only");
        };
        let readback = &slots[i].readback;
        let (size, stride_px) = (self.size, readback.row_bytes / 4);
        readback
            .map_wait(&self.renderer.device, Some(at))
            .map_err(RenderError::Readback)?;
        let (shown, rgba) = readback
            .with_mapped(|rows| {
                let rgba = read.then(|| rgba_of_bgra_rows(rows, stride_px, size));
                (sink.show(rows, stride_px, size), rgba)
            })
            .map_err(RenderError::Readback)?;
        shown.map_err(|e| RenderError::Device(format!("cannot show the frame: {e}")))?;
        if let Some(rgba) = rgba {
            self.read = Some(DisplayFrame {
                width: size.0,
                height: size.1,
                rgba,
                gpu_ms: None,
                gpu: None,
                meshes_drawn,
            });
        }
        Ok(())
    }

    /// Submits a frame's encoder and starts its mirror copy's readback.
    fn submit(
        &self,
        encoder: wgpu::CommandEncoder,
        copy: Option<EncodedCopy<'_>>,
    ) -> wgpu::SubmissionIndex {
        let submitted = self.renderer.queue.submit([encoder.finish()]);
        if let Some(c) = copy {
            c.start();
        }
        submitted
    }

    /// Encodes the scene into `texture` (in the output's format), the
    /// mirror's copy, and the overlay over it (through `overlay_format`,
    /// its non-sRGB view where it has one), in a new encoder. Returns the
    /// encoder, the meshes drawn and the mirror's copy, to start once the
    /// encoder is submitted.
    fn draw<'m>(
        &self,
        scene: &RenderScene,
        (overlay, mirror): (Option<&mut Overlay<'_>>, Option<MirrorCopy<'m>>),
        texture: &wgpu::Texture,
        overlay_format: Option<wgpu::TextureFormat>,
    ) -> Result<(wgpu::CommandEncoder, usize, Option<EncodedCopy<'m>>), RenderError> {
        let mut frame = self
            .renderer
            .device
            .create_command_encoder(&Default::default());
        let encoder = &mut frame;
        let format = self.format();
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(format),
            ..Default::default()
        });
        // The texture without its sRGB coding, where it has such a view:
        // the overlay's, and where the scene is enlarged, post's.
        let raw = overlay_format.map(|f| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                format: Some(f),
                ..Default::default()
            })
        });
        let (w, h) = self.size();
        let meshes_drawn =
            self.renderer
                .encode_to_view(encoder, scene, (&view, format, raw.as_ref()), w, h);
        let copy = match mirror {
            Some(m) => m
                .capture
                .encode_copy(&self.renderer, encoder, texture, m.size, m.tag)?
                .map(|slot| EncodedCopy {
                    capture: m.capture,
                    slot,
                }),
            None => None,
        };
        if let Some(draw) = overlay {
            draw(
                &self.renderer.device,
                &self.renderer.queue,
                encoder,
                raw.as_ref().unwrap_or(&view),
                overlay_format.unwrap_or(format),
                (w, h),
            );
        }
        Ok((frame, meshes_drawn, copy))
    }

    /// Asks for the next presented frame to be read back (what the window
    /// really showed); `take_read_frame` hands it over. Fails if the
    /// swapchain cannot be copied from.
    pub fn read_next_frame(&mut self) -> Result<(), RenderError> {
        if let Output::Surface { config, .. } = &self.output
            && !config.usage.contains(wgpu::TextureUsages::COPY_SRC)
        {
            return Err(RenderError::Readback(
                "this window surface cannot be copied from".into(),
            ));
        }
        self.read_next = true;
        Ok(())
    }

    /// The frame `read_next_frame` asked for, once presented (RGBA, sRGB).
    pub fn take_read_frame(&mut self) -> Option<DisplayFrame> {
        self.read.take()
    }

    fn read_back(
        &self,
        texture: &wgpu::Texture,
        meshes_drawn: usize,
    ) -> Result<DisplayFrame, RenderError> {
        let device = &self.renderer.device;
        let mut encoder = device.create_command_encoder(&Default::default());
        let readback = Readback::encode(device, &mut encoder, texture, 4);
        self.renderer.queue.submit([encoder.finish()]);
        let mut rgba = readback.wait_rows(device).map_err(RenderError::Readback)?;
        if matches!(
            self.format(),
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        ) {
            for px in rgba.chunks_exact_mut(4) {
                px.swap(0, 2);
            }
        }
        let (width, height) = self.size();
        Ok(DisplayFrame {
            width,
            height,
            rgba,
            gpu_ms: None,
            gpu: None,
            meshes_drawn,
        })
    }

    /// The same view rendered offscreen at the window's size and read back
    /// (HUD-free snapshots).
    pub fn snapshot(&self, scene: &RenderScene) -> Result<DisplayFrame, RenderError> {
        let (w, h) = self.size();
        self.renderer.render_display(scene, w, h)
    }
}

/// The swapchain's configuration for `size`: an sRGB format where the
/// surface has one, copyable where it allows (screenshots of what was
/// really presented), and a non-sRGB view for the overlay.
fn surface_config(
    surface: &wgpu::Surface<'static>,
    adapter: &wgpu::Adapter,
    device: &wgpu::Device,
    (width, height): (u32, u32),
) -> Result<wgpu::SurfaceConfiguration, RenderError> {
    let caps = surface.get_capabilities(adapter);
    let format = caps
        .formats
        .iter()
        .copied()
        .find(|f| f.is_srgb())
        .or(caps.formats.first().copied())
        .ok_or_else(|| RenderError::NoAdapter("the surface offers no format".into()))?;
    let mut config = surface
        .get_default_config(adapter, width, height)
        .ok_or_else(|| RenderError::NoAdapter("the surface does not suit the adapter".into()))?;
    config.format = format;
    if caps.usages.contains(wgpu::TextureUsages::COPY_SRC) {
        config.usage |= wgpu::TextureUsages::COPY_SRC;
    }
    // Sampled for the stream's mirror copy (`MirrorCopy`) where allowed.
    if caps.usages.contains(wgpu::TextureUsages::TEXTURE_BINDING) {
        config.usage |= wgpu::TextureUsages::TEXTURE_BINDING;
    }
    // The overlay (egui) writes gamma-encoded colours itself, so it draws
    // through a non-sRGB view of the same texture.
    let linear = format.remove_srgb_suffix();
    if linear != format {
        config.view_formats = vec![linear];
    }
    config.present_mode = wgpu::PresentMode::AutoVsync;
    config.desired_maximum_frame_latency = 2;
    surface.configure(device, &config);
    Ok(config)
}

/// Tight RGBA rows from BGRA rows `stride_px` apart.
fn rgba_of_bgra_rows(rows: &[u8], stride_px: u32, (w, h): (u32, u32)) -> Vec<u8> {
    let mut out = Vec::with_capacity((w * h * 4) as usize);
    for row in rows.chunks_exact(stride_px as usize * 4).take(h as usize) {
        for px in row[..w as usize * 4].chunks_exact(4) {
            out.extend_from_slice(&[px[2], px[1], px[0], px[3]]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_window_frame_serves_a_copy_of_its_shape_no_larger() {
        assert!(frame_serves_copy((1280, 720), (960, 540)));
        assert!(frame_serves_copy((1920, 1080), (960, 540)));
        assert!(frame_serves_copy((960, 540), (960, 540)));
        // A window a pixel off 16:9 still serves.
        assert!(frame_serves_copy((1280, 721), (960, 540)));
        // Another shape, or smaller than the copy: drawn for it instead.
        assert!(!frame_serves_copy((1000, 700), (960, 540)));
        assert!(!frame_serves_copy((1280, 720), (1920, 1080)));
        assert!(!frame_serves_copy((640, 480), (640, 360)));
    }

    #[test]
    fn bgra_rows_with_padding_become_tight_rgba() {
        // Two rows of two pixels, each row padded to three pixels.
        let rows = [
            1, 2, 3, 4, 5, 6, 7, 8, 0, 0, 0, 0, //
            9, 10, 11, 12, 13, 14, 15, 16, 0, 0, 0, 0,
        ];
        assert_eq!(
            rgba_of_bgra_rows(&rows, 3, (2, 2)),
            vec![3, 2, 1, 4, 7, 6, 5, 8, 11, 10, 9, 12, 15, 14, 13, 16]
        );
    }
}
