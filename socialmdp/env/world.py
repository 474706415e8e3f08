"""What the grid world and the MuJoCo world share: a PettingZoo ``ParallelEnv`` over one scenario.

Agents ``yellow`` and ``red``; actions ``Discrete(5)`` (no-op, up, down, left, right:
``socialmdp.world.grid.ACTIONS``); the observation of each agent is every entity's cell,
``[yellow, red, *objects]`` (``MultiDiscrete([n_cells] * E)``); each robot's reward is its own level
reward of Table I (Eq. 2, ``socialmdp.rewards.level_reward``) with the other robot's true type as the
estimate, evaluated on the state reached: ``R_i = sum_k w_k r(g_k, s') + kappa_y c(a_y) + kappa_r c(a_r)``.
Episodes are truncated after the scenario's step count (or ``Settings.steps``); they terminate when the
work is over in a scenario that runs until done (the paper's 72: both goals met, or what is left beyond
reach), and a MuJoCo world also when the simulation diverges. Subclasses implement `_start` and `_transition`.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from socialmdp.rewards import action_costs, level_reward, physical_reward
from socialmdp.scenarios import Scenario
from socialmdp.settings import DEFAULT_SETTINGS, Settings
from socialmdp.world.grid import N_ACTIONS
from socialmdp.world.layout import AGENTS


class SocialWorld(ParallelEnv):
    """A scenario as a PettingZoo parallel environment (see the module docstring).

    Attributes:
        scenario: What runs.
        settings: The settings (planner constants for the rewards; physics and render for MuJoCo).
        layout: ``scenario.layout``.
        max_steps: Steps until truncation.
        cells: The current state ``(yellow, red, *objects)``.
        t: Steps taken since the reset.
        ended: ``"steps"`` (ran every step), ``"done"`` (both goals met, `Scenario.until_done`),
            ``"impossible"`` (what is left of them beyond reach) or, in MuJoCo, ``"diverged"``.
        last_physical: The last step's `socialmdp.trajectory.PhysicalStep` (None in the grid world).
        frame_listeners: Called with every frame a MuJoCo world takes (`run_episode` sets them).
    """

    metadata = {"name": "socialmdp", "render_modes": ["rgb_array"], "is_parallelizable": True}
    possible_agents = list(AGENTS)

    def __init__(self, scenario: Scenario, settings: Settings = DEFAULT_SETTINGS,
                 render_mode: str | None = None) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode={render_mode!r} is not one of None, 'rgb_array'")
        self.scenario = scenario
        self.settings = settings
        self.layout = scenario.layout
        self.render_mode = render_mode
        self.max_steps = settings.episode_steps(scenario.steps)
        types = (scenario.yellow, scenario.red)
        params = settings.planner.params
        self._rewards = tuple(level_reward(scenario.levels[k], k, types[k], types[1 - k], params)
                              for k in range(2))
        self._costs = action_costs(params)
        self.agents: list[str] = []
        self.cells: tuple[int, ...] = self.layout.initial_cells()
        self.t = 0
        self.ended = "steps"
        self.last_physical = None
        self.frame_listeners: list[Callable[[Any], None]] = []

    @functools.cache  # noqa: B019  (PettingZoo wants the same space object every call)
    def observation_space(self, agent: str) -> spaces.MultiDiscrete:
        return spaces.MultiDiscrete([self.layout.n_cells] * self.layout.n_entities, seed=None)

    @functools.cache  # noqa: B019
    def action_space(self, agent: str) -> spaces.Discrete:
        return spaces.Discrete(N_ACTIONS)

    def _observations(self) -> dict[str, np.ndarray]:
        obs = np.asarray(self.cells, dtype=np.int64)
        return {a: obs.copy() for a in self.agents}

    def _infos(self) -> dict[str, dict[str, Any]]:
        return {a: {"t": self.t} for a in self.agents}

    def reward(self, cells: tuple[int, ...], actions: tuple[int, int]) -> dict[str, float]:
        """Each robot's level reward for reaching ``cells`` with ``actions`` (module docstring)."""
        state = np.asarray(cells, dtype=np.int64)[None]
        out = {}
        for name, lr in zip(AGENTS, self._rewards, strict=True):
            value = sum(w * float(physical_reward(self.layout, g, k, state, self.settings.planner.params)[0])
                        for k, g, w in lr.goal_terms)
            value += sum(kappa * float(self._costs[a])
                         for kappa, a in zip(lr.cost_weights, actions, strict=True))
            out[name] = float(value)
        return out

    def reset(self, seed: int | None = None, options: Mapping[str, Any] | None = None):
        """Back to the scenario's start. The worlds are deterministic: ``seed`` seeds the action spaces."""
        if seed is not None:
            for k, agent in enumerate(AGENTS):
                self.action_space(agent).seed(seed + k)
        self.agents = list(AGENTS)
        self.t = 0
        self.ended = "steps"
        self.last_physical = None
        self.cells = self._start()
        return self._observations(), self._infos()

    def step(self, actions: Mapping[str, int]):
        """Carries out both robots' actions (a missing or finished robot does a no-op)."""
        if not self.agents:
            raise RuntimeError("step() after the episode ended: call reset()")
        joint = tuple(int(actions.get(a, 0)) for a in AGENTS)
        for a in joint:
            if not 0 <= a < N_ACTIONS:
                raise ValueError(f"action {a} is not in 0..{N_ACTIONS - 1}")
        nxt = self._transition(self.cells, (joint[0], joint[1]))
        live = list(self.agents)
        self.t += 1
        diverged = nxt is None
        if diverged:
            self.ended = "diverged"
        else:
            self.cells = nxt
        rewards = dict.fromkeys(live, 0.0) if diverged else self.reward(self.cells, (joint[0], joint[1]))
        terminated = diverged or (self.scenario.until_done and self.scenario.work_over(
            self.cells, whole_goals=self.settings.planner.params.whole_goals))
        if terminated and not diverged:
            self.ended = "done" if self.scenario.goals_met(self.cells) else "impossible"
        truncated = not terminated and self.t >= self.max_steps
        obs, infos = self._observations(), self._infos()
        terms = dict.fromkeys(live, terminated)
        truncs = dict.fromkeys(live, truncated)
        if terminated or truncated:
            self.agents = []
        return obs, {a: rewards[a] for a in live}, terms, truncs, infos

    def physical_record(self) -> dict[str, Any] | None:
        """The physical settings a trajectory records (None for a world without physics)."""
        return None

    @property
    def frames(self) -> list[dict[str, Any]]:
        """Pose records of the frames taken so far (none without physics)."""
        return []

    @property
    def sim_time(self) -> float:
        """Simulated seconds since the reset (0 without physics)."""
        return 0.0

    def _start(self) -> tuple[int, ...]:
        """Resets the world's own state; returns the start cells."""
        raise NotImplementedError

    def _transition(self, cells: tuple[int, ...], actions: tuple[int, int]) -> tuple[int, ...] | None:
        """The next cells, or None when the world can no longer say (MuJoCo diverged)."""
        raise NotImplementedError
