// Depth-only pass from a side lamp, for its shadow map. Standalone.

struct ShadowView {
    view_proj: mat4x4<f32>,
};

@group(0) @binding(0) var<uniform> shadow_view: ShadowView;

@vertex
fn vs_shadow(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return shadow_view.view_proj * vec4<f32>(position, 1.0);
}
