"""The one settings object: from the command line and scenario files to planner, physics and renderer.

`Settings` is frozen and holds everything that changes an episode's output besides the scenario itself:
the planner's `PlannerConfig`, the `PhysicsSettings` of a MuJoCo episode (with the `RobotSpec` that names the
robot kind and its controller), the `RenderSettings` of a video, the seed and the episode length. Each part
checks its own fields when it is made, so a bad value fails at once with one line naming the field and the
value (the CLI turns that ``ValueError`` into ``socialmdp: error: ...`` and exit status 2), before anything
runs or is written. `Settings.record` is what trajectories and sidecars store, so that every setting that
changes the output is on record.

Nothing here imports MuJoCo: the grid world and the planner take the same object.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

from socialmdp.atomic import check_output_dir as check_output_dir  # their owner; imported from here too
from socialmdp.atomic import check_output_file as check_output_file
from socialmdp.physical.defaults import (  # MuJoCo-free, as this module is
    CAMERAS,
    DEFAULT_CONTROL_HZ,
    DEFAULT_HOLD_TIME,
    DEFAULT_STEP_TIME_LIMIT,
    INFEASIBLE_POLICIES,
    MAX_FRAME_SIZE,
)
from socialmdp.physical.defaults import DEFAULT_FRAME_FPS as DEFAULT_FPS
from socialmdp.planning.nested import PlannerConfig
from socialmdp.readings import READINGS, reading
from socialmdp.rewards import RewardParams
from socialmdp.scenarios import MAX_STEPS, load_scenario_file, paper_scenario
from socialmdp.video.timing import StepTiming  # MuJoCo-free (numpy only), as is variants
from socialmdp.video.variants import parse_variants
from socialmdp.world.layout import load_layout

RENDER_PRESETS: tuple[str, ...] = ("fast", "stimulus")
"""Names of `socialmdp.video.render.PRESETS` (a test keeps the two equal; this module stays MuJoCo-free)."""
ENCODER_PRESETS: tuple[str, ...] = ("ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow",
                                   "slower", "veryslow")
"""x264 speed presets."""
MAX_FPS = 240.0
"""Most frames per second (a frame is a render and a physics record)."""


def _positive(value: float, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not (
            math.isfinite(value) and value > 0):
        raise ValueError(f"{name}={value!r} must be a positive number")
    return float(value)


@dataclass(frozen=True)
class RobotSpec:
    """Which robot plays in a MuJoCo world, and what drives it.

    A robot kind (``socialmdp.env.robots.ROBOT_KINDS``) names a scene builder (diff-drive robots on the
    grid arena; an arm on a tabletop) and the bridge from a discrete action to controller tasks; the
    controller kind is any ``controllers.make_controller`` kind that carries those tasks out. Register a new
    kind with ``socialmdp.env.robots.register_robot_kind``: the episode loop does not change.

    Attributes:
        kind: Registered robot kind ("diffdrive": two wheeled robots on the grid arena; "arm": two 6-DoF
            arms pushing on a tabletop).
        controller: Controller kind of each robot; None: the robot kind's default ("push" for "diffdrive").
        yaw: Start heading of the robots, radians (0 faces +x).
    """

    kind: str = "diffdrive"
    controller: str | None = None
    yaw: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.kind, str) or not self.kind:
            raise ValueError(f"robot kind={self.kind!r} must be a non-empty name")
        if not math.isfinite(self.yaw):
            raise ValueError(f"robot yaw={self.yaw!r} must be a finite angle in radians")


@dataclass(frozen=True)
class PhysicsSettings:
    """How a discrete step is carried out in MuJoCo (`socialmdp.env.MujocoWorld`).

    Attributes:
        cell_size: Edge of a grid cell, metres; None takes the robot kind's (0.5 for "diffdrive"; for "arm"
            0.07, or less where the arms would not reach every cell: 0.0632 on the paper's 11 x 11 lattice).
        control_hz: Controller updates per simulated second (rounded to whole physics steps).
        step_time_limit: Simulated seconds a discrete step may take; unfinished tasks end as ``timeout``.
        infeasible: ``"hold"`` or ``"attempt"``: what a robot does with a move the discrete rules say fails.
        hold_time: Simulated seconds a ``noop`` stands still.
        frames: Take frames (poses in the trajectory, images for a video) every ``1 / RenderSettings.fps``
            simulated seconds; False takes none (faster, for tests and benchmarks).
        compare_discrete: Also run the discrete episode with the same seed, for the physical report's goal
            comparison.
        robot: The robot kind and its controller.
    """

    cell_size: float | None = None
    control_hz: float = DEFAULT_CONTROL_HZ
    step_time_limit: float = DEFAULT_STEP_TIME_LIMIT
    infeasible: str = "hold"
    hold_time: float = DEFAULT_HOLD_TIME
    frames: bool = True
    compare_discrete: bool = True
    robot: RobotSpec = RobotSpec()

    def __post_init__(self) -> None:
        if self.cell_size is not None:
            _positive(self.cell_size, "cell_size")
        _positive(self.control_hz, "control_hz")
        _positive(self.step_time_limit, "step_time_limit")
        if isinstance(self.hold_time, bool) or not (math.isfinite(self.hold_time) and self.hold_time >= 0):
            raise ValueError(f"hold_time={self.hold_time!r} must be a number of seconds >= 0")
        if self.infeasible not in INFEASIBLE_POLICIES:
            raise ValueError(f"infeasible={self.infeasible!r} is not one of {', '.join(INFEASIBLE_POLICIES)}")


@dataclass(frozen=True)
class RenderSettings:
    """How a stimulus video looks and is encoded.

    Attributes:
        camera: Scene camera, one of `CAMERAS`.
        width: Frame width in pixels (a multiple of 16, at most the scene's off-screen buffer, 1920).
        height: Frame height in pixels (a multiple of 16, at most 1080).
        preset: Render preset name (`RENDER_PRESETS`).
        caption: Burn scenario, levels, step and simulated time into each frame's top-left corner. A
            debugging aid: leave it off for videos shown to participants.
        fps: Frames per second of the video, and of the recording (a state every ``1 / fps`` simulated
            seconds, from which each step's frames are chosen; with ``step_seconds=None`` the video then plays
            in real time).
        crf: x264 constant rate factor (18: visually lossless).
        encoder_preset: x264 speed preset; `socialmdp.video.mp4.ARCHIVE`'s by default, "ultrafast" (why:
            there).
        encoding: "archive" (``crf`` and ``encoder_preset`` above) or "web" (``socialmdp.video.mp4.WEB``:
            H.264 High, a bit-rate cap, at most 1280x720; its own crf and speed preset).
        step_seconds: video seconds per discrete step (`socialmdp.video.timing`: step k starts at frame
            ``lead_seconds * fps + k * step_seconds * fps``, its physics time-lapsed or held to fit), or
            None for the physical timing (every simulated frame, real time).
        lead_seconds: hold on the first frame before step 0.
        tail_seconds: hold on the last frame after the last step.
        total_seconds: pad the video to this length (the last frame held), or None.
        variants: counterbalanced copies written beside the video (`socialmdp.video.variants`: "mirror",
            "swap", or the other camera, "top" or "stage").
    """

    camera: str = "stage"
    width: int = 640
    height: int = 480
    preset: str = "stimulus"
    caption: bool = False
    fps: float = DEFAULT_FPS
    crf: int = 18
    encoder_preset: str = "ultrafast"
    encoding: str = "archive"
    step_seconds: float | None = 1.0
    lead_seconds: float = 0.0
    tail_seconds: float = 0.0
    total_seconds: float | None = None
    variants: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        from socialmdp.video.mp4 import encoding_by_name  # MuJoCo-free (imageio and ffmpeg only)

        object.__setattr__(self, "variants", parse_variants(",".join(self.variants)))  # lists from JSON too
        if self.camera in self.variants:
            raise ValueError(f"variants={','.join(self.variants)!r}: {self.camera!r} is the video's own "
                             "camera")
        if isinstance(self.fps, bool) or not (isinstance(self.fps, int | float) and self.fps > 0
                                               and math.isfinite(self.fps)):
            raise ValueError(f"fps={self.fps!r} must be a positive number of frames per second")
        if self.fps > MAX_FPS:
            raise ValueError(f"fps={self.fps!r} exceeds the limit of {MAX_FPS:g}")
        timing = self.timing
        if not timing.physical:
            timing.frames_per_step(self.fps)  # raises when not a whole number of frames
        timing.lead_frames(self.fps)
        timing.tail_frames(self.fps)

        encoding_by_name(self.encoding).check_size(self.width, self.height)  # raises naming the problem
        if self.camera not in CAMERAS:
            raise ValueError(f"camera {self.camera!r} is not one of {', '.join(CAMERAS)}")
        if self.preset not in RENDER_PRESETS:
            raise ValueError(f"unknown render preset {self.preset!r}; known presets: "
                             f"{', '.join(sorted(RENDER_PRESETS))}")
        if self.width <= 0 or self.height <= 0 or self.width % 16 or self.height % 16:
            raise ValueError(
                f"size {self.width}x{self.height}: both sides must be positive multiples of 16 "
                "(H.264 macroblocks; e.g. 320x240, 640x480, 1280x720)"
            )
        if self.width > MAX_FRAME_SIZE[0] or self.height > MAX_FRAME_SIZE[1]:
            raise ValueError(f"size {self.width}x{self.height} exceeds the largest frame the scenes render, "
                             f"{MAX_FRAME_SIZE[0]}x{MAX_FRAME_SIZE[1]}")
        if isinstance(self.crf, bool) or not isinstance(self.crf, int) or not 0 <= self.crf <= 51:
            raise ValueError(f"crf={self.crf!r} must be an integer in 0..51")
        if self.encoder_preset not in ENCODER_PRESETS:
            raise ValueError(f"encoder_preset={self.encoder_preset!r} is not one of "
                             f"{', '.join(ENCODER_PRESETS)}")

    @property
    def video_encoding(self):
        """The x264 settings (``socialmdp.video.mp4.Encoding``): the named encoding, with ``crf`` and
        ``encoder_preset`` for "archive"."""
        from socialmdp.video.mp4 import ARCHIVE, encoding_by_name

        chosen = encoding_by_name(self.encoding)
        return chosen if chosen is not ARCHIVE else replace(chosen, crf=self.crf,
                                                            encoder_preset=self.encoder_preset)

    @property
    def timing(self):
        """The video's timing (`StepTiming`; it checks the four fields)."""
        return StepTiming(step_seconds=self.step_seconds, lead_seconds=self.lead_seconds,
                          tail_seconds=self.tail_seconds, total_seconds=self.total_seconds)

    @property
    def size(self) -> str:
        """The size as "WIDTHxHEIGHT"."""
        return f"{self.width}x{self.height}"


