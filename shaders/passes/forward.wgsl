// Forward pass: lit (or unlit) textured geometry, with the D3D9 render-state variants
// ALPHA_TEST (alpha test), FOG (FOG_MODE linear/exp/exp2, FOG_VERTEX, FOG_RANGE) and CLIP_PLANES (user clip
// planes) from xframe.renderstate.
#ifdef CLIP_DISTANCES
enable clip_distances;
#endif
#include "common/frame.wgsl"
#include "common/material.wgsl"
#include "common/lighting.wgsl"
#include "common/alphatest.wgsl"
#include "common/clip.wgsl"
#ifdef FOG
#include "common/fog.wgsl"
#endif
#ifdef SKINNED
#include "common/skinning.wgsl"
#endif
#include "common/depth.wgsl"

#ifdef IMMEDIATE_SLOT
// the draw's object slot (xframe.gpu.scene.DrawSlots): uniform across the draw, so the object
// and material rows below are read once, not gathered vertex by vertex as a lookup by
// instance_index is on llvmpipe (tiny.x's frame 14 % faster)
var<immediate> draw_slot: u32;
#endif

// Varyings the fragment stage does not read are left out (xframe.passes.meshes.forward_defines): each one
// costs llvmpipe a plane equation per triangle and an interpolation per pixel (tiny.x's frame
// 6 % faster without the world position and the general stage's)
struct VsOut {
  @builtin(position) clip: vec4f,
#ifndef NO_WORLD_POS
  @location(0) world_pos: vec3f,
#endif
  // Direct3D 9's vertex colours: lighting is per vertex and Gouraud-interpolated, as the
  // fixed-function pipeline does it (lighting.wgsl); diffuse clamped, with the material's alpha
  @location(1) diffuse: vec4f,
#ifdef LEAN_TC
  @location(2) tc: vec2f,  // the plain stage's texture coordinates
#else
  @location(2) tc: vec4f,  // texture stage 0's output (material.wgsl's stage_coords)
  @location(4) @interpolate(flat) stage: vec4f,  // frames, frame shown, count, flags (stage_of)
#endif
  @location(3) specular: vec3f,  // added after the texture stage (unlit: the emissive)
#ifdef FOG_VERTEX
  @location(5) fog: f32,  // D3D9 vertex fog: the factor at the vertices, interpolated
#endif
#ifdef CLIP_DISTANCES
  @builtin(clip_distances) clip_distances: array<f32, {{CLIP_PLANES}}>,  // clip.wgsl
#endif
};

#ifdef CLIP_DISTANCES
// a fragment stage cannot take clip distances: VsOut's other members, kept in step with it
struct FsIn {
  @builtin(position) clip: vec4f,
#ifndef NO_WORLD_POS
  @location(0) world_pos: vec3f,
#endif
  @location(1) diffuse: vec4f,
#ifdef LEAN_TC
  @location(2) tc: vec2f,
#else
  @location(2) tc: vec4f,
  @location(4) @interpolate(flat) stage: vec4f,
#endif
  @location(3) specular: vec3f,
#ifdef FOG_VERTEX
  @location(5) fog: f32,
#endif
};
#else
alias FsIn = VsOut;
#endif

