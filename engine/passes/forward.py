"""Forward pass: draws a DrawList lit and textured, with depth test.

Per-object data lives in one storage buffer written once per frame and indexed by the draw's
first_instance; pipelines, bind groups and buffers are created at load time only.
"""
from __future__ import annotations

import numpy as np
import wgpu

from engine import d3dx
from engine.drawlist import DrawList
from engine.gpu import layouts
from engine.gpu.upload import WHITE, GpuMesh, create_texture

DEPTH_FORMAT = wgpu.TextureFormat.depth24plus_stencil8


def normal_matrices(worlds: np.ndarray) -> np.ndarray:
    """Inverse transpose of each world's 3x3, embedded in 4x4 (vectorised over objects)."""
    n = np.zeros_like(worlds)
    m3 = worlds[:, :3, :3].astype(np.float64)
    n[:, :3, :3] = np.swapaxes(np.linalg.inv(m3), 1, 2)
    n[:, 3, 3] = 1.0
    return n


class ForwardPass:
    def __init__(self, ctx, scene: DrawList, color_format: str, depth_format: str = DEPTH_FORMAT,
                 sample_count: int = 1):
        self.ctx = ctx
        self.scene = scene
        self.color_format = color_format
        self.depth_format = depth_format
        self.sample_count = sample_count
        self._frame = np.zeros((), layouts.FRAME)
        self._objects = np.zeros(max(1, len(scene.instances)), layouts.OBJECT)
        self._build(ctx.device)
        ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx.device)

    # --- load time ------------------------------------------------------------------------------
    def _build(self, device) -> None:
        scene = self.scene
        self.meshes = [GpuMesh(device, m) for m in scene.meshes]
        self.frame_buffer = device.create_buffer(
            label="frame", size=layouts.FRAME.itemsize, usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.object_buffer = device.create_buffer(
            label="objects", size=self._objects.nbytes, usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_DST)
        self.sampler = device.create_sampler(
            label="linear-repeat", address_mode_u="repeat", address_mode_v="repeat",
            mag_filter="linear", min_filter="linear", mipmap_filter="linear", max_anisotropy=1)
        frame_layout = device.create_bind_group_layout(label="frame", entries=[
            {"binding": layouts.BINDING_FRAME, "visibility": wgpu.ShaderStage.VERTEX | wgpu.ShaderStage.FRAGMENT,
             "buffer": {"type": "uniform"}},
            {"binding": layouts.BINDING_OBJECTS, "visibility": wgpu.ShaderStage.VERTEX,
             "buffer": {"type": "read-only-storage"}},
        ])
        material_layout = device.create_bind_group_layout(label="material", entries=[
            {"binding": layouts.BINDING_MATERIAL, "visibility": wgpu.ShaderStage.FRAGMENT,
             "buffer": {"type": "uniform"}},
            {"binding": layouts.BINDING_TEXTURE, "visibility": wgpu.ShaderStage.FRAGMENT, "texture": {}},
            {"binding": layouts.BINDING_SAMPLER, "visibility": wgpu.ShaderStage.FRAGMENT, "sampler": {}},
        ])
        self.frame_group = device.create_bind_group(layout=frame_layout, entries=[
            {"binding": layouts.BINDING_FRAME, "resource": {"buffer": self.frame_buffer}},
            {"binding": layouts.BINDING_OBJECTS, "resource": {"buffer": self.object_buffer}},
        ])
        white = create_texture(device, WHITE)
        textures: dict[int, object] = {}
        self.material_groups = []
        for mat in scene.materials:
            data = np.zeros((), layouts.MATERIAL)
            data["diffuse"] = mat.diffuse
            data["specular"] = (*mat.specular, mat.power)
            data["emissive"] = (*mat.emissive, 1.0 if mat.lit else 0.0)
            buf = device.create_buffer_with_data(label=f"material-{mat.name}", data=data.tobytes(),
                                                 usage=wgpu.BufferUsage.UNIFORM)
            if mat.texture is None:
                view = white.create_view()
            else:
                key = id(mat.texture)
                if key not in textures:
                    textures[key] = create_texture(device, mat.texture)
                view = textures[key].create_view()
            self.material_groups.append(device.create_bind_group(layout=material_layout, entries=[
                {"binding": layouts.BINDING_MATERIAL, "resource": {"buffer": buf}},
                {"binding": layouts.BINDING_TEXTURE, "resource": view},
                {"binding": layouts.BINDING_SAMPLER, "resource": self.sampler},
            ]))
        module = self.ctx.shaders.get("passes/forward.wgsl")
        self.pipeline = device.create_render_pipeline(
            label="forward",
            layout=device.create_pipeline_layout(bind_group_layouts=[frame_layout, material_layout]),
            vertex={"module": module, "entry_point": "vs_main", "buffers": [layouts.VERTEX_LAYOUT]},
            primitive={"topology": "triangle-list", "front_face": "cw", "cull_mode": "back"},
            depth_stencil={"format": self.depth_format, "depth_write_enabled": True, "depth_compare": "less"},
            multisample={"count": self.sample_count},
            fragment={"module": module, "entry_point": "fs_main", "targets": [{"format": self.color_format}]},
        )
        # draws sorted by material then mesh: fewer bind group and buffer switches
        self.order = sorted(range(len(scene.instances)),
                            key=lambda i: (scene.instances[i].material, scene.instances[i].mesh))

    # --- per frame ------------------------------------------------------------------------------
    def update(self, aspect: float) -> None:
        scene, queue = self.scene, self.ctx.queue
        cam = scene.camera
        view = cam.view()
        f = self._frame
        f["view_proj"] = d3dx.multiply(view, cam.projection(aspect))
        f["view"] = view
        f["camera_pos"] = (*cam.eye, 1.0)
        d = np.asarray(scene.light.direction, np.float32)
        f["light_dir"] = (*(d / np.linalg.norm(d)), 0.0)
        f["light_color"] = (*scene.light.color, 1.0)
        f["ambient"] = (*scene.light.ambient, 1.0)
        queue.write_buffer(self.frame_buffer, 0, f.tobytes())
        if scene.instances:
            worlds = scene.worlds()
            self._objects["world"] = worlds
            self._objects["normal_matrix"] = normal_matrices(worlds)
            queue.write_buffer(self.object_buffer, 0, self._objects.tobytes())

    def draw(self, rpass) -> None:
        rpass.set_pipeline(self.pipeline)
        rpass.set_bind_group(0, self.frame_group)
        instances = self.scene.instances
        bound_mat = bound_mesh = None
        for i in self.order:
            inst = instances[i]
            if inst.material != bound_mat:
                rpass.set_bind_group(1, self.material_groups[inst.material])
                bound_mat = inst.material
            mesh = self.meshes[inst.mesh]
            if inst.mesh != bound_mesh:
                rpass.set_vertex_buffer(0, mesh.vertex_buffer)
                rpass.set_index_buffer(mesh.index_buffer, wgpu.IndexFormat.uint32)
                bound_mesh = inst.mesh
            if mesh.index_count:
                rpass.draw_indexed(mesh.index_count, 1, 0, 0, i)
