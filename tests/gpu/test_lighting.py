"""Fixed-function lighting as Direct3D 9 computes it, per vertex, checked on pixels against the
formula:
    diffuse  = saturate(emissive + Cd * (ambient + light * N.L))      (material ambient = Cd)
    colour   = diffuse * texture + specular                           (COLOROP MODULATE, then
                                                                       the specular add)
A flat quad facing the camera, lit from a known direction, drawn into a linear target so the
stored bytes are the shader's values; each case is one material on the same quad."""
from __future__ import annotations

import numpy as np
import pytest
from xframe.drawlist import Camera, DrawList, Light, Material, MeshData, Texture
from xframe.render import SceneRenderer
from xframe.targets.offscreen import OffscreenTarget
from xframe.texels import srgb_to_linear

W = H = 16
# light travelling into the screen and down at 60 degrees from the normal: N.L = 0.5
LIGHT_DIR = (0.0, -np.sin(np.pi / 3), np.cos(np.pi / 3))
NDL = 0.5


def quad_scene(material: Material, light: Light) -> DrawList:
    # a quad in z = 0 facing -z (towards the eye), clockwise as the eye sees it
    quad = MeshData("quad", [(-1, -1, 0), (-1, 1, 0), (1, 1, 0), (1, -1, 0)], [(0, 0, -1)] * 4,
                    [(0, 1), (0, 0), (1, 0), (1, 1)], [0, 1, 2, 0, 2, 3])
    cam = Camera(eye=(0, 0, -2), at=(0, 0, 0), fovy=np.pi / 2, znear=0.1, zfar=10)
    return DrawList.place([quad], [material], [(0, 0, None)], cam, light=light, clear_color=(0, 0, 0, 1))


def render_centre(gpu, material: Material, light: Light) -> np.ndarray:
    tgt = OffscreenTarget(gpu, W, H, color_space="linear")
    SceneRenderer(gpu, quad_scene(material, light), tgt.format).render(tgt.output, W, H)
    return tgt.read()[H // 2, W // 2, :3].astype(int)


def expected(diffuse, emissive, ambient, light, tex=(1.0, 1.0, 1.0), specular=(0.0, 0.0, 0.0)):
    lit = np.clip(np.add(emissive, np.multiply(diffuse, np.add(ambient, np.multiply(light, NDL)))), 0, 1)
    return np.round(np.clip(lit * np.asarray(tex) + specular, 0, 1) * 255).astype(int)


LIGHT = Light(direction=LIGHT_DIR, color=(0.8, 0.6, 0.4), ambient=(0.1, 0.2, 0.3))


@pytest.mark.parametrize("diffuse, emissive", [
    ((0.5, 0.5, 0.5), (0.0, 0.0, 0.0)),
    ((0.4, 0.6, 0.8), (0.25, 0.0, 0.1)),   # emissive inside the clamp, before the texture
    ((1.0, 1.0, 1.0), (0.6, 0.6, 0.6)),    # saturates: 0.6 + (0.5, 0.5, 0.5) clamps to 1
])
def test_lit_colour_is_the_d3d9_equation(gpu, diffuse, emissive):
    got = render_centre(gpu, Material("m", diffuse=(*diffuse, 1.0), emissive=emissive), LIGHT)
    assert np.abs(got - expected(diffuse, emissive, LIGHT.ambient, LIGHT.color)).max() <= 1


def test_emissive_is_modulated_by_the_texture_not_added_after_it(gpu):
    # a texture of sRGB 128 grey (linear 0.2158): emissive 0.5 is scaled by it, not added on top
    tex = Texture("grey", np.full((4, 4, 4), (128, 128, 128, 255), np.uint8))
    grey = float(srgb_to_linear(np.float64(128 / 255)))
    mat = Material("m", diffuse=(0.2, 0.2, 0.2, 1.0), emissive=(0.5, 0.5, 0.5), texture=tex)
    got = render_centre(gpu, mat, LIGHT)
    assert np.abs(got - expected((0.2,) * 3, (0.5,) * 3, LIGHT.ambient, LIGHT.color, tex=(grey,) * 3)).max() <= 1
    added_after = np.round(np.clip(np.multiply(0.2 * grey, np.add(LIGHT.ambient, np.multiply(LIGHT.color, NDL)))
                                   + 0.5, 0, 1) * 255)
    assert np.all(np.abs(got - added_after) > 20)  # what the renderer drew before


def vertex_specular(p, eye, light_dir, power) -> float:
    """max(N.H, 0)^power at a vertex of the quad (normal -z), local viewer (D3DRS_LOCALVIEWER)."""
    n, to_light = np.array([0.0, 0.0, -1.0]), -np.asarray(light_dir, float)
    v = np.subtract(eye, p) / np.linalg.norm(np.subtract(eye, p))
    h = (to_light + v) / np.linalg.norm(to_light + v)
    return max(float(n @ h), 0.0) ** power


def test_specular_only_with_a_positive_power_and_added_after_the_texture(gpu):
    light = Light(direction=(0.0, 0.0, 1.0), color=(1.0, 1.0, 1.0), ambient=(0.0, 0.0, 0.0))  # N.L = 1
    tex = Texture("dark", np.full((4, 4, 4), (0, 0, 0, 255), np.uint8))  # black: only specular shows
    shiny = Material("m", diffuse=(1, 1, 1, 1), specular=(0.5, 0.25, 0.125), power=8.0, texture=tex)
    # lit per vertex and interpolated, as D3D9 does: the centre lies on the diagonal from
    # corner (-1, -1) to (1, 1), halfway, where N.H is that of the corners (eye at z = -2)
    spec = [vertex_specular((x, y, 0.0), (0.0, 0.0, -2.0), (0.0, 0.0, 1.0), 8.0) for x, y in ((-1, -1), (1, 1))]
    want = np.round(np.array([0.5, 0.25, 0.125]) * np.mean(spec) * 255)
    assert np.abs(render_centre(gpu, shiny, light) - want).max() <= 1
    assert np.mean(spec) < 0.75  # not the per-pixel N.H = 1 at the centre
    dull = Material("m", diffuse=(1, 1, 1, 1), specular=(0.5, 0.25, 0.125), power=0.0, texture=tex)
    assert render_centre(gpu, dull, light).tolist() == [0, 0, 0]


def test_unlit_materials_are_diffuse_times_texture_plus_emissive(gpu):
    mat = Material("m", diffuse=(0.5, 0.25, 1.0, 1.0), emissive=(0.25, 0.25, 0.0), lit=False)
    assert np.abs(render_centre(gpu, mat, LIGHT) - np.round(np.array([0.75, 0.5, 1.0]) * 255)).max() <= 1
