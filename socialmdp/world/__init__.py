"""The discrete world of the paper: layouts from ASCII maps, the joint transition, distances."""

from socialmdp.world.grid import ACTIONS, N_ACTIONS, action_index, distance_matrix, neighbour_table
from socialmdp.world.layout import AGENTS, Layout, builtin_layout, default_layout, load_layout, parse_layout
from socialmdp.world.transition import step, step_batch

__all__ = ["ACTIONS", "AGENTS", "N_ACTIONS", "Layout", "action_index", "builtin_layout",
           "default_layout", "distance_matrix", "load_layout", "neighbour_table", "parse_layout",
           "step", "step_batch"]
