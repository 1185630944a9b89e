//! The underwater renderer on wgpu: it draws a plain scene description
//! (camera, meshes, water, lamp, fouling) and never touches rapier or the
//! sim. Runs headless on a CPU adapter (lavapipe) as well as on a GPU.
//!
//! May depend on wgpu, glam, roview-ocean (the water's optics and the
//! shared height field) and roview-vessel (mesh data). Its WGSL lives in the workspace's `shaders/`.
//!
//! Today: the scene pass with the water medium along the view ray's range,
//! depth-attenuated daylight, the flood lamp, procedural fouling, and the
//! final, fouling-mask and range views with offscreen readback.

pub mod harbour_scene;
pub mod renderer;
pub mod scene;

pub use harbour_scene::{flat_seabed, harbour_meshes};
pub use renderer::{
    COMMON_WGSL, Frame, POST_WGSL, RenderError, Renderer, SCENE_WGSL, SHADOW_WGSL, SNOW_WGSL,
    SURFACE_WGSL, ShaderSources, draw_range_m, macrofouling_threshold,
};
pub use scene::{Camera, Lamp, Material, Quality, RenderMesh, RenderScene, View, box_render_mesh};
