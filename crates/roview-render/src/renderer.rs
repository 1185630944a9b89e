//! The wgpu device, the scene pipeline and offscreen capture with readback.

use std::sync::Mutex;

use roview_ocean::WaterOptics;

use crate::daylight::DaylightPipelines;
use crate::layout::{fullscreen_pipeline, sampler_entry, texture_entry, uniform_entry};
use crate::scene::{RenderScene, View};
use crate::water_colour::WaterColour;

use crate::resources::{
    DEPTH_FORMAT, FrameBuffers, METER_FORMAT, PipelineKey, RADIANCE_FORMAT, RANGE_FORMAT,
    Resources, Timestamps, Vertex, WATER_FORMAT, WaterKey, uniform_bind, uniform_buffer,
};

/// The mesh vertex layout (`Vertex`): position, normal, niche and material.
const MESH_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];

/// WGSL shared by every pass (`shaders/common.wgsl`), prepended to each.
pub const COMMON_WGSL: &str = include_str!("../../../shaders/common.wgsl");
/// The scene pass's materials (`shaders/materials.wgsl`), prepended to it.
pub const MATERIALS_WGSL: &str = include_str!("../../../shaders/materials.wgsl");
/// The scene pass (`shaders/scene.wgsl`).
pub const SCENE_WGSL: &str = include_str!("../../../shaders/scene.wgsl");
/// The daylight field's bake (`shaders/daylight.wgsl`, standalone).
pub const DAYLIGHT_WGSL: &str = include_str!("../../../shaders/daylight.wgsl");
/// The sea surface pass (`shaders/surface.wgsl`).
pub const SURFACE_WGSL: &str = include_str!("../../../shaders/surface.wgsl");
/// The side lamps' shadow pass (`shaders/shadow.wgsl`, standalone).
pub const SHADOW_WGSL: &str = include_str!("../../../shaders/shadow.wgsl");

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct LampsUniform {
    pub shadow_view_proj: [[[f32; 4]; 4]; 2],
    pub quality: [f32; 4],
    pub scattering: [f32; 4],
}

/// The post pass (`shaders/post.wgsl`, standalone).
pub const POST_WGSL: &str = include_str!("../../../shaders/post.wgsl");
/// Post defaults: a slight blur, faint grain, a soft vignette, the full grade.
pub(crate) const POST_BLUR: f32 = 0.25;
pub(crate) const POST_GRAIN: f32 = 0.02;
pub(crate) const POST_VIGNETTE: f32 = 0.35;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct PostUniform {
    pub params: [f32; 4],
    pub extra: [f32; 4],
    pub meter: [f32; 4],
    pub dome: [f32; 4],
}

/// The auto exposure (post.wgsl, `fs_meter`): the mean display brightness
/// it aims the picture at (18% grey, the metering convention), how far it
/// can stop down (6 stops: the lamps on a hull at arm's length are tens
/// of times brighter than the daylit water), how far it can gain up (3
/// stops, +18 dB, a low-light camera's gain: under a hull by day the
/// lamp-lit plating is some 4 stops below the open water beside it), and
/// how fast it follows (a camera's iris settles in about a second:
/// τ = 0.4 s of scene time).
pub(crate) const AUTO_EXPOSURE_KEY: f32 = 0.18;
pub(crate) const AUTO_EXPOSURE_MIN_FACTOR: f32 = 1.0 / 64.0;
pub(crate) const AUTO_EXPOSURE_MAX_FACTOR: f32 = 8.0;
pub(crate) const AUTO_EXPOSURE_TAU_S: f64 = 0.4;

/// The marine snow pass (`shaders/snow.wgsl`).
pub const SNOW_WGSL: &str = include_str!("../../../shaders/snow.wgsl");

/// Half-size of the box of marine snow round the camera, m: past 2.5 m
/// a floc of a few millimetres is under a pixel at 960×540 and fades into
/// the veil (the shader fades it out toward the box's edge), so the
/// specks are spent where they show.
pub(crate) const SNOW_BOX_HALF_M: f32 = 2.5;
/// Specks in that box in the clearest water, 12 per m³; turbid water holds
/// up to seven times as many. Counts of aggregates over 0.5 mm run from
/// commonly one or more per litre in coastal surface water (Alldredge &
/// Silver 1988, a review), far more than a frame can draw one by one;
/// these are the ones large and near enough to stand out.
pub(crate) const SNOW_SPECKS_CLEAR: u32 = 1500;
/// Radius of a speck, m (0.5–1.5× this): flocs of marine snow are
/// 0.5 mm and up, commonly a few millimetres.
pub(crate) const SNOW_SPECK_RADIUS_M: f32 = 0.0015;

