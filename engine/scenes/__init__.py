"""Built-in scenes by name: each module has build() -> DrawList and animate(scene, t)."""
from __future__ import annotations

import importlib

BUILTIN = {
    "demo": "engine.scenes.demo",
    "conventions": "engine.scenes.conventions",
    "monitor": "engine.scenes.monitor",
    "terrain": "engine.scenes.terrain",
}


def get(name: str):
    if name not in BUILTIN:
        raise KeyError(name)
    return importlib.import_module(BUILTIN[name])
