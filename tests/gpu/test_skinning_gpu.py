"""GPU skinning (vertex shader and compute) read back and checked against the NumPy reference."""
from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
import wgpu
from xframe import d3dx, layouts
from xframe.drawlist import Camera, DrawList, Light, Material, MeshData
from xframe.gpu.scene import DEPTH_FORMAT, SceneGpu, ViewUniforms
from xframe.gpu.skinning import (
    SkinnedCrowdGpu,
    SkinnedMeshGpu,
    read_back_compute,
    read_back_output,
    read_back_vertex_shader,
    skin_compute_pipeline,
)
from xframe.passes.skinning import SkinnedDraw, SkinnedMeshPass
from xframe.renderstate import RenderState, base_state
from xframe.resources import shader_root
from xframe.scenes.primitives import orient_outward
from xframe.skin.methods import SkinMethod
from xframe.skin.software import skin_vertices
from xframe.targets.offscreen import OffscreenTarget

TOL = 1e-4
GPU_METHODS = {"vertex-shader": read_back_vertex_shader, "compute": read_back_compute}


# --- meshes and poses ------------------------------------------------------------------------------
def skinned_tube(rings: int, around: int, bones: int, length: float = 4.0, radius: float = 0.4):
    """A capless tube along +y, D3D winding, its bones a chain of joints up the axis.

    Each vertex takes up to 4 bones with weights falling off with the distance to their joints,
    renormalised: smooth, overlapping influences like a skinned limb. -> (mesh, indices, weights).
    """
    y = np.linspace(0.0, length, rings)
    a = np.linspace(0.0, 2 * np.pi, around, endpoint=False)
    yy, aa = np.meshgrid(y, a, indexing="ij")
    radial = np.stack([np.cos(aa), np.zeros_like(aa), np.sin(aa)], axis=-1).reshape(-1, 3)
    pos = radial * radius + np.stack([np.zeros(yy.size), yy.ravel(), np.zeros(yy.size)], axis=1)
    uv = np.stack([(aa / (2 * np.pi)).ravel(), (yy / length).ravel()], axis=1)
    r, k = np.meshgrid(np.arange(rings - 1), np.arange(around), indexing="ij")
    v00, v01 = r * around + k, r * around + (k + 1) % around
    v10, v11 = v00 + around, v01 + around
    tri = np.stack([v00, v10, v11, v00, v11, v01], axis=-1).reshape(-1)
    centre = pos[tri.reshape(-1, 3)].mean(axis=1)
    outward = centre * np.array([1.0, 0.0, 1.0])
    idx = orient_outward(pos, tri.astype(np.uint32), outward)
    mesh = MeshData(f"tube-{rings}x{around}", pos, radial, uv, idx)
    joints = joint_heights(bones, length)
    d = np.abs(pos[:, 1:2] - joints[None, :])
    near = np.argsort(d, axis=1, kind="stable")[:, :4]
    w = np.exp(-((np.take_along_axis(d, near, axis=1) / (length / bones)) ** 2))
    w /= w.sum(axis=1, keepdims=True)
    return mesh, near.astype(np.uint32), w.astype(np.float32)


def joint_heights(bones: int, length: float) -> np.ndarray:
    return np.linspace(0.0, length, bones, endpoint=False)


def bend(bones: int, length: float, angle: float) -> np.ndarray:
    """Palette of a chain bent by `angle` radians about z at every joint (combined = local x parent)."""
    pal = np.empty((bones, 4, 4), np.float32)
    parent = d3dx.identity()
    for b, j in enumerate(joint_heights(bones, length)):
        # bind pose to posed space: about the joint, then everything the parent did
        local = d3dx.multiply(d3dx.multiply(d3dx.translation(0, -j, 0), d3dx.rotation_z(angle)),
                              d3dx.translation(0, j, 0))
        parent = d3dx.multiply(local, parent)
        pal[b] = parent
    return pal