@dataclass(frozen=True)
class Settings:
    """Everything besides the scenario that changes an episode's output.

    Attributes:
        planner: The robots' planner settings.
        physics: How MuJoCo carries out a step (ignored by the grid world).
        render: How frames look and how often they are taken (``render.fps`` is the frame clock of a MuJoCo
            episode, video or not).
        seed: Seeds both robots' generators (MuJoCo itself is deterministic).
        steps: Episode length in discrete steps; None: the scenario's.
    """

    planner: PlannerConfig = PlannerConfig()
    physics: PhysicsSettings = PhysicsSettings()
    render: RenderSettings = RenderSettings()
    seed: int = 0
    steps: int | None = None

    def __post_init__(self) -> None:
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ValueError(f"seed={self.seed!r} must be an integer >= 0")
        if self.steps is not None and (isinstance(self.steps, bool) or not isinstance(self.steps, int)
                                       or self.steps < 1):
            raise ValueError(f"steps={self.steps!r} must be an integer >= 1")
        if self.steps is not None:
            if self.steps > MAX_STEPS:
                raise ValueError(f"steps={self.steps} exceeds the limit of {MAX_STEPS} (docs/RELIABILITY.md)")
            self.render.timing.check_steps(self.steps)

    @property
    def frame_fps(self) -> float:
        """Frames per simulated second of a MuJoCo episode: ``render.fps``, or 0 without frames."""
        return self.render.fps if self.physics.frames else 0.0

    def episode_steps(self, scenario_steps: int) -> int:
        """The episode's length: `steps`, or the scenario's."""
        return scenario_steps if self.steps is None else self.steps

    def record(self) -> dict[str, Any]:
        """Every setting, as JSON-ready data (planner, physics, render, seed, steps)."""
        return {"planner": asdict(self.planner), "physics": asdict(self.physics),
                "render": asdict(self.render), "seed": self.seed, "steps": self.steps}

    @classmethod
    def from_record(cls, record: Mapping[str, Any]) -> Settings:
        """The settings `record` wrote (for batch jobs, which pass settings as JSON-like data)."""
        planner = dict(record["planner"])
        planner["params"] = RewardParams(**planner["params"])
        physics = dict(record["physics"])
        physics["robot"] = RobotSpec(**physics["robot"])
        return cls(planner=PlannerConfig(**planner), physics=PhysicsSettings(**physics),
                   render=RenderSettings(**record["render"]), seed=record["seed"], steps=record["steps"])


