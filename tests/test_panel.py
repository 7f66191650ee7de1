"""The viewer's imgui panel: drawn by the overlay pass over an unchanged frame, driven by input,
and its controls map onto D3D9 render states."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from xframe.apps.panel import ViewerControls
from xframe.renderstate import D3DFOG


def test_controls_map_onto_render_states():
    assert ViewerControls().render_state().FOGENABLE is False
    s = ViewerControls(fog_mode="LINEAR", fog_start=2.0, fog_end=9.0, fog_color=(1.0, 0.5, 0.0)).render_state()
    assert (s.FOGENABLE, s.FOGTABLEMODE, s.FOGVERTEXMODE) == (True, D3DFOG.LINEAR, D3DFOG.NONE)
    assert (s.FOGSTART, s.FOGEND, s.FOGCOLOR) == (2.0, 9.0, 0xFFFF8000)
    v = ViewerControls(fog_mode="EXP2", vertex_fog=True, range_fog=True, fog_density=0.3).render_state()
    assert (v.FOGVERTEXMODE, v.FOGTABLEMODE, v.RANGEFOGENABLE, v.FOGDENSITY) == (D3DFOG.EXP2, D3DFOG.NONE, True, 0.3)
    # range fog is a vertex-fog feature in D3D9: asked for with table fog, it is left off
    assert ViewerControls(fog_mode="EXP", range_fog=True).render_state().RANGEFOGENABLE is False
    c = ViewerControls(clip=True, clip_height=1.5).render_state()
    assert c.CLIPPLANEENABLE == 1 and tuple(c.CLIPPLANES[0]) == (0.0, -1.0, 0.0, 1.5)


class _Frames:
    """The demo with and without the panel overlay, into one offscreen target."""

    def __init__(self, ctx, w=480, h=320):
        from xframe.apps.panel import ViewerPanel
        from xframe.render import SceneRenderer
        from xframe.scenes import demo
        from xframe.targets.offscreen import OffscreenTarget

        self.target = OffscreenTarget(ctx, w, h)
        self.scene = demo.build()
        demo.animate(self.scene, 1.0)
        self.panel = ViewerPanel(ctx, self.target.format, facts={"scene": "demo"})
        self.with_panel = SceneRenderer(ctx, self.scene, self.target.format, overlay=self.panel.draw)
        self.plain = SceneRenderer(ctx, self.scene, self.target.format)

    def render(self, renderer) -> np.ndarray:
        t = self.target
        renderer.render(t.output, t.width, t.height)
        return t.read()


@pytest.fixture(scope="module")
def frames(gpu):
    return _Frames(gpu)


def test_panel_draws_over_the_frame_and_nowhere_else(frames):
    for _ in range(2):  # imgui fits the window's height to its contents over the first frames
        frames.render(frames.with_panel)
    img = frames.render(frames.with_panel)
    plain = frames.render(frames.plain)
    x0, y0, x1, y1 = (round(v) for v in frames.panel.rect)
    assert 200 < x1 - x0 < 400 and y1 - y0 > 150  # a real window at the top left
    inside = np.zeros(img.shape[:2], bool)
    inside[y0:y1 + 1, x0:x1 + 1] = True
    assert np.array_equal(img[~inside], plain[~inside])  # the scene is untouched outside
    differs = (np.abs(img.astype(int) - plain)[inside].max(axis=1) > 8).mean()
    assert differs > 0.5, differs  # and covered inside


def click(frames, name):
    x0, y0, x1, y1 = frames.panel.items[name]
    at = ((x0 + x1) / 2, (y0 + y1) / 2)
    for down in (False, True, False):  # move there, press, release
        frames.panel.feed(at, (down, False, False), 1 / 60)
        frames.render(frames.with_panel)


def test_clicking_the_checkboxes_changes_the_controls(frames):
    c = frames.panel.controls
    frames.render(frames.with_panel)  # lays the panel out: the widgets have places
    assert not c.paused and not c.clip
    click(frames, "pause")
    assert c.paused and c.changed
    c.changed = False
    click(frames, "clip")
    assert c.clip and c.changed and c.render_state().CLIPPLANEENABLE == 1
    assert frames.panel.wants_mouse  # the cursor is over the panel: the viewer keeps it
    click(frames, "pause")
    assert not c.paused


def test_the_wireframe_checkbox_sets_fillmode(gpu):
    tall = _Frames(gpu, 480, 720)  # room for the panel down to its fill-mode box
    c = tall.panel.controls
    tall.render(tall.with_panel)
    assert c.render_state().FILLMODE.name == "SOLID"
    click(tall, "wireframe")
    assert c.wireframe and c.changed and c.render_state().FILLMODE.name == "WIREFRAME"


def test_panel_frames_create_no_gpu_object(frames, gpu_creations):
    for _ in range(3):  # warm-up: font atlas, vertex and index buffers
        frames.render(frames.with_panel)
    before = dict(gpu_creations)
    for i in range(10):
        frames.panel.frame_ms = 10.0 + i  # the text changes every frame
        frames.render(frames.with_panel)
    assert {k: gpu_creations[k] - before[k] for k in gpu_creations if gpu_creations[k] != before[k]} == {}


def test_capture_panel_refuses_state_and_draws_the_panel(gpu, tmp_path, capsys):
    from xframe.apps.cli import main
    from xframe.image import read_png

    out = tmp_path / "p.png"
    assert main(["capture", "demo", "--panel", "--state", "FOGENABLE=TRUE", "--out", str(out)]) == 2
    assert "--panel with --state" in capsys.readouterr().err and not out.exists()
    assert main(["capture", "demo", "--panel", "--size", "400x300", "--out", str(out)]) == 0
    img = read_png(out).astype(int)
    # imgui's dark window background at the panel's top left, the sky colour to its right
    assert np.median(img[40:60, 20:40, :3]) < 80 and img[20, 380, 2] > 180


def test_shadow_opacity_reaches_the_shadow_materials(gpu):
    from xframe.apps.viewer import set_shadow_opacity
    from xframe.render import SceneRenderer
    from xframe.scenes import demo
    from xframe.targets.offscreen import OffscreenTarget

    target = OffscreenTarget(gpu, 160, 90)
    scene = demo.build()
    r = SceneRenderer(gpu, scene, target.format)
    r.render(target.output, 160, 90)
    shadowed = target.read()
    set_shadow_opacity(r, 0.0)
    assert scene.materials[scene.shadows[0].material].diffuse[3] == 0.0
    r.render(target.output, 160, 90)
    bare = target.read()
    scene.shadows.clear()  # the same frame without shadow passes at all
    plain = SceneRenderer(gpu, scene, target.format)
    plain.render(target.output, 160, 90)
    assert np.array_equal(bare, target.read()) and not np.array_equal(bare, shadowed)


# --- the viewer session's sections (xframe.apps.session, panel_*) -----------------------------------
TWO_QUADS = """xof 0303txt 0032
Material Grey { 0.5;0.5;0.5;1.0;; 0.0; 0.0;0.0;0.0;; 0.0;0.0;0.0;; }
Frame Left {
  FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, -1.5,0.0,0.0,1.0;; }
  Mesh LeftQuad { 4; -1.0;-1.0;0.0;, -1.0;1.0;0.0;, 1.0;1.0;0.0;, 1.0;-1.0;0.0;; 1; 4;0,1,2,3;;
    MeshMaterialList { 1; 1; 0;; {Grey} } }
}
Frame Right {
  FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 1.5,0.0,0.0,1.0;; }
  Mesh RightQuad { 4; -1.0;-1.0;0.0;, -1.0;1.0;0.0;, 1.0;1.0;0.0;, 1.0;-1.0;0.0;; 1; 4;0,1,2,3;;
    MeshMaterialList { 1; 1; 0;; {Grey} } }
}
"""
CHARACTER = str(Path(__file__).resolve().parents[1] / "assets" / "character" / "character.x")


class _Viewer:
    """A ViewerSession on an offscreen target, stepped as the viewer's loop steps it."""

    def __init__(self, ctx, name, w=900, h=700, **kw):
        from xframe.apps.session import ViewerSession
        from xframe.targets.offscreen import OffscreenTarget

        self.target = OffscreenTarget(ctx, w, h)
        self.session = ViewerSession(name, **kw)
        self.session.attach(ctx, self.target.format)
        self.panel = self.session.panel
        self.cursor = (w - 5.0, h - 5.0)
        for _ in range(3):
            self.frame()

    def frame(self, down=False, dt=1 / 60) -> np.ndarray:
        s, t = self.session, self.target
        s.run_requests()
        c = self.panel.controls
        if c.changed:
            s.renderer.set_state(c.render_state(s.renderer.base_state))
            c.changed = False
        self.panel.feed(self.cursor, (down, False, False), dt)
        s.advance(dt, c.paused, c.speed)
        s.renderer.render(t.output, t.width, t.height)
        self.panel.timer = s.renderer.timer
        return t.read()

    def click(self, item):
        x0, y0, x1, y1 = self.panel.items[item]
        assert y1 <= self.panel.rect[3], f"{item} is below the panel's fold: a taller target"
        self.cursor = ((x0 + x1) / 2, (y0 + y1) / 2)
        for down in (False, True, False):
            self.frame(down)
        self.cursor = (self.target.width - 5.0, self.target.height - 5.0)
        self.frame()
        return self.frame()

    def open(self, *sections):
        for name in sections:
            self.panel.open_section(name)
        self.frame()
        return self.frame()


