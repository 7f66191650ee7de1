// GPU particles drawn as soft additive sprites facing the eye (6 vertices an instance, the
// instance being the particle): the size and colour run from birth to death values; a particle
// not yet born has size 0 and draws nothing.
#include "common/frame.wgsl"

#include "common/particles.wgsl"
#include "common/depth.wgsl"

@group(1) @binding(0) var<storage, read> particles: array<Particle>;
@group(1) @binding(1) var<uniform> params: ParticleParams;

struct SpriteOut {
  @builtin(position) clip: vec4f,
  @location(0) corner: vec2f,
  @location(1) color: vec4f,
};

@vertex
fn vs_main(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> SpriteOut {
  let corners = array<vec2f, 6>(vec2f(-1.0, -1.0), vec2f(1.0, -1.0), vec2f(1.0, 1.0),
                                vec2f(-1.0, -1.0), vec2f(1.0, 1.0), vec2f(-1.0, 1.0));
  let c = corners[v];
  let p = particles[i];
  let t = clamp(p.age / params.lifetime, 0.0, 1.0);
  let size = select(0.0, mix(params.size.x, params.size.y, t), p.age >= 0.0);
  // the view's right and up in world space: D3D columns of the view matrix, WGSL rows
  let right = vec3f(frame.view[0].x, frame.view[1].x, frame.view[2].x);
  let up = vec3f(frame.view[0].y, frame.view[1].y, frame.view[2].y);
  let wp = p.position + (right * c.x + up * c.y) * (0.5 * size);
  var out: SpriteOut;
  out.clip = frame.view_proj * vec4f(wp, 1.0);
  out.corner = c;
  out.color = mix(params.color_start, params.color_end, t);
  return out;
}

@fragment
fn fs_main(in: SpriteOut) -> FsOut {
  var out: FsOut;
#ifdef DEPTH_W
  out.depth = w_buffer_depth(in.clip);
#endif
  let falloff = 1.0 - smoothstep(0.2, 1.0, length(in.corner));  // a soft round spot
  out.color = vec4f(in.color.rgb, in.color.a * falloff);
  return out;
}