def random_palette(rng: np.random.Generator, bones: int) -> np.ndarray:
    """Rigid-ish bones: a random rotation, a scale near 1 and a translation each."""
    pal = np.empty((bones, 4, 4), np.float32)
    for b in range(bones):
        m = d3dx.rotation_axis(rng.normal(size=3), rng.uniform(-np.pi, np.pi))
        m = d3dx.multiply(d3dx.scaling(*([rng.uniform(0.8, 1.25)] * 3)), m)
        m[3, :3] = rng.uniform(-2.0, 2.0, size=3)
        pal[b] = m
    return pal


def random_mesh(rng: np.random.Generator, vertices: int, bones: int):
    pos = rng.uniform(-3.0, 3.0, size=(vertices, 3))
    nrm = rng.normal(size=(vertices, 3))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    tri = rng.integers(0, vertices, size=(vertices // 3) * 3)
    mesh = MeshData("random", pos, nrm, rng.random((vertices, 2)), tri)
    idx = rng.integers(0, bones, size=(vertices, 4)).astype(np.uint32)
    w = rng.random((vertices, 4)) * (rng.random((vertices, 4)) < 0.7)  # some unused slots
    w[:, 0] += 0.05
    w = (w / w.sum(axis=1, keepdims=True)).astype(np.float32)
    return mesh, idx, w


def two_bone_arm():
    """Hand-built: three square rings at y = 0, 1, 2; the middle ring half on each bone."""
    ring = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
    pos = [(x, y, z) for y in (0.0, 1.0, 2.0) for x, z in ring]
    nrm = [(x * 2 ** 0.5, 0.0, z * 2 ** 0.5) for _ in range(3) for x, z in ring]
    uv = [(k / 4, y / 2) for y in (0.0, 1.0, 2.0) for k in range(4)]
    tri = []
    for r in range(2):
        for k in range(4):
            a, b = 4 * r + k, 4 * r + (k + 1) % 4
            tri += [a, a + 4, b + 4, a, b + 4, b]
    pos_a = np.array(pos, np.float32)
    tri = orient_outward(pos_a, np.array(tri, np.uint32), pos_a[np.array(tri).reshape(-1, 3)].mean(1) * (1, 0, 1))
    mesh = MeshData("arm", pos, nrm, uv, tri)
    idx = np.array([[0, 0, 0, 0]] * 4 + [[0, 1, 0, 0]] * 4 + [[1, 0, 0, 0]] * 4, np.uint32)
    w = np.array([[1, 0, 0, 0]] * 4 + [[0.5, 0.5, 0, 0]] * 4 + [[1, 0, 0, 0]] * 4, np.float32)
    return mesh, idx, w


def assert_matches_reference(got, mesh, idx, w, pal, tol=TOL):
    ref_p, ref_n = skin_vertices(mesh.positions, mesh.normals, idx, w, pal)
    pos, nrm = got
    np.testing.assert_allclose(pos, ref_p, atol=tol, rtol=0)
    length = np.linalg.norm(nrm, axis=1, keepdims=True)
    unit = np.divide(nrm, length, out=np.zeros_like(nrm), where=length > 0)
    np.testing.assert_allclose(unit, ref_n, atol=tol, rtol=0)


# --- read back: each GPU method against the NumPy reference ----------------------------------------
@pytest.mark.parametrize("method", GPU_METHODS)
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_palettes_match_software(gpu, method, seed):
    rng = np.random.default_rng(seed)
    bones = 36
    mesh, idx, w = random_mesh(rng, 300, bones)
    pal = random_palette(rng, bones)
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, bones)
    skinned.upload_palette(pal)
    assert_matches_reference(GPU_METHODS[method](skinned), mesh, idx, w, pal)


@pytest.mark.parametrize("method", GPU_METHODS)
def test_hand_built_arm_bent_90_degrees(gpu, method):
    mesh, idx, w = two_bone_arm()
    # bone 1 turns the upper half 90 degrees about z around the elbow at y = 1; bone 0 stays
    pal = np.stack([d3dx.identity(),
                    d3dx.multiply(d3dx.multiply(d3dx.translation(0, -1, 0), d3dx.rotation_z(np.pi / 2)),
                                  d3dx.translation(0, 1, 0))])
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, 2)
    skinned.upload_palette(pal)
    pos, nrm = GPU_METHODS[method](skinned)
    assert_matches_reference((pos, nrm), mesh, idx, w, pal)
    # by hand, row vectors: rotation_z(90) maps (x, y) to (-y, x); the wrist ring (y = 2) lands
    # at x = -1 around the elbow, e.g. (-0.5, 2, -0.5) -> (-1, 0.5, -0.5)
    np.testing.assert_allclose(pos[8], (-1.0, 0.5, -0.5), atol=1e-6)
    np.testing.assert_allclose(pos[:4], mesh.positions[:4], atol=1e-6)
    # the elbow ring is the average of both bones: (-0.5, 1, -0.5) -> ((-0.5 + 0) / 2, (1 + 0.5) / 2)
    np.testing.assert_allclose(pos[4], (-0.25, 0.75, -0.5), atol=1e-6)
    np.testing.assert_allclose(nrm[8], (0.0, -(0.5 ** 0.5), -(0.5 ** 0.5)), atol=1e-6)


