//! The frame's passes in their fixed order, and the public ways to run
//! them: the daylight field (baked only when what shades it moved) →
//! shadow maps → the water volume → depth prepass → scene (meshes family
//! by family, the open water backdrop, the sea surface, marine snow) →
//! post. Every path (the full readback tools and tests use, the display
//! readback of the product, the window, the mirror camera) encodes the
//! same graph (`Renderer::encode`).

use std::ops::Range;

use glam::Vec3;
use roview_ocean::WaterOptics;

use crate::culling::{
    SNOW_CELLS_PER_AXIS, SnowBox, frustum_planes, sphere_in_frustum, visible_snow,
};
use crate::daylight::DaylightField;
use crate::layout::{bind_sampler, bind_view};
use crate::mesh_cells::{Bounds, CellDraw, CellView, FarCells, caster_reach_m, far_range_m};
use crate::renderer::{
    AUTO_EXPOSURE_KEY, AUTO_EXPOSURE_MAX_FACTOR, AUTO_EXPOSURE_MIN_FACTOR, AUTO_EXPOSURE_TAU_S,
    CAMERA_APERTURE_M, CAMERA_FOCUS_M, Frame, FrameUniform, LampsUniform, POST_BLUR, POST_GRAIN,
    POST_VIGNETTE, PostUniform, RenderError, Renderer, SNOW_BOX_HALF_M, SNOW_SPECK_RADIUS_M,
    SNOW_SPECKS_CLEAR, SnowUniform, WavesUniform, draw_range_m,
};
use crate::resolution::RESOLUTION_LEVELS;
use crate::resources::{
    BEAM_DIVISOR, BindKey, CUT_ABOVE_WATER_Y_M, DISPLAY_FORMAT, GRADED_FORMAT, GpuMesh, GpuTimes,
    Mark, PipelineKey, Readback, Resources, TargetKey, Targets, WaterKey, texture_2d, upload,
};
use crate::scene::{MaterialFamily, Quality, QualityPreset, RenderScene, View};
use crate::surface_grid::{SurfaceGrid, draw_surface, surface_grid, waves_uniform};
use crate::water_colour::WaterColour;

/// A frame as the product shows it: 8-bit sRGB RGBA after post, at the
/// asked size (the scene itself drawn at the quality's render scale).
#[derive(Clone, Debug)]
pub struct DisplayFrame {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// sRGB RGBA, row-major from the top.
    pub rgba: Vec<u8>,
    /// GPU time of the frame's passes, ms, where the adapter has
    /// timestamp queries.
    pub gpu_ms: Option<f64>,
    /// The same per stage.
    pub gpu: Option<GpuTimes>,
    /// Meshes drawn in the camera's view (after range-limited and
    /// frustum culling).
    pub meshes_drawn: usize,
}

/// Where the post pass writes, if anywhere.
pub(crate) enum PostTo<'a> {
    /// No post (the linear radiance is what is wanted).
    Nowhere,
    /// The offscreen display texture of the targets.
    Offscreen,
    /// Another view (a window's swapchain texture) of this format and size,
    /// and, where the format is sRGB, a view of the same texture without
    /// it (for the upscale pass, which copies display colour as coded).
    View(
        &'a wgpu::TextureView,
        wgpu::TextureFormat,
        Option<&'a wgpu::TextureView>,
    ),
}

/// Where and how the post pass writes.
struct PostOutput<'a> {
    view: &'a wgpu::TextureView,
    pipeline: &'a wgpu::RenderPipeline,
    size: (u32, u32),
    /// The output's size, where an upscale pass enlarges post's picture.
    enlarged_to: Option<(u32, u32)>,
}

/// What one frame draws and the pipeline variants it draws with (see
/// `PipelineKey`: a software rasteriser pays for code behind a branch no
/// pixel takes, so each case compiles its own).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct FrameVariants {
    /// The lamp rig is on.
    lit: bool,
    /// The lamps' in-water beams are drawn.
    beams: bool,
    /// The veil is shaded where structure shades the daylight.
    veil_shade: bool,
    /// The flood lamp is there (the rig has none).
    flood: bool,
    /// The side lamps share one shadow map (they sit close together).
    shared_shadow: bool,
    /// Structure shades the daylight (the field is sampled).
    field: bool,
    /// Shadow comparisons per side lamp.
    shadow_taps: u32,
    /// The hull families' growth (`FOULING`).
    hull_fouling: u32,
    /// Post into `post_format`, if there is one (into `GRADED_FORMAT`
    /// where `upscale` enlarges its picture into `post_format`).
    post: Option<PipelineKey>,
    /// The upscale pass, where the scene is drawn smaller than the output.
    upscale: Option<PipelineKey>,
    /// The auto exposure's channel, where it meters this frame.
    auto_exposure: Option<u32>,
    /// The fouling-mask tool view.
    mask: bool,
    /// The surfaces' finest patterns (not in the low preset).
    fine: bool,
    /// Cells past the far range are drawn with the far surfaces'
    /// pipelines (`mesh_cells`).
    far: bool,
}

impl FrameVariants {
    fn of(
        scene: &RenderScene,
        key: TargetKey,
        (post, linear_readback): (Option<(wgpu::TextureFormat, bool)>, bool),
        field: bool,
    ) -> Self {
        let post_format = post.map(|(f, _)| f);
        let lit = scene.lamp.is_some() || !scene.side_lamps.is_empty();
        let (beam_steps, _, pcf) = scene.quality.settings();
        let shadows = scene.shadows && !scene.side_lamps.is_empty();
        let shadow_taps = match (shadows, pcf) {
            (false, _) => 0,
            (true, 0) => 1,
            (true, 1) => 4,
            (true, _) => 9,
        };
        let hull_fouling = match scene.fouling_lof {
            0 => 0,
            1 => 1,
            2 => 2,
            3 | 4 => 3,
            _ => 4,
        };
        let underwater = scene.camera.position.y < scene.sea_level_y;
        let final_view = scene.view == View::Final;
        let beams = scene.beams && lit && underwater && beam_steps > 0 && final_view;
        let field = field && final_view;
        let veil_shade = field && underwater;
        let _ = linear_readback;
        // The blur only where the scene is drawn at the output's size: the
        // upsample of a reduced render scale softens as much already.
        let full_size = key.0 >= key.2 && key.1 >= key.3;
        let blur = scene.post && full_size;
        // At a reduced render scale post runs at the scene's size and its
        // 8-bit picture is enlarged: on a software rasteriser the bilinear
        // tap of a half-float radiance was half of post's cost at the
        // window's size (`performance.md`).
        let upscale = post
            .filter(|&(_, raw)| raw && !full_size)
            .map(|(f, _)| f.remove_srgb_suffix());
        // Metering needs post, and only the final view has a picture to
        // expose (tool views are data).
        let auto_exposure = scene
            .auto_exposure
            .filter(|_| post_format.is_some() && final_view);
        Self {
            lit,
            beams,
            veil_shade,
            flood: scene.lamp.is_some(),
            shared_shadow: shared_shadow(&scene.side_lamps),
            field,
            shadow_taps,
            hull_fouling,
            upscale: upscale.map(|format| PipelineKey::Upscale { format }),
            post: post_format.map(|format| PipelineKey::Post {
                format: if upscale.is_some() {
                    GRADED_FORMAT
                } else {
                    format
                },
                blur,
                auto_exposure: auto_exposure.is_some(),
                dome: scene.dome_fog > 0.0 || scene.video_lost,
            }),
            auto_exposure,
            mask: scene.view == View::FoulingMask,
            fine: scene.quality != Quality::Low,
            // Only where structure shades the daylight: the far cells of
            // open water are the seabed's alone, and each far pipeline
            // costs lavapipe ~6 MB and 80 ms to make.
            far: field && far_cells(scene).is_some(),
        }
    }

