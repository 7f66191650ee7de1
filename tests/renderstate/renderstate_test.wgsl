// Test shader for tests/renderstate (not shipped): an 8x8 target where every pixel is its own case.
// Pixel (x, y), y down, has index i = x + 8*y; renderstate_harness.py mirrors them in NumPy.
#include "common/alphatest.wgsl"
#include "common/fog.wgsl"

// @invariant: pipelines with ZFUNC EQUAL need bit-identical depths across pipelines
@vertex
fn vs_main(@builtin(vertex_index) v: u32) -> @builtin(position) @invariant vec4f {
  var corners = array<vec2f, 18>(
    // 0..5: the whole target, two clockwise triangles
    vec2f(-1.0, -1.0), vec2f(-1.0, 1.0), vec2f(1.0, 1.0),
    vec2f(-1.0, -1.0), vec2f(1.0, 1.0), vec2f(1.0, -1.0),
    // 6..8: clockwise triangle in the left half (bottom-left, top, bottom-right)
    vec2f(-1.0, -1.0), vec2f(-0.5, 1.0), vec2f(0.0, -1.0),
    // 9..11: counter-clockwise triangle in the right half (bottom-left, bottom-right, top)
    vec2f(0.0, -1.0), vec2f(1.0, -1.0), vec2f(0.5, 1.0),
    // 12..17: the left half, clockwise
    vec2f(-1.0, -1.0), vec2f(-1.0, 1.0), vec2f(0.0, 1.0),
    vec2f(-1.0, -1.0), vec2f(0.0, 1.0), vec2f(0.0, -1.0),
  );
  return vec4f(corners[v], 0.5, 1.0);
}

fn pixel_index(p: vec4f) -> f32 {
  return floor(p.x) + 8.0 * floor(p.y);
}

// a view-space position per pixel: x, y around the centre, z = i / 4 (0 .. 15.75)
fn view_position(p: vec4f) -> vec3f {
  return vec3f(p.x - 4.0, p.y - 4.0, pixel_index(p) * 0.25);
}

@fragment
fn fs_fog(@builtin(position) p: vec4f) -> @location(0) vec4f {
  let f = fog_factor(fog_distance(view_position(p)));
  return vec4f(apply_fog(vec3f(0.9, 0.5, 0.1), f), 1.0);
}

// alpha (100 + i) / 255: 100 .. 163 in 8-bit steps
@fragment
fn fs_alpha(@builtin(position) p: vec4f) -> @location(0) vec4f {
  let a = (100.0 + pixel_index(p)) / 255.0;
  alpha_test(a);
  return vec4f(1.0, 1.0, 1.0, a);
}

#ifdef COLOR
@fragment
fn fs_color() -> @location(0) vec4f {
  return vec4f({{COLOR}});
}
#endif
