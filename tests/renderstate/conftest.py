"""Fixtures for the render-state tests (the harness itself is in renderstate_harness.py)."""
from __future__ import annotations

import pytest
from renderstate_harness import Harness


@pytest.fixture(scope="module")
def harness(gpu):
    return Harness(gpu)
