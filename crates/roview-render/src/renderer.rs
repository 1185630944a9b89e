//! The wgpu device, the scene pipeline and offscreen capture with readback.

use glam::Vec3;
use roview_ocean::WaterOptics;
use wgpu::util::DeviceExt;

use crate::scene::{RenderScene, View};

/// WGSL shared by every pass (`shaders/common.wgsl`), prepended to each.
pub const COMMON_WGSL: &str = include_str!("../../../shaders/common.wgsl");
/// The scene pass (`shaders/scene.wgsl`).
pub const SCENE_WGSL: &str = include_str!("../../../shaders/scene.wgsl");
/// The sea surface pass (`shaders/surface.wgsl`).
pub const SURFACE_WGSL: &str = include_str!("../../../shaders/surface.wgsl");
/// The side lamps' shadow pass (`shaders/shadow.wgsl`, standalone).
pub const SHADOW_WGSL: &str = include_str!("../../../shaders/shadow.wgsl");

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SideLampUniform {
    view_proj: [[f32; 4]; 4],
    position: [f32; 4],
    axis: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct LampsUniform {
    side: [SideLampUniform; 2],
    quality: [f32; 4],
    scattering: [f32; 4],
}

/// The post pass (`shaders/post.wgsl`, standalone).
pub const POST_WGSL: &str = include_str!("../../../shaders/post.wgsl");
/// Display format the post pass writes.
const DISPLAY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Post defaults: a slight blur, faint grain, a soft vignette, the full grade.
const POST_BLUR: f32 = 0.25;
const POST_GRAIN: f32 = 0.02;
const POST_VIGNETTE: f32 = 0.35;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct PostUniform {
    params: [f32; 4],
    extra: [f32; 4],
}

/// The marine snow pass (`shaders/snow.wgsl`).
pub const SNOW_WGSL: &str = include_str!("../../../shaders/snow.wgsl");

/// Half-size of the box of marine snow round the camera, m.
const SNOW_BOX_HALF_M: f32 = 4.0;
/// Specks in that box in the clearest water; turbid water holds up to
/// seven times as many.
const SNOW_SPECKS_CLEAR: u32 = 1500;
/// Radius of a speck, m (0.5–1.5× this).
const SNOW_SPECK_RADIUS_M: f32 = 0.004;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SnowUniform {
    drift: [f32; 4],
    size: [f32; 4],
}

/// Half-extent of the drawn sea surface round the camera, m, and its grid
/// spacing: 0.5 m keeps the triangles within a millimetre of the analytic
/// Gerstner surface for the shortest preset wave (6 m).
const SURFACE_HALF_EXTENT_M: f32 = 40.0;
const SURFACE_SPACING_M: f32 = 0.5;
/// Most swell components the surface pass takes.
const MAX_WAVES: usize = 4;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct WavesUniform {
    info: [f32; 4],
    shape: [[f32; 4]; MAX_WAVES],
    direction: [[f32; 4]; MAX_WAVES],
    sky: [f32; 4],
}

/// What can go wrong setting up or drawing.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter (no GPU and no software Vulkan such as lavapipe).
    #[error("no graphics adapter: {0} (install mesa-vulkan-drivers for software Vulkan)")]
    NoAdapter(String),
    /// The device could not be created.
    #[error("cannot create the graphics device: {0}")]
    Device(String),
    /// Reading the frame back failed.
    #[error("cannot read the frame back: {0}")]
    Readback(String),
}

/// A rendered frame in linear light, read back to the CPU.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// Linear RGBA per pixel, row-major from the top.
    pub radiance: Vec<[f32; 4]>,
    /// Range of the view ray to the first surface, m (0 where nothing).
    pub range_m: Vec<f32>,
    /// The post-processed display image, 8-bit sRGB RGBA, when the scene
    /// asked for post.
    pub display: Option<Vec<u8>>,
    /// Meshes drawn (after range-limited culling).
    pub meshes_drawn: usize,
}

