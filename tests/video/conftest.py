"""The video tests use the MuJoCo grounding's fixtures (off-screen GL, cached scenes, a projection)."""

from tests.physical.conftest import fresh_data, project, projector, scene, scene_of  # noqa: F401
