from __future__ import annotations

import pytest
from anim_helpers import CHARACTER_DIR, load_generator
from xtext_character import read


@pytest.fixture(scope="session")
def generator():
    return load_generator()


@pytest.fixture(scope="session")
def character():
    """The committed assets/character/character.x, read by the regex reader."""
    return read(CHARACTER_DIR / "character.x")
