// A finished frame resampled to another size: the instructor's stream
// taken from the window's own frame before its HUD is drawn over it,
// instead of rendering the same camera a second time. One bilinear tap
// (at half size it averages each 2×2 block exactly). Standalone.

@group(0) @binding(0) var frame: texture_2d<f32>;
@group(0) @binding(1) var frame_sampler: sampler;

struct Out {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_resample(@builtin(vertex_index) i: u32) -> Out {
    // One triangle covering the target; uv runs 0..1 over it, top down.
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var out: Out;
    out.position = vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
    out.uv = vec2<f32>(p.x, 1.0 - p.y);
    return out;
}

@fragment
fn fs_resample(in: Out) -> @location(0) vec4<f32> {
    return vec4<f32>(textureSampleLevel(frame, frame_sampler, in.uv, 0.0).rgb, 1.0);
}