    /// The scene pipeline for meshes of a family.
    fn scene(&self, family: MaterialFamily) -> PipelineKey {
        let foulable = matches!(family, MaterialFamily::Hull | MaterialFamily::Fitting);
        PipelineKey::Scene {
            lit: self.lit,
            shadow_taps: self.shadow_taps,
            shared_shadow: self.shared_shadow,
            fouling: if foulable { self.hull_fouling } else { 0 },
            family,
            daylight_field: self.field,
            water: self.water(),
            flood: self.flood,
            mask: self.mask,
            fine: self.fine,
            far: false,
        }
    }

    /// The far surfaces' pipeline for meshes of a family: their large
    /// patterns only, and no lamps (materials.wgsl, "The far surfaces").
    fn scene_far(&self, family: MaterialFamily) -> PipelineKey {
        match self.scene(family) {
            PipelineKey::Scene {
                fouling,
                family,
                daylight_field,
                water,
                ..
            } => PipelineKey::Scene {
                lit: false,
                shadow_taps: 0,
                shared_shadow: false,
                fouling,
                family,
                daylight_field,
                water,
                flood: false,
                mask: false,
                fine: false,
                far: true,
            },
            other => other,
        }
    }

    /// Whether the frame has a water volume: beams, or a shaded veil.
    fn water(&self) -> bool {
        self.beams || self.veil_shade
    }

    /// The water volume's pass, where the frame has one.
    fn water_pass(&self, shadowed: bool) -> Option<WaterKey> {
        self.water().then_some(WaterKey {
            beams: self.beams,
            shadowed: shadowed && self.beams,
            veil: self.veil_shade,
            flood: self.flood,
        })
    }
}

/// Whether two side lamps sit close enough together (within half a
/// metre: the rig's pair) that one shadow map from between them shadows
/// both: what they light is metres away.
fn shared_shadow(side_lamps: &[crate::scene::Lamp]) -> bool {
    match side_lamps {
        [a, b] => a.position.distance(b.position) < 0.5,
        _ => false,
    }
}

/// Internal scene size for an output size at a render scale.
pub(crate) fn scaled(width: u32, height: u32, scale: f32) -> (u32, u32) {
    let s = |v: u32| ((v as f32 * scale).round() as u32).clamp(1, v.max(1));
    (s(width), s(height))
}

impl Renderer {
    /// Renders the scene offscreen at `width × height` at full resolution
    /// and reads back the linear radiance, the range and (with post) the
    /// display image: the path of tools and tests.
    pub fn render(
        &self,
        scene: &RenderScene,
        width: u32,
        height: u32,
    ) -> Result<Frame, RenderError> {
        let mut res = self.res.lock().unwrap_or_else(|p| p.into_inner());
        let key = (width, height, width, height);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let with_post = scene.post && scene.view == View::Final;
        let post = if with_post {
            PostTo::Offscreen
        } else {
            PostTo::Nowhere
        };
        let meshes_drawn = self.encode(&mut res, &mut encoder, scene, key, post, true);
        let t = res.targets(key);
        let radiance = Readback::encode(&self.device, &mut encoder, &t.radiance, 8);
        let range = Readback::encode(&self.device, &mut encoder, &t.range, 4);
        let display =
            with_post.then(|| Readback::encode(&self.device, &mut encoder, &t.display, 4));
        self.queue.submit([encoder.finish()]);
        let read = |r: &Readback| r.wait_rows(&self.device).map_err(RenderError::Readback);
        let radiance = read(&radiance)?
            .chunks_exact(8)
            .map(|b| {
                let h = |i: usize| half::f16::from_le_bytes([b[i], b[i + 1]]).to_f32();
                [h(0), h(2), h(4), h(6)]
            })
            .collect();
        let range_m = read(&range)?
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        let display = display.as_ref().map(read).transpose()?;
        let gpu_ms = self
            .timestamps
            .as_ref()
            .and_then(|t| t.read(&self.device))
            .map(|g| g.total_ms);
        Ok(Frame {
            width,
            height,
            radiance,
            range_m,
            display,
            meshes_drawn,
            gpu_ms,
        })
    }

    /// Renders what the product shows at `width × height`: the scene at
    /// the quality preset's render scale, always through post (tone map;
    /// the grade, blur, grain and vignette when the scene asks for post),
    /// and reads back only the 8-bit image.
    pub fn render_display(
        &self,
        scene: &RenderScene,
        width: u32,
        height: u32,
    ) -> Result<DisplayFrame, RenderError> {
        let mut res = self.res.lock().unwrap_or_else(|p| p.into_inner());
        let key = self.display_key(scene, width, height);
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let meshes_drawn =
            self.encode(&mut res, &mut encoder, scene, key, PostTo::Offscreen, false);
        let display = res.display_readback(&self.device, key).clone();
        display.copy_from(&mut encoder, &res.targets(key).display);
        self.queue.submit([encoder.finish()]);
        let rgba = display
            .wait_rows(&self.device)
            .map_err(RenderError::Readback)?;
        let gpu = self.timestamps.as_ref().and_then(|t| t.read(&self.device));
        Ok(DisplayFrame {
            width,
            height,
            rgba,
            gpu_ms: gpu.map(|g| g.total_ms),
            gpu,
            meshes_drawn,
        })
    }

    /// Encodes the product view into `view` (a window's swapchain
    /// texture of `format`, `width × height`) in `encoder`, for the caller
    /// to submit with what else the frame holds (a window's overlay and
    /// copies); returns meshes drawn. `raw`: a view of the texture without
    /// its sRGB coding, where it has one (at a reduced render scale post's
    /// picture is enlarged into it). The frame's uniforms are written to
    /// the renderer's one set of buffers: submit before rendering anything
    /// else with it.
    pub fn encode_to_view(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &RenderScene,
        (view, format, raw): (
            &wgpu::TextureView,
            wgpu::TextureFormat,
            Option<&wgpu::TextureView>,
        ),
        width: u32,
        height: u32,
    ) -> usize {
        let mut res = self.res.lock().unwrap_or_else(|p| p.into_inner());
        let key = self.display_key(scene, width, height);
        self.encode(
            &mut res,
            encoder,
            scene,
            key,
            PostTo::View(view, format, raw),
            false,
        )
    }

