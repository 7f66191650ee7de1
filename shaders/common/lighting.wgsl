// Direct3D 9 fixed-function lighting, one directional light, in linear space, per vertex: the
// forward pass interpolates the results (D3DSHADE_GOURAUD), as the fixed-function pipeline
// does. .x materials have no ambient colour; as the SDK's loaders do, the material's ambient is
// its diffuse:
//   diffuse  = saturate(emissive + diffuse * (ambient + light * max(N.L, 0)))
//   specular = saturate(specular * light * max(N.H, 0)^power)   only where power > 0 and N.L > 0
// then stage 0 (COLOROP MODULATE) multiplies the diffuse by the texture, and the specular is
// added after the texture stages (D3DRS_SPECULARENABLE), as the pipeline does.
struct Lit {
  diffuse: vec3f,
  specular: vec3f,
};

// diffuse: the material's rgb; specular: rgb and power; emissive: rgb
fn light_material(diffuse: vec3f, specular: vec4f, emissive: vec3f, n: vec3f, world_pos: vec3f) -> Lit {
  let l = normalize(-frame.light_dir.xyz);
  let ndl = max(dot(n, l), 0.0);
  let lit = saturate(emissive + diffuse * (frame.ambient.rgb + frame.light_color.rgb * ndl));
  var spec = vec3f(0.0);
  if (specular.w > 0.0 && ndl > 0.0) {
    let v = normalize(frame.camera_pos.xyz - world_pos);
    let h = normalize(l + v);
    spec = saturate(specular.rgb * frame.light_color.rgb * pow(max(dot(n, h), 0.0), specular.w));
  }
  return Lit(lit, spec);
}
