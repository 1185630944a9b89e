// Post: exposure and tone map, an underwater grade, a slight blur, film
// grain and a vignette, from the linear radiance to 8-bit display colour.
// Grain and blur also mask residual hard edges in the haze (paper 4.4).
// Standalone (it needs nothing of common.wgsl).

struct Post {
    // x: exposure, y: blur mix 0..1, z: grain amplitude, w: vignette strength.
    params: vec4<f32>,
    // x: grain seed (changes per frame), y: grade strength 0..1, zw: unused.
    extra: vec4<f32>,
};

@group(0) @binding(0) var radiance: texture_2d<f32>;
@group(0) @binding(1) var<uniform> post: Post;

@vertex
fn vs_post(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // One triangle covering the screen.
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
}

fn load(p: vec2<i32>) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(radiance));
    return textureLoad(radiance, clamp(p, vec2<i32>(0), size - 1), 0).rgb;
}

fn grain_hash(p: vec2<f32>, seed: f32) -> f32 {
    return fract(sin(dot(p + seed, vec2<f32>(12.9898, 78.233))) * 43758.5453);
}

fn to_srgb(x: vec3<f32>) -> vec3<f32> {
    let lo = 12.92 * x;
    let hi = 1.055 * pow(max(x, vec3<f32>(0.0)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, x <= vec3<f32>(0.0031308));
}

@fragment
fn fs_post(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(frag.xy);
    let centre = load(p);
    var blurred = vec3<f32>(0.0);
    for (var dy = -1; dy <= 1; dy = dy + 1) {
        for (var dx = -1; dx <= 1; dx = dx + 1) {
            blurred += load(p + vec2<i32>(dx, dy));
        }
    }
    var c = mix(centre, blurred / 9.0, post.params.y);
    // Exposure and Reinhard tone mapping.
    c = c * post.params.x;
    c = c / (1.0 + c);
    // Underwater grade: pull toward the water's own blue-green, a touch
    // less saturated.
    let luma = dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
    let graded = mix(vec3<f32>(luma), c, 0.85) * vec3<f32>(0.92, 1.0, 1.04);
    c = mix(c, graded, post.extra.y);
    // Vignette.
    let size = vec2<f32>(textureDimensions(radiance));
    let uv = frag.xy / size - 0.5;
    c *= 1.0 - post.params.w * dot(uv, uv) * 1.6;
    // Film grain, zero-mean.
    c += (grain_hash(frag.xy, post.extra.x) - 0.5) * post.params.z;
    return vec4<f32>(to_srgb(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0))), 1.0);
}
