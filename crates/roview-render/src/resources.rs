//! GPU resources that live across frames: the meshes' vertex and index
//! buffers (uploaded once per mesh, keyed by the scene's `Arc`), the
//! render targets per size, the surface grid, and the timestamp queries.
//! Re-creating these every frame cost more than the drawing on lavapipe.

use std::collections::HashMap;
use std::sync::{Arc, Weak};

use glam::Vec3;
use wgpu::util::DeviceExt;

use crate::mesh_cells::{CELLED_MIN_TRIANGLES, MeshCell, cell_order};
use crate::scene::{Material, MaterialFamily, RenderMesh};

/// Radiance in half floats: blendable and filterable everywhere (the beam
/// composite adds into it, post samples it bilinearly), and 11 bits of
/// mantissa are far finer than the 8-bit display or the contrast tests.
pub(crate) const RADIANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub(crate) const RANGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The water volume (scene.wgsl, `fs_water`): rgb the beams (√-encoded),
/// a the veil's daylit share, per quarter-resolution texel
/// (`BEAM_DIVISOR`) and range slice (`WATER_SLICES`), in a 3D texture so
/// that the scene takes a pixel's value at its range with one trilinear
/// tap (a 2D array's per-pixel layer cost several times that on
/// llvmpipe), 8-bit because a software rasteriser filters those fastest.
pub(crate) const WATER_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Range slices of the water volume (common.wgsl's `WATER_SLICES`).
pub(crate) const WATER_SLICES: u32 = 8;
/// Display format the offscreen post pass writes: 8-bit sRGB, encoded on
/// store (the bytes read back are sRGB).
pub(crate) const DISPLAY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// Post's picture at a reduced render scale, before the upscale pass
/// enlarges it (8-bit sRGB: a software rasteriser filters it in a third
/// of the time a half-float radiance takes, and it is display colour
/// already).
pub(crate) const GRADED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The auto exposure's factor, one texel.
pub(crate) const METER_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
/// The water volume's resolution divisor per axis.
pub(crate) const BEAM_DIVISOR: u32 = 4;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub attributes: [f32; 2],
}

/// One texel of auto exposure factor, and the scene time it was metered
/// at (for the next frame's lag).
pub(crate) struct Meter {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    pub metered_at_s: std::cell::Cell<Option<f64>>,
}

impl Meter {
    fn new(device: &wgpu::Device, label: &str) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: 1,
                height: 1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: METER_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        Self {
            texture,
            view,
            metered_at_s: std::cell::Cell::new(None),
        }
    }
}

/// A pipeline compiled for one case of its shader's pipeline constants.
/// A software rasteriser (llvmpipe) executes both sides of every branch
/// under a lane mask, so a uniform branch round code a frame does not need
/// saves nothing there; a variant per case compiles the code out instead.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PipelineKey {
    /// The scene pass's mesh shading (scene.wgsl, `fs_main`).
    Scene {
        /// The lamp rig is compiled in (`LIT`).
        lit: bool,
        /// Shadow comparisons per side lamp (`SHADOW_TAPS`: 0, 1, 4, 9).
        shadow_taps: u32,
        /// One shadow map for both side lamps (`SHARED_SHADOW`).
        shared_shadow: bool,
        /// The growth the meshes drawn can carry (`FOULING`: 0..=4).
        fouling: u32,
        /// The surfaces' family (`MATERIAL`).
        family: MaterialFamily,
        /// Structure shades the daylight (`DAYLIGHT_FIELD`).
        daylight_field: bool,
        /// The water volume is sampled (`WATER`).
        water: bool,
        /// The flood lamp is there (`FLOOD`).
        flood: bool,
        /// The fouling-mask tool view (`FOULING_MASK`): its growth field
        /// is compiled only where it is drawn.
        mask: bool,
        /// The surfaces' finest patterns (`FINE_DETAIL`): off in the low
        /// preset, whose half resolution cannot show them.
        fine: bool,
        /// The far surfaces' shading (`FAR`, `mesh_cells`).
        far: bool,
    },
    /// Post into a format, with or without the blur (`BLUR`) and the auto
    /// exposure's factor (`AUTO_EXPOSURE`).
    Post {
        format: wgpu::TextureFormat,
        blur: bool,
        auto_exposure: bool,
        /// The dome's fog or the lost video (`DOME`).
        dome: bool,
    },
    /// Post's picture at the scene's size enlarged into a format
    /// (`fs_upscale`).
    Upscale { format: wgpu::TextureFormat },
    /// The open-water backdrop, with the water volume (`WATER`) or not.
    Backdrop { water: bool },
    /// The water volume's pass for half of its slices (`WATER_HALF`).
    Water { key: WaterKey, half: u32 },
    /// The sea surface, with the water volume (`WATER`) or not.
    Surface { water: bool },
}