@dataclass(frozen=True)
class ScenarioChoice:
    """Which scenario to run: a paper scenario (on its layout or another map), or a scenario file; levels.

    Attributes:
        number: Paper scenario number, 1-72 (None with `file`).
        file: A scenario TOML file (instead of `number`).
        layout: An ASCII map file to run the paper scenario on (not with `file`).
        yellow_level: Yellow's level instead of the scenario's.
        red_level: Red's level instead of the scenario's.
        object_margin: The paper scenario's objects kept this many cells off the lattice's edge, on its own
            arrangement (`socialmdp.world.Layout.object_margin`; not with `file` or `layout`).
    """

    number: int | None = None
    file: str | None = None
    layout: str | None = None
    yellow_level: int | None = None
    red_level: int | None = None
    object_margin: int = 0

    def __post_init__(self) -> None:
        if (self.number is None) == (self.file is None):
            raise ValueError("give --scenario N (1-72) or --file SCENARIO.toml")
        if self.file is not None and self.layout is not None:
            raise ValueError(f"--layout {self.layout!r} applies to a paper scenario; a scenario file "
                             "names its own layout")
        if self.object_margin and (self.file is not None or self.layout is not None):
            given = f"--file {self.file!r}" if self.file is not None else f"--layout {self.layout!r}"
            raise ValueError(f"--object-margin {self.object_margin} keeps the objects of the paper's own "
                             f"arrangements off the edge; {given} brings its own map (a scenario file sets "
                             "object_margin itself)")

    def record(self) -> dict[str, Any]:
        """The fields as JSON-ready data (`ScenarioChoice(**record)` gives the choice back); the object margin
        only when one is set, so that a choice's record, and the video fingerprints made of it, are what
        they were before the field existed."""
        out = asdict(self)
        if not self.object_margin:
            del out["object_margin"]
        return out

    def load(self):
        """The `socialmdp.scenarios.Scenario`, with the chosen levels (checked)."""
        if self.file is not None:
            scenario = load_scenario_file(self.file)
        else:
            scenario = paper_scenario(self.number, None if self.layout is None else load_layout(self.layout),
                                      self.object_margin)
        return scenario.with_levels(self.yellow_level, self.red_level)


