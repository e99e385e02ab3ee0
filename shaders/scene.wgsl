// beamlab scene shader: lit solids (beam, hub, rails), unlit lines (grid,
// paths, trail) and an unlit screen-space overlay (legend, labels).
// A vertex whose normal is zero is drawn unlit in its own colour; the colour's
// alpha is the opacity (ghost beams are drawn translucent).

struct Globals {
    // clip_from_world
    clip_from_world: mat4x4<f32>,
    // direction towards the key light, world space; w = 1: the target is
    // plain 8-bit (not sRGB), so the shader encodes its output to sRGB itself
    light_dir: vec4<f32>,
    // camera position, world space (w unused)
    eye: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.color = v.color;
    return out;
}

// overlay vertices are already in normalised device coordinates
@vertex
fn vs_overlay(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = vec4<f32>(v.position.xy, 0.0, 1.0);
    out.world = v.position;
    out.normal = vec3<f32>(0.0);
    out.color = v.color;
    return out;
}

// the sRGB transfer function, for a target that does not apply it
fn srgb_from_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0031308)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn to_target(c: vec4<f32>) -> vec4<f32> {
    if (globals.light_dir.w > 0.5) {
        return vec4<f32>(srgb_from_linear(clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0))), c.a);
    }
    return c;
}

@fragment
fn fs_main(f: VertexOut) -> @location(0) vec4<f32> {
    return to_target(shade(f));
}

fn shade(f: VertexOut) -> vec4<f32> {
    let len = length(f.normal);
    if (len < 0.5) {
        return f.color;
    }
    var n = f.normal / len;
    let view_dir = normalize(globals.eye.xyz - f.world);
    // two-sided lighting: thin strips are seen from both faces
    if (dot(n, view_dir) < 0.0) {
        n = -n;
    }
    let l = normalize(globals.light_dir.xyz);
    let diffuse = max(dot(n, l), 0.0);
    let fill = 0.25 * max(dot(n, normalize(vec3<f32>(-0.4, 0.6, 0.3))), 0.0);
    let h = normalize(l + view_dir);
    let spec = pow(max(dot(n, h), 0.0), 48.0) * 0.35;
    let c = f.color.rgb * (0.22 + 0.75 * diffuse + fill) + vec3<f32>(spec);
    return vec4<f32>(c, f.color.a);
}
