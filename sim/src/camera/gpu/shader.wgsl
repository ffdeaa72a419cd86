// The camera's shaders: lit textured surfaces, the outdoor backdrop, glass, and the box
// filter that turns each supersampled view into its output pixels.

struct ViewU {
    view_proj: mat4x4<f32>,
    // xyz: eye position (m); w: exposure gain.
    eye: vec4<f32>,
    // x: ceiling-light weight; y: daylight weight; z: exterior glass coverage; w: supersampling.
    light: vec4<f32>,
    // x: ceiling height (m); y: backdrop gain; z: unused; w: interior glass coverage.
    misc: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: ViewU;
@group(0) @binding(1) var tex: texture_2d_array<f32>;
@group(0) @binding(2) var samp: sampler;

struct VIn {
    @location(0) pos: vec3<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) layer: u32,
    @location(3) art: vec4<f32>,
    @location(4) day: vec4<f32>,
};

struct VOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat) layer: u32,
    // Perspective-correct: screen-linear interpolation goes wrong where triangles are
    // clipped at the near plane (black wedges above the camera on llvmpipe).
    @location(2) light: vec3<f32>,
};

struct WOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat) layer: u32,
    @location(2) light: vec3<f32>,
    @location(3) world: vec3<f32>,
};

// Irradiance bytes span 0–2, emission bytes 0–4 (mesh.rs: IRRADIANCE_MAX, EMISSION_MAX).
fn received(v: VIn) -> vec3<f32> {
    let irr = (v.art.rgb * u.light.x + v.day.rgb * u.light.y) * 2.0;
    let emit = (v.art.a * u.light.x + v.day.a) * 4.0;
    return (irr + vec3<f32>(emit)) * u.eye.w;
}

// Linear light as the render target stores it: its square root (pipelines.rs, COLOR_FORMAT).
fn encode(c: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(sqrt(max(c, vec3<f32>(0.0))), 1.0);
}

@vertex
fn vs_main(v: VIn) -> VOut {
    var o: VOut;
    o.clip = u.view_proj * vec4<f32>(v.pos, 1.0);
    o.uv = v.uv;
    o.layer = v.layer & 0xffffu;
    o.light = received(v);
    return o;
}

@fragment
fn fs_main(i: VOut) -> @location(0) vec4<f32> {
    // Texels hold the square root of the albedo: √(albedo · light) = texel · √light.
    let t = textureSample(tex, samp, i.uv, i.layer).rgb;
    return vec4<f32>(t * sqrt(i.light), 1.0);
}

@vertex
fn vs_world(v: VIn) -> WOut {
    var o: WOut;
    o.clip = u.view_proj * vec4<f32>(v.pos, 1.0);
    o.uv = v.uv;
    o.layer = v.layer;
    o.light = received(v);
    o.world = v.pos;
    return o;
}

fn hash(x: u32) -> f32 {
    var h = x * 747796405u + 2891336453u;
    h = ((h >> ((h >> 28u) + 4u)) ^ h) * 277803737u;
    h = (h >> 22u) ^ h;
    return f32(h) / 4294967295.0;
}

// The outdoors seen along unit direction d: pavement and lawn, a horizon of trees and
// buildings, a sky brightening towards the horizon.
fn outdoors(d: vec3<f32>) -> vec3<f32> {
    let flat_len = max(length(d.xy), 1e-4);
    let e = d.z / flat_len;
    let az = atan2(d.y, d.x) * 0.15915494 + 0.5;
    let k = az * 96.0;
    let seg = u32(floor(k)) % 96u;
    let f = fract(k);
    let h0 = hash(seg);
    let building = hash(seg / 6u + 1000u) > 0.6;
    if e < -0.01 {
        let lawn = vec3<f32>(0.16, 0.24, 0.09);
        let pavement = vec3<f32>(0.36, 0.35, 0.33);
        return mix(pavement, lawn, smoothstep(-0.6, -0.15, e));
    }
    if building {
        let top = 0.12 + 0.1 * hash(seg / 6u + 2000u);
        if e < top {
            let win = fract(k * 1.5) < 0.5 && fract(e * 40.0) < 0.5;
            return select(vec3<f32>(0.55, 0.52, 0.48), vec3<f32>(0.25, 0.3, 0.35), win);
        }
    }
    // Tree crowns: two rows of rounded bumps, half a segment apart.
    let f2 = fract(k + 0.5);
    let seg2 = u32(floor(k + 0.5)) % 96u;
    let crown1 = (0.05 + 0.11 * h0) * sqrt(max(0.0, 1.0 - (2.0 * f - 1.0) * (2.0 * f - 1.0)));
    let crown2 = (0.04 + 0.09 * hash(seg2 + 700u)) * sqrt(max(0.0, 1.0 - (2.0 * f2 - 1.0) * (2.0 * f2 - 1.0)));
    let tree_top = 0.02 + max(crown1, crown2);
    if e < tree_top {
        return vec3<f32>(0.07, 0.13, 0.05) * (0.8 + 0.4 * hash(seg + 500u));
    }
    let horizon = vec3<f32>(0.85, 0.9, 0.95);
    let zenith = vec3<f32>(0.35, 0.52, 0.85);
    return mix(horizon, zenith, clamp(e * 1.5, 0.0, 1.0));
}

@fragment
fn fs_sky(i: WOut) -> @location(0) vec4<f32> {
    let d = normalize(i.world - u.eye.xyz);
    return encode(outdoors(d) * u.misc.y * u.eye.w);
}

// What a pane mirrors from inside, along reflected direction r from point p: the ceiling
// with its grid of lights above, the walls level, the floor below. A cheap stand-in for a
// second render of the room.
fn interior_mirror(r: vec3<f32>, p: vec3<f32>) -> vec3<f32> {
    let h = u.misc.x;
    if r.z > 0.05 {
        let t = (h - p.z) / r.z;
        let q = p.xy + r.xy * t;
        let g = abs(fract(q / 2.4) - vec2<f32>(0.5));
        let spot = select(0.0, 5.0 * u.light.x, max(g.x, g.y) < 0.125);
        return vec3<f32>(0.4 + spot);
    }
    if r.z < -0.05 {
        return vec3<f32>(0.3, 0.29, 0.27);
    }
    return vec3<f32>(0.45, 0.45, 0.43);
}

@fragment
fn fs_glass(i: WOut) -> @location(0) vec4<f32> {
    let exterior = (i.layer & 0x10000u) != 0u;
    let coverage = select(u.misc.w, u.light.z, exterior);
    // Dithered transparency: a pane covers `coverage` of the rendered pixels of every
    // supersampled block, which the box filter turns into a blend.
    let ss = u32(u.light.w);
    let px = vec2<u32>(i.clip.xy);
    var rank: f32;
    if ss <= 1u {
        rank = (f32((px.x & 1u) + 2u * (px.y & 1u)) + 0.5) / 4.0;
    } else {
        let q = px % vec2<u32>(ss, ss);
        rank = (f32(q.x + q.y * ss) + 0.5) / f32(ss * ss);
    }
    if rank > coverage {
        discard;
    }
    let d = normalize(i.world - u.eye.xyz);
    var n = vec3<f32>(i.uv, 0.0);
    if dot(n, d) > 0.0 {
        n = -n;
    }
    let mirrored = interior_mirror(reflect(d, n), i.world) * i.light;
    let tint = vec3<f32>(0.55, 0.62, 0.62) * i.light;
    return encode(select(tint, mirrored, exterior));
}
