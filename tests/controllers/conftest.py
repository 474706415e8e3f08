"""Fixtures for the controller tests (the scenes themselves are in controller_scenes.py)."""

from collections.abc import Callable

import mujoco
import pytest
from controller_scenes import build_test_scene


@pytest.fixture
def scene() -> Callable[..., tuple[mujoco.MjModel, mujoco.MjData]]:
    """`build_test_scene`: floor, robot "yellow/", real objects and walls, compiled and forwarded."""
    return build_test_scene
