"""GPU data layouts and bind slots, declared once as NumPy dtypes; the WGSL structs under
shaders/ mirror them (tests/test_layouts.py checks every offset). NumPy only: the CPU layers
(render states, particles) use them without a GPU.
"""
from __future__ import annotations

import numpy as np

f4 = np.float32

# group 0: per frame (uniform); per object slot (storage, indexed by instance_index): the world
# and the material index; the material table (storage, indexed by that index)
FRAME = np.dtype([
    ("view_proj", f4, (4, 4)),  # D3D row-vector matrices, uploaded unchanged (see DESIGN)
    ("view", f4, (4, 4)),
    ("camera_pos", f4, 4),
    ("light_dir", f4, 4),  # xyz: direction the light travels
    ("light_color", f4, 4),
    ("ambient", f4, 4),
    ("sky_ray", f4, (4, 4)),  # clip (x, y, 1, 1) -> world direction: inverse of view rotation x proj
    ("depth_range", f4, 4),  # zn, zf, 1 / (zf - zn), 0: what a W buffer's depth is made of
])

OBJECT = np.dtype([
    ("world", f4, (4, 4)),  # the normal matrix is derived in the shader (frame.wgsl)
])

# one row of the material table (storage: engine/gpu/scene.py says why not a uniform)
MATERIAL = np.dtype([
    ("diffuse", f4, 4),
    ("specular", f4, 4),  # rgb + power
    ("emissive", f4, 4),  # rgb + lit flag (1 lit, 0 unlit)
    # stage 0's coordinates (xframe.texgen): D3DTS_TEXTURE0, 4 x 4 for row vectors, and how it
    # applies: source (D3DTSS_TCI_*), count (0 DISABLE), projected, flags (1 world space, 2 cube)
    ("tex_matrix", f4, (4, 4)),
    ("tex_gen", f4, 4),
    ("flipbook", f4, 4),  # frames (rows of the texture), current frame, 0, 0
])

GROUP_FRAME, GROUP_TEXTURE = 0, 1
BINDING_FRAME, BINDING_OBJECTS, BINDING_OBJECT_MATERIALS, BINDING_MATERIALS = 0, 1, 2, 3
# group 1: a texture and its sampler, shared by every material that uses the texture
BINDING_TEXTURE, BINDING_SAMPLER, BINDING_CUBE = 0, 1, 2  # the cube: Material.cube, or a blank one
GROUP_OWN = 1  # a procedural pass's own resources in the same slot (the sky's cube, particles)

VERTEX_STRIDE = 32
VERTEX_ATTRIBUTES = [
    {"shader_location": 0, "offset": 0, "format": "float32x3"},  # position
    {"shader_location": 1, "offset": 12, "format": "float32x3"},  # normal
    {"shader_location": 2, "offset": 24, "format": "float32x2"},  # uv
]
VERTEX_LAYOUT = {"array_stride": VERTEX_STRIDE, "step_mode": "vertex", "attributes": VERTEX_ATTRIBUTES}

# WGSL struct name -> dtype, for the layout test
WGSL_STRUCTS = {"Frame": FRAME, "Object": OBJECT, "Material": MATERIAL}

# group 2: render-state uniforms (xframe.renderstate.uniform_values); mirrored by
# shaders/common/renderparams.wgsl, whose @group/@binding tests/renderstate checks against these
RENDER_PARAMS = np.dtype([
    ("fog_color", f4, 4),  # linear rgba, decoded from D3DRS_FOGCOLOR
    ("fog_start", f4),
    ("fog_end", f4),
    ("fog_density", f4),
    ("alpha_ref", f4),  # D3DRS_ALPHAREF / 255
    *[(f"clip{i}", f4, 4) for i in range(6)],  # enabled user clip planes, packed in bit order
])
GROUP_RENDER, BINDING_RENDER_PARAMS = 2, 0
WGSL_STRUCTS["RenderParams"] = RENDER_PARAMS

# GPU skinning (xframe.gpu.skinning; shaders/common/skinning.wgsl mirrors these). Group 3, not 2:
# group 2 is the render-state uniforms, which a skinned forward variant may need as well.
GROUP_SKIN = 3
BINDING_PALETTE = 0  # uniform array<vec4f, PALETTE_BINDING_ROWS>: PALETTE_ROWS rows a bone
PALETTE_ROWS = 3  # the D3DX bone matrix's first three columns, each a vec4 (its 4x3 affine part)
# a palette binding is 64 KiB, the uniform binding size every WebGPU adapter allows: one
# character's bones (at most MAX_BONES), or a run of a crowd's characters one after another
PALETTE_BINDING_ROWS = 4096
MAX_BONES = PALETTE_BINDING_ROWS // PALETTE_ROWS  # 1365: D3D9's indexed vertex blending had 256
# compute pre-skinning only (same group): source vertices, influences, skinned output, parameters
BINDING_SKIN_SOURCE, BINDING_SKIN_INFLUENCES, BINDING_SKIN_OUTPUT, BINDING_SKIN_PARAMS = 1, 2, 3, 4
# 256: 3.5 % faster than 64 on lavapipe (tests/bench/bench_skinning_gpu.py's crowd, 400 interleaved
# dispatches each); a GPU runs either well
SKIN_WORKGROUP_SIZE = 256
SKIN_PARAMS = np.dtype([
    ("vertex_count", np.uint32),
    ("palette_stride", np.uint32),  # vec4 rows from one character's palette to the next
    ("first_character", np.uint32),  # the dispatch's first character (its palette binding's)
    ("pad1", np.uint32),
])
WGSL_STRUCTS["SkinParams"] = SKIN_PARAMS

# the second vertex buffer of a skinned mesh: 4 bone indices and 4 weights per vertex
SKIN_INFLUENCE = np.dtype([
    ("bones", np.uint32, 4),
    ("weights", f4, 4),
])
SKIN_VERTEX_ATTRIBUTES = [
    {"shader_location": 3, "offset": 0, "format": "uint32x4"},  # bone indices
    {"shader_location": 4, "offset": 16, "format": "float32x4"},  # weights
]
SKIN_VERTEX_LAYOUT = {"array_stride": SKIN_INFLUENCE.itemsize, "step_mode": "vertex",
                      "attributes": SKIN_VERTEX_ATTRIBUTES}
WGSL_STRUCTS["SkinInfluence"] = SKIN_INFLUENCE

# GPU particles (xframe.particles; shaders/common/particles.wgsl mirrors these)
PARTICLE = np.dtype([
    ("position", np.float32, 3),
    ("age", np.float32),  # seconds since birth; negative: not born yet
    ("velocity", np.float32, 3),
    ("births", np.uint32),  # how many times this particle was born (feeds the hash)
])
# the update's parameters (a uniform)
PARTICLE_PARAMS = np.dtype([
    ("origin", np.float32, 3),
    ("lifetime", np.float32),
    ("gravity", np.float32, 3),
    ("speed", np.float32),
    ("cos_spread", np.float32),
    ("dt", np.float32),
    ("count", np.uint32),
    ("pad", np.uint32),
    ("color_start", np.float32, 4),  # linear rgb, alpha (the additive weight)
    ("color_end", np.float32, 4),
    ("size", np.float32, 2),  # width at birth, at death
    ("pad2", np.float32, 2),
])
WGSL_STRUCTS["Particle"] = PARTICLE
WGSL_STRUCTS["ParticleParams"] = PARTICLE_PARAMS
