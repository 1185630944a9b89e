// Shared by every pass: the per-frame uniform, noise, and the water
// medium along a view ray. The renderer prepends this file to each pass.

struct Frame {
    view_proj: mat4x4<f32>,
    // Clip to world, for passes that draw rays rather than meshes.
    inv_view_proj: mat4x4<f32>,
    // xyz camera position (world), w: view mode (0 final, 1 fouling mask, 2 range).
    camera: vec4<f32>,
    // rgb beam attenuation c (1/m), w: sea level y.
    attenuation: vec4<f32>,
    // rgb veiling light B_inf at the camera's depth, w: daylight at the surface.
    veil: vec4<f32>,
    // rgb diffuse attenuation K_d of daylight (1/m), w: lamps on (0 or 1).
    diffuse: vec4<f32>,
    // xyz lamp position, w: lamp radiant intensity (relative).
    lamp_position: vec4<f32>,
    // xyz lamp axis, w: cosine of the flood's half angle.
    lamp_axis: vec4<f32>,
    // x: macrofouling threshold (above 1: none), y: Level of Fouling 0..5
    // (slime from 1),
    // zw: viewport width and height, px.
    fouling: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;

struct FragmentOut {
    @location(0) radiance: vec4<f32>,
    @location(1) range: vec4<f32>,
};


fn medium(lit: vec3<f32>, range: f32) -> vec3<f32> {
    // Akkaynak & Treibitz (2018): I = J e^(-c r) + B_inf (1 - e^(-c r)).
    let t = exp(-frame.attenuation.rgb * range);
    return lit * t + frame.veil.rgb * (1.0 - t);
}

fn hash3(p: vec3<f32>) -> f32 {
    let q = fract(p * vec3<f32>(0.1031, 0.1030, 0.0973));
    let r = q + dot(q, q.yxz + 33.33);
    return fract((r.x + r.y) * r.z);
}

// Value noise, trilinear, in [0, 1].
fn noise(p: vec3<f32>) -> f32 {
    let i = floor(p);
    let f = fract(p);
    let u = f * f * (3.0 - 2.0 * f);
    let a = mix(mix(hash3(i), hash3(i + vec3<f32>(1.0, 0.0, 0.0)), u.x),
                mix(hash3(i + vec3<f32>(0.0, 1.0, 0.0)), hash3(i + vec3<f32>(1.0, 1.0, 0.0)), u.x), u.y);
    let b = mix(mix(hash3(i + vec3<f32>(0.0, 0.0, 1.0)), hash3(i + vec3<f32>(1.0, 0.0, 1.0)), u.x),
                mix(hash3(i + vec3<f32>(0.0, 1.0, 1.0)), hash3(i + vec3<f32>(1.0, 1.0, 1.0)), u.x), u.y);
    return mix(a, b, u.z);
}