impl Frame {
    /// 8-bit sRGB RGBA with a simple exposure (Reinhard on `exposure × L`).
    pub fn to_srgb8(&self, exposure: f32) -> Vec<u8> {
        let encode = |x: f32| {
            let x = x * exposure;
            let x = x / (1.0 + x);
            let s = if x <= 0.003_130_8 {
                12.92 * x
            } else {
                1.055 * x.powf(1.0 / 2.4) - 0.055
            };
            (s.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
        };
        self.radiance
            .iter()
            .flat_map(|p| [encode(p[0]), encode(p[1]), encode(p[2]), 255])
            .collect()
    }

    /// The fouling mask as 8-bit RGB: 255 where the channel is set.
    pub fn to_mask8(&self) -> Vec<u8> {
        self.radiance
            .iter()
            .flat_map(|p| {
                [p[0], p[1], p[2]]
                    .map(|c| if c > 0.5 { 255 } else { 0 })
                    .into_iter()
                    .chain([255])
            })
            .collect()
    }

    /// The range in centimetres, 16-bit (0 where nothing is hit).
    pub fn to_range_cm(&self) -> Vec<u16> {
        self.range_m
            .iter()
            .map(|r| (r * 100.0).round().clamp(0.0, 65535.0) as u16)
            .collect()
    }

    /// Linear radiance at a pixel.
    pub fn at(&self, x: u32, y: u32) -> [f32; 4] {
        self.radiance[(y * self.width + x) as usize]
    }
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct FrameUniform {
    view_proj: [[f32; 4]; 4],
    inv_view_proj: [[f32; 4]; 4],
    camera: [f32; 4],
    attenuation: [f32; 4],
    veil: [f32; 4],
    diffuse: [f32; 4],
    lamp_position: [f32; 4],
    lamp_axis: [f32; 4],
    fouling: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
    attributes: [f32; 2],
}

const RADIANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
const RANGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Macrofouling threshold of the shader's growth field for a Level of
/// Fouling: the share of the underwater hull whose growth exceeds it is
/// the macrofouling cover. Calibrated on the shipped hulls (the
/// `fouling_sweep` example measures it) to the middle of the Floerl
/// et al. (2005) bands, 1–5, 6–15, 16–40 and 41–100% for LoF 2–5; above
/// 1 means none (LoF 0 clean, LoF 1 slime only). Niches and the keel-ward
/// bias of the field raise the cover there.
pub fn macrofouling_threshold(lof: u8) -> f32 {
    match lof {
        0 | 1 => 2.0,
        2 => 0.85,
        3 => 0.72,
        4 => 0.60,
        _ => 0.36,
    }
}

/// The renderer: device, queue and the scene pipeline.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: wgpu::RenderPipeline,
    unlit_pipeline: wgpu::RenderPipeline,
    bind_layout: wgpu::BindGroupLayout,
    surface_pipeline: wgpu::RenderPipeline,
    surface_layout: wgpu::BindGroupLayout,
    snow_pipeline: wgpu::RenderPipeline,
    backdrop_pipeline: wgpu::RenderPipeline,
    unlit_backdrop_pipeline: wgpu::RenderPipeline,
    post_pipeline: wgpu::RenderPipeline,
    post_layout: wgpu::BindGroupLayout,
    lamps_layout: wgpu::BindGroupLayout,
    shadow_pipeline: wgpu::RenderPipeline,
    shadow_view_layout: wgpu::BindGroupLayout,
    shadow_sampler: wgpu::Sampler,
    /// The adapter's name, for reports ("llvmpipe" on lavapipe).
    pub adapter_name: String,
    /// When the shaders in the source tree were last loaded (debug reload).
    shaders_loaded_at: Option<std::time::SystemTime>,
}

impl Renderer {
    /// A renderer without a window, on any adapter (a CPU one such as
    /// lavapipe is fine).
    pub fn new_headless() -> Result<Self, RenderError> {
        // Vulkan, Metal or DX12 unless WGPU_BACKEND says otherwise: the GL
        // backend would probe EGL and complain on headless machines.
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if std::env::var_os("WGPU_BACKEND").is_none() {
            desc.backends = wgpu::Backends::PRIMARY;
        }
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface: None,
            force_fallback_adapter: false,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let adapter_name = adapter.get_info().name;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("roview"),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Self::build(
            device,
            queue,
            adapter_name,
            &ShaderSources::embedded(),
        ))
    }

