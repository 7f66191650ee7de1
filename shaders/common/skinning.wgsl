// Palette skinning shared by every GPU method (vertex shader, compute pre-skinning, readback
// checks): the same functions, so the methods agree to the bit. Mirrors engine/layouts.py
// (GROUP_SKIN, BINDING_PALETTE, SKIN_INFLUENCE, PALETTE_ROWS).
struct SkinInfluence {
  bones: vec4u,
  weights: vec4f,
};

struct SkinnedVertex {
  position: vec3f,
  normal: vec3f,
};

// Three vec4 rows per bone: the first three columns of the D3DX row-vector matrix
// (bone = offset x combined), i.e. its affine 4x3 part, the layout D3D9 skinning shaders kept in
// constant registers. 48 bytes a bone instead of 64: the palette reads are the dearest part.
// A uniform array like D3D9's constants, not a storage one: lavapipe reads it per vertex 23 %
// faster in the compute pass (tests/bench/bench_skinning_gpu.py's crowd, interleaved A/B).
// 64 KiB (layouts.PALETTE_BINDING_ROWS), the size every adapter binds: up to 1365 bones, and
// one binding may hold a run of a crowd's palettes, `base` picks a character's (in vec4 rows).
@group(3) @binding(0) var<uniform> palette: array<vec4f, 4096>;

fn bone(base: u32, i: u32) -> mat3x4f {
  let k = base + 3u * i;
  return mat3x4f(palette[k], palette[k + 1u], palette[k + 2u]);
}

// sum_i w_i * P_i. Most vertices of a character have one or two influences (tiny.x: 3036 one,
// 1396 two): a zero weight skips its read
fn skin_matrix(base: u32, idx: vec4u, w: vec4f) -> mat3x4f {
  var m = bone(base, idx.x) * w.x;
  if (w.y != 0.0) {
    m += bone(base, idx.y) * w.y;
  }
  if (w.z != 0.0) {
    m += bone(base, idx.z) * w.z;
  }
  if (w.w != 0.0) {
    m += bone(base, idx.w) * w.w;
  }
  return m;
}

// row vector times the columns: D3D's v * M
fn skin_position(m: mat3x4f, p: vec3f) -> vec3f {
  return vec4f(p, 1.0) * m;
}

// the upper 3x3 (exact for rotations and uniform scale), renormalised; a vertex with no weight
// keeps a zero normal like the CPU reference instead of normalize()'s NaN
fn skin_normal(m: mat3x4f, n: vec3f) -> vec3f {
  let s = vec4f(n, 0.0) * m;
  let len = length(s);
  return select(vec3f(0.0), s / len, len > 0.0);
}

fn skin_vertex(base: u32, p: vec3f, n: vec3f, idx: vec4u, w: vec4f) -> SkinnedVertex {
  let m = skin_matrix(base, idx, w);
  return SkinnedVertex(skin_position(m, p), skin_normal(m, n));
}
