"""Recorders of the episode loop: the trajectory (JSON) and the physical report.

The video recorder is `socialmdp.stimuli.stimulus.VideoRecorder` (it needs MuJoCo and OpenGL). Any object
with the `socialmdp.env.episode.Recorder` methods plugs into `run_episode` the same way.
"""

from __future__ import annotations

from collections.abc import Callable

from socialmdp.env.episode import EpisodeEnd, EpisodeStart, Recorder
from socialmdp.trajectory import StepRecord, Trajectory
from socialmdp.world.freezes import DEFAULT_K, episode_freezes


class TrajectoryRecorder(Recorder):
    """Keeps the episode as a `Trajectory` (a `PhysicalTrajectory` in a MuJoCo world).

    Args:
        on_step: Also called with each step's record (for printing progress).
        freeze_k: Steps in a row that make a freeze in the trajectory's ``freezes``.

    Attributes:
        trajectory: The trajectory, from `start` on; at the end it holds the episode's freezes
            (`socialmdp.world.freezes`, runs of ``freeze_k`` steps or more, each a freeze or, against a
            hindering partner, blocking).
    """

    def __init__(self, on_step: Callable[[StepRecord], None] | None = None,
                 freeze_k: int = DEFAULT_K) -> None:
        self.on_step_callback = on_step
        self.freeze_k = freeze_k
        self.trajectory: Trajectory | None = None
        self.scenario = None

    def start(self, episode: EpisodeStart) -> None:
        world = episode.world
        self.scenario = episode.scenario
        base = Trajectory.start(episode.scenario, world.settings, episode.policies)
        physical = world.physical_record()
        if physical is None:
            self.trajectory = base
            return
        from socialmdp.physical.episode import PhysicalTrajectory

        self.trajectory = PhysicalTrajectory.extend(base, physical)

    def on_step(self, record: StepRecord) -> None:
        self.trajectory.steps.append(record)
        if record.physical is not None:
            self.trajectory.wall_seconds.append(record.physical.wall_seconds)
        if self.on_step_callback is not None:
            self.on_step_callback(record)

    def finish(self, end: EpisodeEnd) -> None:
        traj = self.trajectory
        traj.final_cells = end.final_cells
        s = self.scenario
        traj.freeze_k = self.freeze_k
        traj.freezes = episode_freezes(s.layout, (s.yellow.goal, s.red.goal),
                                       [r.cells for r in traj.steps], [r.actions for r in traj.steps],
                                       end.final_cells, self.freeze_k, (s.yellow.social, s.red.social))
        traj.ended = end.ended
        if end.world.physical_record() is not None:
            traj.frames = end.world.frames
            traj.physical["sim_time"] = round(end.world.sim_time, 6)


class PhysicalReportRecorder(Recorder):
    """Adds `socialmdp.physical.report.physical_report` to a physical trajectory at the end.

    Args:
        trajectory: The recorder whose trajectory gets the report (it must come before this one).
        discrete: The discrete episode from the same start and seed, for the goal comparison, or None.
    """

    def __init__(self, trajectory: TrajectoryRecorder, discrete: Trajectory | None = None) -> None:
        self.source = trajectory
        self.discrete = discrete
        self.scenario = None

    def start(self, episode: EpisodeStart) -> None:
        self.scenario = episode.scenario

    def finish(self, end: EpisodeEnd) -> None:
        from socialmdp.physical.report import physical_report

        self.source.trajectory.physical_report = physical_report(self.source.trajectory, self.scenario,
                                                                 self.discrete)
