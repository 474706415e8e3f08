"""The observer interface: an observed episode in, per-step posteriors over both robots' goals out.

Shape convention of every observer (T = number of steps, G = number of physical goals):

    episode.cells[t]          state before step t            int   [T + 1, E]  (row T: final state)
    episode.actions[t]        (yellow, red) actions of step t int  [T, 2]
    posterior.social[t, k]    P(social goal of robot k)      float [T + 1, 2, 6]  (order `SOCIALS`)
    posterior.goal[t, k]      P(physical goal of robot k)    float [T + 1, 2, G]  (order `posterior.goals`)

Row 0 is the prior (uniform, before any step); row t + 1 is the posterior after seeing step t
(``cells[t] -> actions[t] -> cells[t + 1]``). Robot index 0 is yellow, 1 is red.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from socialmdp.rewards import SOCIAL_GOALS, AgentType, PhysicalGoal, SocialGoal, goal_space
from socialmdp.world.grid import ACTIONS, action_index
from socialmdp.world.layout import AGENTS, Layout, builtin_layout, parse_layout

SOCIALS: tuple[SocialGoal, ...] = SOCIAL_GOALS
"""Social goal order of every posterior: neutral, cooperation, conflict, competition, coercion, exchange."""
SOCIAL_NAMES: tuple[str, ...] = tuple(s.value for s in SOCIALS)
INTERACTIONS: tuple[SocialGoal, ...] = tuple(s for s in SOCIALS if s is not SocialGoal.NONE)
"""The five interactions scored in Table II (neutral is reported apart)."""


@dataclass(frozen=True)
class Episode:
    """What an observer sees: the states and both robots' actions, step by step.

    Attributes:
        layout: The world.
        cells: Int array ``[T + 1, E]``; ``cells[t]`` is the state before step ``t``, the last
            row the final state. For physical runs these are the discretised cells.
        actions: Int array ``[T, 2]`` of ``(yellow, red)`` action indices.
        truth: The robots' true types ``(yellow, red)`` when known (for scoring), else None.
        scenario: The paper's scenario number (0 if none).
        levels: The robots' true reasoning levels, when known.
        planner: The planner settings that made it, as the trajectory JSON records them
            (``settings.planner``), when it does.
    """

    layout: Layout
    cells: np.ndarray
    actions: np.ndarray
    truth: tuple[AgentType, AgentType] | None = None
    scenario: int = 0
    levels: tuple[int, int] | None = None
    planner: dict[str, Any] | None = field(default=None, compare=False, hash=False)

    def __post_init__(self) -> None:
        T = self.actions.shape[0]
        if self.actions.ndim != 2 or self.actions.shape[1] != 2:
            raise ValueError(f"actions must be [T, 2], got shape {self.actions.shape}")
        if self.cells.shape != (T + 1, self.layout.n_entities):
            raise ValueError(f"cells must be [T + 1, E] = [{T + 1}, {self.layout.n_entities}], "
                             f"got {self.cells.shape}")

    @property
    def n_steps(self) -> int:
        return int(self.actions.shape[0])

    @property
    def behaviour_key(self) -> bytes:
        """Equal for two episodes exactly when their cells and actions are equal at every step."""
        return self.cells.tobytes() + b"|" + self.actions.tobytes()

    @classmethod
    def from_trajectory(cls, traj: Any, layout: Layout) -> Episode:
        """An episode from an in-memory `socialmdp.trajectory.Trajectory` run on ``layout``."""
        cells = [s.cells for s in traj.steps] + [tuple(traj.final_cells)]
        actions = np.array([s.actions for s in traj.steps], dtype=np.int64).reshape(-1, 2)
        return cls(layout, np.array(cells, dtype=np.int64), actions, _truth(traj.scenario),
                   int(traj.scenario.get("number", 0)), _levels(traj.scenario))

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Episode:
        """An episode from a trajectory JSON document (``Trajectory.to_dict()``, discrete or physical).

        Raises:
            ValueError: naming the missing key or an unknown entity / action.
        """
        for key in ("schema_version", "layout", "entities", "steps", "final_cells"):
            if key not in data:
                raise ValueError(f"trajectory JSON has no {key!r} field")
        layout = _layout_of(data["layout"])
        names = list(layout.entity_names)
        if list(data["entities"]) != names:
            raise ValueError(f"trajectory entities {data['entities']} do not match layout {names}")

        def cells_of(d: dict[str, list[int]]) -> list[int]:
            missing = [n for n in names if n not in d]
            if missing:
                raise ValueError(f"trajectory step has no cell for {missing[0]!r}")
            return [layout.cell(*d[n]) for n in names]

        cells = [cells_of(s["cells"]) for s in data["steps"]] + [cells_of(data["final_cells"])]
        actions = [[action_index(s["actions"][a]) for a in AGENTS] for s in data["steps"]]
        scen = data.get("scenario", {})
        return cls(layout, np.array(cells, dtype=np.int64), np.array(actions, dtype=np.int64).reshape(-1, 2),
                   _truth(scen), int(scen.get("number", 0) or 0), _levels(scen),
                   (data.get("settings") or {}).get("planner"))


def _truth(scen: dict[str, Any]) -> tuple[AgentType, AgentType] | None:
    try:
        return tuple(AgentType(PhysicalGoal.parse(scen[a]["goal"]), SocialGoal.parse(scen[a]["social"]))
                     for a in AGENTS)                                                   # type: ignore
    except (KeyError, TypeError):
        return None


def _levels(scen: dict[str, Any]) -> tuple[int, int] | None:
    try:
        return (int(scen["yellow"]["level"]), int(scen["red"]["level"]))
    except (KeyError, TypeError):
        return None


def _layout_of(d: dict[str, Any]) -> Layout:
    """The layout of a trajectory: the built-in of that name if its start map matches, else the map.

    The JSON map is ``Layout.render()`` of the start state: landmarks in lower case (hidden when
    an entity starts on one), so a non built-in map is parsed with its landmarks upper-cased.
    """
    lines = list(d.get("map", []))
    name = d.get("name", "layout")
    margin = int(d.get("object_margin", 0))             # `Layout.object_margin`; absent in older files
    try:
        lay = builtin_layout(name)
        if lay.render().splitlines() == lines and margin == 0:
            return lay
    except ValueError:
        pass
    if not lines:
        raise ValueError(f"trajectory layout {name!r} is not built in and has no map")
    return parse_layout("\n".join(line.replace("t", "T").replace("c", "C") for line in lines), name=name,
                        object_margin=margin)


@dataclass(frozen=True)
class Posterior:
    """One observer's per-step beliefs about both robots (shapes in the module docstring).

    Attributes:
        observer: The observer's name.
        social: ``[T + 1, 2, 6]`` social-goal distributions, order `SOCIALS`.
        goal: ``[T + 1, 2, G]`` physical-goal distributions, order ``goals``.
        goals: The G physical goals.
    """

    observer: str
    social: np.ndarray
    goal: np.ndarray
    goals: tuple[PhysicalGoal, ...]

    def __post_init__(self) -> None:
        for name, arr, n in (("social", self.social, len(SOCIALS)), ("goal", self.goal, len(self.goals))):
            if arr.ndim != 3 or arr.shape[1:] != (2, n):
                raise ValueError(f"{self.observer}: {name} must be [T + 1, 2, {n}], got {arr.shape}")
            if not np.all(np.isfinite(arr)) or np.any(arr < 0):
                raise ValueError(f"{self.observer}: {name} has negative or non-finite entries")
            bad = np.argwhere(np.abs(arr.sum(axis=2) - 1.0) > 1e-6)
            if bad.size:
                t, k = bad[0]
                raise ValueError(f"{self.observer}: {name}[{t}, {AGENTS[k]}] sums to {arr[t, k].sum():.6f}")

    @property
    def n_steps(self) -> int:
        return self.social.shape[0] - 1


class Observer(ABC):
    """A third party that watches both robots and keeps, step by step, a posterior over each one's goals.

    Subclasses implement `reset` and `update`; `observe` runs them over a whole episode. An
    observer keeps state between `reset` and the end of an episode, so that several observers
    can walk one episode in lockstep (`observe_all`) and share work (e.g. one planner per state).
    """

    name: str = "observer"

    @abstractmethod
    def reset(self, episode: Episode) -> tuple[np.ndarray, np.ndarray]:
        """Start an episode; return the prior ``(social [2, 6], goal [2, G])``."""

    @abstractmethod
    def update(self, t: int) -> tuple[np.ndarray, np.ndarray]:
        """See step ``t``; return the posterior ``(social [2, 6], goal [2, G])`` after it."""

    def goals_for(self, episode: Episode) -> tuple[PhysicalGoal, ...]:
        """The physical goals considered: `episode_goals`."""
        return episode_goals(episode)

    def observe(self, episode: Episode) -> Posterior:
        """Posteriors at every step of ``episode``."""
        return observe_all([self], episode)[self.name]


def observe_all(observers: list[Observer], episode: Episode) -> dict[str, Posterior]:
    """Run several observers over one episode in lockstep (step-major, so shared caches hit).

    Returns:
        ``{observer.name: Posterior}``.
    """
    names = [o.name for o in observers]
    if len(set(names)) != len(names):
        raise ValueError(f"observer names must be distinct, got {names}")
    rows: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {o.name: [o.reset(episode)] for o in observers}
    for t in range(episode.n_steps):
        for o in observers:
            rows[o.name].append(o.update(t))
    return {o.name: Posterior(o.name, np.stack([r[0] for r in rows[o.name]]),
                              np.stack([r[1] for r in rows[o.name]]), o.goals_for(episode))
            for o in observers}


def episode_goals(episode: Episode) -> tuple[PhysicalGoal, ...]:
    """The physical goals an observer of ``episode`` considers: `goal_space` of its layout and its robots'
    true goals (the paper's landmark goals, or every object goal where the robots pursue object goals)."""
    truth = () if episode.truth is None else tuple(t.goal for t in episode.truth)
    return goal_space(episode.layout, truth)


def uniform_prior(n_goals: int) -> tuple[np.ndarray, np.ndarray]:
    """The t = 0 row: ``(social [2, 6], goal [2, G])``, both uniform."""
    return np.full((2, len(SOCIALS)), 1.0 / len(SOCIALS)), np.full((2, n_goals), 1.0 / n_goals)


__all__ = ["ACTIONS", "Episode", "INTERACTIONS", "Observer", "Posterior", "SOCIALS", "SOCIAL_NAMES",
           "episode_goals", "observe_all", "uniform_prior"]
