"""The MuJoCo grounding of the grid world: model files, scene assembly and discretisation."""

from socialmdp.physical.scene import (Discretised, Scene, build_scene, cell_center, cell_of,
                                      discretise)

__all__ = ["Discretised", "Scene", "build_scene", "cell_center", "cell_of", "discretise"]
