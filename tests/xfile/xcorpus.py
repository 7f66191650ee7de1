"""The third-party .x corpus and its truth.json, for the loader tests.

The corpus lives beside the repository (``<repo>/../shared/xcorpus``, or ``$XFRAME_XCORPUS``);
tests that need it are skipped when it is absent and run in CI, where it is present.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def corpus_dir() -> Path:
    override = os.environ.get("XFRAME_XCORPUS")
    return Path(override) if override else (REPO / ".." / "shared" / "xcorpus").resolve()


def truth() -> dict:
    path = corpus_dir() / "truth.json"
    return json.loads(path.read_text())["files"] if path.is_file() else {}


TRUTH = truth()
needs_corpus = pytest.mark.skipif(not TRUTH, reason=f"no .x corpus at {corpus_dir()}")


def corpus_files(loads: bool | None = None) -> list[str]:
    return sorted(name for name, entry in TRUTH.items()
                  if loads is None or entry["expect"]["loads"] == loads)


def corpus_path(name: str) -> Path:
    return corpus_dir() / name