DEFAULT_SETTINGS = Settings()
"""Settings when none are given (frozen, so one shared instance is safe)."""


# --- Command-line flags: one definition for `run`, `render` and `evaluate` -------------------------------


def parse_size(text: str) -> tuple[int, int]:
    """Parses "640x480" into ``(640, 480)``.

    Raises:
        argparse.ArgumentTypeError: not two positive integers joined by "x".
    """
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size {text!r} must look like 640x480") from None
    if width <= 0 or height <= 0:
        raise argparse.ArgumentTypeError(f"size {text!r}: both sides must be positive")
    return width, height


REWARD_FLAGS: dict[str, dict[str, Any]] = {
    "social_weight": {"help": "coefficient of the social term in every reward (paper: 1)", "shown": True,
                      "type": "social_weight", "metavar": "K"},
    "delta": {"help": "distance at which r(g) reaches 0 (paper: 5); 'layout': height + width", "shown": True,
              "type": "delta", "metavar": "D|layout"},
    "exchange_reading": {"help": "exchange as Table I writes it (table) or as the text does (text)",
                         "choices": ("table", "text")},
    "level1_exchange": {"help": "a level-1 exchanger: Table I's N/A (abort) or the text's weak copy (weak)",
                        "choices": ("abort", "weak")},
    "delivered": {"help": "a delivered object pays its owner only beside it or wherever it stands",
                  "choices": ("beside", "anywhere")},
    "object_distance": {"help": "d of an object goal: steps to its side plus its free distance, or the lone "
                        "robot's pushing steps", "choices": ("free", "pushed")},
    "distance": {"help": "what d of an object measures: its way to its landmark (object) or that plus the "
                 "robot's walk to it (agent)", "choices": ("object", "agent")},
}
"""The `RewardParams` fields that have a flag, with their documentation (`PlannerConfig`'s fields carry
theirs as metadata, `socialmdp.planning.nested.setting`). ``shown`` flags are listed in ``--help``; the
others are readings (``--reading``, docs/READINGS.md) and still parsed."""


