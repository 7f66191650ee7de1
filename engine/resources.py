"""Where the shipped data lives: shaders/ and assets/, installed as xframe_shaders / xframe_assets."""
from __future__ import annotations

from importlib import resources
from pathlib import Path


def shader_root() -> Path:
    return Path(str(resources.files("xframe_shaders")))


def asset_root() -> Path:
    return Path(str(resources.files("xframe_assets")))


def asset_path(name: str) -> Path:
    return asset_root() / name