    /// Builds every layout and pipeline on a device from shader sources.
    fn build(
        device: wgpu::Device,
        queue: wgpu::Queue,
        adapter_name: String,
        src: &ShaderSources,
    ) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(format!("{}\n{}", src.common, src.scene).into()),
        });
        let post_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("post.wgsl"),
            source: wgpu::ShaderSource::Wgsl(src.post.as_str().into()),
        });
        let snow_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("snow.wgsl"),
            source: wgpu::ShaderSource::Wgsl(format!("{}\n{}", src.common, src.snow).into()),
        });
        let surface_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("surface.wgsl"),
            source: wgpu::ShaderSource::Wgsl(format!("{}\n{}", src.common, src.surface).into()),
        });
        let uniform_entry = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[uniform_entry(0)],
        });
        let surface_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("surface"),
            entries: &[uniform_entry(0), uniform_entry(1)],
        });
        let surface_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("surface"),
                bind_group_layouts: &[Some(&surface_layout)],
                immediate_size: 0,
            });
        let lamps_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lamps"),
            entries: &[
                uniform_entry(0),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2Array,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
            ],
        });
        let shadow_view_layout =
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("shadow view"),
                entries: &[uniform_entry(0)],
            });
        let shadow_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shadow.wgsl"),
            source: wgpu::ShaderSource::Wgsl(src.shadow.as_str().into()),
        });
        let shadow_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow"),
                bind_group_layouts: &[Some(&shadow_view_layout)],
                immediate_size: 0,
            });
        let position_only = [wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x3,
            offset: 0,
            shader_location: 0,
        }];
        let shadow_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadow"),
            layout: Some(&shadow_pipeline_layout),
            vertex: wgpu::VertexState {
                module: &shadow_module,
                entry_point: Some("vs_shadow"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &position_only,
                })],
            },
            primitive: Default::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: None,
            multiview_mask: None,
            cache: None,
        });
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&bind_layout), Some(&lamps_layout)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];
        let pipeline = mesh_pipeline(
            &device,
            "scene",
            &layout,
            &module,
            ("vs_main", "fs_main"),
            &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
            &[],
        );
        let unlit_pipeline = mesh_pipeline(
            &device,
            "scene (lights off)",
            &layout,
            &module,
            ("vs_main", "fs_main"),
            &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
            &[("LIT", 0.0)],
        );
        let backdrop = |constants: &[(&str, f64)]| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("backdrop"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_backdrop"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants,
                        ..Default::default()
                    },
                    buffers: &[],
                },
                primitive: Default::default(),
                // Only where nothing nearer was drawn.
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_backdrop"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants,
                        ..Default::default()
                    },
                    targets: &[Some(RADIANCE_FORMAT.into()), Some(RANGE_FORMAT.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let backdrop_pipeline = backdrop(&[]);
        let unlit_backdrop_pipeline = backdrop(&[("LIT", 0.0)]);
        let rest = wgpu::vertex_attr_array![0 => Float32x2];
        let surface_pipeline = mesh_pipeline(
            &device,
            "surface",
            &surface_pipeline_layout,
            &surface_module,
            ("vs_surface", "fs_surface"),
            &[Some(wgpu::VertexBufferLayout {
                array_stride: 8,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &rest,
            })],
            &[],
        );
        let post_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                uniform_entry(1),
            ],
        });
        let post_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("post"),
            bind_group_layouts: &[Some(&post_layout)],
            immediate_size: 0,
        });
        let post_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("post"),
            layout: Some(&post_pipeline_layout),
            vertex: wgpu::VertexState {
                module: &post_module,
                entry_point: Some("vs_post"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &post_module,
                entry_point: Some("fs_post"),
                compilation_options: Default::default(),
                targets: &[Some(DISPLAY_FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        // The snow pass shares the surface pass's two-uniform layout.
        let snow_pipeline = mesh_pipeline(
            &device,
            "snow",
            &surface_pipeline_layout,
            &snow_module,
            ("vs_snow", "fs_snow"),
            &[],
            &[],
        );
        Self {
            device,
            queue,
            pipeline,
            unlit_pipeline,
            bind_layout,
            surface_pipeline,
            surface_layout,
            snow_pipeline,
            backdrop_pipeline,
            unlit_backdrop_pipeline,
            post_pipeline,
            post_layout,
            lamps_layout,
            shadow_pipeline,
            shadow_view_layout,
            shadow_sampler,
            adapter_name,
            shaders_loaded_at: None,
        }
    }

    fn uniform(scene: &RenderScene, width: u32, height: u32) -> FrameUniform {
        let aspect = width as f32 / height as f32;
        let c = &scene.camera;
        let view = glam::camera::rh::view::look_to_mat4(c.position, c.forward.normalize(), c.up);
        // Depth 0..1 (wgpu's clip convention, as DirectX's).
        let proj = glam::camera::rh::proj::directx::perspective(
            c.fov_y_deg.to_radians(),
            aspect,
            0.05,
            2000.0,
        );
        let w = &scene.water;
        let depth = (scene.sea_level_y - c.position.y).max(0.0) as f64;
        let veil = w
            .veiling_light_rgb(depth)
            .map(|v| v as f32 * scene.daylight);
        let kd = w.diffuse_attenuation_rgb().map(|v| v as f32);
        let att = w.attenuation_rgb.map(|v| v as f32);
        let mode = match scene.view {
            View::Final => 0.0,
            View::FoulingMask => 1.0,
            View::Range => 2.0,
        };
        let (lamp_position, lamp_axis, lamps_on) = match scene.lamp {
            Some(l) => (
                [l.position.x, l.position.y, l.position.z, l.intensity],
                {
                    let a = l.axis.normalize();
                    [a.x, a.y, a.z, l.half_angle_deg.to_radians().cos()]
                },
                1.0,
            ),
            None => ([0.0; 4], [0.0, 0.0, -1.0, 1.0], 0.0),
        };
        let lamps_on = if lamps_on > 0.0 || !scene.side_lamps.is_empty() {
            1.0
        } else {
            0.0
        };
        let view_proj = proj * view;
        FrameUniform {
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            camera: [c.position.x, c.position.y, c.position.z, mode],
            attenuation: [att[0], att[1], att[2], scene.sea_level_y],
            veil: [veil[0], veil[1], veil[2], scene.daylight],
            diffuse: [kd[0], kd[1], kd[2], lamps_on],
            lamp_position,
            lamp_axis,
            fouling: [
                macrofouling_threshold(scene.fouling_lof),
                scene.fouling_lof as f32,
                width as f32,
                height as f32,
            ],
        }
    }

    /// Renders the scene offscreen at `width × height` and reads it back.
    pub fn render(
        &self,
        scene: &RenderScene,
        width: u32,
        height: u32,
    ) -> Result<Frame, RenderError> {
        let device = &self.device;
        let uniform = Self::uniform(scene, width, height);
        let ubuf = upload(
            device,
            Some("frame"),
            bytemuck::bytes_of(&uniform),
            wgpu::BufferUsages::UNIFORM,
        );
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &self.bind_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: ubuf.as_entire_binding(),
            }],
        });
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let target = |format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: None,
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let copy = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let radiance = target(RADIANCE_FORMAT, copy | wgpu::TextureUsages::TEXTURE_BINDING);
        let range = target(RANGE_FORMAT, copy);
        let depth = target(DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let views = [&radiance, &range, &depth].map(|t| t.create_view(&Default::default()));

        let range_limit = if scene.camera.position.y < scene.sea_level_y {
            draw_range_m(&scene.water)
        } else {
            f32::INFINITY
        };
        let meshes: Vec<(wgpu::Buffer, wgpu::Buffer, u32)> = scene
            .meshes
            .iter()
            .filter(|m| !m.triangles.is_empty())
            // Range-limited drawing: what lies wholly beyond the water's
            // draw range cannot show, so murkier water draws less.
            .filter(|m| within_range(m, scene.camera.position, range_limit))
            .map(|m| {
                let vertices: Vec<Vertex> = (0..m.positions.len())
                    .map(|i| Vertex {
                        position: m.positions[i].to_array(),
                        normal: m.normals.get(i).copied().unwrap_or(Vec3::Y).to_array(),
                        attributes: [
                            m.niche.get(i).copied().unwrap_or(0.0),
                            m.material as u32 as f32,
                        ],
                    })
                    .collect();
                let indices: Vec<u32> = m.triangles.iter().flatten().copied().collect();
                let vb = upload(
                    device,
                    None,
                    bytemuck::cast_slice(&vertices),
                    wgpu::BufferUsages::VERTEX,
                );
                let ib = upload(
                    device,
                    None,
                    bytemuck::cast_slice(&indices),
                    wgpu::BufferUsages::INDEX,
                );
                (vb, ib, indices.len() as u32)
            })
            .collect();

        // The sea surface: a rest grid round the camera, displaced on the GPU.
        let waves = waves_uniform(scene);
        let wbuf = upload(
            device,
            Some("waves"),
            bytemuck::bytes_of(&waves),
            wgpu::BufferUsages::UNIFORM,
        );
        let surface_bind = self.frame_and(&ubuf, &wbuf, "surface");
        let (grid, grid_indices) = surface_grid(scene.camera.position);
        let grid_vb = upload(
            device,
            Some("surface grid"),
            bytemuck::cast_slice(&grid),
            wgpu::BufferUsages::VERTEX,
        );
        let grid_ib = upload(
            device,
            Some("surface grid"),
            bytemuck::cast_slice(&grid_indices),
            wgpu::BufferUsages::INDEX,
        );

        // Marine snow: denser as the water turns murky.
        let turbidity = ((WaterOptics::RANGE_M.1 - scene.water.visibility_m)
            / (WaterOptics::RANGE_M.1 - WaterOptics::RANGE_M.0))
            .clamp(0.0, 1.0) as f32;
        let specks = (SNOW_SPECKS_CLEAR as f32 * (1.0 + 6.0 * turbidity)) as u32;
        let drift = scene.current_mps * scene.time_s as f32;
        let snow = SnowUniform {
            drift: [drift.x, drift.y, drift.z, SNOW_BOX_HALF_M],
            size: [SNOW_SPECK_RADIUS_M, 0.0, 0.0, 0.0],
        };
        let sbuf = upload(
            device,
            Some("snow"),
            bytemuck::bytes_of(&snow),
            wgpu::BufferUsages::UNIFORM,
        );
        let snow_bind = self.frame_and(&ubuf, &sbuf, "snow");

        let meshes_drawn = meshes.len();
        let underwater = scene.camera.position.y < scene.sea_level_y;
        let background = if scene.view == View::Final && underwater {
            wgpu::Color {
                r: uniform.veil[0] as f64,
                g: uniform.veil[1] as f64,
                b: uniform.veil[2] as f64,
                a: 1.0,
            }
        } else if scene.view == View::Final {
            wgpu::Color {
                r: 0.55,
                g: 0.65,
                b: 0.8,
                a: 1.0,
            }
        } else {
            wgpu::Color::BLACK
        };
        let mut encoder = device.create_command_encoder(&Default::default());
        let lamps_bind = self.shadow_passes(&mut encoder, scene, &meshes);
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[
                    Some(wgpu::RenderPassColorAttachment {
                        view: &views[0],
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(background),
                            store: wgpu::StoreOp::Store,
                        },
                    }),
                    Some(wgpu::RenderPassColorAttachment {
                        view: &views[1],
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Store,
                        },
                    }),
                ],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &views[2],
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let lit = scene.lamp.is_some() || !scene.side_lamps.is_empty();
            pass.set_pipeline(if lit {
                &self.pipeline
            } else {
                &self.unlit_pipeline
            });
            pass.set_bind_group(0, &bind, &[]);
            pass.set_bind_group(1, &lamps_bind, &[]);
            for (vb, ib, n) in &meshes {
                pass.set_vertex_buffer(0, vb.slice(..));
                pass.set_index_buffer(ib.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..*n, 0, 0..1);
            }
            if scene.surface {
                pass.set_pipeline(&self.surface_pipeline);
                pass.set_bind_group(0, &surface_bind, &[]);
                pass.set_vertex_buffer(0, grid_vb.slice(..));
                pass.set_index_buffer(grid_ib.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..grid_indices.len() as u32, 0, 0..1);
            }
            pass.set_pipeline(if lit {
                &self.backdrop_pipeline
            } else {
                &self.unlit_backdrop_pipeline
            });
            pass.set_bind_group(0, &bind, &[]);
            pass.set_bind_group(1, &lamps_bind, &[]);
            pass.draw(0..3, 0..1);
            if scene.snow && scene.view == View::Final && underwater {
                pass.set_pipeline(&self.snow_pipeline);
                pass.set_bind_group(0, &snow_bind, &[]);
                pass.draw(0..6, 0..specks);
            }
        }
        let read =
            |encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture, bytes_per_px: u32| {
                let row = (width * bytes_per_px).div_ceil(256) * 256;
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: None,
                    size: (row * height) as u64,
                    usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                    mapped_at_creation: false,
                });
                encoder.copy_texture_to_buffer(
                    texture.as_image_copy(),
                    wgpu::TexelCopyBufferInfo {
                        buffer: &buffer,
                        layout: wgpu::TexelCopyBufferLayout {
                            offset: 0,
                            bytes_per_row: Some(row),
                            rows_per_image: Some(height),
                        },
                    },
                    size,
                );
                (buffer, row)
            };
        // Post: the final view through the GPU post pass to 8-bit colour.
        let post = (scene.post && scene.view == View::Final).then(|| {
            let display = target(DISPLAY_FORMAT, copy);
            let uniform = PostUniform {
                params: [scene.exposure, POST_BLUR, POST_GRAIN, POST_VIGNETTE],
                extra: [(scene.time_s.fract() * 97.0) as f32, 1.0, 0.0, 0.0],
            };
            let pbuf = upload(
                device,
                Some("post"),
                bytemuck::bytes_of(&uniform),
                wgpu::BufferUsages::UNIFORM,
            );
            let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("post"),
                layout: &self.post_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&views[0]),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: pbuf.as_entire_binding(),
                    },
                ],
            });
            let view = display.create_view(&Default::default());
            {
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("post"),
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
                pass.set_pipeline(&self.post_pipeline);
                pass.set_bind_group(0, &bind, &[]);
                pass.draw(0..3, 0..1);
            }
            read(&mut encoder, &display, 4)
        });
        let (rad_buf, rad_row) = read(&mut encoder, &radiance, 16);
        let (range_buf, range_row) = read(&mut encoder, &range, 4);
        self.queue.submit([encoder.finish()]);

        let fetch =
            |buffer: &wgpu::Buffer, row: u32, px_bytes: u32| -> Result<Vec<f32>, RenderError> {
                let bytes = self.read_rows(buffer, row, width * px_bytes, height)?;
                Ok(bytes
                    .chunks_exact(4)
                    .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                    .collect())
            };
        let rad = fetch(&rad_buf, rad_row, 16)?;
        let range_m = fetch(&range_buf, range_row, 4)?;
        let display = match &post {
            None => None,
            Some((buffer, row)) => Some(self.read_rows(buffer, *row, width * 4, height)?),
        };
        Ok(Frame {
            width,
            height,
            radiance: rad
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect(),
            range_m,
            display,
            meshes_drawn,
        })
    }
}