/// The pilot camera's optics for the snow's defocus: focused at 1.5 m
/// (inspection cameras are set for the stand-off they work at), through
/// a 5 mm aperture (an 8 mm lens at f/1.6, a low-light inspection
/// camera's). Near specks blur into discs several times their size.
pub(crate) const CAMERA_FOCUS_M: f32 = 1.5;
pub(crate) const CAMERA_APERTURE_M: f32 = 0.005;

/// Upwelling irradiance as a share of the downwelling, under water: the
/// water's own backscatter (R ≈ 0.33 b_b/a, Morel & Prieur 1977, a few
/// tenths of a per cent to 2% here) plus the light the seabed of a
/// harbour berth reflects back up (sand and mud, albedo 0.2–0.4, a few
/// metres below): about 5%.
pub(crate) const UPWELLING_SHARE: f32 = 0.05;

/// The sun's direction above the water, toward it: 40° up, from the
/// south-south-west (world: north is −z, east +x).
pub(crate) const SUN_DIRECTION: [f32; 3] = [-0.27, 0.643, 0.717];

/// How far the ripples on the swell tilt the surface (their slope), for
/// the sea presets' light wind.
pub(crate) const RIPPLE_SLOPE: f32 = 0.06;
/// Boxes of structure standing above the water that the surface shows
/// through Snell's window.
pub(crate) const WINDOW_BOXES: usize = 6;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct SnowUniform {
    pub drift: [f32; 4],
    pub size: [f32; 4],
}