/// The water volume's pass for one case of its constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct WaterKey {
    /// The lamps' in-scatter (`WATER_BEAMS`).
    pub beams: bool,
    /// ... with the side lamps' shadows (`WATER_SHADOWED`).
    pub shadowed: bool,
    /// The veil's daylit share (`WATER_VEIL`).
    pub veil: bool,
    /// The flood lamp is there (`FLOOD`).
    pub flood: bool,
}

/// A bind group made once and kept (STYLE.md, "a pass is a unit"): the
/// lamps' over a shadow-map size and sampler, and those over a set of
/// targets (dropped with the targets).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BindKey {
    /// The lamps' uniform, shadow maps of this size and the hard (unfiltered) or bilinear comparison sampler.
    Lamps { size: u32, hard: bool },
    /// The water volume of a target set, to sample.
    WaterIn(TargetKey),
    /// Post over a target set, with the exposure factor of this frame
    /// (`None`) or a camera channel's previous one (the meter pass).
    Post(TargetKey, Option<u32>),
    /// The enlargement of a target set's graded picture.
    Upscale(TargetKey),
}

impl BindKey {
    fn targets(self) -> Option<TargetKey> {
        match self {
            Self::Lamps { .. } => None,
            Self::WaterIn(k) | Self::Post(k, _) | Self::Upscale(k) => Some(k),
        }
    }
}

/// The uniform buffers every frame rewrites with `queue.write_buffer`,
/// and the bind groups over them, made once with the renderer: buffers
/// and bind groups made every frame cost time on a software rasteriser
/// and memory until the device is polled (STYLE.md). Each frame's render
/// call writes and submits before the next one writes (the renderer's
/// resources are locked meanwhile), so one copy of each suffices.
pub(crate) struct FrameBuffers {
    pub frame: wgpu::Buffer,
    pub frame_bind: wgpu::BindGroup,
    pub waves: wgpu::Buffer,
    pub surface_bind: wgpu::BindGroup,
    pub snow: wgpu::Buffer,
    pub snow_bind: wgpu::BindGroup,
    pub lamps: wgpu::Buffer,
    /// Each side lamp's shadow view-projection and its bind group.
    pub shadow_views: [(wgpu::Buffer, wgpu::BindGroup); 2],
    pub post: wgpu::Buffer,
    /// Post's uniform for the upscale pass (its output's size).
    pub upscale: wgpu::Buffer,
}

