"""`run_discrete`'s former home, kept so that old imports work: it lives in `socialmdp.env.grid_world`."""

from socialmdp.env.grid_world import run_discrete

__all__ = ["run_discrete"]
