"""The physical grounding's defaults, MuJoCo-free so that `socialmdp.settings` imports them from here.

Each is owned by the module named beside it, which imports it from here (those modules load MuJoCo).
"""

DEFAULT_CELL_SIZE = 0.5
"""Edge of one grid cell in metres of the wheeled robots' arena (`socialmdp.physical.scene`); each robot kind
has its own (`socialmdp.env.robots`)."""
TABLETOP_CELL_SIZE = 0.07
"""Edge of one grid cell in metres on the arms' tabletop (`socialmdp.physical.tabletop`): 0.14 of the
wheeled scene's 0.5 m (the props are scaled alike)."""
DEFAULT_CONTROL_HZ = 50.0
"""Controller updates per simulated second (`socialmdp.physical.episode`)."""
DEFAULT_STEP_TIME_LIMIT = 25.0
"""Simulated seconds one discrete step may take before its unfinished tasks end as ``timeout``."""
DEFAULT_HOLD_TIME = 1.0
"""Simulated seconds a ``noop`` (or a held infeasible move) stands still, so that it shows in a video
(`socialmdp.physical.bridge`)."""
INFEASIBLE_POLICIES = ("hold", "attempt")
"""What a robot does with a move the discrete rules say fails (`socialmdp.physical.bridge`)."""
CAMERAS: tuple[str, ...] = ("top", "stage")
"""Cameras every scene has (`socialmdp.physical.scene`, models/arena/arena.xml and models/tabletop/table.xml):
orthographic from above, perspective from the front."""
DEFAULT_FRAME_FPS = 30.0
"""Frames per simulated second handed to ``on_frame`` and recorded in a physical trajectory
(`socialmdp.physical.episode`); a video's frames per second by default."""
MAX_FRAME_SIZE = (1920, 1080)
"""Largest frame, width by height: the scenes' off-screen buffer (``<global offwidth offheight>`` of
models/arena/arena.xml and models/tabletop/table.xml)."""