/// An empty uniform buffer of `size` bytes that `queue.write_buffer` fills.
pub(crate) fn uniform_buffer(device: &wgpu::Device, label: &str, size: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// A bind group of uniform buffers at bindings 0, 1, ... in order.
pub(crate) fn uniform_bind(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    buffers: &[&wgpu::Buffer],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: b.as_entire_binding(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// The side lamps' two-layer shadow map array of one size, with a view of
/// each layer (to render into) and of the array (to sample).
pub(crate) struct ShadowMaps {
    pub size: u32,
    pub layers: [wgpu::TextureView; 2],
    pub array: wgpu::TextureView,
}

/// One mesh on the GPU and its bounding sphere.
pub(crate) struct GpuMesh {
    /// Keeps the allocation (not the mesh) alive, so the address key
    /// cannot be reused by another mesh while this entry exists.
    owner: Weak<RenderMesh>,
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    /// The indices of the triangles with a corner at or below
    /// [`CUT_ABOVE_WATER_Y_M`], which come first: a camera under the water
    /// draws only these where the swell cannot reach the cut.
    pub index_count_low: u32,
    pub centre: Vec3,
    pub radius: f32,
    /// What it is made of: its family picks the scene pipeline, fouling
    /// grows on hull families (`Material::can_foul`).
    pub material: Material,
    /// Its axis-aligned bounds, world, m.
    pub min: Vec3,
    pub max: Vec3,
    /// Its triangles cell by cell (`mesh_cells`), those reaching down to
    /// the cut first: the cells cover the index buffer in order, and
    /// `index_count_low` is where one ends.
    pub cells: Vec<MeshCell>,
}

/// The offscreen targets for one internal size and one display size.
pub(crate) struct Targets {
    pub radiance: wgpu::Texture,
    pub radiance_view: wgpu::TextureView,
    pub range: wgpu::Texture,
    pub range_view: wgpu::TextureView,
    pub depth_view: wgpu::TextureView,
    /// The water volume (a depth slice per range slice) and its size.
    pub water_view: wgpu::TextureView,
    pub display: wgpu::Texture,
    pub display_view: wgpu::TextureView,
    /// The display texture without its sRGB coding (the upscale pass's
    /// output).
    pub display_raw_view: wgpu::TextureView,
    /// Post's picture at the scene's size, where that is smaller than the
    /// display's (`GRADED_FORMAT`): drawn through the first view, sampled
    /// as coded through the second by the upscale pass.
    pub graded_view: Option<(wgpu::TextureView, wgpu::TextureView)>,
}

/// Sizes a set of targets is made for: (internal w, h, display w, h).
pub(crate) type TargetKey = (u32, u32, u32, u32);

/// Most target sets kept (a window, the mirror camera and a snapshot size
/// at once); beyond it the least recently used is dropped.
const MAX_TARGET_SETS: usize = 4;

/// Everything the renderer keeps between frames.
#[derive(Default)]
pub(crate) struct Resources {
    meshes: HashMap<usize, GpuMesh>,
    targets: Vec<(TargetKey, Targets)>,
    /// Pipeline variants made on first use (see `PipelineKey`).
    pipelines: Vec<(PipelineKey, wgpu::RenderPipeline)>,
    /// The two side lamps' shadow maps, per map size.
    shadow_maps: Vec<ShadowMaps>,
    /// Bind groups made once (see `BindKey`).
    binds: Vec<(BindKey, wgpu::BindGroup)>,
    /// The display image's readback buffer per target set (`render_display`).
    display_readbacks: Vec<(TargetKey, Readback)>,
    /// The auto exposure: the factor the meter pass writes each frame, and
    /// each camera channel's factor from its last frame.
    meter_now: Option<Meter>,
    meters: Vec<(u32, Meter)>,
    /// The sea surface grid: vertices, indices and the patches they run in.
    pub grid: Option<(
        wgpu::Buffer,
        wgpu::Buffer,
        Vec<crate::surface_grid::GridPatch>,
    )>,
    /// The daylight field and what it was baked for.
    pub daylight: Option<crate::daylight::DaylightField>,
    /// Set only while `Renderer::warm_up` draws: the daylight field's
    /// state to compile for, whatever shades it this frame.
    pub field_override: Option<bool>,
    /// Draw what a camera under the water cannot see too (tests compare
    /// the pictures with and without the skipping).
    pub draw_hidden: bool,
    /// Draw every cell with the full shading (tests compare the pictures
    /// with and without the far surfaces' pipeline).
    pub full_detail: bool,
}

impl Resources {
    /// The meshes on the GPU (tests).
    #[cfg(test)]
    pub fn gpu_meshes(&self) -> impl Iterator<Item = &GpuMesh> {
        self.meshes.values()
    }

    /// Uploads the meshes not yet on the GPU and forgets those the scene
    /// no longer holds anywhere.
    pub fn sync_meshes(&mut self, device: &wgpu::Device, meshes: &[Arc<RenderMesh>]) {
        self.meshes.retain(|_, m| m.owner.strong_count() > 0);
        for mesh in meshes {
            let key = Arc::as_ptr(mesh) as usize;
            if self.meshes.contains_key(&key) || mesh.triangles.is_empty() {
                continue;
            }
            self.meshes.insert(key, upload_mesh(device, mesh));
        }
    }

    /// Bakes the daylight field (made first) for the meshes that shade it
    /// round `at`, unless it holds them already. Returns whether anything
    /// shades it.
    pub fn update_daylight(
        &mut self,
        pipelines: &crate::daylight::DaylightPipelines,
        gpu: (&wgpu::Queue, &mut wgpu::CommandEncoder),
        meshes: &[Arc<RenderMesh>],
        at: [f32; 4],
        sea_level_y: f32,
    ) -> bool {
        let shading: Vec<(usize, &GpuMesh)> = meshes
            .iter()
            .filter_map(|m| {
                let key = Arc::as_ptr(m) as usize;
                self.meshes.get(&key).map(|g| (key, g))
            })
            .filter(|(_, g)| crate::daylight::DaylightField::shades(g, at, sea_level_y))
            .collect();
        if let Some(field) = self.daylight.as_mut() {
            field.update(pipelines, gpu, &shading, at, sea_level_y);
        }
        !shading.is_empty()
    }

    /// Bakes the daylight field once for every structure mesh at `at`,
    /// whatever its reach, and forgets it again: the software rasteriser
    /// builds the bake's variants at its first draw (`Renderer::warm_up`).
    pub fn warm_daylight(
        &mut self,
        pipelines: &crate::daylight::DaylightPipelines,
        gpu: (&wgpu::Queue, &mut wgpu::CommandEncoder),
        at: [f32; 4],
        sea_level_y: f32,
    ) {
        let shading: Vec<(usize, &GpuMesh)> = self
            .meshes
            .iter()
            .filter(|(_, g)| g.material.shades_daylight())
            .map(|(k, g)| (*k, g))
            .collect();
        if let Some(field) = self.daylight.as_mut() {
            field.update(pipelines, gpu, &shading, at, sea_level_y);
            field.forget();
        }
    }

    /// The GPU copy of a mesh `sync_meshes` has seen.
    pub fn mesh(&self, mesh: &Arc<RenderMesh>) -> Option<&GpuMesh> {
        self.meshes.get(&(Arc::as_ptr(mesh) as usize))
    }

    /// Pipeline variants made so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    /// Meshes held on the GPU now.
    pub fn mesh_count(&self) -> usize {
        self.meshes.len()
    }

    /// Makes the targets for these sizes on first use (and marks them the
    /// most recently used).
    pub fn ensure_targets(&mut self, device: &wgpu::Device, key: TargetKey) {
        if let Some(i) = self.targets.iter().position(|(k, _)| *k == key) {
            let entry = self.targets.remove(i);
            self.targets.push(entry);
        } else {
            if self.targets.len() >= MAX_TARGET_SETS {
                let (old, _) = self.targets.remove(0);
                self.binds.retain(|(k, _)| k.targets() != Some(old));
                self.display_readbacks.retain(|(k, _)| *k != old);
            }
            self.targets.push((key, make_targets(device, key)));
        }
    }

    /// The targets `ensure_targets` made for these sizes.
    pub fn targets(&self, key: TargetKey) -> &Targets {
        &self
            .targets
            .iter()
            .find(|(k, _)| *k == key)
            .expect("ensure_targets before targets")
            .1
    }

    /// Makes the side lamps' two-layer shadow map array of this size on
    /// first use.
    pub fn ensure_shadow_maps(&mut self, device: &wgpu::Device, size: u32) {
        if self.shadow_maps.iter().any(|m| m.size == size) {
            return;
        }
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
        let layer = |i: u32| {
            maps.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: i,
                array_layer_count: Some(1),
                ..Default::default()
            })
        };
        self.shadow_maps.push(ShadowMaps {
            size,
            layers: [layer(0), layer(1)],
            array: maps.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            }),
        });
    }

    /// The shadow maps `ensure_shadow_maps` made for this size.
    pub fn shadow_maps(&self, size: u32) -> &ShadowMaps {
        self.shadow_maps
            .iter()
            .find(|m| m.size == size)
            .expect("ensure_shadow_maps before shadow_maps")
    }

    /// The bind group for `key`, made by `make` on first use.
    pub fn ensure_bind(&mut self, key: BindKey, make: impl FnOnce(&Self) -> wgpu::BindGroup) {
        if !self.binds.iter().any(|(k, _)| *k == key) {
            let b = make(self);
            self.binds.push((key, b));
        }
    }

    /// A bind group `ensure_bind` made.
    pub fn bind(&self, key: BindKey) -> &wgpu::BindGroup {
        &self
            .binds
            .iter()
            .find(|(k, _)| *k == key)
            .expect("ensure_bind before bind")
            .1
    }

    /// The display image's readback buffer for a target set, made on first use.
    pub fn display_readback(&mut self, device: &wgpu::Device, key: TargetKey) -> &Readback {
        if let Some(i) = self.display_readbacks.iter().position(|(k, _)| *k == key) {
            return &self.display_readbacks[i].1;
        }
        self.display_readbacks
            .push((key, Readback::new(device, key.2, key.3, 4)));
        &self.display_readbacks.last().expect("just pushed").1
    }

    /// Makes the auto exposure's textures for `channel` on first use (new
    /// ones read 0: no previous frame, so the first adapts at once).
    pub fn ensure_meter(&mut self, device: &wgpu::Device, channel: Option<u32>) {
        if self.meter_now.is_none() {
            self.meter_now = Some(Meter::new(device, "exposure factor"));
        }
        if let Some(c) = channel
            && !self.meters.iter().any(|(k, _)| *k == c)
        {
            self.meters
                .push((c, Meter::new(device, "previous exposure factor")));
        }
    }

    /// The factor the meter pass writes (`ensure_meter` first).
    pub fn meter_now(&self) -> &Meter {
        self.meter_now
            .as_ref()
            .expect("ensure_meter before meter_now")
    }

    /// A camera channel's factor from its last frame (`ensure_meter`).
    pub fn meter(&self, channel: u32) -> &Meter {
        &self
            .meters
            .iter()
            .find(|(k, _)| *k == channel)
            .expect("ensure_meter before meter")
            .1
    }

    /// Whether the pipeline `key` names is made.
    pub fn has_pipeline(&self, key: PipelineKey) -> bool {
        self.pipelines.iter().any(|(k, _)| *k == key)
    }

    /// The pipeline variant for `key`, made by `make` on first use.
    pub fn pipeline(
        &mut self,
        key: PipelineKey,
        make: impl FnOnce() -> wgpu::RenderPipeline,
    ) -> wgpu::RenderPipeline {
        if let Some((_, p)) = self.pipelines.iter().find(|(k, _)| *k == key) {
            return p.clone();
        }
        let p = make();
        self.pipelines.push((key, p.clone()));
        p
    }

    /// The variants made so far (a shader reload rebuilds these).
    pub fn pipeline_keys(&self) -> Vec<PipelineKey> {
        self.pipelines.iter().map(|(k, _)| *k).collect()
    }
}

