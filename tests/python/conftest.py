"""Shared fixtures: the committed maps, found through the source tree."""

import os

import pytest

SOURCE_DIR = os.environ.get("MARBLEBOT_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))


@pytest.fixture
def smallworld():
    return os.path.join(SOURCE_DIR, "maps", "smallworld.yaml")


@pytest.fixture
def source_dir():
    return SOURCE_DIR