    /// Compiles what the frames of `scene` drawn into `format` can need
    /// before the first is shown: the pipelines for the camera above and
    /// under the water (below the troughs, with the far cells' pipelines)
    /// and for both states of the daylight field (structure comes into
    /// its box as the vehicle moves), made side by side on the cores
    /// (`make_pipelines`), and the software rasteriser's own variants,
    /// which it builds at the first draw, by drawing each case once into
    /// a small target (and baking the daylight field once). A dive then
    /// starts after this instead of freezing in its first seconds (each
    /// scene pipeline costs ~80 ms to make on lavapipe, a dive needs 18, and
    /// the first draw with one costs as much again). The auto exposure
    /// meters a channel of its own here, so no camera's exposure moves.
    pub fn warm_up(&self, scene: &RenderScene, format: wgpu::TextureFormat) {
        let (w, h) = (64, 36);
        let texture = texture_2d(
            &self.device,
            "warm-up",
            (w, h),
            (format, &[format.remove_srgb_suffix()]),
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let view = texture.create_view(&Default::default());
        let raw = texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(format.remove_srgb_suffix()),
            ..Default::default()
        });
        let mut scene = scene.clone();
        scene.auto_exposure = scene.auto_exposure.map(|_| WARM_UP_METER_CHANNEL);
        let mut res = self.res.lock().unwrap_or_else(|p| p.into_inner());
        let key = self.display_key(&scene, w, h);
        // Above and under the surface (the dive starts on the quay), with
        // and without structure shading the daylight; under it below the
        // troughs, where the far cells' pipelines are drawn too.
        let under_m = -(scene.swell.max_height_m() as f32 + 1.0);
        let cases = [(1.0, false), (1.0, true), (under_m, false), (under_m, true)];
        // Their pipelines first, made side by side.
        let mut keys: Vec<PipelineKey> = Vec::new();
        for (side_m, field) in cases {
            scene.camera.position.y = scene.sea_level_y + side_m;
            let mut v = FrameVariants::of(&scene, key, (Some((format, true)), false), field);
            v.far &= !res.full_detail;
            for k in FrameKeys::of(&scene, v).all() {
                if !keys.contains(&k) && !res.has_pipeline(k) {
                    keys.push(k);
                }
            }
        }
        for (k, made) in self.make_pipelines(&keys) {
            res.pipeline(k, || made);
        }
        // Then a frame of each, for the driver's own variants.
        for (side_m, field) in cases {
            scene.camera.position.y = scene.sea_level_y + side_m;
            res.field_override = Some(field);
            let mut encoder = self.device.create_command_encoder(&Default::default());
            self.encode(
                &mut res,
                &mut encoder,
                &scene,
                key,
                PostTo::View(&view, format, Some(&raw)),
                false,
            );
            self.queue.submit([encoder.finish()]);
        }
        res.field_override = None;
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let at = DaylightField::placement(field_anchor(&scene));
        res.warm_daylight(
            &self.daylight,
            (&self.queue, &mut encoder),
            at,
            scene.sea_level_y,
        );
        self.queue.submit([encoder.finish()]);
        let _ = self.device.poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        });
    }

    /// Pipeline variants made so far (each is made once, on first use or
    /// in `warm_up`).
    pub fn pipelines_cached(&self) -> usize {
        self.res
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .pipeline_count()
    }

    /// Meshes held on the GPU between frames.
    pub fn meshes_cached(&self) -> usize {
        self.res
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .mesh_count()
    }

    /// The device and queue, for a window's surface.
    pub fn device(&self) -> (&wgpu::Device, &wgpu::Queue) {
        (&self.device, &self.queue)
    }

    pub(crate) fn display_key(&self, scene: &RenderScene, width: u32, height: u32) -> TargetKey {
        let lowest = RESOLUTION_LEVELS[RESOLUTION_LEVELS.len() - 1];
        let dynamic = match scene.resolution_scale {
            s if s.is_finite() => s.clamp(lowest, 1.0),
            _ => 1.0,
        };
        let (w, h) = scaled(width, height, scene.quality.render_scale() * dynamic);
        (w, h, width, height)
    }

    /// Encodes every pass of one frame into the targets for `key`, and the
    /// post pass to `post`. Returns the meshes drawn.
    pub(crate) fn encode(
        &self,
        res: &mut Resources,
        encoder: &mut wgpu::CommandEncoder,
        scene: &RenderScene,
        key: TargetKey,
        post: PostTo<'_>,
        linear_readback: bool,
    ) -> usize {
        self.ensure_frame_resources(res, scene, key);
        self.mark(encoder, Mark::Start);
        // The daylight field, baked again only when what shades it moved.
        let field_at = DaylightField::placement(field_anchor(scene));
        let field = res.update_daylight(
            &self.daylight,
            (&self.queue, encoder),
            &scene.meshes,
            field_at,
            scene.sea_level_y,
        );
        let field = res.field_override.unwrap_or(field);
        let post_format = match post {
            PostTo::Nowhere => None,
            PostTo::Offscreen => Some((DISPLAY_FORMAT, true)),
            PostTo::View(_, format, raw) => Some((format, raw.is_some() || !format.is_srgb())),
        };
        let mut v = FrameVariants::of(scene, key, (post_format, linear_readback), field);
        v.far &= !res.full_detail;
        let pipelines = self.frame_pipelines(res, &FrameKeys::of(scene, v));
        self.ensure_binds(res, scene, key, v.auto_exposure);
        let res = &*res;
        let mut uniform = Self::uniform(scene, key.0, key.1);
        uniform.field = field_at;
        self.queue
            .write_buffer(&self.bufs.frame, 0, bytemuck::bytes_of(&uniform));
        let drawn = Drawn::of(scene, res, &uniform, v.far);
        let waves = waves_uniform(scene, &drawn.in_range);
        self.queue
            .write_buffer(&self.bufs.waves, 0, bytemuck::bytes_of(&waves));
        let snow = snow_uniform(scene);
        self.queue
            .write_buffer(&self.bufs.snow, 0, bytemuck::bytes_of(&snow));

        let lamps_bind = self.shadow_passes(encoder, scene, &drawn, v, res);
        self.mark(encoder, Mark::Shadows);
        let targets = res.targets(key);
        if let Some(water) = &pipelines.water {
            self.water_volume_passes(encoder, targets, water, lamps_bind);
        }
        self.mark(encoder, Mark::Beams);
        {
            let mut pass = depth_pass(encoder, &targets.depth_view, "depth prepass");
            pass.set_pipeline(&self.prepass_pipeline);
            pass.set_bind_group(0, &self.bufs.frame_bind, &[]);
            drawn.draw_cells(&mut pass, |_| true, None);
        }
        self.mark(encoder, Mark::Prepass);
        let binds = [
            &self.bufs.frame_bind,
            lamps_bind,
            res.bind(BindKey::WaterIn(key)),
        ];
        let frame = SceneDraw {
            scene,
            targets,
            pipelines: &pipelines,
            drawn: &drawn,
            uniform: &uniform,
            waves: &waves,
            snow: &snow,
        };
        self.scene_pass(encoder, frame, binds, key.1);
        self.mark(encoder, Mark::Scene);
        let post_view = match post {
            PostTo::Nowhere => None,
            PostTo::Offscreen => Some(&targets.display_view),
            PostTo::View(view, _, _) => Some(view),
        };
        // The upscale pass's output: the same texture without sRGB coding.
        let raw_view = match post {
            PostTo::Nowhere => None,
            PostTo::Offscreen => Some(&targets.display_raw_view),
            PostTo::View(view, _, raw) => Some(raw.unwrap_or(view)),
        };
        if let (Some(view), Some(pipeline)) = (post_view, &pipelines.post) {
            let enlarged = pipelines.upscale.as_ref().zip(targets.graded_view.as_ref());
            let out = PostOutput {
                view: enlarged.map_or(view, |(_, (graded, _))| graded),
                pipeline,
                size: enlarged.map_or((key.2, key.3), |_| (key.0, key.1)),
                enlarged_to: enlarged.map(|_| (key.2, key.3)),
            };
            self.post_pass(encoder, scene, (res, key), out, v.auto_exposure);
            if let (Some((upscale, _)), Some(raw)) = (enlarged, raw_view) {
                fullscreen(
                    encoder,
                    "upscale",
                    (raw, wgpu::LoadOp::Clear(wgpu::Color::BLACK)),
                    upscale,
                    &[res.bind(BindKey::Upscale(key))],
                );
            }
        }
        if let Some(t) = &self.timestamps {
            t.mark(encoder, Mark::End);
            t.resolve(encoder);
        }
        drawn.in_view.len()
    }

    /// A timestamp at `m`, where the adapter takes them.
    fn mark(&self, encoder: &mut wgpu::CommandEncoder, m: Mark) {
        if let Some(t) = &self.timestamps {
            t.mark(encoder, m);
        }
    }

    /// Makes what a frame of `scene` at `key` draws into and with, where
    /// it is not made yet: the meshes' buffers, the targets, the shadow
    /// maps, the auto exposure's meter, the daylight field and the sea
    /// surface's grid.
    fn ensure_frame_resources(&self, res: &mut Resources, scene: &RenderScene, key: TargetKey) {
        let device = &self.device;
        res.sync_meshes(device, &scene.meshes);
        res.ensure_targets(device, key);
        let (_, map_size, _) = scene.quality.settings();
        let shadows = scene.shadows && !scene.side_lamps.is_empty();
        res.ensure_shadow_maps(device, if shadows { map_size } else { 1 });
        res.ensure_meter(device, scene.auto_exposure);
        if res.daylight.is_none() {
            res.daylight = Some(DaylightField::new(device, &self.daylight));
        }
        if res.grid.is_none() {
            let (grid, indices, patches) = surface_grid();
            res.grid = Some((
                upload(
                    device,
                    Some("surface grid"),
                    bytemuck::cast_slice(&grid),
                    wgpu::BufferUsages::VERTEX,
                ),
                upload(
                    device,
                    Some("surface grid"),
                    bytemuck::cast_slice(&indices),
                    wgpu::BufferUsages::INDEX,
                ),
                patches,
            ));
        }
    }

    /// The pipelines `keys` name, made on first use.
    fn frame_pipelines(&self, res: &mut Resources, keys: &FrameKeys) -> FramePipelines {
        let mut get = |k| self.pipeline(res, k);
        FramePipelines {
            scene: keys.scene.map(&mut get),
            scene_far: keys.scene_far.map(|f| f.map(&mut get)),
            post: keys.post.map(&mut get),
            upscale: keys.upscale.map(&mut get),
            water: keys.water.map(|w| w.map(&mut get)),
            backdrop: get(keys.backdrop),
            surface: get(keys.surface),
        }
    }

    /// Makes the pipelines `keys` name, on as many threads as there are
    /// cores (up to four): a software driver compiles each on the thread
    /// that asks, ~80 ms for a scene pipeline on lavapipe.
    fn make_pipelines(&self, keys: &[PipelineKey]) -> Vec<(PipelineKey, wgpu::RenderPipeline)> {
        let threads = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .clamp(1, 4);
        std::thread::scope(|s| {
            let workers: Vec<_> = (0..threads)
                .map(|t| {
                    s.spawn(move || {
                        keys.iter()
                            .skip(t)
                            .step_by(threads)
                            .map(|&k| (k, self.make_pipeline(k)))
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            // A worker that failed leaves its pipelines to be made on
            // first use.
            workers
                .into_iter()
                .flat_map(|w| w.join().unwrap_or_default())
                .collect()
        })
    }

    /// The water volume, four range slices a pass (what a render pass may
    /// hold of 8-bit targets).
    fn water_volume_passes(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &Targets,
        pipelines: &[wgpu::RenderPipeline; 2],
        lamps_bind: &wgpu::BindGroup,
    ) {
        for (half, pipeline) in pipelines.iter().enumerate() {
            let slice = |k: u32| {
                Some(wgpu::RenderPassColorAttachment {
                    view: &targets.water_view,
                    depth_slice: Some(4 * half as u32 + k),
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("water volume"),
                color_attachments: &[slice(0), slice(1), slice(2), slice(3)],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.bufs.frame_bind, &[]);
            pass.set_bind_group(1, lamps_bind, &[]);
            pass.draw(0..3, 0..1);
        }
    }

    /// The scene pass over the prepass's depth: the meshes family by
    /// family, the open water behind them, the sea surface and the snow.
    /// `binds`: the frame, the lamps and the water volume.
    fn scene_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame: SceneDraw<'_>,
        binds: [&wgpu::BindGroup; 3],
        height_px: u32,
    ) {
        let SceneDraw {
            scene,
            targets,
            pipelines,
            drawn,
            uniform,
            waves,
            snow,
        } = frame;
        let underwater = scene.camera.position.y < scene.sea_level_y;
        // Cleared to the veil, under water, where nothing is drawn.
        let background = if scene.view == View::Final && underwater {
            wgpu::Color {
                r: uniform.veil[0] as f64,
                g: uniform.veil[1] as f64,
                b: uniform.veil[2] as f64,
                a: 1.0,
            }
        } else {
            wgpu::Color::BLACK
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[
                Some(color_attachment(
                    &targets.radiance_view,
                    wgpu::LoadOp::Clear(background),
                )),
                Some(color_attachment(
                    &targets.range_view,
                    wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                )),
            ],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        for (i, b) in binds.iter().enumerate() {
            pass.set_bind_group(i as u32, *b, &[]);
        }
        for (i, family) in SCENE_FAMILIES.iter().enumerate() {
            let of_family = |m: &GpuMesh| m.material.family() == *family;
            drawn.draw_cells(
                &mut pass,
                of_family,
                Some((CellDraw::Near, &pipelines.scene[i])),
            );
            let far = FAR_FAMILIES.iter().position(|f| f == family);
            if let (Some(far), Some(j)) = (&pipelines.scene_far, far) {
                drawn.draw_cells(&mut pass, of_family, Some((CellDraw::Far, &far[j])));
            }
        }
        // The backdrop before the surface: seen from above, the sea
        // surface blends over the water behind it.
        pass.set_pipeline(&pipelines.backdrop);
        pass.draw(0..3, 0..1);
        let view_proj = glam::Mat4::from_cols_array_2d(&uniform.view_proj);
        if scene.surface
            && let Some(grid) = &drawn.grid
        {
            pass.set_pipeline(&pipelines.surface);
            pass.set_bind_group(0, &self.bufs.surface_bind, &[]);
            draw_surface(&mut pass, grid, scene, waves, view_proj);
        }
        if scene.snow && scene.view == View::Final && underwater {
            pass.set_pipeline(&self.snow_pipeline);
            pass.set_bind_group(0, &self.bufs.snow_bind, &[]);
            let field = SnowBox {
                camera_m: scene.camera.position,
                drift_m: Vec3::new(snow.drift[0], snow.drift[1], snow.drift[2]),
                half_m: SNOW_BOX_HALF_M,
                reach_m: snow_reach_m(view_proj, height_px),
            };
            for run in visible_snow(view_proj, field, snow.size[1] as u32) {
                pass.draw(0..3, run);
            }
        }
    }

    /// Makes the bind groups this frame uses that are not made yet: they
    /// are kept with the targets or the shadow maps they bind.
    fn ensure_binds(
        &self,
        res: &mut Resources,
        scene: &RenderScene,
        key: TargetKey,
        channel: Option<u32>,
    ) {
        let device = &self.device;
        let (_, map_size, pcf) = scene.quality.settings();
        let shadows = scene.shadows && !scene.side_lamps.is_empty();
        let size = if shadows { map_size } else { 1 };
        res.ensure_bind(
            BindKey::Lamps {
                size,
                hard: pcf == 0,
            },
            |res| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("lamps"),
                    layout: &self.lamps_layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: self.bufs.lamps.as_entire_binding(),
                        },
                        bind_view(1, &res.shadow_maps(size).array),
                        bind_sampler(
                            2,
                            if pcf == 0 {
                                &self.hard_shadow_sampler
                            } else {
                                &self.shadow_sampler
                            },
                        ),
                        bind_view(
                            3,
                            res.daylight
                                .as_ref()
                                .expect("the daylight field is made first")
                                .view(),
                        ),
                        bind_sampler(4, &self.daylight.sampler),
                    ],
                })
            },
        );
        res.ensure_bind(BindKey::WaterIn(key), |res| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("water volume"),
                layout: &self.water_in_layout,
                entries: &[
                    bind_view(1, &res.targets(key).water_view),
                    bind_sampler(2, &self.linear_sampler),
                ],
            })
        });
        res.ensure_bind(BindKey::Upscale(key), |res| {
            let targets = res.targets(key);
            let graded =
                (targets.graded_view.as_ref()).map_or(&targets.display_view, |(_, raw)| raw);
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("upscale"),
                layout: &self.post_layout,
                entries: &[
                    bind_view(0, graded),
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: self.bufs.upscale.as_entire_binding(),
                    },
                    bind_sampler(2, &self.linear_sampler),
                    bind_view(4, &res.meter_now().view),
                ],
            })
        });
        for c in [None, channel] {
            res.ensure_bind(BindKey::Post(key, c), |res| {
                let targets = res.targets(key);
                let factor = match c {
                    None => &res.meter_now().view,
                    Some(c) => &res.meter(c).view,
                };
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("post"),
                    layout: &self.post_layout,
                    entries: &[
                        bind_view(0, &targets.radiance_view),
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: self.bufs.post.as_entire_binding(),
                        },
                        bind_sampler(2, &self.linear_sampler),
                        bind_view(4, factor),
                    ],
                })
            });
        }
    }

    /// Post: exposure and tone map always; the grade, blur, grain and
    /// vignette when the scene asks for post. Upsamples the radiance to
    /// the output size.
    fn post_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &RenderScene,
        (res, key): (&Resources, TargetKey),
        out: PostOutput<'_>,
        channel: Option<u32>,
    ) {
        let PostOutput {
            view,
            pipeline,
            size: (out_w, out_h),
            ..
        } = out;
        let meter_now = res.meter_now();
        let meter = channel.map(|c| res.meter(c));
        let effects = if scene.post { 1.0 } else { 0.0 };
        // The auto exposure's lag toward this frame: at once on a camera's
        // first frame, after a jump back in time (a restart) or a long gap.
        let weight = meter
            .and_then(|m| m.metered_at_s.get())
            .map(|last| scene.time_s - last)
            .filter(|dt| (0.0..5.0 * AUTO_EXPOSURE_TAU_S).contains(dt))
            .map_or(1.0, |dt| 1.0 - (-dt / AUTO_EXPOSURE_TAU_S).exp());
        let uniform = PostUniform {
            params: [
                scene.exposure,
                POST_BLUR * effects,
                POST_GRAIN * effects,
                POST_VIGNETTE * effects,
            ],
            extra: [
                (scene.time_s.fract() * 97.0) as f32,
                effects,
                out_w as f32,
                out_h as f32,
            ],
            meter: [
                weight as f32,
                AUTO_EXPOSURE_KEY,
                AUTO_EXPOSURE_MIN_FACTOR,
                AUTO_EXPOSURE_MAX_FACTOR,
            ],
            dome: [
                scene.dome_fog.clamp(0.0, 1.0),
                if scene.video_lost { 1.0 } else { 0.0 },
                0.0,
                0.0,
            ],
        };
        self.queue
            .write_buffer(&self.bufs.post, 0, bytemuck::bytes_of(&uniform));
        if let Some(size) = out.enlarged_to {
            let mut enlarged = uniform;
            enlarged.extra[2..4].copy_from_slice(&[size.0 as f32, size.1 as f32]);
            self.queue
                .write_buffer(&self.bufs.upscale, 0, bytemuck::bytes_of(&enlarged));
        }
        if let Some(previous) = meter {
            // Meter from the previous factor into this frame's, which post
            // reads and which then becomes the channel's previous.
            fullscreen(
                encoder,
                "auto exposure",
                (&meter_now.view, wgpu::LoadOp::Clear(wgpu::Color::BLACK)),
                &self.meter_pipeline,
                &[res.bind(BindKey::Post(key, channel))],
            );
            previous.metered_at_s.set(Some(scene.time_s));
        }
        fullscreen(
            encoder,
            "post",
            (view, wgpu::LoadOp::Clear(wgpu::Color::BLACK)),
            pipeline,
            &[res.bind(BindKey::Post(key, None))],
        );
        if let Some(previous) = meter {
            encoder.copy_texture_to_texture(
                meter_now.texture.as_image_copy(),
                previous.texture.as_image_copy(),
                wgpu::Extent3d {
                    width: 1,
                    height: 1,
                    depth_or_array_layers: 1,
                },
            );
        }
    }

    /// Renders each side lamp's shadow map (one for both where they share
    /// it) and returns the scene pass's lamp bind group (a 1×1 cleared
    /// map when there is nothing to shadow).
    fn shadow_passes<'r>(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &RenderScene,
        drawn: &Drawn<'_>,
        v: FrameVariants,
        res: &'r Resources,
    ) -> &'r wgpu::BindGroup {
        let (_, map_size, pcf) = scene.quality.settings();
        let shadows = scene.shadows && !scene.side_lamps.is_empty();
        let size = if shadows { map_size } else { 1 };
        let maps = res.shadow_maps(size);
        // Shadow shafts in the water (the beams sample the maps along the
        // view rays, `FrameKeys::of`).
        let shafts = v
            .water_pass(scene.shadows && pcf >= 2)
            .is_some_and(|k| k.shadowed);
        // The lamps' reach: under water their light keeps under 1/1000 of
        // itself past the draw range, so what lies beyond casts no shadow
        // anyone can see (the shadow maps' far plane) and scatters nothing
        // back (the end of the beams' march, at most 20 m).
        let underwater = scene.camera.position.y < scene.sea_level_y;
        let reach_m = if underwater {
            draw_range_m(&scene.water).clamp(1.0, 80.0)
        } else {
            80.0
        };
        let b = WaterColour::of(&scene.water).scattering_rgb;
        let mut uniform = LampsUniform {
            shadow_view_proj: [glam::Mat4::IDENTITY.to_cols_array_2d(); 2],
            // The shadow filter is the scene pipeline's SHADOW_TAPS.
            quality: [0.0, 1.0 / size as f32, 0.0, 0.0],
            scattering: [b[0] as f32, b[1] as f32, b[2] as f32, BEAM_DIVISOR as f32],
        };
        // Each map's eye and axis: the lamp's own, or for a shared map the
        // pair's midpoint and mean axis.
        let views: Vec<(Vec3, Vec3, f32)> = if v.shared_shadow {
            let (a, b) = (&scene.side_lamps[0], &scene.side_lamps[1]);
            vec![(
                0.5 * (a.position + b.position),
                (a.axis.normalize() + b.axis.normalize()).normalize(),
                a.half_angle_deg.max(b.half_angle_deg),
            )]
        } else {
            scene
                .side_lamps
                .iter()
                .take(2)
                .map(|l| (l.position, l.axis.normalize(), l.half_angle_deg))
                .collect()
        };
        for (i, (eye, axis, half_angle_deg)) in views.into_iter().enumerate() {
            let up = if axis.y.abs() > 0.95 {
                Vec3::X
            } else {
                Vec3::Y
            };
            let view = glam::camera::rh::view::look_to_mat4(eye, axis, up);
            // The beam carries on past its half angle (a fifth of its
            // power at 1.5 times it), so the map looks wider.
            let fov = (2.0 * (half_angle_deg * 1.5 + 5.0)).min(130.0).to_radians();
            let proj = glam::camera::rh::proj::directx::perspective(fov, 1.0, 0.05, reach_m);
            let view_proj = proj * view;
            uniform.shadow_view_proj[i] = view_proj.to_cols_array_2d();
            if !shadows {
                continue;
            }
            let (vbuf, vbind) = &self.bufs.shadow_views[i];
            self.queue
                .write_buffer(vbuf, 0, bytemuck::cast_slice(&view_proj.to_cols_array()));
            let mut pass = depth_pass(encoder, &maps.layers[i], "shadow");
            pass.set_pipeline(&self.shadow_pipeline);
            pass.set_bind_group(0, vbind, &[]);
            // The casters: in the map's frustum and, unless the beams'
            // shafts sample the map along the view rays, no farther from
            // the lamp than what receives the shadows.
            let casters = CellView {
                planes: frustum_planes(view_proj),
                eye,
                far: None,
                reach_m: (!shafts)
                    .then(|| drawn.near_bounds.map_or(0.0, |b| caster_reach_m(eye, b))),
            };
            for m in &drawn.in_range {
                let runs = casters.runs(&m.cells, m.index_count);
                if !runs.is_empty() {
                    draw_runs(&mut pass, m, runs.into_iter().map(|(run, _)| run));
                }
            }
        }
        if !shadows {
            // Clear both layers so the bound map is defined.
            for layer in &maps.layers {
                depth_pass(encoder, layer, "shadow clear");
            }
        }
        self.queue
            .write_buffer(&self.bufs.lamps, 0, bytemuck::bytes_of(&uniform));
        res.bind(BindKey::Lamps {
            size,
            hard: pcf == 0,
        })
    }
}