/// Where a mesh's triangles are parted, world y, m: above the crests of
/// every harbour sea (the inspection swell's reach 0.21 m) over the sea
/// level at y = 0. From under the water, below every trough, the sea
/// surface is opaque (inside Snell's window it shows the sky and traces
/// the silhouettes of what stands out of the water itself; outside it the
/// water reflected), so the triangles wholly above can never show, and
/// their shading would only be drawn over: the hull's freeboard, the
/// quay's face and deck.
pub(crate) const CUT_ABOVE_WATER_Y_M: f32 = 0.35;

fn upload_mesh(device: &wgpu::Device, m: &Arc<RenderMesh>) -> GpuMesh {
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
    // The triangles reaching down to the cut first, each side in its order.
    let wholly_above = |t: &&[u32; 3]| {
        t.iter().all(|&i| {
            m.positions
                .get(i as usize)
                .is_some_and(|p| p.y > CUT_ABOVE_WATER_Y_M)
        })
    };
    let (above, low): (Vec<&[u32; 3]>, Vec<&[u32; 3]>) = m.triangles.iter().partition(wholly_above);
    let index_count_low = 3 * low.len() as u32;
    let celled = m.triangles.len() >= CELLED_MIN_TRIANGLES;
    let (mut indices, mut cells) = cell_order(&m.positions, &low, 0, celled);
    let (above_indices, above_cells) = cell_order(&m.positions, &above, index_count_low, celled);
    indices.extend(above_indices);
    cells.extend(above_cells);
    let (lo, hi) = m.positions.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    GpuMesh {
        owner: Arc::downgrade(m),
        vertices: upload(
            device,
            Some("mesh vertices"),
            bytemuck::cast_slice(&vertices),
            wgpu::BufferUsages::VERTEX,
        ),
        indices: upload(
            device,
            Some("mesh indices"),
            bytemuck::cast_slice(&indices),
            wgpu::BufferUsages::INDEX,
        ),
        index_count: indices.len() as u32,
        index_count_low,
        centre: 0.5 * (lo + hi),
        radius: 0.5 * lo.distance(hi),
        material: m.material,
        min: lo,
        max: hi,
        cells,
    }
}

