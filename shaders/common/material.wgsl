// D3DMATERIAL9-like material; mirrors engine/layouts.py (MATERIAL). One table for the scene
// (storage: a uniform per material would be a bind group per material), indexed by the object
// slot's material (frame.wgsl's object_materials); the texture is group 1's. The vertex stage
// reads the row and hands the fragment stage what it needs as flat varyings: a per-fragment
// fetch of the row cost more than the rest of the fragment shader on lavapipe.
struct Material {
  diffuse: vec4f,
  specular: vec4f,   // rgb, power
  emissive: vec4f,   // rgb, lit flag
  tex_matrix: mat4x4f,  // D3DTS_TEXTURE0 (row vectors, uploaded unchanged: M * v is D3D's v x M)
  tex_gen: vec4f,    // source (D3DTSS_TCI_*), count (0 DISABLE), projected, flags (1 world, 2 cube)
  flipbook: vec4f,   // frames stacked down the texture, the frame shown
};

@group(0) @binding(3) var<storage, read> materials: array<Material>;
@group(1) @binding(0) var diffuse_map: texture_2d<f32>;
@group(1) @binding(1) var diffuse_sampler: sampler;
@group(1) @binding(2) var env_map: texture_cube<f32>;  // Material.cube (a black texel without one)

// D3D9's stage 0 (xframe.texgen): the input -- the vertex's (u, v, 1, 0), or a vector generated
// from the position and normal in camera space (in world space for flag 1: the per-view
// inverse(view) x M a D3D9 application set, done here), then x M unless DISABLE. Per vertex, as
// the fixed-function pipeline does; a projective divide waits for the fragment (stage_lookup).
// The row's fields are read where they are needed, not the whole row: the common case, the
// vertex's own coordinates, reads the flags and the matrix only (static.x's forward pass 7 %
// faster than with the row loaded whole, 30 interleaved blocks in one process).
fn stage_coords(mi: u32, uv: vec2f, world_pos: vec3f, world_normal: vec3f) -> vec4f {
  let gen = materials[mi].tex_gen;
  let source = u32(gen.x);
  var input = vec4f(uv, 1.0, 0.0);
  if (source != 0u) {
    var p = world_pos;
    var n = normalize(world_normal);
    var eye = frame.camera_pos.xyz;
    if ((u32(gen.w) & 1u) == 0u) {  // camera space
      p = (frame.view * vec4f(world_pos, 1.0)).xyz;
      n = normalize((frame.view * vec4f(world_normal, 0.0)).xyz);
      eye = vec3f(0.0);
    }
    var v = p;  // CAMERASPACEPOSITION
    if (source == 1u) {
      v = n;
    } else if (source == 3u) {
      v = reflect(normalize(p - eye), n);  // i - 2 (n . i) n, a local viewer
    }
    input = vec4f(v, 1.0);
  }
  if (gen.y == 0.0) {
    return input;
  }
  return materials[mi].tex_matrix * input;
}

// What a fragment samples with, from the interpolated stage output t: the first `count`
// elements (2D: two; cube: three), divided by the last of them when projected.
fn stage_lookup(t: vec4f, count: u32, projected: bool) -> vec3f {
  if (!projected) {
    return t.xyz;
  }
  if (count == 2u) {
    return vec3f(t.x / t.y, 0.0, 0.0);
  }
  if (count == 3u) {
    return vec3f(t.xy / t.z, 0.0);
  }
  return t.xyz / t.w;
}

// The flat per-draw stage values the vertex stage hands on: frames, frame shown, count,
// flags (1 projected, 2 cube)
fn stage_of(mi: u32) -> vec4f {
  let gen = materials[mi].tex_gen;
  let cube = f32((u32(gen.w) >> 1u) & 1u);
  return vec4f(materials[mi].flipbook.xy, gen.y, gen.z + 2.0 * cube);
}

// The flipbook: `flipbook.x` frames stacked down the texture, frame `flipbook.y` shown. The
// gradients (dx, dy) are taken by the caller, of the whole-texture coordinate, in uniform
// control flow (the material is uniform per draw, not per shader), and both branches sample with
// them: no mip jump where a flipbook cell wraps, and the cell's v is kept half a texel inside it
// so bilinear filtering never reaches the next frame.
fn sample_material(t: vec2f, flipbook: vec2f, dx: vec2f, dy: vec2f) -> vec4f {
  if (flipbook.x <= 1.0) {
    return textureSampleGrad(diffuse_map, diffuse_sampler, t, dx, dy);
  }
  let n = flipbook.x;
  let rows = f32(textureDimensions(diffuse_map).y) / n;
  let v = clamp(fract(t.y), 0.5 / rows, 1.0 - 0.5 / rows);
  let frame = floor(flipbook.y) - n * floor(floor(flipbook.y) / n);
  let cell = vec2f(t.x, (v + frame) / n);
  let scale = vec2f(1.0, 1.0 / n);
  return textureSampleGrad(diffuse_map, diffuse_sampler, cell, dx * scale, dy * scale);
}

// The material's texel: its cube map along the stage's three coordinates, or its 2D texture
// at the first two. Derivatives first, in uniform control flow.
fn sample_stage(t: vec4f, stage: vec4f) -> vec4f {
#ifdef STAGE_PLAIN
  // the common stage (a 2D texture, not projected, no flipbook; xframe.gpu.scene.plain_stage)
  // in a pipeline of its own: implicit derivatives instead of the general path's explicit ones
  // (static.x's forward pass ~14 % faster on lavapipe, in-process A/B)
  return textureSample(diffuse_map, diffuse_sampler, t.xy);
#else
  let flags = u32(stage.w);
  let c = stage_lookup(t, u32(stage.z), (flags & 1u) != 0u);
  let dx = dpdx(c);
  let dy = dpdy(c);
  if ((flags & 2u) != 0u) {
    return textureSampleGrad(env_map, diffuse_sampler, c, dx, dy);
  }
  return sample_material(c.xy, stage.xy, dx.xy, dy.xy);
#endif
}