/// Half-extent of the drawn sea surface round the camera, m, and its grid
/// spacing: 0.5 m keeps the triangles within a millimetre of the analytic
/// Gerstner surface for the shortest preset wave (6 m).
pub(crate) const SURFACE_HALF_EXTENT_M: f32 = 40.0;
pub(crate) const SURFACE_SPACING_M: f32 = 0.5;
/// Most swell components the surface pass takes.
pub(crate) const MAX_WAVES: usize = 4;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct WavesUniform {
    pub info: [f32; 4],
    pub shape: [[f32; 4]; MAX_WAVES],
    pub direction: [[f32; 4]; MAX_WAVES],
    pub ripple: [f32; 4],
    pub box_min: [[f32; 4]; WINDOW_BOXES],
    pub box_max: [[f32; 4]; WINDOW_BOXES],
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
    /// Meshes drawn in the camera's view (after range-limited and
    /// frustum culling).
    pub meshes_drawn: usize,
    /// GPU time of the frame's passes, ms, where the adapter has
    /// timestamp queries.
    pub gpu_ms: Option<f64>,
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
pub(crate) struct FrameUniform {
    pub view_proj: [[f32; 4]; 4],
    pub inv_view_proj: [[f32; 4]; 4],
    pub camera: [f32; 4],
    pub attenuation: [f32; 4],
    pub veil: [f32; 4],
    pub diffuse: [f32; 4],
    pub lamp_at: [[f32; 4]; 3],
    pub lamp_axis: [[f32; 4]; 3],
    pub rig: [f32; 4],
    pub fouling: [f32; 4],
    pub sun: [f32; 4],
    pub light: [f32; 4],
    pub field: [f32; 4],
}

/// Macrofouling threshold of the shader's growth field for a Level of
/// Fouling: the share of the underwater hull whose growth exceeds it is
/// the macrofouling cover. Calibrated on the shipped hulls (the
/// `fouling_sweep` example measures it) to the middle of the Floerl
/// et al. (2005) bands, 1–5, 6–15, 16–40 and 41–100% for LoF 2–5; above
/// 1 means none (LoF 0 clean, LoF 1 slime only). Niches, the weld seams,
/// the keel-ward bias of the field and the weed band under the waterline
/// raise the cover there. Re-calibrated with the seams and the band
/// (issue 18): each threshold lies inside the interval that puts all
/// three shipped hulls in their band (LoF 2: 0.84–0.93, 3: 0.73–0.77,
/// 4: 0.58–0.67, 5: under 0.54, for the abeam views of
/// tests/fouling_cover.rs).
pub fn macrofouling_threshold(lof: u8) -> f32 {
    match lof {
        0 | 1 => 2.0,
        2 => 0.88,
        3 => 0.75,
        4 => 0.62,
        _ => 0.36,
    }
}

/// The renderer: device, queue and the scene pipeline.
pub struct Renderer {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    /// The scene pass's module and layout: its mesh pipelines are made per
    /// `PipelineKey::Scene` on first use.
    scene_module: wgpu::ShaderModule,
    scene_layout: wgpu::PipelineLayout,
    pub(crate) prepass_pipeline: wgpu::RenderPipeline,
    pub(crate) snow_pipeline: wgpu::RenderPipeline,
    /// The water volume's pass (made per `PipelineKey::Water`) and the
    /// layout of its sampled volume.
    water_layout: wgpu::PipelineLayout,
    pub(crate) water_in_layout: wgpu::BindGroupLayout,
    /// The sea surface's module and layout (made per `PipelineKey::Surface`).
    surface_module: wgpu::ShaderModule,
    surface_pipeline_layout: wgpu::PipelineLayout,
    /// The daylight field's bake (daylight.rs).
    pub(crate) daylight: DaylightPipelines,
    pub(crate) linear_sampler: wgpu::Sampler,
    pub(crate) post_layout: wgpu::BindGroupLayout,
    /// The post pass, made per output format and blur on first use.
    post_module: wgpu::ShaderModule,
    post_pipeline_layout: wgpu::PipelineLayout,
    /// The auto exposure's metering pass (post.wgsl, `fs_meter`).
    pub(crate) meter_pipeline: wgpu::RenderPipeline,
    pub(crate) lamps_layout: wgpu::BindGroupLayout,
    pub(crate) shadow_pipeline: wgpu::RenderPipeline,
    pub(crate) shadow_sampler: wgpu::Sampler,
    /// A comparison sampler without filtering, for the low preset's hard
    /// shadows (one texel compared instead of four).
    pub(crate) hard_shadow_sampler: wgpu::Sampler,
    /// The per-frame uniform buffers and their bind groups.
    pub(crate) bufs: FrameBuffers,
    /// Buffers and targets kept between frames.
    pub(crate) res: Mutex<Resources>,
    /// GPU timestamps, where the adapter has them.
    pub(crate) timestamps: Option<Timestamps>,
    /// The adapter's name, for reports ("llvmpipe" on lavapipe).
    pub adapter_name: String,
    /// Whether the adapter is a software rasteriser (lavapipe): products
    /// pick lighter defaults there.
    pub software: bool,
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
        Self::from_adapter(&adapter)
    }

    /// A renderer on an adapter already chosen (the window picks one that
    /// can present to its surface). Asks for timestamp queries where the
    /// adapter has them, for the GPU times the benches report.
    pub fn from_adapter(adapter: &wgpu::Adapter) -> Result<Self, RenderError> {
        let info = adapter.get_info();
        let adapter_name = info.name;
        let software = info.device_type == wgpu::DeviceType::Cpu;
        let required_features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("roview"),
            required_features,
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        let mut renderer = Self::build(device, queue, adapter_name, &ShaderSources::embedded());
        renderer.software = software;
        Ok(renderer)
    }

    /// Builds every layout and pipeline on a device from shader sources.
    fn build(
        device: wgpu::Device,
        queue: wgpu::Queue,
        adapter_name: String,
        src: &ShaderSources,
    ) -> Self {
        let modules = Modules::new(&device, src);
        let layouts = Layouts::new(&device);
        let position_only = [wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x3,
            offset: 0,
            shader_location: 0,
        }];
        let shadow_pipeline = depth_only_pipeline(
            &device,
            ("shadow", &layouts.shadow_pipeline),
            (&modules.shadow, "vs_shadow"),
            &position_only,
            SHADOW_DEPTH_BIAS,
        );
        let meter_pipeline = fullscreen_pipeline(
            &device,
            ("auto exposure", &layouts.post_pipeline),
            (&modules.post, "vs_post", "fs_meter"),
            &[],
            METER_FORMAT.into(),
        );
        // The depth prepass: every mesh's depth first, so the costly scene
        // shading runs once per pixel (LessEqual) whatever the draw order.
        let prepass_pipeline = depth_only_pipeline(
            &device,
            ("depth prepass", &layouts.prepass_pipeline),
            (&modules.scene, "vs_main"),
            &MESH_ATTRIBUTES,
            // The scene pass tests against these depths with LessEqual:
            // the same depths, no bias.
            wgpu::DepthBiasState::default(),
        );
        let snow_pipeline = snow_pipeline(&device, &layouts.snow_pipeline, &modules.snow);
        let sampler = |label, filter, compare| {
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some(label),
                mag_filter: filter,
                min_filter: filter,
                compare,
                ..Default::default()
            })
        };
        let less_equal = Some(wgpu::CompareFunction::LessEqual);
        let (nearest, linear) = (wgpu::FilterMode::Nearest, wgpu::FilterMode::Linear);
        let timestamps = Timestamps::new(&device, &queue);
        Self {
            bufs: FrameBuffers::new(&device, &layouts),
            prepass_pipeline,
            daylight: DaylightPipelines::new(&device, &src.daylight),
            linear_sampler: sampler("linear clamp", linear, None),
            shadow_sampler: sampler("shadow", linear, less_equal),
            hard_shadow_sampler: sampler("hard shadow", nearest, less_equal),
            post_module: modules.post,
            meter_pipeline,
            res: Mutex::new(Resources::default()),
            timestamps,
            device,
            queue,
            scene_module: modules.scene,
            surface_module: modules.surface,
            snow_pipeline,
            shadow_pipeline,
            water_layout: layouts.water_pipeline,
            water_in_layout: layouts.water_in,
            surface_pipeline_layout: layouts.surface_pipeline,
            post_pipeline_layout: layouts.post_pipeline,
            scene_layout: layouts.scene_pipeline,
            post_layout: layouts.post,
            lamps_layout: layouts.lamps,
            adapter_name,
            software: false,
            shaders_loaded_at: None,
        }
    }

    pub(crate) fn uniform(scene: &RenderScene, width: u32, height: u32) -> FrameUniform {
        let aspect = width as f32 / height as f32;
        let c = &scene.camera;
        let view = glam::camera::rh::view::look_to_mat4(c.position, c.forward.normalize(), c.up);
        // Range-limited drawing per pixel: under water the final view's far
        // plane sits at the draw range, where a target keeps 1/1000 of its
        // contrast, so the rasteriser clips what lies beyond (the backdrop's
        // veiling light shows there, as it would). Every point nearer than
        // the draw range has a view depth nearer still, so nothing visible
        // is lost. Tool views keep the far plane at 2 km.
        let underwater = c.position.y < scene.sea_level_y;
        let far_m = if underwater && scene.view == View::Final {
            draw_range_m(&scene.water).clamp(1.0, 2000.0)
        } else {
            2000.0
        };
        // Depth 0..1 (wgpu's clip convention, as DirectX's).
        let proj = glam::camera::rh::proj::directx::perspective(
            c.fov_y_deg.to_radians(),
            aspect,
            0.05,
            far_m,
        );
        let w = WaterColour::of(&scene.water);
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
        // The flood (slot 0) and the side lamps (1, 2), off where absent.
        let lamps: [Option<&crate::scene::Lamp>; 3] = [
            scene.lamp.as_ref(),
            scene.side_lamps.first(),
            scene.side_lamps.get(1),
        ];
        let lamp_at = lamps.map(|l| match l {
            Some(l) => [l.position.x, l.position.y, l.position.z, l.intensity],
            None => [0.0; 4],
        });
        let lamp_axis = lamps.map(|l| match l {
            Some(l) => {
                let a = l.axis.normalize();
                let k = (1.0 - l.half_angle_deg.to_radians().cos()).max(1e-4);
                [a.x, a.y, a.z, 1.0 / k]
            }
            None => [0.0, 0.0, -1.0, 1.0],
        });
        let on: Vec<glam::Vec3> = lamps.iter().flatten().map(|l| l.position).collect();
        let lamps_on = if on.is_empty() { 0.0 } else { 1.0 };
        let rig = on.iter().copied().sum::<glam::Vec3>() / (on.len().max(1) as f32);
        let view_proj = proj * view;
        FrameUniform {
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            camera: [c.position.x, c.position.y, c.position.z, mode],
            attenuation: [att[0], att[1], att[2], scene.sea_level_y],
            veil: [veil[0], veil[1], veil[2], scene.daylight],
            diffuse: [kd[0], kd[1], kd[2], lamps_on],
            lamp_at,
            lamp_axis,
            rig: [
                rig.x,
                rig.y,
                rig.z,
                water_slices_per_ln_m(water_reach_m(scene)),
            ],
            fouling: [
                macrofouling_threshold(scene.fouling_lof),
                scene.fouling_lof as f32,
                width as f32,
                height as f32,
            ],
            sun: [
                SUN_DIRECTION[0],
                SUN_DIRECTION[1],
                SUN_DIRECTION[2],
                scene.time_s.rem_euclid(1000.0) as f32,
            ],
            light: [
                UPWELLING_SHARE,
                CAMERA_FOCUS_M,
                CAMERA_APERTURE_M,
                water_reach_m(scene),
            ],
            field: [0.0, 0.0, 1.0, 1.0],
        }
    }
}

