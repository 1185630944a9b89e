// Marine snow: instanced specks in a box that wraps round the camera,
// drifting with the current, denser in turbid water, lit only where light
// reaches them (daylight by depth, and the lamps' beams), and seen
// through the medium like everything else. Near the lens they are out of
// focus: each speck is drawn as its circle of confusion for the pilot
// camera's focus and aperture, a soft disc whose light spreads over it
// (alpha-blended, so a blurred speck is fainter, not only bigger).
// Prepended with common.wgsl.

struct Snow {
    // xyz: drift so far (current × time), w: box half-size, m.
    drift: vec4<f32>,
    // x: speck radius, m; y: specks a cell (the box is cut into
    // SNOW_CELLS³ cells so a frame draws only those in view; culling.rs);
    // zw: unused.
    size: vec4<f32>,
};

@group(0) @binding(1) var<uniform> snow: Snow;

struct SnowOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    // Position in the speck's own plane, in radii of its drawn disc (the
    // disc is r ≤ 1).
    @location(1) local: vec2<f32>,
    // x: the share of the drawn disc the speck itself would cover sharp
    // ((r / r_drawn)²), y: the disc's soft rim, as a share of its radius.
    // z: the fade toward the box's edge (no speck pops in or out as the
    // box wraps).
    @location(2) blur: vec3<f32>,
};

// The box's cells a side (culling.rs, SNOW_CELLS_PER_AXIS).
const SNOW_CELLS: u32 = 4u;

fn hash1(n: f32) -> f32 {
    return fract(sin(n * 12.9898) * 43758.5453);
}

@vertex
fn vs_snow(@builtin(vertex_index) corner: u32, @builtin(instance_index) speck: u32) -> SnowOut {
    let half = snow.drift.w;
    let id = f32(speck);
    let jitter = vec3<f32>(hash1(id), hash1(id + 17.31), hash1(id + 41.7));
    // Speck `speck` lies at a random point of its cell (stratified: as
    // uniform as before, and a cell's specks are one instance run).
    let cell = speck / max(u32(snow.size.y), 1u);
    let index = vec3<f32>(f32(cell % SNOW_CELLS), f32((cell / SNOW_CELLS) % SNOW_CELLS), f32(cell / (SNOW_CELLS * SNOW_CELLS)));
    let seed = (index + jitter) / f32(SNOW_CELLS);
    // Home position in a box of side 2·half, moved by the drift, wrapped so
    // the box always surrounds the camera.
    let box_pos = seed * 2.0 * half + snow.drift.xyz;
    let rel = box_pos - frame.camera.xyz;
    let wrapped = rel - 2.0 * half * floor((rel + half) / (2.0 * half));
    let centre = frame.camera.xyz + wrapped;
    // A camera-facing triangle round the speck's disc (the equilateral one
    // whose inscribed circle it is), half the vertices of a quad (software
    // rasterisers pay per vertex); the fragment keeps the disc only.
    let to_eye = frame.camera.xyz - centre;
    let dist = length(to_eye);
    let view_dir = to_eye / max(dist, 1e-4);
    let right = normalize(cross(vec3<f32>(0.0, 1.0, 0.0), view_dir) + vec3<f32>(1e-4, 0.0, 0.0));
    let up = cross(view_dir, right);
    let corners = array<vec2<f32>, 3>(vec2<f32>(-1.7320508, -1.0), vec2<f32>(1.7320508, -1.0), vec2<f32>(0.0, 2.0));
    let c = corners[corner];
    let r = snow.size.x * (0.5 + jitter.x);
    // The circle of confusion at the speck's distance d for a lens of
    // aperture A focused at d_f: A |d_f − d| / d_f across, in world units
    // at the speck (thin lens).
    let focus = frame.light.y;
    let blur_r = 0.5 * frame.light.z * abs(focus - dist) / max(focus, 1e-3);
    // No smaller than three quarters of a pixel across its radius: a speck
    // finer than a pixel still puts its light on the sensor (spread over
    // the pixel, fainter), where a disc that misses every pixel centre
    // would vanish and pop back as it drifts.
    let centre_clip = frame.view_proj * vec4<f32>(centre, 1.0);
    let up_clip = frame.view_proj * vec4<f32>(up, 0.0);
    let ndc_per_m = length(up_clip.xy) / max(centre_clip.w, 1e-4);
    let pixel_m = 2.0 / (frame.fouling.w * max(ndc_per_m, 1e-6));
    let drawn = max(sqrt(r * r + blur_r * blur_r), 0.75 * pixel_m);
    let world = centre + (right * c.x + up * c.y) * drawn;
    var out: SnowOut;
    out.world = world;
    out.local = c;
    let fade = 1.0 - smoothstep(0.75 * half, half, dist);
    out.blur = vec3<f32>((r / drawn) * (r / drawn), clamp(blur_r / drawn, 0.08, 1.0), fade);
    out.clip = frame.view_proj * vec4<f32>(world, 1.0);
    return out;
}

@fragment
fn fs_snow(v: SnowOut) -> FragmentOut {
    var out: FragmentOut;
    let rho = length(v.local);
    if (rho > 1.0) {
        discard;
    }
    // A sharp speck's disc has an edge a pixel wide; a defocused one a
    // rim that softens over its blur.
    let coverage = 1.0 - smoothstep(1.0 - v.blur.y, 1.0, rho);
    let sea = frame.attenuation.w;
    let to_camera = frame.camera.xyz - v.world;
    let range = length(to_camera);
    out.range = vec4<f32>(range, 0.0, 0.0, 1.0);
    let depth = max(sea - v.world.y, 0.0);
    // Particles scatter what reaches them: daylight by depth, and the lamps.
    var lit = 0.25 * frame.veil.w * exp(-frame.diffuse.rgb * depth);
    if (frame.diffuse.w > 0.5) {
        let d = length(frame.rig.xyz - v.world);
        let power = frame.lamp_at[0].w * beam_profile(0u, v.world)
            + frame.lamp_at[1].w * beam_profile(1u, v.world)
            + frame.lamp_at[2].w * beam_profile(2u, v.world);
        lit += vec3<f32>(0.8) * power * exp(-frame.attenuation.rgb * d) / max(d * d, 0.01);
    }
    out.radiance = vec4<f32>(medium(lit, range, -to_camera.y / max(range, 1e-4)), min(coverage * v.blur.x * 1.6, 1.0) * v.blur.z);
    return out;
}
