// Compute pre-skinning: one invocation per vertex writes the skinned vertex in the 32-byte
// interleaved layout (engine/gpu/layouts.py VERTEX_LAYOUT), so the unchanged forward pipeline
// (and any other pass) draws the output buffer: a character is skinned once per frame.
#include "common/skinning.wgsl"

// a vertex as two vec4f (position.xyz normal.x | normal.yz uv): two loads and stores instead of
// eight, each bounds-checked once; a struct with vec3f members would be padded to 48 bytes
@group(3) @binding(1) var<storage, read> src: array<vec4f>;
@group(3) @binding(2) var<storage, read> influences: array<SkinInfluence>;
@group(3) @binding(3) var<storage, read_write> dst: array<vec4f>;

@compute @workgroup_size({{WORKGROUP_SIZE}})
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
  let i = id.x;
  if (i >= arrayLength(&influences)) {
    return;
  }
  let a = src[2u * i];
  let b = src[2u * i + 1u];
  let inf = influences[i];
  let s = skin_vertex(a.xyz, vec3f(a.w, b.xy), inf.bones, inf.weights);
  dst[2u * i] = vec4f(s.position, s.normal.x);
  dst[2u * i + 1u] = vec4f(s.normal.yz, b.zw);
}