/// For a camera under the water below every trough, the height above
/// which structure is hidden from it, world y (see `CUT_ABOVE_WATER_Y_M`:
/// the surface is opaque from below): the highest crest. `None` for a
/// camera above the water or among the waves, or a frame without the
/// surface.
/// The point the frame's daylight field is placed round: the scene's
/// anchor (the vehicle), else the camera.
fn field_anchor(scene: &RenderScene) -> Vec3 {
    scene.daylight_anchor.unwrap_or(scene.camera.position)
}

fn hidden_above_y(scene: &RenderScene) -> Option<f32> {
    let crest_m = scene.swell.max_height_m() as f32 + 0.1;
    let under = scene.camera.position.y < scene.sea_level_y - crest_m;
    (under && scene.surface && scene.view == View::Final).then_some(scene.sea_level_y + crest_m)
}

/// One screen-covering triangle into `target` with `pipeline` and its
/// bind groups in order.
fn fullscreen(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    (view, load): (&wgpu::TextureView, wgpu::LoadOp<wgpu::Color>),
    pipeline: &wgpu::RenderPipeline,
    groups: &[&wgpu::BindGroup],
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(color_attachment(view, load))],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_pipeline(pipeline);
    for (i, g) in groups.iter().enumerate() {
        pass.set_bind_group(i as u32, *g, &[]);
    }
    pass.draw(0..3, 0..1);
}