@pytest.mark.parametrize("method", GPU_METHODS)
def test_bend_poses_of_a_tube_match_software(gpu, method):
    bones = 35
    mesh, idx, w = skinned_tube(40, 24, bones)
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, bones)
    for angle in (0.05, -0.2, 0.4):
        pal = bend(bones, 4.0, angle)
        skinned.upload_palette(pal)
        assert_matches_reference(GPU_METHODS[method](skinned), mesh, idx, w, pal)


@pytest.mark.parametrize("method", GPU_METHODS)
def test_bind_pose_gives_the_mesh(gpu, method):
    mesh, idx, w = skinned_tube(20, 16, 35)
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, 35)  # a new mesh starts in bind pose
    pos, nrm = GPU_METHODS[method](skinned)
    np.testing.assert_allclose(pos, mesh.positions, atol=1e-6, rtol=0)
    np.testing.assert_allclose(nrm, mesh.normals, atol=1e-6, rtol=0)
    skinned.upload_palette(np.tile(np.eye(4, dtype=np.float32), (35, 1, 1)))
    np.testing.assert_allclose(GPU_METHODS[method](skinned)[0], mesh.positions, atol=1e-6, rtol=0)


@pytest.mark.parametrize("method", GPU_METHODS)
def test_300_bones(gpu, method):
    # far past D3D9's 26 palette matrices: every bone is used and moves its vertices differently
    rng = np.random.default_rng(300)
    bones = 300
    mesh, idx, w = random_mesh(rng, 1200, bones)
    idx[:bones, 0] = np.arange(bones)
    pal = random_palette(rng, bones)
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, bones)
    skinned.upload_palette(pal)
    assert_matches_reference(GPU_METHODS[method](skinned), mesh, idx, w, pal)


def test_both_methods_agree(gpu):
    rng = np.random.default_rng(7)
    mesh, idx, w = random_mesh(rng, 500, 40)
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, 40)
    skinned.upload_palette(random_palette(rng, 40))
    vs, cs = read_back_vertex_shader(skinned), read_back_compute(skinned)
    # one WGSL function (skin_vertex) in both: equal up to the compilers' instruction choice
    np.testing.assert_allclose(vs[0], cs[0], atol=1e-6, rtol=0)
    np.testing.assert_allclose(vs[1], cs[1], atol=1e-6, rtol=0)


