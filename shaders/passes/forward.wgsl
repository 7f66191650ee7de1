// Forward pass: lit (or unlit) textured geometry.
#include "common/frame.wgsl"
#include "common/material.wgsl"
#include "common/lighting.wgsl"

struct VsOut {
  @builtin(position) clip: vec4f,
  @location(0) world_pos: vec3f,
  @location(1) normal: vec3f,
  @location(2) uv: vec2f,
};

@vertex
fn vs_main(@location(0) pos: vec3f, @location(1) normal: vec3f, @location(2) uv: vec2f,
           @builtin(instance_index) obj: u32) -> VsOut {
  let o = objects[obj];
  let wp = o.world * vec4f(pos, 1.0);
  var out: VsOut;
  out.clip = frame.view_proj * wp;
  out.world_pos = wp.xyz;
  out.normal = (o.normal_matrix * vec4f(normal, 0.0)).xyz;
  out.uv = uv;
  return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
  let base = material.diffuse * textureSample(diffuse_map, diffuse_sampler, in.uv);
  var rgb = base.rgb;
  if (material.emissive.w > 0.5) {
    rgb = light_surface(normalize(in.normal), in.world_pos, base);
  }
  return vec4f(rgb + material.emissive.rgb, base.a);
}
