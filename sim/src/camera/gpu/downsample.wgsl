// The box filter: each view's supersampled layer to its output pixels, packed as RGB8 bytes
// view after view (4 pixels, 12 bytes, 3 words per invocation).

struct Down {
    size: u32,
    ss: u32,
    pixels: u32,
    pad: u32,
};

@group(0) @binding(0) var src: texture_2d_array<f32>;
@group(0) @binding(1) var<storage, read_write> dst: array<u32>;
@group(0) @binding(2) var<uniform> dp: Down;

fn filtered(p: u32) -> vec3<f32> {
    let per = dp.size * dp.size;
    let view = p / per;
    let k = p % per;
    let x0 = (k % dp.size) * dp.ss;
    let y0 = (k / dp.size) * dp.ss;
    var acc = vec3<f32>(0.0);
    for (var j = 0u; j < dp.ss; j++) {
        for (var i = 0u; i < dp.ss; i++) {
            // Stored as the square root of linear light.
            let s = textureLoad(src, vec2<i32>(i32(x0 + i), i32(y0 + j)), i32(view), 0).rgb;
            acc += s * s;
        }
    }
    return acc / f32(dp.ss * dp.ss);
}

fn srgb_byte(c: f32) -> u32 {
    let l = clamp(c, 0.0, 1.0);
    var s: f32;
    if l <= 0.0031308 {
        s = l * 12.92;
    } else {
        s = 1.055 * pow(l, 1.0 / 2.4) - 0.055;
    }
    return u32(s * 255.0 + 0.5);
}

@compute @workgroup_size(64)
fn cs_down(@builtin(global_invocation_id) g: vec3<u32>) {
    let first = g.x * 4u;
    if first >= dp.pixels {
        return;
    }
    var b: array<u32, 12>;
    for (var k = 0u; k < 4u; k++) {
        let p = first + k;
        if p < dp.pixels {
            let c = filtered(p);
            b[3u * k] = srgb_byte(c.r);
            b[3u * k + 1u] = srgb_byte(c.g);
            b[3u * k + 2u] = srgb_byte(c.b);
        } else {
            b[3u * k] = 0u;
            b[3u * k + 1u] = 0u;
            b[3u * k + 2u] = 0u;
        }
    }
    for (var w = 0u; w < 3u; w++) {
        dst[3u * g.x + w] = b[4u * w] | (b[4u * w + 1u] << 8u) | (b[4u * w + 2u] << 16u) | (b[4u * w + 3u] << 24u);
    }
}