@vertex
fn vs_main(@location(0) pos: vec3f, @location(1) normal: vec3f, @location(2) uv: vec2f,
#ifdef SKINNED
           @location(3) bones: vec4u, @location(4) weights: vec4f,
#endif
           @builtin(instance_index) instance: u32) -> VsOut {
#ifdef IMMEDIATE_SLOT
  let obj = draw_slot;
#else
  let obj = instance;  // first_instance is the slot
#endif
  let o = objects[obj];
#ifdef SKINNED
  // skin in mesh space (bone = offset x combined), then place the character by its world
  let s = skin_vertex(0u, pos, normal, bones, weights);
  let wp = o.world * vec4f(s.position, 1.0);
  let n = s.normal;
#else
#ifdef BILLBOARD
  // a billboard (xframe.billboards): the world holds the base point (translation, the quad's
  // bottom middle) and width, height (row lengths); the quad is rebuilt on axes taken from the
  // view. D3D columns of the view matrix are the WGSL rows: the camera's right, up and forward
  // in world coordinates are (view[0].k, view[1].k, view[2].k) for k = x, y, z.
  let base = o.world[3].xyz;
  let size = vec2f(length(o.world[0].xyz), length(o.world[1].xyz));
  let cam_right = vec3f(frame.view[0].x, frame.view[1].x, frame.view[2].x);
  let cam_up = vec3f(frame.view[0].y, frame.view[1].y, frame.view[2].y);
#ifdef BILLBOARD_SCREEN
  // parallel to the screen: the camera's own right and up
  let right = cam_right;
  let up = cam_up;
  let n = -vec3f(frame.view[0].z, frame.view[1].z, frame.view[2].z);
#else
#ifdef BILLBOARD_VIEWPOINT
  // facing the eye: the normal from the base to the eye, up the camera's made perpendicular
  let n = normalize(frame.camera_pos.xyz - base);
  let right = normalize(cross(n, cam_up) + vec3f(1e-7, 0.0, 0.0));
  let up = cross(right, n);
#else
  // about world y: the view's right flattened onto the ground plane, world up
  let right = normalize(vec3f(cam_right.x, 0.0, cam_right.z) + vec3f(1e-6, 0.0, 0.0));
  let up = vec3f(0.0, 1.0, 0.0);
  let n = vec3f(0.0, 1.0, 0.0);  // lit like the ground it stands on, from any side
#endif
#endif
  let wp = vec4f(base + right * pos.x * size.x + up * pos.y * size.y, 1.0);
#else
  let wp = o.world * vec4f(pos, 1.0);
  let n = normal;
#endif
#endif
  var out: VsOut;
  out.clip = frame.view_proj * wp;
#ifndef NO_WORLD_POS
  out.world_pos = wp.xyz;
#endif
#ifdef BILLBOARD
  let world_normal = n;
#else
  let world_normal = normal_matrix(o.world) * n;
#endif
  let mi = object_materials[obj];
#ifdef LEAN_TC
  out.tc = stage_coords(mi, uv, wp.xyz, world_normal).xy;
#else
  out.tc = stage_coords(mi, uv, wp.xyz, world_normal);
#endif
  let diffuse = materials[mi].diffuse;
  let emissive = materials[mi].emissive;
  if (emissive.w > 0.5) {  // lit
    let lit = light_material(diffuse.rgb, materials[mi].specular, emissive.rgb, normalize(world_normal), wp.xyz);
    out.diffuse = vec4f(lit.diffuse, diffuse.a);
    out.specular = lit.specular;
  } else {
    out.diffuse = diffuse;
    out.specular = emissive.rgb;
  }
#ifndef LEAN_TC
  out.stage = stage_of(mi);
#endif
#ifdef FOG_VERTEX
  out.fog = fog_factor(fog_distance((frame.view * wp).xyz));
#endif
#ifdef CLIP_DISTANCES
  out.clip_distances = clip_distances(wp.xyz);
#endif
  return out;
}

@fragment
fn fs_main(in: FsIn) -> FsOut {
  var out: FsOut;
#ifdef DEPTH_W
  out.depth = w_buffer_depth(in.clip);
#endif
#ifdef WORLD_POSITION_OUT
  // checks only (tests/gpu/test_billboards.py): the surface's world position, into a float target
  out.color = vec4f(in.world_pos, 1.0);
  return out;
#endif
#ifdef STAGE_OUT
  // checks only (tests/gpu/test_texture_transforms.py): texture stage 0's interpolated output
  out.color = in.tc;
  return out;
#endif
#ifndef NO_WORLD_POS
  clip_test(in.world_pos);
#endif
#ifdef LEAN_TC
  let tex = sample_stage(vec4f(in.tc, 0.0, 0.0), vec4f(0.0));  // the plain stage reads t.xy
#else
  let tex = sample_stage(in.tc, in.stage);
#endif
  let alpha = in.diffuse.a * tex.a;
  alpha_test(alpha);
  var rgb = in.diffuse.rgb * tex.rgb + in.specular;  // COLOROP MODULATE, then the specular add
#ifdef FOG
#ifdef FOG_VERTEX
  rgb = apply_fog(rgb, in.fog);
#else
  rgb = apply_fog(rgb, fog_factor(fog_distance((frame.view * vec4f(in.world_pos, 1.0)).xyz)));
#endif
#endif
  out.color = vec4f(rgb, alpha);
  return out;
}
