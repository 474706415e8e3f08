"""A recorder that runs the freeze detector (`socialmdp.world.freezes`) on the episode it watches."""

from __future__ import annotations

from socialmdp.env.episode import EpisodeEnd, EpisodeStart, Recorder
from socialmdp.trajectory import StepRecord
from socialmdp.world.freezes import DEFAULT_K, Freeze, episode_freezes


class FreezeRecorder(Recorder):
    """Collects each step's state and actions and, at the end, the episode's freezes.

    Args:
        k: Consecutive frozen steps that make a freeze.

    Attributes:
        freezes: The `Freeze` runs found, set by `finish` (empty before); a run whose partner holds
            conflict, competition or coercion is blocking (`Freeze.category`).
    """

    def __init__(self, k: int = DEFAULT_K) -> None:
        self.k = k
        self.freezes: list[Freeze] = []
        self._states: list[tuple[int, ...]] = []
        self._actions: list[tuple[int, int]] = []

    def start(self, episode: EpisodeStart) -> None:
        self._scenario = episode.scenario
        self._states, self._actions, self.freezes = [], [], []

    def on_step(self, record: StepRecord) -> None:
        self._states.append(tuple(record.cells))
        self._actions.append(tuple(record.actions))

    def finish(self, end: EpisodeEnd) -> None:
        s = self._scenario
        self.freezes = episode_freezes(s.layout, (s.yellow.goal, s.red.goal), self._states, self._actions,
                                       end.final_cells, self.k, (s.yellow.social, s.red.social))

    def to_dict(self) -> list[dict[str, int | str]]:
        """The freezes as JSON-ready dicts (`Freeze.to_dict`)."""
        return [f.to_dict() for f in self.freezes]
