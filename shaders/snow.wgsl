// Marine snow: instanced specks in a box that wraps round the camera,
// drifting with the current, denser in turbid water, lit only where light
// reaches them (daylight by depth, and the flood lamp's cone), and seen
// through the medium like everything else. Prepended with common.wgsl.

struct Snow {
    // xyz: drift so far (current × time), w: box half-size, m.
    drift: vec4<f32>,
    // x: speck radius, m; yzw: unused.
    size: vec4<f32>,
};

@group(0) @binding(1) var<uniform> snow: Snow;

struct SnowOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    // Position in the speck's own plane, in radii (the disc is r ≤ 1).
    @location(1) local: vec2<f32>,
};

fn hash1(n: f32) -> f32 {
    return fract(sin(n * 12.9898) * 43758.5453);
}

@vertex
fn vs_snow(@builtin(vertex_index) corner: u32, @builtin(instance_index) speck: u32) -> SnowOut {
    let half = snow.drift.w;
    let id = f32(speck);
    let seed = vec3<f32>(hash1(id), hash1(id + 17.31), hash1(id + 41.7));
    // Home position in a box of side 2·half, moved by the drift, wrapped so
    // the box always surrounds the camera.
    let box_pos = seed * 2.0 * half + snow.drift.xyz;
    let rel = box_pos - frame.camera.xyz;
    let wrapped = rel - 2.0 * half * floor((rel + half) / (2.0 * half));
    let centre = frame.camera.xyz + wrapped;
    // A camera-facing triangle round the speck's disc (the equilateral one
    // whose inscribed circle it is), half the vertices of a quad (software
    // rasterisers pay per vertex); the fragment keeps the disc only.
    let view_dir = normalize(frame.camera.xyz - centre);
    let right = normalize(cross(vec3<f32>(0.0, 1.0, 0.0), view_dir) + vec3<f32>(1e-4, 0.0, 0.0));
    let up = cross(view_dir, right);
    let corners = array<vec2<f32>, 3>(vec2<f32>(-1.7320508, -1.0), vec2<f32>(1.7320508, -1.0), vec2<f32>(0.0, 2.0));
    let c = corners[corner];
    let r = snow.size.x * (0.5 + seed.x);
    let world = centre + (right * c.x + up * c.y) * r;
    var out: SnowOut;
    out.world = world;
    out.local = c;
    out.clip = frame.view_proj * vec4<f32>(world, 1.0);
    return out;
}

@fragment
fn fs_snow(v: SnowOut) -> FragmentOut {
    var out: FragmentOut;
    // Round specks: a speck near the lens spans many pixels, where the
    // triangle would show.
    if (dot(v.local, v.local) > 1.0) {
        discard;
    }
    let sea = frame.attenuation.w;
    let range = length(frame.camera.xyz - v.world);
    out.range = vec4<f32>(range, 0.0, 0.0, 1.0);
    let depth = max(sea - v.world.y, 0.0);
    // Particles scatter what reaches them: daylight by depth, and the lamp.
    var lit = 0.25 * frame.veil.w * exp(-frame.diffuse.rgb * depth);
    if (frame.diffuse.w > 0.5) {
        let to_lamp = frame.lamp_position.xyz - v.world;
        let d = length(to_lamp);
        let l = to_lamp / max(d, 1e-4);
        let cone = smoothstep(frame.lamp_axis.w, frame.lamp_axis.w + 0.08, dot(-l, frame.lamp_axis.xyz));
        lit += vec3<f32>(0.8) * frame.lamp_position.w * cone * exp(-frame.attenuation.rgb * d) / max(d * d, 0.04);
    }
    out.radiance = vec4<f32>(medium(lit, range), 1.0);
    return out;
}
