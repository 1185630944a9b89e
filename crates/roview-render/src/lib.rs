//! The underwater renderer on wgpu: it draws a plain scene description
//! (camera, meshes, water, lamp, fouling) and never touches rapier or the
//! sim. Runs headless on a CPU adapter (lavapipe) as well as on a GPU.
//!
//! May depend on wgpu (with pollster to wait on it, bytemuck for uniforms,
//! half for reading half-float radiance), glam, roview-ocean (the water's
//! optics and the shared height field) and roview-vessel (mesh data). It
//! knows no windowing crate: a window hands it a `wgpu::SurfaceTarget`.
//! Its WGSL lives in the workspace's `shaders/`.
//!
//! Passes in a fixed order (see `passes`): side-lamp shadow maps, a depth
//! prepass, the scene (meshes through the water medium, the sea surface,
//! the open-water backdrop, marine snow), the lamps' beams at reduced
//! resolution, the auto exposure's one-pixel meter (where the scene asks
//! for it, per camera channel), and post. The scene and post shaders take
//! pipeline constants, and `resources::PipelineKey` names one compiled
//! pipeline per case a frame needs (`passes::FrameVariants`): a software
//! rasteriser pays for code behind a branch no pixel takes, so untaken
//! cases are compiled out rather than branched round. Frames come out
//! three ways: a full linear
//! readback for tools and tests (`Renderer::render`), the 8-bit display
//! image at the quality's render scale (`render_display`, and the
//! double-buffered asynchronous `Capture` for the mirror camera, which can
//! also take a `MirrorCopy` of a window's frame before its HUD instead of
//! drawing the camera again), and a
//! window (`WindowRenderer`: its swapchain on a GPU, or on a CPU adapter
//! pixels handed to the binary's `FrameSink`, a shared-memory image). The
//! daylight field is placed round a scene's `daylight_anchor` (the
//! vehicle), so two cameras drawn in one frame share it.
//! Before the passes, `culling` drops what the camera cannot see (meshes
//! outside the frustum, the marine snow's cells out of view; from under
//! the water, the triangles standing above the crests, which the opaque
//! surface hides: `resources::CUT_ABOVE_WATER_Y_M`; a large mesh's grid
//! cells outside the frustum, `mesh_cells`), the cells the water leaves
//! too faint for detail go to the far surfaces' pipeline (`mesh_cells`),
//! and
//! `Renderer::warm_up` builds a dive's pipelines before its first frame.
//! `layout` has the descriptor shorthands the passes share with a front
//! end's own overlay (the game's HUD painter draws with them on the
//! renderer's device). `resolution` is the dynamic resolution a front end
//! may drive with its frames' wall times (`ResolutionGovernor`, carried
//! to the display path by `RenderScene::resolution_scale`); the renderer
//! itself reads no clock.

mod capture;
mod culling;
mod daylight;
pub mod harbour_scene;
pub mod layout;
mod lettering;
mod mesh_cells;
mod passes;
pub mod renderer;
pub mod resolution;
mod resources;
pub mod scene;
mod surface_grid;
pub mod vehicle_scene;
pub mod water_colour;
mod window;

pub use capture::{Capture, CapturedFrame};
pub use harbour_scene::{flat_seabed, harbour_meshes};
pub use mesh_cells::{FAR_TRANSMITTANCE, far_range_m};
pub use passes::DisplayFrame;
pub use renderer::{
    COMMON_WGSL, DAYLIGHT_WGSL, Frame, MATERIALS_WGSL, POST_WGSL, RenderError, Renderer,
    SCENE_WGSL, SHADOW_WGSL, SNOW_WGSL, SURFACE_WGSL, ShaderSources, draw_range_m,
    macrofouling_threshold,
};
pub use resolution::{HELD_FRAME_RATE_FPS, RESOLUTION_LEVELS, ResolutionGovernor};
pub use resources::GpuTimes;
pub use scene::{
    Camera, DAYLIGHT_LUX, LAMP_SPACING_M, LUMEN_HALF_ANGLE_IN_WATER_DEG, LUMEN_LUMENS, Lamp,
    Material, MaterialFamily, Quality, QualityPreset, RenderMesh, RenderScene, View,
    box_render_mesh,
};
pub use vehicle_scene::{UMBILICAL_DRAWN_RADIUS_M, umbilical_mesh, vehicle_meshes};
pub use water_colour::WaterColour;
pub use window::{FrameSink, MirrorCopy, Overlay, Presented, WindowRenderer, frame_serves_copy};
