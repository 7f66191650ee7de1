// D3DMATERIAL9-like material; mirrors engine/gpu/layouts.py (MATERIAL).
struct Material {
  diffuse: vec4f,
  specular: vec4f,   // rgb, power
  emissive: vec4f,   // rgb, lit flag
  uv_u: vec4f,       // texture transform: u' = dot(uv_u.xyz, (u, v, 1))
  uv_v: vec4f,       // v' = dot(uv_v.xyz, (u, v, 1))
  flipbook: vec4f,   // frames stacked down the texture, the frame shown
};

@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var diffuse_map: texture_2d<f32>;
@group(1) @binding(2) var diffuse_sampler: sampler;

// D3D9's texture transform, then the flipbook: `flipbook.x` frames stacked down the texture,
// frame `flipbook.y` shown. The cell is sampled with the gradients of the whole-texture
// coordinate (no mip jump where the cell wraps), its v kept half a texel inside the cell so
// bilinear filtering never reaches the next frame.
fn sample_material(uv: vec2f) -> vec4f {
  let t = vec2f(dot(material.uv_u.xyz, vec3f(uv, 1.0)), dot(material.uv_v.xyz, vec3f(uv, 1.0)));
  if (material.flipbook.x <= 1.0) {  // a uniform: every fragment takes the same branch
    return textureSample(diffuse_map, diffuse_sampler, t);
  }
  let n = material.flipbook.x;
  let rows = f32(textureDimensions(diffuse_map).y) / n;
  let v = clamp(fract(t.y), 0.5 / rows, 1.0 - 0.5 / rows);
  let frame = floor(material.flipbook.y) - n * floor(floor(material.flipbook.y) / n);
  let cell = vec2f(t.x, (v + frame) / n);
  let scale = vec2f(1.0, 1.0 / n);
  return textureSampleGrad(diffuse_map, diffuse_sampler, cell, dpdx(t) * scale, dpdy(t) * scale);
}