/// The side lamps' shadow maps' depth bias (in the map's pass, so free in
/// the scene's): the slope-scaled term pushes a surface seen by the lamp
/// at a grazing angle back by its own depth slope across a texel, which
/// a constant bias cannot do without detaching contact shadows; without
/// it the hull's bilge under the lamps at a metre showed acne, dark
/// stripes a texel apart (the low preset's 256² map, one tap).
const SHADOW_DEPTH_BIAS: wgpu::DepthBiasState = wgpu::DepthBiasState {
    constant: 2,
    slope_scale: 2.0,
    clamp: 0.0,
};

/// A pipeline that only writes depth (shadow maps, the depth prepass),
/// both faces, nearer wins.
fn depth_only_pipeline(
    device: &wgpu::Device,
    (label, layout): (&str, &wgpu::PipelineLayout),
    (module, entry): (&wgpu::ShaderModule, &str),
    attributes: &[wgpu::VertexAttribute],
    bias: wgpu::DepthBiasState,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes,
            })],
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
            bias,
        }),
        multisample: Default::default(),
        fragment: None,
        multiview_mask: None,
        cache: None,
    })
}

/// The renderer's shader modules, each pass's WGSL with what it shares
/// prepended.
struct Modules {
    scene: wgpu::ShaderModule,
    post: wgpu::ShaderModule,
    snow: wgpu::ShaderModule,
    surface: wgpu::ShaderModule,
    shadow: wgpu::ShaderModule,
}

