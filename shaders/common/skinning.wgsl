// Palette skinning shared by every GPU method (vertex shader, compute pre-skinning, readback
// checks): the same functions, so the methods agree to the bit. Mirrors engine/gpu/layouts.py
// (GROUP_SKIN, BINDING_PALETTE, SKIN_INFLUENCE). Bone matrices are D3DX row-vector matrices
// uploaded unchanged (bone = offset x combined): M * v here equals D3D's v * M.
struct SkinInfluence {
  bones: vec4u,
  weights: vec4f,
};

struct SkinnedVertex {
  position: vec3f,
  normal: vec3f,
};

// runtime-sized: any number of bones, not D3D9's 26-matrix constant-register limit
@group(3) @binding(0) var<storage, read> palette: array<mat4x4f>;

// sum_i w_i * P_i. Most vertices of a character have one or two influences (tiny.x: 3036 one,
// 1396 two), and palette reads are gathers, the dearest part: a zero weight skips its read
fn skin_matrix(idx: vec4u, w: vec4f) -> mat4x4f {
  var m = palette[idx.x] * w.x;
  if (w.y != 0.0) {
    m += palette[idx.y] * w.y;
  }
  if (w.z != 0.0) {
    m += palette[idx.z] * w.z;
  }
  if (w.w != 0.0) {
    m += palette[idx.w] * w.w;
  }
  return m;
}

fn skin_position(m: mat4x4f, p: vec3f) -> vec3f {
  return (m * vec4f(p, 1.0)).xyz;
}

// the upper 3x3 (exact for rotations and uniform scale), renormalised; a vertex with no weight
// keeps a zero normal like the CPU reference instead of normalize()'s NaN
fn skin_normal(m: mat4x4f, n: vec3f) -> vec3f {
  let s = (m * vec4f(n, 0.0)).xyz;
  let len = length(s);
  return select(vec3f(0.0), s / len, len > 0.0);
}

fn skin_vertex(p: vec3f, n: vec3f, idx: vec4u, w: vec4f) -> SkinnedVertex {
  let m = skin_matrix(idx, w);
  return SkinnedVertex(skin_position(m, p), skin_normal(m, n));
}