impl Renderer {
    /// Renders each side lamp's shadow map and returns the scene pass's
    /// lamp bind group (a 1×1 cleared map when there is nothing to shadow).
    fn shadow_passes(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &RenderScene,
        meshes: &[(wgpu::Buffer, wgpu::Buffer, u32)],
    ) -> wgpu::BindGroup {
        let device = &self.device;
        let (steps, map_size, pcf) = scene.quality.settings();
        let lit = scene.lamp.is_some() || !scene.side_lamps.is_empty();
        let shadows = scene.shadows && !scene.side_lamps.is_empty();
        let size = if shadows { map_size } else { 1 };
        let maps = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow maps"),
            size: wgpu::Extent3d {
                width: size,
                height: size,
                depth_or_array_layers: 2,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let mut uniform = LampsUniform {
            side: [SideLampUniform {
                view_proj: glam::Mat4::IDENTITY.to_cols_array_2d(),
                position: [0.0; 4],
                axis: [0.0, 0.0, -1.0, 1.0],
            }; 2],
            quality: [
                if lit { steps as f32 } else { 0.0 },
                1.0 / size as f32,
                pcf as f32,
                if shadows { 1.0 } else { 0.0 },
            ],
            scattering: {
                let b = scene.water.scattering_rgb;
                [b[0] as f32, b[1] as f32, b[2] as f32, 0.0]
            },
        };
        for (i, lamp) in scene.side_lamps.iter().take(2).enumerate() {
            let axis = lamp.axis.normalize();
            let up = if axis.y.abs() > 0.95 {
                Vec3::X
            } else {
                Vec3::Y
            };
            let view = glam::camera::rh::view::look_to_mat4(lamp.position, axis, up);
            let fov = (2.0 * lamp.half_angle_deg + 10.0).min(170.0).to_radians();
            let proj = glam::camera::rh::proj::directx::perspective(fov, 1.0, 0.05, 80.0);
            let view_proj = proj * view;
            uniform.side[i] = SideLampUniform {
                view_proj: view_proj.to_cols_array_2d(),
                position: [
                    lamp.position.x,
                    lamp.position.y,
                    lamp.position.z,
                    lamp.intensity,
                ],
                axis: [
                    axis.x,
                    axis.y,
                    axis.z,
                    lamp.half_angle_deg.to_radians().cos(),
                ],
            };
            if !shadows {
                continue;
            }
            let vbuf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("shadow view"),
                contents: bytemuck::cast_slice(&view_proj.to_cols_array()),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let vbind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("shadow view"),
                layout: &self.shadow_view_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: vbuf.as_entire_binding(),
                }],
            });
            let layer = maps.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: i as u32,
                array_layer_count: Some(1),
                ..Default::default()
            });
            let mut pass = depth_pass(encoder, &layer, "shadow");
            pass.set_pipeline(&self.shadow_pipeline);
            pass.set_bind_group(0, &vbind, &[]);
            for (vb, ib, n) in meshes {
                pass.set_vertex_buffer(0, vb.slice(..));
                pass.set_index_buffer(ib.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..*n, 0, 0..1);
            }
        }
        if !shadows {
            // Clear both layers so the bound map is defined.
            for i in 0..2u32 {
                let layer = maps.create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: i,
                    array_layer_count: Some(1),
                    ..Default::default()
                });
                depth_pass(encoder, &layer, "shadow clear");
            }
        }
        let ubuf = upload(
            device,
            Some("lamps"),
            bytemuck::bytes_of(&uniform),
            wgpu::BufferUsages::UNIFORM,
        );
        let array_view = maps.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lamps"),
            layout: &self.lamps_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: ubuf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&array_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&self.shadow_sampler),
                },
            ],
        })
    }
}