impl Modules {
    fn new(device: &wgpu::Device, src: &ShaderSources) -> Self {
        let module = |label, wgsl: String| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(wgsl.into()),
            })
        };
        Self {
            scene: module(
                "scene.wgsl",
                format!("{}\n{}\n{}", src.common, src.materials, src.scene),
            ),
            post: module("post.wgsl", src.post.clone()),
            snow: module("snow.wgsl", format!("{}\n{}", src.common, src.snow)),
            surface: module("surface.wgsl", format!("{}\n{}", src.common, src.surface)),
            shadow: module("shadow.wgsl", src.shadow.clone()),
        }
    }
}

/// The bind group layouts and pipeline layouts of the passes.
struct Layouts {
    /// Group 0 of the scene passes: the frame's uniform.
    frame: wgpu::BindGroupLayout,
    /// The frame's and a pass's own uniform (surface, snow).
    surface: wgpu::BindGroupLayout,
    /// The water volume, sampled by the scene, backdrop and surface
    /// (group 2).
    water_in: wgpu::BindGroupLayout,
    /// The lamps' uniform, shadow maps and the daylight field (group 1).
    lamps: wgpu::BindGroupLayout,
    shadow_view: wgpu::BindGroupLayout,
    post: wgpu::BindGroupLayout,
    scene_pipeline: wgpu::PipelineLayout,
    water_pipeline: wgpu::PipelineLayout,
    surface_pipeline: wgpu::PipelineLayout,
    snow_pipeline: wgpu::PipelineLayout,
    shadow_pipeline: wgpu::PipelineLayout,
    prepass_pipeline: wgpu::PipelineLayout,
    post_pipeline: wgpu::PipelineLayout,
}

impl Layouts {
    fn new(device: &wgpu::Device) -> Self {
        let uniform = |binding| {
            uniform_entry(
                binding,
                wgpu::ShaderStages::VERTEX_FRAGMENT | wgpu::ShaderStages::COMPUTE,
            )
        };
        let group = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let frame = group("frame", &[uniform(0)]);
        let surface = group("surface", &[uniform(0), uniform(1)]);
        let water_in = group(
            "water volume",
            &[
                texture_entry(1, wgpu::TextureViewDimension::D3, true),
                sampler_entry(2),
            ],
        );
        let empty = group("empty", &[]);
        let lamps = group("lamps", &lamps_entries(uniform(0)));
        let shadow_view = group("shadow view", &[uniform(0)]);
        let flat = |binding, filterable| {
            texture_entry(binding, wgpu::TextureViewDimension::D2, filterable)
        };
        let post = group(
            "post",
            &[flat(0, true), uniform(1), sampler_entry(2), flat(4, false)],
        );
        let pipeline = |label, groups: &[Option<&wgpu::BindGroupLayout>]| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: groups,
                immediate_size: 0,
            })
        };
        Self {
            scene_pipeline: pipeline("scene", &[Some(&frame), Some(&lamps), Some(&water_in)]),
            water_pipeline: pipeline("water volume", &[Some(&frame), Some(&lamps)]),
            surface_pipeline: pipeline("surface", &[Some(&surface), Some(&empty), Some(&water_in)]),
            snow_pipeline: pipeline("snow", &[Some(&surface)]),
            shadow_pipeline: pipeline("shadow", &[Some(&shadow_view)]),
            prepass_pipeline: pipeline("depth prepass", &[Some(&frame)]),
            post_pipeline: pipeline("post", &[Some(&post)]),
            frame,
            surface,
            water_in,
            lamps,
            shadow_view,
            post,
        }
    }
}