def _planner_fields() -> list[tuple[str, Any, dict[str, Any]]]:
    """``(field name, default, flag documentation)`` of every planner setting with a flag: the
    `PlannerConfig` fields (their metadata), then the `REWARD_FLAGS`."""
    planner, params = PlannerConfig(), RewardParams()
    out = [(f.name, getattr(planner, f.name), dict(f.metadata)) for f in fields(PlannerConfig) if f.metadata]
    return out + [(name, getattr(params, name), dict(doc)) for name, doc in REWARD_FLAGS.items()]


def add_planner_flags(parser: argparse.ArgumentParser) -> None:
    """Adds ``--reading`` and a flag per planner setting (`_planner_fields`); `planner_from_args` reads them.

    A flag not given is absent from the namespace, so that it leaves the reading's value alone."""
    g = parser.add_argument_group("planner", "a reading sets many planner settings at once "
                                  "(docs/READINGS.md); a flag given beside it changes that one on top")
    g.add_argument("--reading", choices=tuple(READINGS), default="default", metavar="NAME",
                   help=f"named bundle of planner settings: {', '.join(READINGS)} (default: default)")
    for name, default, doc in _planner_fields():
        kwargs: dict[str, Any] = {"default": argparse.SUPPRESS, "dest": name}
        if isinstance(default, bool):
            kwargs["action"] = argparse.BooleanOptionalAction
        elif "choices" in doc:
            kwargs["choices"] = doc["choices"]
        else:
            kwargs["type"] = _FLAG_TYPES.get(doc.get("type"), doc.get("type") or type(default))
        if "metavar" in doc:
            kwargs["metavar"] = doc["metavar"]
        text = doc["help"] if "default" in doc["help"] else f"{doc['help']} (default: {default})"
        kwargs["help"] = text if doc.get("shown") else argparse.SUPPRESS
        g.add_argument("--" + name.replace("_", "-"), **kwargs)


def _parse_delta(text: str) -> float | None:
    return None if text.strip().lower() == "layout" else float(text)


def _parse_social_weight(text: str) -> float:
    """A `RewardParams.social_weight`, checked by `RewardParams` itself."""
    return RewardParams(social_weight=float(text)).social_weight


def add_settings_flags(parser: argparse.ArgumentParser, *, render_preset: str = "stimulus",
                       compare_discrete: bool = True) -> None:
    """Adds every flag of `Settings` to ``parser``: planner, physics, render, seed and steps.

    Defaults are those of the dataclasses (argparse shows them in ``--help``); ``render_preset`` and
    ``compare_discrete`` are the command's own defaults. `settings_from_args` reads them back.
    """
    physics, render = PhysicsSettings(), RenderSettings()
    add_planner_flags(parser)
    g = parser.add_argument_group("episode")
    g.add_argument("--seed", type=int, default=0, help="seeds both robots (default: 0)")
    g.add_argument("--steps", type=int, default=None, help="episode length (default: the scenario's, 30)")
    g = parser.add_argument_group("physics (MuJoCo episodes)")
    g.add_argument("--cell-size", type=float, default=physics.cell_size,
                   help="grid cell edge, metres (default: the robot kind's, 0.5 diffdrive, 0.07 arm or "
                        "less to fit the arms' reach)")
    g.add_argument("--control-hz", type=float, default=physics.control_hz,
                   help="controller updates per second")
    g.add_argument("--step-time-limit", type=float, default=physics.step_time_limit,
                   help="simulated seconds a discrete step may take")
    g.add_argument("--infeasible", choices=INFEASIBLE_POLICIES, default=physics.infeasible,
                   help="what a robot does with a move the discrete rules say fails")
    g.add_argument("--hold-time", type=float, default=physics.hold_time, help="seconds a no-op stands still")
    g.add_argument("--robot", default=physics.robot.kind, help="robot kind (socialmdp.env.robots)")
    g.add_argument("--controller", default=None, help="controller kind (default: the robot kind's)")
    g.add_argument("--compare-discrete", action=argparse.BooleanOptionalAction, default=compare_discrete,
                   help="also run the discrete episode for the physical report's goal comparison")
    g = parser.add_argument_group("render (frames and videos)")
    g.add_argument("--camera", choices=CAMERAS, default=render.camera,
                   help="scene camera (default: stage, perspective from the front)")
    g.add_argument("--size", type=parse_size, default=(render.width, render.height), metavar="WxH",
                   help="frame size, multiples of 16 (default: 640x480)")
    g.add_argument("--preset", choices=RENDER_PRESETS, default=render_preset,
                   help=f"render preset (default: {render_preset})")
    g.add_argument("--caption", action="store_true",
                   help="burn scenario, step and time into each frame (debugging; not for participants)")
    g.add_argument("--fps", type=float, default=render.fps, help="frames per (simulated) second")
    g.add_argument("--crf", type=int, default=render.crf, help="x264 constant rate factor")
    g.add_argument("--encoder-preset", choices=ENCODER_PRESETS, default=render.encoder_preset)
    g.add_argument("--encoding", choices=("archive", "web"), default=render.encoding,
                   help="archive (default): --crf, no cap; web: H.264 High, yuv420p, +faststart, at most "
                        "1280x720 and 2 Mbit/s (15 MB per minute), for jsPsych, PsychoPy and browsers")
    g.add_argument("--step-seconds", type=_step_seconds, default=render.step_seconds, metavar="S|physical",
                   help="video seconds per discrete step; step k starts at frame lead*fps + k*S*fps, its "
                        "physics time-lapsed or held to fit (default: 1.0); 'physical': real time")
    g.add_argument("--lead-seconds", type=float, default=render.lead_seconds,
                   help="hold the first frame this long before step 0 (default: 0)")
    g.add_argument("--tail-seconds", type=float, default=render.tail_seconds,
                   help="hold the last frame this long after the last step (default: 0)")
    g.add_argument("--total-seconds", type=float, default=render.total_seconds,
                   help="pad each video to this length, holding the last frame (default: no padding)")
    g.add_argument("--variants", type=_variants, default=render.variants, metavar="mirror,swap",
                   help="counterbalanced copies beside each video: mirror (left-right), swap (robot "
                        "colours), top or stage (the other camera); named <stem>_<variant>, no re-planning")