@pytest.fixture
def quads(gpu, tmp_path):
    path = tmp_path / "quads.x"
    path.write_text(TWO_QUADS)
    return _Viewer(gpu, str(path))


def test_selecting_a_frame_lights_its_meshes_only(quads):
    v, s = quads, quads.session
    v.panel.open_section("scene")
    plain = v.frame()
    plain = v.frame()
    assert s.xs.hierarchy.names == ("Left", "Right") and s.selected is None
    lit = v.click("frame:0")  # the tree node of Left
    assert s.selected == 0 and s.frame_instances(0) == [0]
    diff = np.abs(lit.astype(int) - plain).max(axis=2) > 30
    outside_panel = np.zeros_like(diff)
    outside_panel[:, 320:] = True
    changed = diff & outside_panel
    xs = np.flatnonzero(changed.any(axis=0))
    assert xs.size > 20  # the left quad brightened...
    assert (lit[changed][:, :3].astype(int) >= plain[changed][:, :3]).all()  # by the emissive tint
    # ...and the right one, with the same material, did not: the whole change is left of centre
    assert xs.max() < 320 + (v.target.width - 320) * 0.6, (xs.min(), xs.max())
    assert s.scene.materials[0].emissive == (0.0, 0.0, 0.0)  # the material itself is unchanged
    v.click("frame:0")  # clicked again: deselected
    assert s.selected is None and np.array_equal(v.frame()[:, 320:], plain[:, 320:])


