// The daylight field: how much of the downwelling daylight reaches each
// point of the water round the camera past the structure in it (a hull
// shades the water and the seabed under it, the quay the gap behind the
// fenders). Baked when the static structure or the field's place changes,
// in three passes: the structure seen from straight above into an
// occluder map (the lowest and the highest surface over each cell), then,
// for every cell of a grid in x, z and depth, the share of a bundle of
// downwelling directions (the zenith and two rings, weighted as the light
// under a surface comes down, most of it inside Snell's cone) that climb
// to the surface without passing through structure, then each layer
// paired with the next in one texel. The scene pass samples it for the
// surfaces' daylight, the beam pass along each view ray for the veil.
// Standalone.

struct Bake {
    // World to the occluder map's clip space: orthographic, straight down.
    view_proj: mat4x4<f32>,
    // The field: xy its origin (world x, z), z its side, m, w its depth
    // span below the sea, m.
    field: vec4<f32>,
    // x: sea level y, y: cells per side, z: depth layers, w: unused.
    info: vec4<f32>,
};

@group(0) @binding(0) var<uniform> bake: Bake;

struct OccluderOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) y: f32,
};

@vertex
fn vs_occluder(@location(0) position: vec3<f32>) -> OccluderOut {
    var out: OccluderOut;
    out.clip = bake.view_proj * vec4<f32>(position, 1.0);
    out.y = position.y;
    return out;
}

// Blended with Min: red keeps the lowest surface over the cell, green
// (negated) the highest.
@fragment
fn fs_occluder(v: OccluderOut) -> @location(0) vec4<f32> {
    return vec4<f32>(v.y, -v.y, 0.0, 0.0);
}

// The bake's occluder map; the pair pass's atlas of layers.
@group(1) @binding(0) var occluders: texture_2d<f32>;

@vertex
fn vs_bake(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
}

// Whether structure stands at world point p (x, z over the occluder map,
// between its lowest and highest surface there).
fn solid(p: vec3<f32>) -> bool {
    let size = vec2<f32>(textureDimensions(occluders));
    let uv = (p.xz - bake.field.xy) / bake.field.z;
    if (any(uv < vec2<f32>(0.0)) || any(uv >= vec2<f32>(1.0))) { return false; }
    let span = textureLoad(occluders, vec2<i32>(uv * size), 0).rg;
    return p.y >= span.r - 0.05 && p.y <= -span.g + 0.05;
}

// The share of the bundle that reaches world point p.
fn daylight_share(p: vec3<f32>) -> f32 {
    let sea = bake.info.x;
    // The zenith and rings at 25° and 50° from it, five directions each
    // (the second turned half a step), weighted 0.2, 0.48 and 0.32.
    let heights = array<f32, 3>(0.6, 2.0, 5.0);
    var lit = 0.0;
    for (var d = 0u; d < 11u; d = d + 1u) {
        var dir = vec3<f32>(0.0, 1.0, 0.0);
        var weight = 0.2;
        if (d > 0u) {
            let ring = select(0.0, 1.0, d > 5u);
            let k = f32(d - 1u) - 5.0 * ring;
            let tilt = mix(0.436, 0.873, ring);
            let azimuth = (k + 0.5 * ring) * 1.2566;
            dir = vec3<f32>(sin(tilt) * cos(azimuth), cos(tilt), sin(tilt) * sin(azimuth));
            weight = mix(0.096, 0.064, ring);
        }
        var clear = true;
        for (var h = 0u; h < 3u; h = h + 1u) {
            let q = p + dir * (heights[h] / dir.y);
            if (q.y < sea && solid(q)) {
                clear = false;
            }
        }
        // The point itself inside structure sees nothing.
        if (solid(p + vec3<f32>(0.0, 0.2, 0.0))) {
            clear = false;
        }
        lit += select(0.0, weight, clear);
    }
    return lit;
}

// The atlas of layers: the depth layers side by side along x, each
// cells × cells.
@fragment
fn fs_bake(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let cells = bake.info.y;
    let layers = bake.info.z;
    let layer = floor(frag.x / cells);
    let ix = frag.x - layer * cells - 0.5;
    let iz = frag.y - 0.5;
    let p = vec3<f32>(
        bake.field.x + ix / (cells - 1.0) * bake.field.z,
        bake.info.x - layer / (layers - 1.0) * bake.field.w,
        bake.field.y + iz / (cells - 1.0) * bake.field.z,
    );
    return vec4<f32>(daylight_share(p), 0.0, 0.0, 1.0);
}

// The field the scene samples: the atlas of layers with each texel's
// red its layer's share and green the next layer's (the last layer's
// own for the last), so the scene's one bilinear tap reads both layers
// it blends between (a texture tap is dear on a software rasteriser).
// Bound to group 1: the atlas of layers.
@fragment
fn fs_pair(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let cells = bake.info.y;
    let layer = floor(frag.x / cells);
    let step = select(i32(cells), 0, layer >= bake.info.z - 1.0);
    let at = vec2<i32>(frag.xy);
    let here = textureLoad(occluders, at, 0).r;
    let below = textureLoad(occluders, at + vec2<i32>(step, 0), 0).r;
    return vec4<f32>(here, below, 0.0, 1.0);
}