pub(crate) use crate::layout::texture_2d;

fn make_targets(device: &wgpu::Device, (w, h, dw, dh): TargetKey) -> Targets {
    let texture = |label, width, height, format, usage| {
        texture_2d(device, label, (width, height), (format, &[]), usage)
    };
    let rw = wgpu::TextureUsages::RENDER_ATTACHMENT
        | wgpu::TextureUsages::COPY_SRC
        | wgpu::TextureUsages::TEXTURE_BINDING;
    let radiance = texture("radiance", w, h, RADIANCE_FORMAT, rw);
    let range = texture("range", w, h, RANGE_FORMAT, rw);
    let depth = texture(
        "depth",
        w,
        h,
        DEPTH_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    );
    let water_size = (w.div_ceil(BEAM_DIVISOR), h.div_ceil(BEAM_DIVISOR));
    let water = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("water volume"),
        size: wgpu::Extent3d {
            width: water_size.0,
            height: water_size.1,
            depth_or_array_layers: WATER_SLICES,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D3,
        format: WATER_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let raw_format = DISPLAY_FORMAT.remove_srgb_suffix();
    let coded = |label, width, height, format: wgpu::TextureFormat| {
        texture_2d(
            device,
            label,
            (width, height),
            (format, &[format.remove_srgb_suffix()]),
            rw,
        )
    };
    let display = coded("display", dw, dh, DISPLAY_FORMAT);
    let view = |t: &wgpu::Texture| t.create_view(&Default::default());
    let raw = |t: &wgpu::Texture, format: wgpu::TextureFormat| {
        t.create_view(&wgpu::TextureViewDescriptor {
            format: Some(format.remove_srgb_suffix()),
            ..Default::default()
        })
    };
    let graded = ((w, h) != (dw, dh)).then(|| {
        let t = coded("graded", w, h, GRADED_FORMAT);
        (view(&t), raw(&t, GRADED_FORMAT))
    });
    Targets {
        display_raw_view: raw(&display, raw_format),
        graded_view: graded,
        radiance_view: view(&radiance),
        range_view: view(&range),
        depth_view: view(&depth),
        water_view: water.create_view(&Default::default()),
        display_view: view(&display),
        radiance,
        range,
        display,
    }
}

/// A buffer initialised with `contents`.
pub(crate) fn upload(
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

/// A texture-to-buffer copy laid out for mapping: rows padded to 256 bytes.
#[derive(Clone)]
pub(crate) struct Readback {
    pub buffer: wgpu::Buffer,
    pub row_bytes: u32,
    pub used_bytes: u32,
    pub height: u32,
}

impl Readback {
    /// A mappable buffer for a `width × height` texture of `bytes_per_px`.
    pub fn new(device: &wgpu::Device, width: u32, height: u32, bytes_per_px: u32) -> Self {
        let row_bytes = (width * bytes_per_px).div_ceil(256) * 256;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (row_bytes * height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Self {
            buffer,
            row_bytes,
            used_bytes: width * bytes_per_px,
            height,
        }
    }

    /// Encodes the copy of `texture` (`bytes_per_px` per texel) into a new
    /// mappable buffer.
    pub fn encode(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        bytes_per_px: u32,
    ) -> Self {
        let out = Self::new(device, texture.width(), texture.height(), bytes_per_px);
        out.copy_from(encoder, texture);
        out
    }

    /// Encodes a copy of `texture` into this buffer.
    pub fn copy_from(&self, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) {
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.row_bytes),
                    rows_per_image: Some(self.height),
                },
            },
            texture.size(),
        );
    }

    /// The rows without their padding, from a buffer already mapped.
    pub fn rows(&self) -> Result<Vec<u8>, String> {
        let data = self
            .buffer
            .slice(..)
            .get_mapped_range()
            .map_err(|e| format!("{e:?}"))?;
        Ok(self.unpadded(&data))
    }

    /// The rows of mapped `data` without their padding.
    fn unpadded(&self, data: &[u8]) -> Vec<u8> {
        let mut out = Vec::with_capacity((self.used_bytes * self.height) as usize);
        for y in 0..self.height {
            let start = (y * self.row_bytes) as usize;
            out.extend_from_slice(&data[start..start + self.used_bytes as usize]);
        }
        out
    }

    /// Maps the buffer, waiting for the GPU, hands the padded rows
    /// (`row_bytes` apart) to `read`, and unmaps it again: no copy of the
    /// frame is made here.
    pub fn wait_mapped<T>(
        &self,
        device: &wgpu::Device,
        read: impl FnOnce(&[u8]) -> T,
    ) -> Result<T, String> {
        self.map_wait(device, None)?;
        self.with_mapped(read)
    }

    /// Maps the buffer, waiting for the GPU: for submission `at` (the one
    /// with the copy into it), or for everything submitted.
    pub fn map_wait(
        &self,
        device: &wgpu::Device,
        at: Option<wgpu::SubmissionIndex>,
    ) -> Result<(), String> {
        self.buffer.slice(..).map_async(wgpu::MapMode::Read, |_| {});
        device
            .poll(wgpu::PollType::Wait {
                submission_index: at,
                timeout: None,
            })
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    /// Hands the padded rows of the buffer `map_wait` mapped to `read`,
    /// and unmaps it.
    pub fn with_mapped<T>(&self, read: impl FnOnce(&[u8]) -> T) -> Result<T, String> {
        let out = {
            let data = self
                .buffer
                .slice(..)
                .get_mapped_range()
                .map_err(|e| format!("{e:?}"))?;
            read(&data)
        };
        self.buffer.unmap();
        Ok(out)
    }

    /// Maps the buffer, waiting for the GPU, and returns the rows; the
    /// buffer is unmapped again, so it can be reused.
    pub fn wait_rows(&self, device: &wgpu::Device) -> Result<Vec<u8>, String> {
        self.wait_mapped(device, |data| self.unpadded(data))
    }
}