def test_compute_output_keeps_the_vertex_layout(gpu):
    mesh, idx, w = skinned_tube(10, 8, 5)
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, 5)
    skinned.upload_palette(bend(5, 4.0, 0.3))
    read_back_compute(skinned)
    out = read_back_output(skinned)
    assert out.shape == (mesh.positions.shape[0], layouts.VERTEX_STRIDE // 4)
    np.testing.assert_array_equal(out[:, 6:8], mesh.uvs)  # uvs copied through untouched


def test_unweighted_vertex_goes_to_the_origin_like_the_reference(gpu):
    mesh, idx, w = two_bone_arm()
    w[0] = 0.0
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, 2)
    skinned.upload_palette(np.stack([d3dx.translation(1, 2, 3)] * 2))
    for read in GPU_METHODS.values():
        pos, nrm = read(skinned)
        assert np.array_equal(pos[0], [0, 0, 0]) and np.array_equal(nrm[0], [0, 0, 0])  # no NaN
        np.testing.assert_allclose(pos[1], mesh.positions[1] + (1, 2, 3), atol=1e-6)


def test_instances_share_vertex_data_but_not_the_pose(gpu):
    mesh, idx, w = skinned_tube(10, 8, 6)
    a = SkinnedMeshGpu(gpu, mesh, idx, w, 6)
    b = a.instance()
    assert b.geometry is a.geometry and b.palette_buffer is not a.palette_buffer
    a.upload_palette(bend(6, 4.0, 0.3))
    b.upload_palette(bend(6, 4.0, -0.3))
    assert_matches_reference(read_back_compute(a), mesh, idx, w, bend(6, 4.0, 0.3))
    assert_matches_reference(read_back_vertex_shader(b), mesh, idx, w, bend(6, 4.0, -0.3))


def test_crowd_past_one_palette_binding_dispatches_per_run(gpu):
    """A 64 KiB palette binding holds per_binding characters; a bigger crowd dispatches a run
    each, every character still skinned by its own palette, for both GPU methods."""
    rng = np.random.default_rng(11)
    mesh, idx, w = random_mesh(rng, 150, 40)
    probe = SkinnedCrowdGpu(gpu, mesh, idx, w, 40, count=1)
    n = probe.per_binding + 2
    crowd = SkinnedCrowdGpu(gpu, mesh, idx, w, 40, count=n)
    assert crowd.palette_stride * crowd.per_binding <= layouts.PALETTE_BINDING_ROWS
    pals = [random_palette(rng, 40) for _ in range(n)]
    crowd.upload_palettes(pals)
    rec = _RecordingPass()
    crowd.dispatch_bound(rec)
    assert [c for c in rec.calls if c[0] == "dispatch_workgroups"] == [
        ("dispatch_workgroups", (crowd.workgroups, crowd.per_binding)), ("dispatch_workgroups", (crowd.workgroups, 2))]
    for k in (0, crowd.per_binding - 1, crowd.per_binding, n - 1):
        for read in GPU_METHODS.values():
            assert_matches_reference(read(crowd.characters[k]), mesh, idx, w, pals[k])


def test_more_bones_than_a_palette_binding_holds_skins_in_software_only(gpu):
    from xframe.errors import InputError

    rng = np.random.default_rng(2)
    mesh, idx, w = random_mesh(rng, 20, 3)
    SkinnedMeshGpu(gpu, mesh, idx, w, layouts.MAX_BONES).upload_palette(random_palette(rng, layouts.MAX_BONES))
    big = SkinnedMeshGpu(gpu, mesh, idx, w, layouts.MAX_BONES + 1)
    msg = f"{layouts.MAX_BONES + 1} bones, more than the {layouts.MAX_BONES} a GPU palette holds"
    with pytest.raises(InputError, match=msg):
        big.upload_palette(random_palette(rng, layouts.MAX_BONES + 1))
    with pytest.raises(InputError, match=msg):
        _ = big.palette_group
    with pytest.raises(InputError, match=msg):
        big.crowd.dispatch_bound(_RecordingPass())
    big.upload_software(mesh.positions, mesh.normals)  # SOFTWARE skins any number of bones
    np.testing.assert_array_equal(read_back_output(big)[:, :3], mesh.positions)


