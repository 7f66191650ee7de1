"""`xframe view`: the desktop viewer (glfw window; Esc or closing the window quits)."""
from __future__ import annotations

import argparse
import time


def add_parser(sub) -> None:
    p = sub.add_parser("view", help="open the desktop viewer", description="Show a scene in a window.")
    p.add_argument("scene", nargs="?", default="demo", help="built-in scene name (default: demo)")
    p.add_argument("--size", default="1280x720", help="initial window size WIDTHxHEIGHT")
    p.add_argument("--frames", type=int, default=0, help="quit after N frames (0: run until closed)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from xframe_apps.capture import parse_size

    from engine.capture import load_scene
    from engine.gpu.context import get_context
    from engine.render import SceneRenderer
    from engine.targets.window import WindowTarget

    width, height = parse_size(args.size)
    scene, animate = load_scene(args.scene)
    ctx = get_context()
    win = WindowTarget(ctx, f"xframe - {args.scene}", width, height)
    renderer = SceneRenderer(ctx, scene, win.format)
    glfw = win.glfw
    start, frames = time.perf_counter(), 0
    try:
        while not win.should_close:
            glfw.poll_events()
            if glfw.get_key(win.window, glfw.KEY_ESCAPE) == glfw.PRESS:
                break
            views = win.acquire()
            if views is None:  # minimised: wait for events instead of spinning
                glfw.wait_events_timeout(0.1)
                continue
            animate(scene, time.perf_counter() - start)
            renderer.render(*views)
            win.present()
            frames += 1
            if args.frames and frames >= args.frames:
                break
    finally:
        win.close()
    return 0
