"""What each layer of the demo world costs on the GPU (a script, not a test).

    .venv/bin/python tests/bench/demo_layers.py [--rounds 10] [--size 1280x720]

Timestamps written between the layers of one pass do not split its time on lavapipe (it bins
the draws and rasterises them when the pass ends), so each layer is measured by drawing it
alone: the main pass with only that layer (the mirror pass empty), then the mirror pass with
only that reflected draw (the main pass complete), each against the same pass with nothing in
it. Configurations are interleaved frame by frame, so a change in machine load hits them all
alike. A layer alone covers pixels that others would hide (the sky fills the screen then), so
the figures bound a layer's cost; docs/performance.md says what they showed.

The filtering replaces SceneRenderer._main_pass and Mirror._execute for this process only; it
follows the loops of those methods (engine/render.py, engine/passes/mirror.py).
"""
from __future__ import annotations

import argparse
import statistics

from xframe import mirrors
from xframe.gpu.context import get_context
from xframe.passes import mirror as mirror_pass
from xframe.render import SceneRenderer
from xframe.scenes import demo
from xframe.targets.offscreen import OffscreenTarget

ALL, NONE = "all", "none"
_main_only: list = [ALL]  # ALL, NONE or a layer index
_mirror_only: list = [ALL]


def _main_pass(self, pc) -> None:
    w, h = pc.extent
    for t in self.techniques:
        t.begin_main(pc)
    self.main_view.update(self.setup.view_camera(), w / h)
    for k, layer in enumerate(self.layers):
        if _main_only[0] == ALL or _main_only[0] == k:
            layer.drawer.draw(pc.rpass, self.main_view)


def _mirror_execute(self, pc) -> None:
    w, h = pc.extent
    rect = mirrors.screen_rect(self.corners, self.setup.main_view.view_proj, w, h)
    if rect is None:
        return
    pc.rpass.set_scissor_rect(*rect)
    self.view.update(self.setup.view_camera(), w / h, reflect=self.reflection)
    for k, (fpass, view) in enumerate(self.draws):
        if _mirror_only[0] == ALL or _mirror_only[0] == k:
            fpass.draw(pc.rpass, view)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=10)
    ap.add_argument("--size", default="1280x720")
    args = ap.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))
    SceneRenderer._main_pass = _main_pass
    mirror_pass.Mirror._execute = _mirror_execute
    ctx = get_context()
    scene = demo.build()
    demo.animate(scene, 1.0)
    target = OffscreenTarget(ctx, w, h)
    renderer = SceneRenderer(ctx, scene, target.format)
    renderer.timer.every = 1  # every frame timed: the GPU times are the measurement
    renderer.render(target.output, w, h)
    target.sync()
    mirror = renderer.technique("mirror")
    configs = [("main", ALL, ALL), ("main", NONE, NONE)]
    configs += [("main", k, NONE) for k in range(len(renderer.layers))]
    configs += [("mirror", ALL, NONE)] + [("mirror", ALL, k) for k in range(len(mirror.draws))]
    times: dict = {c: [] for c in configs}
    for r in range(args.rounds + 1):
        for c in configs:
            _, _main_only[0], _mirror_only[0] = c
            for i in range(3):
                demo.animate(scene, 1.0 + i / 60)
                renderer.render(target.output, w, h)
                target.sync()
                renderer.timer.wait_all()
                renderer.timer.collect()
                ms = renderer.timer.gpu_ms or {}
                if r and ms.get("forward") is not None:
                    times[c].append((ms["forward"], ms.get("mirror") or 0.0))
    med = {c: tuple(statistics.median(v[j] for v in times[c]) for j in (0, 1)) for c in configs}
    full, empty = med[("main", ALL, ALL)], med[("main", NONE, NONE)]
    print(f"adapter: {ctx.describe()}; {w}x{h}; GPU ms, medians of {args.rounds} rounds of 3 frames")
    print(f"frame as drawn: forward {full[0]:.2f}, mirror {full[1]:.2f}")
    print(f"main pass with no layer: {empty[0]:.2f}")
    for k, layer in enumerate(renderer.layers):
        print(f"  main   {layer.name:<22} alone +{med[('main', k, NONE)][0] - empty[0]:6.2f}")
    base = med[("mirror", ALL, NONE)][1]
    print(f"mirror pass with no draw: {base:.2f}")
    # Mirror.draws: [the backdrop without a sky], the reflected layers in order, the glass
    names = ([] if scene.sky is not None else ["backdrop"]) + [
        layer.name for layer in renderer.layers if layer.reflected] + ["mirror surface"]
    if len(names) != len(mirror.draws):
        names = [type(fpass).__name__ for fpass, _ in mirror.draws]
    for k, name in enumerate(names):
        print(f"  mirror {name:<22} alone +{med[('mirror', ALL, k)][1] - base:6.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