/// The swell's components for the GPU, phases reduced to φ − ω t mod 2π
/// in f64 so long runs keep their precision in f32.
fn waves_uniform(scene: &RenderScene) -> WavesUniform {
    let mut u = WavesUniform {
        info: [0.0, scene.sea_level_y, 0.0, 0.0],
        shape: [[0.0; 4]; MAX_WAVES],
        direction: [[0.0; 4]; MAX_WAVES],
        sky: [
            0.75 * scene.daylight,
            0.85 * scene.daylight,
            1.0 * scene.daylight,
            0.0,
        ],
    };
    let waves = &scene.swell.waves;
    u.info[0] = waves.len().min(MAX_WAVES) as f32;
    for (i, w) in waves.iter().take(MAX_WAVES).enumerate() {
        let phase =
            (w.phase_rad - w.angular_frequency() * scene.time_s).rem_euclid(std::f64::consts::TAU);
        u.shape[i] = [
            w.amplitude_m as f32,
            w.wavenumber() as f32,
            w.steepness as f32,
            phase as f32,
        ];
        let d = glam::DVec2::from(w.direction_xz).normalize_or_zero();
        u.direction[i] = [d.x as f32, d.y as f32, 0.0, 0.0];
    }
    u
}

/// Rest positions of the surface grid round the camera, snapped to the
/// spacing so the grid does not swim as the camera moves.
fn surface_grid(camera: Vec3) -> (Vec<[f32; 2]>, Vec<u32>) {
    let n = (2.0 * SURFACE_HALF_EXTENT_M / SURFACE_SPACING_M) as u32;
    let x0 = (camera.x / SURFACE_SPACING_M).round() * SURFACE_SPACING_M - SURFACE_HALF_EXTENT_M;
    let z0 = (camera.z / SURFACE_SPACING_M).round() * SURFACE_SPACING_M - SURFACE_HALF_EXTENT_M;
    let mut vertices = Vec::with_capacity(((n + 1) * (n + 1)) as usize);
    for j in 0..=n {
        for i in 0..=n {
            vertices.push([
                x0 + i as f32 * SURFACE_SPACING_M,
                z0 + j as f32 * SURFACE_SPACING_M,
            ]);
        }
    }
    let mut indices = Vec::with_capacity((n * n * 6) as usize);
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            indices.extend_from_slice(&[a, a + n + 1, a + 1, a + 1, a + n + 1, a + n + 2]);
        }
    }
    (vertices, indices)
}

