// Copies a picture texture onto the target's viewport, texel for texel:
// one triangle that covers the viewport, no blending, no filtering (the
// texture is drawn at the viewport's size). `fs_gamma` writes the texture's
// sRGB-encoded values as they are (a plain 8-bit target); `fs_linear`
// decodes them for an sRGB target, which encodes them again on store.

@group(0) @binding(0) var picture: texture_2d<f32>;

struct Out {
    @builtin(position) pos: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs(@builtin(vertex_index) i: u32) -> Out {
    // (0,0), (2,0), (0,2): the viewport is the triangle's lower-left half
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var o: Out;
    o.pos = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    o.uv = uv;
    return o;
}

fn texel(uv: vec2<f32>) -> vec4<f32> {
    let size = vec2<f32>(textureDimensions(picture));
    let at = vec2<i32>(clamp(uv * size, vec2<f32>(0.0), size - 1.0));
    return textureLoad(picture, at, 0);
}

@fragment
fn fs_gamma(in: Out) -> @location(0) vec4<f32> {
    return texel(in.uv);
}

fn linear_from_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

@fragment
fn fs_linear(in: Out) -> @location(0) vec4<f32> {
    let c = texel(in.uv);
    return vec4<f32>(linear_from_srgb(c.rgb), c.a);
}
