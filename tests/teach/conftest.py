"""Fixtures of the teaching station's tests."""

from __future__ import annotations

import pytest
from teach_helpers import write_patch_folder


@pytest.fixture
def patch_folder(tmp_path):
    """A folder of three patch frames (PNG)."""
    return write_patch_folder(tmp_path / "frames")
