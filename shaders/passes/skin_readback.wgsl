// Checks the vertex-shader skinning path (WebGPU has no transform feedback): vertex i is drawn as
// a point on pixel (i % width, i / width) of two rgba32float targets and carries its skinned
// position and normal as colours. It skins with skin_vertex(), the function the SKINNED forward
// vertex stage calls, from the same vertex buffers and palette binding.
#include "common/skinning.wgsl"

struct ReadbackOut {
  @builtin(position) clip: vec4f,
  @location(0) @interpolate(flat) position: vec3f,
  @location(1) @interpolate(flat) normal: vec3f,
};

struct ReadbackTargets {
  @location(0) position: vec4f,
  @location(1) normal: vec4f,
};

@vertex
fn vs_main(@location(0) pos: vec3f, @location(1) normal: vec3f, @location(2) uv: vec2f,
           @location(3) bones: vec4u, @location(4) weights: vec4f,
           @builtin(vertex_index) i: u32) -> ReadbackOut {
  let s = skin_vertex(0u, pos, normal, bones, weights);
  let size = vec2f(f32({{WIDTH}}), f32({{HEIGHT}}));
  let pixel = vec2f(f32(i % {{WIDTH}}u), f32(i / {{WIDTH}}u)) + 0.5;
  var out: ReadbackOut;
  out.clip = vec4f(pixel.x / size.x * 2.0 - 1.0, 1.0 - pixel.y / size.y * 2.0, 0.0, 1.0);
  out.position = s.position;
  out.normal = s.normal;
  return out;
}

@fragment
fn fs_main(in: ReadbackOut) -> ReadbackTargets {
  return ReadbackTargets(vec4f(in.position, 1.0), vec4f(in.normal, 0.0));
}