/// A depth-tested pipeline drawing into the radiance and range targets.
fn mesh_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    (vs, fs): (&str, &str),
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    constants: &[(&str, f64)],
) -> wgpu::RenderPipeline {
    let options = || wgpu::PipelineCompilationOptions {
        constants,
        ..Default::default()
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs),
            compilation_options: options(),
            buffers,
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fs),
            compilation_options: options(),
            targets: &[Some(RADIANCE_FORMAT.into()), Some(RANGE_FORMAT.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl Renderer {
    /// A bind group of the frame uniform and one more uniform, for the
    /// passes that share the two-uniform layout (surface, snow).
    fn frame_and(
        &self,
        frame: &wgpu::Buffer,
        other: &wgpu::Buffer,
        label: &str,
    ) -> wgpu::BindGroup {
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &self.surface_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: frame.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: other.as_entire_binding(),
                },
            ],
        })
    }

    /// Maps a readback buffer and returns its rows without the padding.
    fn read_rows(
        &self,
        buffer: &wgpu::Buffer,
        row: u32,
        used: u32,
        height: u32,
    ) -> Result<Vec<u8>, RenderError> {
        let slice = buffer.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(format!("{e:?}")))?;
        let mut out = Vec::with_capacity((used * height) as usize);
        for y in 0..height {
            let start = (y * row) as usize;
            out.extend_from_slice(&data[start..start + used as usize]);
        }
        Ok(out)
    }
}

