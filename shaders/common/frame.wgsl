// Per-frame and per-object data; mirrors engine/gpu/layouts.py (FRAME, OBJECT).
// Matrices are D3DX row-vector matrices uploaded unchanged: M * v here equals D3D's v * M.
struct Frame {
  view_proj: mat4x4f,
  view: mat4x4f,
  camera_pos: vec4f,
  light_dir: vec4f,
  light_color: vec4f,
  ambient: vec4f,
};

struct Object {
  world: mat4x4f,
  normal_matrix: mat4x4f,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<storage, read> objects: array<Object>;