/// The lamps' group: their uniform (`uniform`), the side lamps' shadow
/// maps and comparison sampler, and the daylight field with its bilinear
/// sampler.
fn lamps_entries(uniform: wgpu::BindGroupLayoutEntry) -> [wgpu::BindGroupLayoutEntry; 5] {
    let visibility = wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE;
    let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty,
        count: None,
    };
    [
        uniform,
        entry(
            1,
            wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Depth,
                view_dimension: wgpu::TextureViewDimension::D2Array,
                multisampled: false,
            },
        ),
        entry(
            2,
            wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
        ),
        entry(
            3,
            wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
        ),
        entry(
            4,
            wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        ),
    ]
}

impl FrameBuffers {
    /// The per-frame uniforms, written with `write_buffer` each frame, and
    /// the bind groups over them.
    fn new(device: &wgpu::Device, layouts: &Layouts) -> Self {
        let frame = uniform_buffer(device, "frame", std::mem::size_of::<FrameUniform>());
        let waves = uniform_buffer(device, "waves", std::mem::size_of::<WavesUniform>());
        let snow = uniform_buffer(device, "snow", std::mem::size_of::<SnowUniform>());
        let shadow_view = || {
            let b = uniform_buffer(device, "shadow view", 64);
            let g = uniform_bind(device, "shadow view", &layouts.shadow_view, &[&b]);
            (b, g)
        };
        Self {
            frame_bind: uniform_bind(device, "frame", &layouts.frame, &[&frame]),
            surface_bind: uniform_bind(device, "surface", &layouts.surface, &[&frame, &waves]),
            snow_bind: uniform_bind(device, "snow", &layouts.surface, &[&frame, &snow]),
            lamps: uniform_buffer(device, "lamps", std::mem::size_of::<LampsUniform>()),
            shadow_views: [shadow_view(), shadow_view()],
            post: uniform_buffer(device, "post", std::mem::size_of::<PostUniform>()),
            upscale: uniform_buffer(device, "upscale", std::mem::size_of::<PostUniform>()),
            frame,
            waves,
            snow,
        }
    }
}

/// The snow pass: it shares the surface pass's two-uniform layout; its
/// specks are blended (a defocused one is a faint disc) without writing
/// depth or range, and keep the radiance's alpha (the veil's share) of
/// what lies behind them.
fn snow_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
) -> wgpu::RenderPipeline {
    blended_pipeline(
        device,
        ("snow", layout, module),
        ("vs_snow", "fs_snow"),
        &[],
        (
            wgpu::BlendState {
                color: wgpu::BlendComponent {
                    src_factor: wgpu::BlendFactor::SrcAlpha,
                    dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                    operation: wgpu::BlendOperation::Add,
                },
                alpha: wgpu::BlendComponent {
                    src_factor: wgpu::BlendFactor::Zero,
                    dst_factor: wgpu::BlendFactor::One,
                    operation: wgpu::BlendOperation::Add,
                },
            },
            false,
        ),
        &[],
    )
}

/// A depth-tested pipeline that blends into the radiance (with `blend`)
/// and, where `writes` says so, writes depth and the range; otherwise it
/// leaves them (the snow).
fn blended_pipeline(
    device: &wgpu::Device,
    (label, layout, module): (&str, &wgpu::PipelineLayout, &wgpu::ShaderModule),
    (vs, fs): (&str, &str),
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    (blend, writes): (wgpu::BlendState, bool),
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
            depth_write_enabled: Some(writes),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fs),
            compilation_options: options(),
            targets: &[
                Some(wgpu::ColorTargetState {
                    format: RADIANCE_FORMAT,
                    blend: Some(blend),
                    write_mask: wgpu::ColorWrites::ALL,
                }),
                Some(wgpu::ColorTargetState {
                    format: RANGE_FORMAT,
                    blend: None,
                    write_mask: if writes {
                        wgpu::ColorWrites::ALL
                    } else {
                        wgpu::ColorWrites::empty()
                    },
                }),
            ],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A depth-tested pipeline drawing into the radiance and range targets.
