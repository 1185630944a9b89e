// A finished frame resampled to another size: the instructor's stream
// taken from the window's own frame before its HUD is drawn over it,
// instead of rendering the same camera a second time. Four bilinear taps
// a quarter of an output pixel off its centre: a box over the pixel's
// footprint down to a quarter of the frame's size (at half size each 2×2
// block exactly). Standalone.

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
    let d = 0.25 * vec2<f32>(dpdx(in.uv.x), dpdy(in.uv.y));
    let e = vec2<f32>(d.x, -d.y);
    let sum = textureSampleLevel(frame, frame_sampler, in.uv + d, 0.0).rgb
        + textureSampleLevel(frame, frame_sampler, in.uv - d, 0.0).rgb
        + textureSampleLevel(frame, frame_sampler, in.uv + e, 0.0).rgb
        + textureSampleLevel(frame, frame_sampler, in.uv - e, 0.0).rgb;
    return vec4<f32>(0.25 * sum, 1.0);
}