def test_a_skeleton_too_big_for_the_gpu_is_skinned_in_software_or_refused_when_asked_for(gpu, tmp_path, capsys):
    """The default falls back to software with a warning (the SDK sample's software vertex
    processing past the hardware palette); a GPU method asked for is refused, naming the place."""
    from many_bones import many_bones_x
    from xframe.apps.cli import main

    x, out = tmp_path / "bones.x", tmp_path / "bones.png"
    many_bones_x(x, layouts.MAX_BONES + 1)
    too_many = f"{layouts.MAX_BONES + 1} bones, more than the {layouts.MAX_BONES} a GPU palette holds"
    for method in ("vertex-shader", "compute"):
        assert main(["capture", str(x), "--out", str(out), "--size", "64x48", "--skinning", method]) == 2
        err = capsys.readouterr().err
        assert f"{x}:{layouts.MAX_BONES + 4}:3: skinned mesh 'Strip': {too_many}" in err, err
        assert "--skinning software" in err and "Traceback" not in err
        assert not out.exists()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert main(["capture", str(x), "--out", str(out), "--size", "64x48"]) == 0
    # the CLI prints warnings as "warning: ..." lines where it handles them itself
    said = capsys.readouterr().err + "".join(str(w.message) for w in caught)
    assert f"{x}:{layouts.MAX_BONES + 4}:3: skinned mesh 'Strip': {too_many}: skinned in software" in said
    assert out.is_file()
    out.unlink()
    assert main(["capture", str(x), "--out", str(out), "--size", "64x48", "--skinning", "software"]) == 0
    assert out.is_file()


class _RecordingPass:
    """Stands in for a GPUComputePassEncoder: records what a crowd encodes."""

    def __init__(self):
        self.calls = []

    def __getattr__(self, name):
        return lambda *args: self.calls.append((name, args))


def test_crowd_skins_every_character_in_one_dispatch(gpu):
    rng = np.random.default_rng(5)
    mesh, idx, w = random_mesh(rng, 200, 40)  # 40 bones: the palette stride is not a power of two
    crowd = SkinnedCrowdGpu(gpu, mesh, idx, w, 40, count=3)
    pals = [random_palette(rng, 40) for _ in range(3)]
    crowd.upload_palettes(pals)
    rec = _RecordingPass()
    crowd.dispatch_bound(rec)
    assert [c for c in rec.calls if c[0] == "dispatch_workgroups"] == [("dispatch_workgroups", (crowd.workgroups, 3))]
    # every slot holds its own character's pose, for both GPU methods
    for ch, pal in zip(crowd.characters, pals):
        for read in GPU_METHODS.values():
            assert_matches_reference(read(ch), mesh, idx, w, pal)
    assert crowd.characters[1].output_offset == crowd.slot_bytes
    assert crowd.palette_stride * 16 % gpu.device.limits["min-uniform-buffer-offset-alignment"] == 0
    # one character's write leaves the others' rows alone
    crowd.characters[2].upload_palette(pals[0])
    assert_matches_reference(read_back_compute(crowd.characters[1]), mesh, idx, w, pals[1])
    assert_matches_reference(read_back_vertex_shader(crowd.characters[2]), mesh, idx, w, pals[0])
    with pytest.raises(ValueError, match="2 palettes for a crowd of 3"):
        crowd.upload_palettes(pals[:2])
    with pytest.raises(ValueError, match="at least 1 character"):
        SkinnedCrowdGpu(gpu, mesh, idx, w, 40, count=0)