/// Draws `runs` of a mesh's index buffer.
fn draw_runs(pass: &mut wgpu::RenderPass<'_>, m: &GpuMesh, runs: impl Iterator<Item = Range<u32>>) {
    pass.set_vertex_buffer(0, m.vertices.slice(..));
    pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
    for run in runs {
        pass.draw_indexed(run, 0, 0..1);
    }
}

fn color_attachment<'a>(
    view: &'a wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPassColorAttachment<'a> {
    wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        },
    }
}

/// The mesh families in the order the scene pass draws them, each with
/// its own pipeline.
const SCENE_FAMILIES: [MaterialFamily; 5] = [
    MaterialFamily::Plain,
    MaterialFamily::Hull,
    MaterialFamily::Fitting,
    MaterialFamily::Seabed,
    MaterialFamily::Concrete,
];

/// The pipeline variants one frame draws with, in `FramePipelines`'s
/// shape.
struct FrameKeys {
    scene: [PipelineKey; 5],
    scene_far: Option<[PipelineKey; 3]>,
    post: Option<PipelineKey>,
    upscale: Option<PipelineKey>,
    water: Option<[PipelineKey; 2]>,
    backdrop: PipelineKey,
    surface: PipelineKey,
}

impl FrameKeys {
    fn of(scene: &RenderScene, v: FrameVariants) -> Self {
        // Shadow shafts in the water where the preset filters its shadows
        // widest (high); see scene.wgsl, beams().
        let shafts = scene.shadows && scene.quality.settings().2 >= 2;
        Self {
            scene: SCENE_FAMILIES.map(|f| v.scene(f)),
            scene_far: v.far.then(|| FAR_FAMILIES.map(|f| v.scene_far(f))),
            post: v.post,
            upscale: v.upscale,
            water: v
                .water_pass(shafts)
                .map(|key| [0, 1].map(|half| PipelineKey::Water { key, half })),
            backdrop: PipelineKey::Backdrop { water: v.water() },
            surface: PipelineKey::Surface { water: v.water() },
        }
    }