/// A buffer initialised with `contents`.
fn upload(
    device: &wgpu::Device,
    label: Option<&str>,
    contents: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label,
        contents,
        usage,
    })
}

/// A depth-only render pass that clears `view` to the far plane.
fn depth_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    label: &str,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// The WGSL of every pass, as the renderer compiles it.
#[derive(Clone, Debug)]
pub struct ShaderSources {
    /// `common.wgsl`, prepended to the scene, surface and snow passes.
    pub common: String,
    /// `scene.wgsl`.
    pub scene: String,
    /// `surface.wgsl`.
    pub surface: String,
    /// `snow.wgsl`.
    pub snow: String,
    /// `post.wgsl` (standalone).
    pub post: String,
    /// `shadow.wgsl` (standalone).
    pub shadow: String,
}

impl ShaderSources {
    /// The sources built into the binary.
    pub fn embedded() -> Self {
        Self {
            common: COMMON_WGSL.into(),
            scene: SCENE_WGSL.into(),
            surface: SURFACE_WGSL.into(),
            snow: SNOW_WGSL.into(),
            post: POST_WGSL.into(),
            shadow: SHADOW_WGSL.into(),
        }
    }

    /// The sources in a `shaders/` folder.
    pub fn from_dir(dir: &std::path::Path) -> std::io::Result<Self> {
        let read = |name: &str| std::fs::read_to_string(dir.join(name));
        Ok(Self {
            common: read("common.wgsl")?,
            scene: read("scene.wgsl")?,
            surface: read("surface.wgsl")?,
            snow: read("snow.wgsl")?,
            post: read("post.wgsl")?,
            shadow: read("shadow.wgsl")?,
        })
    }