def test_material_edits_save_and_load(quads, tmp_path):
    from dataclasses import replace

    v, s = quads, quads.session
    before = v.frame()[:, 320:]
    red = replace(s.scene.materials[0], diffuse=(1.0, 0.0, 0.0, 1.0))
    s.request(s.set_material, 0, red)
    after = v.frame()[:, 320:]
    quad = np.abs(after.astype(int) - before).max(axis=2) > 30
    assert quad.mean() > 0.05 and (after[quad][:, 0] >= after[quad][:, 1]).all()
    path = tmp_path / "m.json"
    s.save_materials(0, path)  # LeftQuad's one material
    assert '"mesh": "LeftQuad"' in path.read_text()
    s.set_material(0, replace(red, diffuse=(0.0, 0.0, 1.0, 1.0)))
    s.load_materials(0, path)
    assert s.scene.materials[0].diffuse == (1.0, 0.0, 0.0, 1.0)
    assert np.array_equal(v.frame()[:, 320:], after)
    path.write_text("{ not json")  # a bad file: its error, nothing changed
    s.request(s.load_materials, 0, path)
    v.frame()
    assert s.error.startswith(f"{path}:1:") and s.scene.materials[0].diffuse == (1.0, 0.0, 0.0, 1.0)


def test_a_file_that_fails_to_open_keeps_the_scene(quads, tmp_path):
    v, s = quads, quads.session
    shown, scene = v.frame(), s.scene
    bad = tmp_path / "bad.x"
    bad.write_text("xof 0303txt 0032\nFrame { oops")
    assert not s.open(str(bad))
    assert s.error.startswith(str(bad)) and "\n" not in s.error and s.scene is scene
    v.panel.items.pop("error", None)
    assert np.array_equal(v.frame()[:, 320:], shown[:, 320:])  # the scene as it was
    assert "error" in v.panel.items  # and the message in the panel
    assert s.open("demo") and s.error is None and s.name == "demo" and s.xs is None