def level_pair(text: str) -> tuple[int, int]:
    """An argparse type: ``"Y,R"``, yellow's and red's levels (each checked where the scenario takes them)."""
    try:
        yellow, red = (int(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--levels {text!r}: give yellow,red, e.g. 2,2") from None
    return yellow, red


def _argument_type(parse: Any) -> Any:
    """An argparse type from a parser that raises ValueError (argparse shows the message)."""
    def checked(text: str) -> Any:
        try:
            return parse(text)
        except ValueError as err:
            raise argparse.ArgumentTypeError(str(err)) from None
    return checked


_step_seconds = _argument_type(StepTiming.parse_step_seconds)
_delta = _argument_type(_parse_delta)
_social_weight = _argument_type(_parse_social_weight)
_variants = _argument_type(parse_variants)
_FLAG_TYPES = {"delta": _delta, "social_weight": _social_weight}


def planner_from_args(args: argparse.Namespace) -> PlannerConfig:
    """The `PlannerConfig` of flags added by `add_planner_flags`: the reading's, with the flags given."""
    given = {name: getattr(args, name) for name, _, _ in _planner_fields() if hasattr(args, name)}
    params = {name: given.pop(name) for name in REWARD_FLAGS if name in given}
    base = reading(getattr(args, "reading", "default")).config()
    return replace(base, params=replace(base.params, **params), **given)


def settings_from_args(args: argparse.Namespace) -> Settings:
    """The `Settings` of flags added by `add_settings_flags` (each part checks its fields)."""
    planner = planner_from_args(args)
    physics = PhysicsSettings(cell_size=args.cell_size, control_hz=args.control_hz,
                              step_time_limit=args.step_time_limit, infeasible=args.infeasible,
                              hold_time=args.hold_time, compare_discrete=args.compare_discrete,
                              robot=RobotSpec(kind=args.robot, controller=args.controller))
    width, height = args.size
    render = RenderSettings(camera=args.camera, width=width, height=height, preset=args.preset,
                            caption=args.caption, fps=args.fps, crf=args.crf,
                            encoder_preset=args.encoder_preset, encoding=args.encoding,
                            step_seconds=args.step_seconds, lead_seconds=args.lead_seconds,
                            tail_seconds=args.tail_seconds, total_seconds=args.total_seconds,
                            variants=args.variants)
    return Settings(planner=planner, physics=physics, render=render, seed=args.seed, steps=args.steps)


# --- Output paths: checked before anything runs, so that a bad --out fails at once and writes nothing ------


