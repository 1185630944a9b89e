//! The renderer on a window's surface: adapter chosen for the surface, a
//! swapchain in an sRGB format where the surface has one, resizing, and
//! the frame drawn through the same passes as offscreen with post writing
//! straight into the swapchain texture. Takes any `wgpu::SurfaceTarget`
//! (the binary gives it a winit window); this crate knows no windowing.

use crate::passes::DisplayFrame;
use crate::renderer::{RenderError, Renderer};
use crate::resources::Readback;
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
/// device, the queue, a view of the swapchain texture, its format (the
/// non-sRGB twin of an sRGB swapchain, for UI that encodes its own gamma)
/// and size.
pub type Overlay<'a> = dyn FnMut(&wgpu::Device, &wgpu::Queue, &wgpu::TextureView, wgpu::TextureFormat, (u32, u32))
    + 'a;

/// A renderer presenting to a window.
pub struct WindowRenderer {
    /// The renderer (offscreen captures share its device and caches).
    pub renderer: Renderer,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// Read the next presented frame back (`read_next_frame`).
    read_next: bool,
    read: Option<DisplayFrame>,
}

impl WindowRenderer {
    /// Sets up the device on an adapter that can present to `target`, at
    /// `width × height` px.
    pub fn new(
        target: impl Into<wgpu::SurfaceTarget<'static>>,
        width: u32,
        height: u32,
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
        let caps = surface.get_capabilities(&adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .or(caps.formats.first().copied())
            .ok_or_else(|| RenderError::NoAdapter("the surface offers no format".into()))?;
        let mut config = surface
            .get_default_config(&adapter, width.max(1), height.max(1))
            .ok_or_else(|| {
                RenderError::NoAdapter("the surface does not suit the adapter".into())
            })?;
        config.format = format;
        // Copyable where the surface allows, for screenshots of what was
        // really presented.
        if caps.usages.contains(wgpu::TextureUsages::COPY_SRC) {
            config.usage |= wgpu::TextureUsages::COPY_SRC;
        }
        // The overlay (egui) writes gamma-encoded colours itself, so it
        // draws through a non-sRGB view of the same texture.
        let linear = format.remove_srgb_suffix();
        if linear != format {
            config.view_formats = vec![linear];
        }
        config.present_mode = wgpu::PresentMode::AutoVsync;
        config.desired_maximum_frame_latency = 2;
        surface.configure(&renderer.device, &config);
        Ok(Self {
            renderer,
            surface,
            config,
            read_next: false,
            read: None,
        })
    }

    /// The swapchain's size, px.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// The swapchain's format.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.config.format
    }

    /// Vertical sync on (frames wait for the display) or off (as fast as
    /// the device draws, where the surface allows it).
    pub fn set_vsync(&mut self, on: bool) {
        let mode = if on {
            wgpu::PresentMode::AutoVsync
        } else {
            wgpu::PresentMode::AutoNoVsync
        };
        if self.config.present_mode != mode {
            self.config.present_mode = mode;
            self.surface.configure(&self.renderer.device, &self.config);
        }
    }

    /// Follows the window's new size (zero sizes, a minimised window, are
    /// ignored).
    pub fn resize(&mut self, width: u32, height: u32) {
        if width == 0 || height == 0 || (width, height) == self.size() {
            return;
        }
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&self.renderer.device, &self.config);
    }

    /// Draws the scene (and the overlay over it) into the next swapchain
    /// texture and presents it.
    pub fn present(
        &mut self,
        scene: &RenderScene,
        overlay: Option<&mut Overlay<'_>>,
    ) -> Result<Presented, RenderError> {
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.renderer.device, &self.config);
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
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.config.format),
            ..Default::default()
        });
        let (w, h) = self.size();
        let meshes_drawn = self
            .renderer
            .render_to_view(scene, &view, self.config.format, w, h);
        if let Some(draw) = overlay {
            let format = self
                .config
                .view_formats
                .first()
                .copied()
                .unwrap_or(self.config.format);
            let overlay_view = texture.texture.create_view(&wgpu::TextureViewDescriptor {
                format: Some(format),
                ..Default::default()
            });
            draw(
                &self.renderer.device,
                &self.renderer.queue,
                &overlay_view,
                format,
                (w, h),
            );
        }
        if std::mem::take(&mut self.read_next) {
            self.read = Some(self.read_back(&texture.texture, meshes_drawn)?);
        }
        self.renderer.queue.present(texture);
        Ok(Presented::Shown { meshes_drawn })
    }

    /// Asks for the next presented frame to be read back from the
    /// swapchain itself (what the window really showed); `take_read_frame`
    /// hands it over. Fails if the surface cannot be copied from.
    pub fn read_next_frame(&mut self) -> Result<(), RenderError> {
        if !self.config.usage.contains(wgpu::TextureUsages::COPY_SRC) {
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
            self.config.format,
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