def test_path_box_completes_and_opens(gpu, tmp_path, monkeypatch):
    import glfw
    from xframe.apps.panel_open import completions

    (tmp_path / "one.x").write_text(TWO_QUADS)
    (tmp_path / "notes.txt").write_text("")
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(tmp_path)
    assert completions("o") == ["one.x"] and completions("") == ["one.x", "sub/"]
    assert completions(str(tmp_path) + "/") == [f"{tmp_path}/one.x", f"{tmp_path}/sub/"]
    v = _Viewer(gpu, "demo", 700, 800)
    v.open("open")
    v.click("open-path")  # focus the box, then type as glfw's char callback delivers text
    v.panel.feed_events("on", [])
    v.frame()
    assert v.panel.state["open-path"] == "on", v.panel.state["open-path"]
    assert v.panel.state["completions"] == ["one.x"]
    v.panel.feed_events("e.x", [])
    v.frame()
    v.panel.feed_events("", [(glfw.KEY_ENTER, True)])
    v.frame()
    v.panel.feed_events("", [(glfw.KEY_ENTER, False)])
    v.frame()
    assert v.session.name == "one.x" and v.session.xs is not None


def test_the_file_dialog_opens_what_the_user_picks(gpu, tmp_path, monkeypatch):
    # the portable file dialog runs zenity on Linux: a stand-in answers as zenity does, with the path
    import os
    import time

    (tmp_path / "picked.x").write_text(TWO_QUADS)
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "zenity").write_text(f"#!/bin/sh\necho \"$@\" > {tmp_path}/args\necho {tmp_path}/picked.x\n")
    (fake / "zenity").chmod(0o755)
    monkeypatch.setenv("PATH", f"{fake}{os.pathsep}{os.environ['PATH']}")
    v = _Viewer(gpu, "demo", 700, 800)
    v.open("open")
    v.click("browse")
    deadline = time.time() + 20
    while not v.session.name.endswith("picked.x") and time.time() < deadline:  # polled by the frames, never waited on
        v.frame()
        time.sleep(0.05)
    assert v.session.name == str(tmp_path / "picked.x") and v.session.xs is not None
    assert "--file-selection" in (tmp_path / "args").read_text()


def test_animation_tracks_cross_fade_timeline_and_tps(gpu):
    v = _Viewer(gpu, CHARACTER, 640, 1000)
    s, ctrl = v.session, v.session.xs.controller
    v.open("animation sets")
    assert ctrl.track_desc(0).enabled is True
    v.click("track-enable:0")
    assert ctrl.track_desc(0).enabled is False
    v.click("track-enable:0")
    v.panel.state["fade-to"] = 1  # idle
    v.frame()
    v.click("cross-fade")
    assert ctrl.num_tracks == 2 and ctrl.track_desc(1).animation_set == "idle"
    for _ in range(40):  # 0.5 s of 1/60 s frames: the fade is over
        v.frame()
    assert ctrl.track_desc(0).enabled is False and ctrl.track_desc(1).weight == pytest.approx(1.0)
    s.scrub(0.25)
    assert ctrl.time == 0.25 and ctrl.track_desc(1).position == pytest.approx(0.25)
    period = ctrl.animation_sets[0].period
    v.panel.state["tps"] = ctrl.animation_sets[0].ticks_per_second * 2
    v.frame()
    v.click("tps-override")
    assert s.xs.controller.animation_sets[0].period == pytest.approx(period / 2)
    assert "in use" in v.panel.facts["ticks"]


