// Fixed-function style lighting in linear space: one directional light, Blinn-Phong specular.
fn light_surface(n: vec3f, world_pos: vec3f, base: vec4f) -> vec3f {
  let l = normalize(-frame.light_dir.xyz);
  let ndl = max(dot(n, l), 0.0);
  var c = base.rgb * (frame.ambient.rgb + frame.light_color.rgb * ndl);
  if (material.specular.w > 0.0 && ndl > 0.0) {
    let v = normalize(frame.camera_pos.xyz - world_pos);
    let h = normalize(l + v);
    c += material.specular.rgb * frame.light_color.rgb * pow(max(dot(n, h), 0.0), material.specular.w);
  }
  return c;
}