    /// The workspace's `shaders/` folder, where debug builds reload from.
    pub fn source_dir() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders")
    }
}

impl Renderer {
    /// Recompiles every pipeline from the WGSL in `dir`. If any shader or
    /// pipeline fails to compile, the renderer keeps its last good
    /// pipelines and returns the error (an edit in progress never takes the
    /// picture away).
    pub fn reload_shaders(&mut self, dir: &std::path::Path) -> Result<(), String> {
        let sources = ShaderSources::from_dir(dir)
            .map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let candidate = Self::build(
            self.device.clone(),
            self.queue.clone(),
            self.adapter_name.clone(),
            &sources,
        );
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(e.to_string());
        }
        let stamp = self.shaders_loaded_at;
        *self = candidate;
        self.shaders_loaded_at = stamp;
        Ok(())
    }

    /// In debug builds, reloads the shaders from the source tree when a
    /// file there is newer than the last load; the window loop calls it
    /// each frame. Returns what a reload did, if one was tried. Release
    /// builds use the embedded sources only and return `None`.
    pub fn reload_if_changed(&mut self) -> Option<Result<(), String>> {
        if !cfg!(debug_assertions) {
            return None;
        }
        let dir = ShaderSources::source_dir();
        let newest = std::fs::read_dir(&dir)
            .ok()?
            .filter_map(|e| e.ok()?.metadata().ok()?.modified().ok())
            .max()?;
        if self.shaders_loaded_at.is_some_and(|t| newest <= t) {
            return None;
        }
        self.shaders_loaded_at = Some(newest);
        Some(self.reload_shaders(&dir))
    }
}

/// How far anything can be seen under water, m: where a target's contrast
/// e^(−c r) at green falls under 1/1000 of itself (r = 6.9/c = 1.5 V).
pub fn draw_range_m(water: &WaterOptics) -> f32 {
    (1000f64.ln() / water.attenuation_rgb[1]) as f32
}

/// True when some part of the mesh's bounding sphere is within `range` of
/// `eye`.
fn within_range(mesh: &crate::scene::RenderMesh, eye: Vec3, range: f32) -> bool {
    if !range.is_finite() {
        return true;
    }
    let (lo, hi) = mesh.positions.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let centre = 0.5 * (lo + hi);
    let radius = 0.5 * lo.distance(hi);
    eye.distance(centre) - radius <= range
}