def test_copy_only_variant_copies_the_bind_pose(gpu):
    # the benchmark's floor must be the same dispatch doing no skinning, not something cheaper
    mesh, idx, w = skinned_tube(10, 8, 6)
    crowd = SkinnedCrowdGpu(gpu, mesh, idx, w, 6, count=2)
    crowd.upload_palettes([bend(6, 4.0, 0.3)] * 2)
    enc = gpu.device.create_command_encoder()
    cpass = enc.begin_compute_pass()
    cpass.set_pipeline(skin_compute_pipeline(gpu, copy_only=True))
    crowd.dispatch_bound(cpass)
    cpass.end()
    gpu.queue.submit([enc.finish()])
    for ch in crowd.characters:
        np.testing.assert_array_equal(read_back_output(ch), mesh.interleaved())


def test_renderer_makes_one_crowd_per_skinned_mesh(gpu):
    from xframe.bench import crowd_scene
    from xframe.render import SceneRenderer

    _, scene = crowd_scene(5, "compute")
    renderer = SceneRenderer(gpu, scene, "rgba8unorm-srgb")
    skinning = renderer.technique("skinning")
    assert [(c.count, m) for c, m in skinning.crowds] == [(5, [0, 1, 2, 3, 4])]
    assert [m.slot for m in skinning.meshes] == [0, 1, 2, 3, 4]


def test_software_method_fills_the_same_output_buffer(gpu):
    mesh, idx, w = skinned_tube(10, 8, 6)
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, 6)
    ref_p, ref_n = skin_vertices(mesh.positions, mesh.normals, idx, w, bend(6, 4.0, 0.2))
    skinned.upload_software(ref_p, ref_n)
    out = read_back_output(skinned)
    np.testing.assert_array_equal(out[:, :3], ref_p)
    np.testing.assert_array_equal(out[:, 3:6], ref_n)
    np.testing.assert_array_equal(out[:, 6:], mesh.uvs)


def test_from_skin_takes_engine_skin_fields(gpu):
    from types import SimpleNamespace

    mesh, idx, w = two_bone_arm()
    skin = SimpleNamespace(bone_names=("upper", "lower"), indices=idx, weights=w)  # xframe.skin.Skin's
    skinned = SkinnedMeshGpu.from_skin(gpu, mesh, skin)
    assert skinned.bone_count == 2 and skinned.vertex_count == 12
    np.testing.assert_array_equal(skinned.geometry.influences["bones"], idx)


def test_bad_skin_data_is_refused(gpu):
    mesh, idx, w = two_bone_arm()
    with pytest.raises(ValueError, match="bone index 1 out of range for 1 bones"):
        SkinnedMeshGpu(gpu, mesh, idx, w, 1)
    with pytest.raises(ValueError, match=r"must both be \(12, 4\)"):
        SkinnedMeshGpu(gpu, mesh, idx[:5], w, 2)
    skinned = SkinnedMeshGpu(gpu, mesh, idx, w, 2)
    with pytest.raises(ValueError, match=r"palette shape \(3, 4, 4\), expected \(2, 4, 4\)"):
        skinned.upload_palette(np.zeros((3, 4, 4), np.float32))


def test_wgsl_bindings_match_layouts():
    text = (shader_root() / "common" / "skinning.wgsl").read_text()
    m = re.search(r"@group\((\d+)\)\s*@binding\((\d+)\)\s*var<uniform> palette: array<vec4f, (\d+)>", text)
    assert m and (int(m.group(1)), int(m.group(2))) == (layouts.GROUP_SKIN, layouts.BINDING_PALETTE)
    assert int(m.group(3)) == layouts.PALETTE_BINDING_ROWS
    compute = (shader_root() / "passes" / "skin_compute.wgsl").read_text()
    found = {name: (int(g), int(b)) for g, b, name in
             re.findall(r"@group\((\d+)\)\s*@binding\((\d+)\)\s*var<[^>]*>\s*(\w+)", compute)}
    assert found == {"src": (layouts.GROUP_SKIN, layouts.BINDING_SKIN_SOURCE),
                     "influences": (layouts.GROUP_SKIN, layouts.BINDING_SKIN_INFLUENCES),
                     "dst": (layouts.GROUP_SKIN, layouts.BINDING_SKIN_OUTPUT),
                     "params": (layouts.GROUP_SKIN, layouts.BINDING_SKIN_PARAMS)}
    # the size is one constant, within WebGPU's default limits every adapter meets
    assert "@workgroup_size({{WORKGROUP_SIZE}})" in compute
    assert 1 <= layouts.SKIN_WORKGROUP_SIZE <= 256


