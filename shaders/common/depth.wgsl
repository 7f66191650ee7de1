// D3DZB_USEW (xframe.depth): the fragment's depth linear in view-space w, (w - zn) / (zf - zn),
// with the pass's DEPTHBIAS and SLOPESCALEDEPTHBIAS applied here, as the rasteriser's bias is
// lost with the depth it replaces. Call it before any discard: it takes derivatives.
#ifdef DEPTH_W
fn w_buffer_depth(frag: vec4f) -> f32 {
  // @builtin(position).w of a fragment is 1 / clip w; clip w is view-space z for D3DX projections
  let d = (1.0 / frag.w - frame.depth_range.x) * frame.depth_range.z;
  let slope = max(abs(dpdx(d)), abs(dpdy(d)));
  return clamp(d + {{DEPTH_BIAS}} + {{SLOPE_BIAS}} * slope, 0.0, 1.0);
}
#endif

// A fragment stage's output: the colour, and its own depth under D3DZB_USEW
struct FsOut {
  @location(0) color: vec4f,
#ifdef DEPTH_W
  @builtin(frag_depth) depth: f32,
#endif
};