fn mesh_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    (vs, fs): (&str, &str),
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    (constants, depth_compare): (&[(&str, f64)], wgpu::CompareFunction),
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
            depth_compare: Some(depth_compare),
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
    /// Compiles the pipeline variant `key` names.
    pub(crate) fn make_pipeline(&self, key: PipelineKey) -> wgpu::RenderPipeline {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        match key {
            PipelineKey::Scene {
                lit,
                shadow_taps,
                shared_shadow,
                fouling,
                family,
                daylight_field,
                water,
                flood,
                mask,
                fine,
                far,
            } => mesh_pipeline(
                &self.device,
                "scene",
                &self.scene_layout,
                &self.scene_module,
                ("vs_main", "fs_main"),
                &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &MESH_ATTRIBUTES,
                })],
                (
                    &[
                        ("LIT", flag(lit)),
                        ("SHADOW_TAPS", shadow_taps as f64),
                        ("SHARED_SHADOW", flag(shared_shadow)),
                        ("FOULING", fouling as f64),
                        ("MATERIAL", family as u32 as f64),
                        ("DAYLIGHT_FIELD", flag(daylight_field)),
                        ("WATER", flag(water)),
                        ("FLOOD", flag(flood)),
                        ("FOULING_MASK", flag(mask)),
                        ("FINE_DETAIL", flag(fine)),
                        ("FAR", flag(far)),
                    ],
                    wgpu::CompareFunction::LessEqual,
                ),
            ),
            // 8-bit output; the shader encodes sRGB where the format does not.
            PipelineKey::Post {
                format,
                blur,
                auto_exposure,
                dome,
            } => fullscreen_pipeline(
                &self.device,
                ("post", &self.post_pipeline_layout),
                (&self.post_module, "vs_post", "fs_post"),
                &[
                    ("ENCODE_SRGB", flag(!format.is_srgb())),
                    ("BLUR", flag(blur)),
                    ("AUTO_EXPOSURE", flag(auto_exposure)),
                    ("DOME", flag(dome)),
                ],
                format.into(),
            ),
            PipelineKey::Upscale { format } => fullscreen_pipeline(
                &self.device,
                ("upscale", &self.post_pipeline_layout),
                (&self.post_module, "vs_post", "fs_upscale"),
                &[],
                format.into(),
            ),
            PipelineKey::Backdrop { water } => self.backdrop_pipeline(water),
            PipelineKey::Water { key, half } => self.make_water_pipeline(key, half),
            PipelineKey::Surface { water } => {
                let over = wgpu::BlendComponent {
                    src_factor: wgpu::BlendFactor::One,
                    dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                    operation: wgpu::BlendOperation::Add,
                };
                let rest = wgpu::vertex_attr_array![0 => Float32x2];
                // Premultiplied: from above the surface passes (1 − F) of
                // what lies under it; from below it is opaque (alpha 1).
                blended_pipeline(
                    &self.device,
                    (
                        "surface",
                        &self.surface_pipeline_layout,
                        &self.surface_module,
                    ),
                    ("vs_surface", "fs_surface"),
                    &[Some(wgpu::VertexBufferLayout {
                        array_stride: 8,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &rest,
                    })],
                    (
                        wgpu::BlendState {
                            color: over,
                            alpha: over,
                        },
                        true,
                    ),
                    &[("WATER", flag(water))],
                )
            }
        }
    }

    /// The backdrop: a screen triangle at the far plane, only where
    /// nothing nearer was drawn.
    fn backdrop_pipeline(&self, water: bool) -> wgpu::RenderPipeline {
        let constants = [("WATER", if water { 1.0 } else { 0.0 })];
        let options = || wgpu::PipelineCompilationOptions {
            constants: &constants,
            ..Default::default()
        };
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("backdrop"),
                layout: Some(&self.scene_layout),
                vertex: wgpu::VertexState {
                    module: &self.scene_module,
                    entry_point: Some("vs_backdrop"),
                    compilation_options: options(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(false),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &self.scene_module,
                    entry_point: Some("fs_backdrop"),
                    compilation_options: options(),
                    targets: &[Some(RADIANCE_FORMAT.into()), Some(RANGE_FORMAT.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
    }

    /// Compiles the water volume's pass for `key` and half of the slices.
    fn make_water_pipeline(&self, key: WaterKey, half: u32) -> wgpu::RenderPipeline {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        let constants = [
            ("WATER_BEAMS", flag(key.beams)),
            ("WATER_SHADOWED", flag(key.shadowed)),
            ("WATER_VEIL", flag(key.veil)),
            ("WATER_HALF", half as f64),
            ("FLOOD", flag(key.flood)),
            ("DAYLIGHT_FIELD", flag(key.veil)),
        ];
        let target = Some(wgpu::ColorTargetState::from(WATER_FORMAT));
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("water volume"),
                layout: Some(&self.water_layout),
                vertex: wgpu::VertexState {
                    module: &self.scene_module,
                    entry_point: Some("vs_backdrop"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &self.scene_module,
                    entry_point: Some("fs_water"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        ..Default::default()
                    },
                    targets: &[target.clone(), target.clone(), target.clone(), target],
                }),
                multiview_mask: None,
                cache: None,
            })
    }

    /// The pipeline variant `key` names, compiled on first use and kept.
    pub(crate) fn pipeline(&self, res: &mut Resources, key: PipelineKey) -> wgpu::RenderPipeline {
        res.pipeline(key, || self.make_pipeline(key))
    }
}

/// The WGSL of every pass, as the renderer compiles it.
#[derive(Clone, Debug)]
pub struct ShaderSources {
    /// `common.wgsl`, prepended to the scene, surface and snow passes.
    pub common: String,
    /// `materials.wgsl`, prepended to the scene pass after `common`.
    pub materials: String,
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
    /// `daylight.wgsl` (standalone).
    pub daylight: String,
}

impl ShaderSources {
    /// The sources built into the binary.
    pub fn embedded() -> Self {
        Self {
            common: COMMON_WGSL.into(),
            materials: MATERIALS_WGSL.into(),
            scene: SCENE_WGSL.into(),
            surface: SURFACE_WGSL.into(),
            snow: SNOW_WGSL.into(),
            post: POST_WGSL.into(),
            shadow: SHADOW_WGSL.into(),
            daylight: DAYLIGHT_WGSL.into(),
        }
    }

    /// The sources in a `shaders/` folder.
    pub fn from_dir(dir: &std::path::Path) -> std::io::Result<Self> {
        let read = |name: &str| std::fs::read_to_string(dir.join(name));
        Ok(Self {
            common: read("common.wgsl")?,
            materials: read("materials.wgsl")?,
            scene: read("scene.wgsl")?,
            surface: read("surface.wgsl")?,
            snow: read("snow.wgsl")?,
            post: read("post.wgsl")?,
            shadow: read("shadow.wgsl")?,
            daylight: read("daylight.wgsl")?,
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
        // The variants in use compile now, inside the error scope, so an
        // edit that breaks one of them keeps the old pipelines too.
        let keys = self
            .res
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .pipeline_keys();
        {
            let mut res = candidate.res.lock().unwrap_or_else(|p| p.into_inner());
            for key in keys {
                candidate.pipeline(&mut res, key);
            }
        }
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(e.to_string());
        }
        let (stamp, software) = (self.shaders_loaded_at, self.software);
        *self = candidate;
        self.shaders_loaded_at = stamp;
        self.software = software;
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

/// The water volume's reach, m: the lamps' reach under water (their light
/// keeps under 1/1000 of itself past the draw range) and at most 20 m
/// (the single-scattered lamp light from farther is lost in the veil even
/// in 35 m water).
pub(crate) fn water_reach_m(scene: &RenderScene) -> f32 {
    draw_range_m(&scene.water).clamp(1.0, 20.0)
}

/// The water volume's nearest slice, m (common.wgsl's `WATER_NEAR_M`).
pub(crate) const WATER_NEAR_M: f32 = 0.5;

/// The water volume's slices are geometric in range from `WATER_NEAR_M`
/// out to its reach: the share of that span per natural log of range,
/// 1 / ln(reach / near) (the frame uniform's `rig.w`; `water_at`).
pub(crate) fn water_slices_per_ln_m(reach_m: f32) -> f32 {
    1.0 / (reach_m.max(WATER_NEAR_M * 1.01) / WATER_NEAR_M).ln()
}

/// How far anything can be seen under water, m: where a target's contrast
/// e^(−c r) at green falls under 1/1000 of itself (r = 6.9/c = 1.5 V).
pub fn draw_range_m(water: &WaterOptics) -> f32 {
    (1000f64.ln() / water.attenuation_rgb[1]) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_water_volumes_near_slice_is_the_shaders() {
        let line = format!("const WATER_NEAR_M: f32 = {WATER_NEAR_M:?};");
        assert!(
            COMMON_WGSL.contains(&line),
            "common.wgsl no longer says {line:?}"
        );
    }

    #[test]
    fn the_slice_scale_maps_near_to_zero_and_the_reach_to_one() {
        // water_at's slice position: ln(range / near) × the scale.
        for reach in [1.0f32, 7.5, 20.0] {
            let k = water_slices_per_ln_m(reach);
            assert!(
                ((reach / WATER_NEAR_M).ln() * k - 1.0).abs() < 1e-5,
                "{reach}: {k}"
            );
        }
        // A reach under the near slice keeps a finite scale (the shader's
        // old clamp at 1.01 × near).
        assert!(water_slices_per_ln_m(0.1).is_finite());
    }
}