def test_non_skinned_forward_shader_is_unchanged_by_the_variant():
    from xframe.gpu.shaders import preprocess

    plain, skinned = preprocess("passes/forward.wgsl").code, preprocess("passes/forward.wgsl", {"SKINNED": 1}).code
    vs_inputs = plain[plain.index("fn vs_main"):plain.index("-> VsOut")]
    assert "palette" not in plain and "@location(3)" not in vs_inputs
    assert "skin_vertex(" in skinned and skinned.count("fn vs_main") == 1


# --- drawing: both methods through the forward pass ------------------------------------------------
class Stage:
    """One lit tube character in a SceneGpu, drawn by SkinnedMeshPass into a small target."""

    W, H = 96, 96
    BONES = 12

    def __init__(self, ctx, state: RenderState | None = None):
        self.ctx = ctx
        mesh, idx, w = skinned_tube(30, 20, self.BONES, length=4.0, radius=0.5)
        cam = Camera(eye=(0.0, 2.0, -7.0), at=(0.0, 2.0, 0.0))
        scene = DrawList.place([mesh], [Material("skin", diffuse=(0.8, 0.5, 0.3, 1.0), specular=(0.4,) * 3,
                                                 power=16.0)], [(0, 0, d3dx.rotation_y(0.3))], cam, light=Light())
        self.scene_gpu = SceneGpu(ctx, scene)
        self.scene_gpu.upload_objects()
        self.view = ViewUniforms(self.scene_gpu)
        self.view.update(cam, self.W / self.H)
        self.skinned = SkinnedMeshGpu(ctx, mesh, idx, w, self.BONES)
        self.target = OffscreenTarget(ctx, self.W, self.H)
        self.depth = ctx.device.create_texture(size=(self.W, self.H, 1), format=DEPTH_FORMAT,
                                               usage=wgpu.TextureUsage.RENDER_ATTACHMENT).create_view()
        draws = [SkinnedDraw(self.skinned, material=0, object=0)]
        self.passes = {m: SkinnedMeshPass(self.scene_gpu, draws, self.target.format, state=state, method=m)
                       for m in (SkinMethod.VERTEX_SHADER, SkinMethod.COMPUTE)}

    def frame(self, method: SkinMethod, palette: np.ndarray) -> None:
        """What a renderer does per frame: palette write, compute pass, render pass, submit."""
        fpass = self.passes[method]
        self.skinned.upload_palette(palette)
        enc = self.ctx.device.create_command_encoder()
        cpass = enc.begin_compute_pass()
        fpass.dispatch(cpass)
        cpass.end()
        rpass = enc.begin_render_pass(
            color_attachments=[{"view": self.target.color_view, "load_op": "clear", "store_op": "store",
                                "clear_value": (0.0, 0.0, 0.0, 1.0)}],
            depth_stencil_attachment={"view": self.depth, "depth_clear_value": 1.0, "depth_load_op": "clear",
                                      "depth_store_op": "store", "stencil_load_op": "clear",
                                      "stencil_store_op": "store"})
        fpass.draw(rpass, self.view)
        rpass.end()
        self.ctx.queue.submit([enc.finish()])

    def render(self, method: SkinMethod, palette: np.ndarray) -> np.ndarray:
        self.frame(method, palette)
        return self.target.read()