    /// Every key, once each.
    fn all(&self) -> Vec<PipelineKey> {
        let mut keys: Vec<PipelineKey> = self.scene.to_vec();
        keys.extend(self.scene_far.iter().flatten());
        keys.extend(self.post);
        keys.extend(self.upscale);
        keys.extend(self.water.iter().flatten());
        keys.extend([self.backdrop, self.surface]);
        keys
    }
}

/// The families drawn with a far pipeline past the far range: the big
/// meshes (the hull, the seabed, the quay and piles); the rest (the
/// vehicle, fittings, fenders, lettering) are small and mostly near.
pub(crate) const FAR_FAMILIES: [MaterialFamily; 3] = [
    MaterialFamily::Hull,
    MaterialFamily::Seabed,
    MaterialFamily::Concrete,
];

/// The pipelines one frame draws with (made, or found, before its passes).
struct FramePipelines {
    /// Per `SCENE_FAMILIES`.
    scene: [wgpu::RenderPipeline; 5],
    /// Per `FAR_FAMILIES`, for the far cells, where the frame has them.
    scene_far: Option<[wgpu::RenderPipeline; 3]>,
    post: Option<wgpu::RenderPipeline>,
    upscale: Option<wgpu::RenderPipeline>,
    /// Each half of the water volume's slices, where the frame has one.
    water: Option<[wgpu::RenderPipeline; 2]>,
    backdrop: wgpu::RenderPipeline,
    surface: wgpu::RenderPipeline,
}

/// What of the scene's meshes one frame draws.
struct Drawn<'r> {
    /// Those within the water's draw range: the shadows and Snell's
    /// window's boxes look among these (from the lamps and the sky).
    in_range: Vec<&'r GpuMesh>,
    /// Those of them in the camera's frustum, less what stands out of
    /// the water unseen from under it.
    in_view: Vec<&'r GpuMesh>,
    /// Per mesh in view, the runs of its cells drawn and how: those in
    /// the frustum, only the triangles reaching down to
    /// `CUT_ABOVE_WATER_Y_M` where the rest is hidden.
    runs: Vec<Vec<(Range<u32>, CellDraw)>>,
    /// The bounds of the cells drawn near: all that receives the lamps'
    /// shadows.
    near_bounds: Option<Bounds>,
    /// The sea surface's grid.
    grid: Option<&'r SurfaceGrid>,
}

impl<'r> Drawn<'r> {
    fn of(scene: &RenderScene, res: &'r Resources, uniform: &FrameUniform, far: bool) -> Self {
        let underwater = scene.camera.position.y < scene.sea_level_y;
        let range_limit = if underwater {
            draw_range_m(&scene.water)
        } else {
            f32::INFINITY
        };
        // Range-limited drawing: what lies wholly beyond the water's draw
        // range cannot show, so murkier water draws less.
        let in_range: Vec<&GpuMesh> = scene
            .meshes
            .iter()
            .filter_map(|m| res.mesh(m))
            .filter(|m| within_range(m, scene.camera.position, range_limit))
            .collect();
        // The camera's passes skip what lies outside its frustum.
        let planes = frustum_planes(glam::Mat4::from_cols_array_2d(&uniform.view_proj));
        // From under the water, what stands out of it above the crests is
        // hidden (`CUT_ABOVE_WATER_Y_M`): whole meshes, and the triangles
        // of the rest above the cut.
        let hidden_above = hidden_above_y(scene).filter(|_| !res.draw_hidden);
        let in_view: Vec<&GpuMesh> = in_range
            .iter()
            .copied()
            .filter(|m| sphere_in_frustum(&planes, m.centre, m.radius))
            .filter(|m| hidden_above.is_none_or(|y| m.min.y <= y))
            .collect();
        let low_only = hidden_above.is_some_and(|y| y <= CUT_ABOVE_WATER_Y_M);
        let cells = CellView {
            planes,
            eye: scene.camera.position,
            far: far_cells(scene).filter(|_| far),
            reach_m: None,
        };
        // The small meshes' families have no far pipeline: all near.
        let near_only = CellView { far: None, ..cells };
        let view_of = |m: &GpuMesh| {
            if FAR_FAMILIES.contains(&m.material.family()) {
                &cells
            } else {
                &near_only
            }
        };
        let end = |m: &GpuMesh| {
            if low_only {
                m.index_count_low
            } else {
                m.index_count
            }
        };
        let runs = in_view
            .iter()
            .map(|m| view_of(m).runs(&m.cells, end(m)))
            .collect();
        let near_bounds = in_view
            .iter()
            .fold(None, |b, m| view_of(m).near_bounds(&m.cells, end(m), b));
        Self {
            in_range,
            in_view,
            runs,
            near_bounds,
            grid: res.grid.as_ref(),
        }
    }