/// GPU time of one frame, ms, in total and per stage, from timestamp
/// queries (where the adapter has them).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GpuTimes {
    /// The whole frame.
    pub total_ms: f64,
    /// The side lamps' shadow maps (and the daylight field, when baked).
    pub shadows_ms: f64,
    /// The depth prepass.
    pub prepass_ms: f64,
    /// The scene pass: meshes, surface, backdrop, snow.
    pub scene_ms: f64,
    /// The water volume: the beams and the veil's shade.
    pub beams_ms: f64,
    /// Post.
    pub post_ms: f64,
}

/// Where the frame's timestamps are written: the start and after each
/// stage of `GpuTimes`.
#[derive(Clone, Copy)]
pub(crate) enum Mark {
    Start = 0,
    Shadows = 1,
    Beams = 2,
    Prepass = 3,
    Scene = 4,
    End = 5,
}

const MARKS: u32 = 6;

/// GPU timestamps round a frame's passes, where the adapter has them.
pub(crate) struct Timestamps {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    period_ns: f32,
}

impl Timestamps {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("frame timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: MARKS,
        });
        let buffer = |usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamps"),
                size: 8 * MARKS as u64,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(Self {
            set,
            resolve: buffer(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC),
            read: buffer(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ),
            period_ns: queue.get_timestamp_period(),
        })
    }

    /// An empty compute pass that writes the timestamp of `mark`, so each
    /// figure spans the passes encoded between two marks.
    pub fn mark(&self, encoder: &mut wgpu::CommandEncoder, mark: Mark) {
        let writes = wgpu::ComputePassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(mark as u32),
            end_of_pass_write_index: None,
        };
        drop(encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("timestamp"),
            timestamp_writes: Some(writes),
        }));
    }

    /// Encodes the resolve and the copy to the mappable buffer.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.set, 0..MARKS, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, 8 * MARKS as u64);
    }

    /// The frame's GPU times (after its submission has completed).
    pub fn read(&self, device: &wgpu::Device) -> Option<GpuTimes> {
        let slice = self.read.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .ok()?;
        let ticks: Vec<u64> = {
            let data = slice.get_mapped_range().ok()?;
            data.chunks_exact(8)
                .map(|b| u64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
                .collect()
        };
        self.read.unmap();
        let ms = |a: Mark, b: Mark| {
            ticks[b as usize].saturating_sub(ticks[a as usize]) as f64
                * self.period_ns as f64
                * 1e-6
        };
        Some(GpuTimes {
            total_ms: ms(Mark::Start, Mark::End),
            shadows_ms: ms(Mark::Start, Mark::Shadows),
            beams_ms: ms(Mark::Shadows, Mark::Beams),
            prepass_ms: ms(Mark::Beams, Mark::Prepass),
            scene_ms: ms(Mark::Prepass, Mark::Scene),
            post_ms: ms(Mark::Scene, Mark::End),
        })
    }
}