@pytest.fixture(scope="module")
def stage(gpu):
    return Stage(gpu)


def test_vertex_shader_and_compute_images_are_identical(stage):
    bent = bend(stage.BONES, 4.0, 0.12)
    vs = stage.render(SkinMethod.VERTEX_SHADER, bent)
    cs = stage.render(SkinMethod.COMPUTE, bent)
    assert (vs[..., :3].max(axis=2) > 20).mean() > 0.1  # the character covers part of the image
    assert np.array_equal(vs, cs)


def test_both_methods_take_the_render_states(gpu, stage):
    # linear table fog (group 2 uniforms, FOG variant) reaches the skinned variant as well
    fog = base_state(stage.target.format).set(FOGENABLE=True, FOGTABLEMODE="LINEAR", FOGSTART=6.0, FOGEND=8.0,
                                             FOGCOLOR=0xFF3060FF)
    foggy = Stage(gpu, fog)
    bent = bend(stage.BONES, 4.0, 0.12)
    vs = foggy.render(SkinMethod.VERTEX_SHADER, bent)
    assert np.array_equal(vs, foggy.render(SkinMethod.COMPUTE, bent))
    clear = stage.render(SkinMethod.VERTEX_SHADER, bent)
    covered = clear[..., :3].max(axis=2) > 20
    assert (np.abs(vs.astype(int) - clear)[covered].max(axis=1) > 10).mean() > 0.5  # fogged


@pytest.mark.parametrize("method", [SkinMethod.VERTEX_SHADER, SkinMethod.COMPUTE])
def test_bent_pose_differs_from_bind_pose(stage, method):
    bind = stage.render(method, bend(stage.BONES, 4.0, 0.0))
    bent = stage.render(method, bend(stage.BONES, 4.0, 0.12))

    def lit(img):
        return img[..., :3].max(axis=2) > 20

    # the tip swings sideways: a good share of the silhouette moves
    changed = (lit(bind) != lit(bent)).mean()
    assert changed > 0.05, changed
    # bent about +z the tube curls towards -x, which is left in this view: its pixels move left
    assert np.nonzero(lit(bent))[1].mean() < np.nonzero(lit(bind))[1].mean() - 5


@pytest.mark.parametrize("method", [SkinMethod.VERTEX_SHADER, SkinMethod.COMPUTE])
def test_frames_create_no_gpu_object(stage, gpu_creations, method):
    seen = gpu_creations
    stage.frame(method, bend(stage.BONES, 4.0, 0.0))  # warm-up: pipelines and bundles
    before = dict(seen)
    for i in range(10):
        stage.frame(method, bend(stage.BONES, 4.0, 0.02 * i))
    assert {k: seen[k] - before[k] for k in seen if seen[k] != before[k]} == {}
    stage.target.sync()


def test_device_loss_rebuilds_buffers_and_keeps_the_pose(gpu):
    from xframe.gpu.context import GPUContext

    ctx = GPUContext(gpu.adapter)  # own context: the shared one stays healthy for other tests
    mesh, idx, w = skinned_tube(12, 8, 6)
    skinned = SkinnedMeshGpu(ctx, mesh, idx, w, 6)
    other = skinned.instance()
    pal = bend(6, 4.0, 0.25)
    skinned.upload_palette(pal)
    for read in GPU_METHODS.values():
        read(skinned)  # pipelines exist before the loss, as in a running frame loop
    old = skinned.palette_buffer
    ctx.lose_device()
    with pytest.raises(wgpu.GPUError):
        read_back_compute(skinned)
    ctx.recreate()
    assert skinned.palette_buffer is not old
    for read in GPU_METHODS.values():
        assert_matches_reference(read(skinned), mesh, idx, w, pal)
        np.testing.assert_allclose(read(other)[0], mesh.positions, atol=1e-6)  # still in bind pose