    /// Draws the runs of the meshes in view that `keep` keeps: those
    /// drawn as `with` says with its pipeline (set only where there is
    /// something to draw), or all with the pass's pipeline.
    fn draw_cells(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        keep: impl Fn(&GpuMesh) -> bool,
        with: Option<(CellDraw, &wgpu::RenderPipeline)>,
    ) {
        let mut pipeline = with.map(|(_, p)| p);
        for (m, runs) in self.in_view.iter().zip(&self.runs) {
            if !keep(m) {
                continue;
            }
            let mut drawn = runs
                .iter()
                .filter(|(_, how)| with.is_none_or(|(want, _)| *how == want))
                .peekable();
            if drawn.peek().is_none() {
                continue;
            }
            if let Some(p) = pipeline.take() {
                pass.set_pipeline(p);
            }
            draw_runs(pass, m, drawn.map(|(run, _)| run.clone()));
        }
    }
}

/// The far cells of a frame's meshes (`mesh_cells`): in the pilot's
/// picture from under the water, below every trough, past the far range;
/// none for a camera among the waves or above them, or a tool view.
pub(crate) fn far_cells(scene: &RenderScene) -> Option<FarCells> {
    let below_y = scene.sea_level_y - (scene.swell.max_height_m() as f32 + 0.1);
    (scene.view == View::Final && scene.camera.position.y < below_y).then(|| FarCells {
        range_m: far_range_m(&scene.water),
        below_y,
    })
}

/// What the scene pass draws and with what.
#[derive(Clone, Copy)]
struct SceneDraw<'a> {
    scene: &'a RenderScene,
    targets: &'a Targets,
    pipelines: &'a FramePipelines,
    drawn: &'a Drawn<'a>,
    uniform: &'a FrameUniform,
    waves: &'a WavesUniform,
    snow: &'a SnowUniform,
}

/// The marine snow's uniform: denser as the water turns murky, drifting
/// with the current.
fn snow_uniform(scene: &RenderScene) -> SnowUniform {
    let turbidity = ((WaterOptics::RANGE_M.1 - scene.water.visibility_m)
        / (WaterOptics::RANGE_M.1 - WaterOptics::RANGE_M.0))
        .clamp(0.0, 1.0) as f32;
    let specks = (SNOW_SPECKS_CLEAR as f32 * (1.0 + 6.0 * turbidity)) as u32;
    let per_cell = specks.div_ceil(SNOW_CELLS_PER_AXIS.pow(3));
    let drift = scene.current_mps * scene.time_s as f32;
    SnowUniform {
        drift: [drift.x, drift.y, drift.z, SNOW_BOX_HALF_M],
        size: [SNOW_SPECK_RADIUS_M, per_cell as f32, 0.0, 0.0],
    }
}

/// A depth-only render pass that clears `view` to the far plane.
pub(crate) fn depth_pass<'e>(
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

/// The auto exposure's channel for `Renderer::warm_up`'s frames (no
/// camera's).
const WARM_UP_METER_CHANNEL: u32 = u32::MAX;

/// The largest radius `snow.wgsl` draws a speck at anywhere in its box, m:
/// its own disc, its circle of confusion, or three quarters of a pixel at
/// the box's corner, whichever is largest (the same terms as `vs_snow`).
fn snow_reach_m(view_proj: glam::Mat4, height_px: u32) -> f32 {
    let farthest = SNOW_BOX_HALF_M * 3f32.sqrt();
    let disc = 1.5 * SNOW_SPECK_RADIUS_M;
    let blur = 0.5 * CAMERA_APERTURE_M * (farthest - CAMERA_FOCUS_M).abs().max(CAMERA_FOCUS_M)
        / CAMERA_FOCUS_M;
    // Metres per pixel at the corner: the projection's y scale is the
    // clip y per metre at unit depth (the view matrix is a rotation).
    let y_scale = view_proj.row(1).truncate().length().max(1e-6);
    let pixel = 2.0 * farthest / (height_px.max(1) as f32 * y_scale);
    disc.hypot(blur).max(0.75 * pixel)
}

