"""Fixtures for the .x loader tests."""
from __future__ import annotations

import pytest
from xcorpus import TRUTH, corpus_dir


@pytest.fixture
def corpus():
    """The corpus folder; skips the test when it is absent."""
    if not TRUTH:
        pytest.skip(f"no .x corpus at {corpus_dir()}")
    return corpus_dir()
