// GPU particles' data, shared by the update and the draw: mirrors engine/particles.py
// (PARTICLE, PARTICLE_PARAMS).
struct Particle {
  position: vec3f,
  age: f32,
  velocity: vec3f,
  births: u32,
};

struct ParticleParams {
  origin: vec3f,
  lifetime: f32,
  gravity: vec3f,
  speed: f32,
  cos_spread: f32,
  dt: f32,
  count: u32,
  pad: u32,
  color_start: vec4f,
  color_end: vec4f,
  size: vec2f,
  pad2: vec2f,
};
