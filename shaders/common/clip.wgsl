// User clip planes (D3DRS_CLIPPLANEENABLE + SetClipPlane), fixed-function semantics: planes in
// world space, a point is kept where dot(plane, (p, 1)) >= 0. The define CLIP_PLANES holds how
// many planes are enabled (xframe.renderstate.shader_defines). With CLIP_DISTANCES (the
// device has the clip-distances feature) the vertex stage hands the rasteriser the distances
// and it clips the triangles, as D3D9 clipped geometry; otherwise the fragment stage discards,
// which every adapter supports (the clipped fragments are shaded first).
#include "common/renderparams.wgsl"

#ifdef CLIP_PLANES
fn clip_planes() -> array<vec4f, 6> {
  let r = render_params;
  return array<vec4f, 6>(r.clip0, r.clip1, r.clip2, r.clip3, r.clip4, r.clip5);
}
#endif

#ifdef CLIP_DISTANCES
fn clip_distances(world_pos: vec3f) -> array<f32, {{CLIP_PLANES}}> {
  let p = vec4f(world_pos, 1.0);
  let planes = clip_planes();
  var d: array<f32, {{CLIP_PLANES}}>;
  for (var i = 0u; i < {{CLIP_PLANES}}u; i++) {
    d[i] = dot(planes[i], p);
  }
  return d;
}
#endif

fn clip_test(world_pos: vec3f) {
#ifdef CLIP_PLANES
#ifndef CLIP_DISTANCES
  let p = vec4f(world_pos, 1.0);
  let planes = clip_planes();
  for (var i = 0u; i < {{CLIP_PLANES}}u; i++) {
    if (dot(planes[i], p) < 0.0) {
      discard;
    }
  }
#endif
#endif
}