/// True when some part of the mesh's bounding sphere is within `range` of
/// `eye`.
fn within_range(mesh: &GpuMesh, eye: Vec3, range: f32) -> bool {
    !range.is_finite() || eye.distance(mesh.centre) - mesh.radius <= range
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Material, Quality};

    /// Scene size equal to the output (tools, the high preset).
    const NATIVE: TargetKey = (960, 540, 960, 540);
    /// The medium preset's ¾ render scale.
    const SCALED: TargetKey = (720, 405, 960, 540);

    fn lit_underwater() -> RenderScene {
        let mut s = RenderScene::open_water(15.0);
        let (eye, forward) = (s.camera.position, s.camera.forward);
        s.mount_lamp_rig(eye, forward);
        s.post = true;
        s
    }

    fn scene_key(k: PipelineKey) -> (bool, u32, u32) {
        match k {
            PipelineKey::Scene {
                lit,
                shadow_taps,
                fouling,
                ..
            } => (lit, shadow_taps, fouling),
            _ => panic!("not a scene key: {k:?}"),
        }
    }

    fn variants(s: &RenderScene) -> FrameVariants {
        FrameVariants::of(s, SCALED, (None, false), false)
    }

    #[test]
    fn shadow_filter_is_the_presets_and_compiled_out_without_shadows() {
        let mut s = lit_underwater();
        let taps = |s: &RenderScene| scene_key(variants(s).scene(MaterialFamily::Plain)).1;
        for (quality, expected) in [(Quality::Low, 1), (Quality::Medium, 4), (Quality::High, 9)] {
            s.quality = quality;
            assert_eq!(taps(&s), expected, "{quality:?}");
        }
        s.shadows = false;
        assert_eq!(taps(&s), 0, "shadows off: the bare beams");
        let mut dark = RenderScene::open_water(15.0);
        dark.quality = Quality::High;
        let v = variants(&dark);
        assert_eq!(
            scene_key(v.scene(MaterialFamily::Plain)),
            (false, 0, 0),
            "lights off: no lamp code"
        );
        assert!(!v.lit && !v.beams);
        // The rig's two lamps share one shadow map; lamps apart do not.
        assert!(variants(&lit_underwater()).shared_shadow);
        let mut apart = lit_underwater();
        apart.side_lamps[1].position.x += 2.0;
        assert!(!variants(&apart).shared_shadow);
    }

    #[test]
    fn only_hull_meshes_carry_the_fouling_levels_code() {
        let mut s = lit_underwater();
        let expected = [0, 1, 2, 3, 3, 4];
        for (lof, want) in expected.into_iter().enumerate() {
            s.fouling_lof = lof as u8;
            let v = variants(&s);
            for family in [MaterialFamily::Hull, MaterialFamily::Fitting] {
                assert_eq!(scene_key(v.scene(family)).2, want, "LoF {lof}");
            }
            for family in [
                MaterialFamily::Plain,
                MaterialFamily::Seabed,
                MaterialFamily::Concrete,
            ] {
                assert_eq!(
                    scene_key(v.scene(family)).2,
                    0,
                    "LoF {lof}: {family:?} never fouls"
                );
            }
        }
        for m in [
            Material::PaintedSteel,
            Material::Fitting,
            Material::Bronze,
            Material::Zinc,
        ] {
            assert!(m.can_foul(), "{m:?}");
        }
        for m in [
            Material::Concrete,
            Material::Sand,
            Material::Rubber,
            Material::Frame,
        ] {
            assert!(!m.can_foul(), "{m:?}");
        }
    }

    #[test]
    fn post_is_enlarged_only_from_a_smaller_scene_into_a_view_without_srgb_coding() {
        let keys = |key, post| {
            let v = FrameVariants::of(&lit_underwater(), key, (Some(post), false), false);
            (v.post, v.upscale)
        };
        let graded = |k: Option<PipelineKey>| matches!(k, Some(PipelineKey::Post { format, .. }) if format == GRADED_FORMAT);
        // A window's format, another than the graded picture's.
        let window = wgpu::TextureFormat::Bgra8UnormSrgb;
        let (post, upscale) = keys(SCALED, (window, true));
        assert!(graded(post), "post at the scene's size: {post:?}");
        assert_eq!(
            upscale,
            Some(PipelineKey::Upscale {
                format: wgpu::TextureFormat::Bgra8Unorm
            })
        );
        let (post, upscale) = keys(NATIVE, (window, true));
        assert!(!graded(post) && upscale.is_none(), "full size: post alone");
        let (post, upscale) = keys(SCALED, (window, false));
        assert!(
            !graded(post) && upscale.is_none(),
            "no plain view: post alone"
        );
    }

    #[test]
    fn post_compiles_the_blur_and_the_water_volume_only_where_a_frame_uses_them() {
        let post = |s: &RenderScene, key| match FrameVariants::of(
            s,
            key,
            (Some((DISPLAY_FORMAT, true)), false),
            false,
        )
        .post
        {
            Some(PipelineKey::Post { blur, .. }) => blur,
            other => panic!("expected a post key, got {other:?}"),
        };
        let mut s = lit_underwater();
        assert!(!post(&s, SCALED), "medium: upsampled, not blurred");
        assert!(post(&s, NATIVE), "full size: blurred");
        assert!(variants(&s).water(), "medium: the beams' water volume");
        s.quality = Quality::Low;
        assert!(!variants(&s).beams, "low has no beams");
        s.quality = Quality::Medium;
        s.post = false;
        assert!(!post(&s, NATIVE), "post effects off: no blur");
        s.post = true;
        s.camera.position.y = 2.0;
        assert!(!variants(&s).water(), "no water volume above water");
        assert_eq!(variants(&s).post, None);
    }

    /// The fouling mask's growth field only in the mask view's pipelines,
    /// the finest surface patterns in all but the low preset's.
    #[test]
    fn the_mask_and_the_finest_detail_compile_only_where_drawn() {
        let key = |s: &RenderScene| match variants(s).scene(MaterialFamily::Hull) {
            PipelineKey::Scene { mask, fine, .. } => (mask, fine),
            k => panic!("not a scene key: {k:?}"),
        };
        let mut s = lit_underwater();
        assert_eq!(key(&s), (false, true), "medium, final view");
        s.view = View::FoulingMask;
        assert_eq!(key(&s), (true, true), "medium, the fouling mask");
        s.view = View::Final;
        s.quality = Quality::Low;
        assert_eq!(key(&s), (false, false), "low: no finest detail");
        s.quality = Quality::High;
        assert_eq!(key(&s), (false, true), "high");
    }

    /// From under the water, below the troughs, the triangles standing
    /// above the crests are skipped and the picture is the one drawn with
    /// them; among the waves and above the water nothing is skipped.
    #[test]
    fn under_the_water_what_stands_out_of_it_is_skipped_unseen() {
        let renderer = match Renderer::new_headless() {
            Ok(r) => r,
            Err(e) => {
                eprintln!("skipped: {e}");
                return;
            }
        };
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/vessels/supply-vessel.toml");
        let harbour = roview_vessel::Harbour::new(roview_vessel::Vessel::load(&path).unwrap());
        let mut s = RenderScene::open_water(15.0);
        s.meshes = crate::harbour_meshes(&harbour);
        s.swell = roview_ocean::Ocean::new(roview_ocean::SeaPreset::Inspection).swell;
        s.surface = true;
        s.fouling_lof = 3;
        // The view `render_frame` benches: the hull's side to the waterline.
        s.camera = crate::Camera {
            position: Vec3::new(-20.0, -3.0, 15.0),
            forward: Vec3::new(0.3, 0.05, -1.0).normalize(),
            up: Vec3::Y,
            fov_y_deg: 60.0,
        };
        let draw = |s: &RenderScene, all: bool| {
            renderer.res.lock().unwrap().draw_hidden = all;
            let f = renderer.render(s, 160, 90).unwrap();
            renderer.res.lock().unwrap().draw_hidden = false;
            f
        };
        let differ = |a: &crate::renderer::Frame, b: &crate::renderer::Frame| {
            a.radiance
                .iter()
                .zip(&b.radiance)
                .flat_map(|(p, q)| (0..3).map(move |c| (p[c] - q[c]).abs()))
                .fold(0.0f32, f32::max)
        };
        assert!(hidden_above_y(&s).is_some_and(|y| y <= CUT_ABOVE_WATER_Y_M));
        let (skipping, all) = (draw(&s, false), draw(&s, true));
        assert_eq!(differ(&skipping, &all), 0.0, "the skipped triangles showed");
        assert_eq!(skipping.range_m, all.range_m);
        // Something stood above the cut: the hull and the quay are parted.
        let parted = renderer
            .res
            .lock()
            .unwrap()
            .gpu_meshes()
            .filter(|m| m.index_count_low > 0 && m.index_count_low < m.index_count)
            .count();
        assert!(parted >= 2, "{parted} meshes reach above the cut");
        // Among the waves (above the lowest trough) and above the water,
        // everything is drawn.
        for y in [-0.2, 2.0] {
            s.camera.position.y = y;
            assert_eq!(hidden_above_y(&s), None, "camera at {y} m");
        }
    }

    /// Two cameras a few metres apart drawn in turn (the window's chase
    /// camera and the stream's FPV) on either side of one of the field's
    /// snap lines: placed round each camera the daylight field is baked
    /// again for every frame; placed round their shared anchor (the
    /// vehicle), once.
    #[test]
    fn cameras_sharing_an_anchor_share_the_daylight_field() {
        let renderer = match Renderer::new_headless() {
            Ok(r) => r,
            Err(e) => {
                eprintln!("skipped: {e}");
                return;
            }
        };
        // A quay wall standing in the water, shading the daylight.
        let wall = crate::scene::box_render_mesh(
            Vec3::new(-30.0, -4.0, 0.0),
            Vec3::new(1.0, 6.0, 20.0),
            Material::Concrete,
        );
        let vehicle = Vec3::new(-22.8, -2.5, 0.0);
        let at = |x: f32, anchor: Option<Vec3>| {
            let mut s = RenderScene::open_water(15.0);
            s.meshes = vec![wall.clone()];
            s.camera.position = Vec3::new(x, -2.0, 0.0);
            s.daylight_anchor = anchor;
            s
        };
        // The snap line at x = −24 m between the two cameras.
        assert_ne!(
            DaylightField::placement(Vec3::new(-22.8, 0.0, 0.0)),
            DaylightField::placement(Vec3::new(-25.8, 0.0, 0.0))
        );
        let bakes = || {
            let res = renderer.res.lock().unwrap();
            res.daylight.as_ref().map_or(0, |f| f.bakes())
        };
        let count = |anchor: Option<Vec3>| {
            let start = bakes();
            for _ in 0..3 {
                for x in [-22.8, -25.8] {
                    renderer.render_display(&at(x, anchor), 64, 36).unwrap();
                }
            }
            bakes() - start
        };
        assert_eq!(count(None), 6, "each camera's own field, each frame");
        assert!(count(Some(vehicle)) <= 1, "one field for both");
    }
}
