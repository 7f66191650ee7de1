// Compute pre-skinning of a crowd: invocation (i, c) writes vertex i of character c in the 32-byte
// interleaved layout (engine/layouts.py VERTEX_LAYOUT), so the unchanged forward pipeline
// (and any other pass) draws the output: a character is skinned once per frame. One dispatch
// skins the characters of one mesh whose palettes one binding holds (workgroups.y = characters,
// counted from params.first_character): tiny.x's 35 bones fit 36 characters in a binding.
#include "common/skinning.wgsl"

struct SkinParams {
  vertex_count: u32,
  palette_stride: u32,
  first_character: u32,
  pad1: u32,
};

// a vertex as two vec4f (position.xyz normal.x | normal.yz uv): two loads and stores instead of
// eight, each bounds-checked once; a struct with vec3f members would be padded to 48 bytes
@group(3) @binding(1) var<storage, read> src: array<vec4f>;
@group(3) @binding(2) var<storage, read> influences: array<SkinInfluence>;
@group(3) @binding(3) var<storage, read_write> dst: array<vec4f>;
@group(3) @binding(4) var<uniform> params: SkinParams;

@compute @workgroup_size({{WORKGROUP_SIZE}})
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
  let i = id.x;
  let n = params.vertex_count;
  if (i >= n) {
    return;
  }
  let a = src[2u * i];
  let b = src[2u * i + 1u];
  let o = 2u * ((params.first_character + id.y) * n + i);
#ifdef COPY_ONLY
  // tests/bench/bench_skinning_gpu.py's floor: the same dispatch, loads and stores, no skinning
  dst[o] = a;
  dst[o + 1u] = b;
#else
  let inf = influences[i];
  let s = skin_vertex(id.y * params.palette_stride, a.xyz, vec3f(a.w, b.xy), inf.bones, inf.weights);
  dst[o] = vec4f(s.position, s.normal.x);
  dst[o + 1u] = vec4f(s.normal.yz, b.zw);
#endif
}