def test_skinning_method_switches_live(gpu):
    from xframe.skin.methods import SkinMethod

    v = _Viewer(gpu, CHARACTER, 640, 700)
    s = v.session
    v.panel.controls.paused = True
    v.open("skinning")
    ref = v.frame()[:, 320:]
    for m in (SkinMethod.COMPUTE, SkinMethod.SOFTWARE, SkinMethod.VERTEX_SHADER):
        v.click(f"skin:{m.value}")
        assert s.skin_method is m and s.scene.skin_method is m
        passes = {p.name for p in s.renderer.graph.passes}
        assert any("skin" in n for n in passes) == (m is SkinMethod.COMPUTE), passes
        img = v.frame()[:, 320:]
        assert (np.abs(img.astype(int) - ref).max(axis=2) > 12).mean() < 0.002  # the same character
        assert s.timings[m].frame_ms and s.timings[m].medians()[0] is not None


def test_a_gpu_method_the_skeleton_is_too_big_for_keeps_the_method(gpu, tmp_path):
    import warnings

    from many_bones import many_bones_x
    from xframe import layouts
    from xframe.skin.methods import SkinMethod

    x = tmp_path / "bones.x"
    many_bones_x(x, layouts.MAX_BONES + 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the fallback's warning: tests/gpu/test_skinning_gpu.py
        v = _Viewer(gpu, str(x), 640, 700)
    s = v.session
    assert s.skin_method is SkinMethod.SOFTWARE
    v.open("skinning")
    v.click("skin:vertex-shader")
    assert s.skin_method is SkinMethod.SOFTWARE and "more than the 1365 a GPU palette holds" in s.error
    v.frame()  # still draws


def test_technique_toggles_rebuild_without_the_technique(gpu):
    v = _Viewer(gpu, "demo", 640, 900)
    s = v.session
    assert {"mirror", "planar shadows", "sky", "particles", "billboards"} <= set(s.techniques())
    v.open("techniques")
    on = v.frame()
    v.click("technique:mirror")
    assert s.techniques()["mirror"] is False
    assert all(t.name != "mirror" for t in s.renderer.techniques) and s.scene.mirrors  # the record is kept
    off = v.frame()
    assert (np.abs(off.astype(int) - on)[:, 320:].max(axis=2) > 30).mean() > 0.01
    v.click("technique:mirror")
    assert any(t.name == "mirror" for t in s.renderer.techniques)
    v.click("technique:msaa")
    assert s.samples == 4 and s.renderer.samples == 4


def test_frame_history_stacks_the_pass_times():
    from xframe.apps.panel_view import HISTORY, FrameHistory

    h = FrameHistory(("a", "b"))
    h.add(10.0, {"a": 1.0, "b": 2.0})
    h.add(12.0, {"a": 3.0})  # b not measured this frame
    assert h.count == 2 and h.frame[-2:].tolist() == [10.0, 12.0]
    assert h.stacked[:, -1].tolist() == [0.0, 3.0, 3.0] and h.stacked[:, -2].tolist() == [0.0, 1.0, 3.0]
    for _ in range(HISTORY + 5):
        h.add(1.0, {})
    assert h.count == HISTORY and (h.frame == 1.0).all()


def test_screenshots_never_overwrite(gpu, tmp_path):
    from xframe.apps.session import ViewerSession
    from xframe.image import read_png

    s = ViewerSession("demo")
    s.shots = tmp_path
    px = np.zeros((4, 6, 4), np.uint8)
    px[..., 3] = 255
    first = s.screenshot(px, now=0.0)
    px[0, 0] = (255, 0, 0, 255)
    second = s.screenshot(px, now=0.0)  # the same second
    assert first != second and first.name.startswith("xframe-") and second.stem.endswith("-2")
    assert read_png(first)[0, 0, 0] == 0 and read_png(second)[0, 0, 0] == 255
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([first.name, second.name])  # no temporary left


def test_session_frames_with_every_section_open_create_no_gpu_object(gpu, gpu_creations):
    v = _Viewer(gpu, CHARACTER)
    v.open("scene", "animation sets", "skinning", "techniques", "frame times")
    v.session.select_frame(3)
    for _ in range(4):
        v.frame()
    before = dict(gpu_creations)
    for _ in range(10):
        v.frame()
    assert {k: gpu_creations[k] - before[k] for k in gpu_creations if gpu_creations[k] != before[k]} == {}
