// D3DMATERIAL9-like material; mirrors engine/gpu/layouts.py (MATERIAL).
struct Material {
  diffuse: vec4f,
  specular: vec4f,   // rgb, power
  emissive: vec4f,   // rgb, lit flag
};

@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var diffuse_map: texture_2d<f32>;
@group(1) @binding(2) var diffuse_sampler: sampler;
