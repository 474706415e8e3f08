"""The one episode loop: policies choose, a World carries the joint action out, recorders keep what happened.

Each discrete step of `run_episode`:

1. every policy `act`s on the same `Situation` (layout, current cells, step index). Social MDP robots share
   one state graph and `NestedPlanner` per step (`socialmdp.planning.agent.StatePlanners`), so every MDP
   they have in common is solved once; a state the episode comes back to (robots that wait or pace) reuses
   its planner from a recent step;
2. the World (`GridWorld` or `MujocoWorld`) `step`s with both actions and reaches the next state (the joint
   transition, or MuJoCo driven by controllers and discretised back to cells);
3. each policy `observe`s the other's action (Eq. 5-6 for a Social MDP robot);
4. every recorder gets the step's `StepRecord` (with the typed `PhysicalStep` of a MuJoCo world).

The loop ends when the World has no agent left: truncated at the episode's step count, or terminated
(MuJoCo diverged). Recorders get ``start`` before the World resets (so that a video recorder sees frame 0),
``on_frame`` for every frame a MuJoCo world takes, ``on_step`` per step and ``finish`` at the end.
"""

from __future__ import annotations

import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from socialmdp.planning.agent import SocialAgent, StatePlanners
from socialmdp.planning.nested import NestedPlanner, PlannerConfig
from socialmdp.trajectory import StepRecord
from socialmdp.world.layout import AGENTS, Layout

if TYPE_CHECKING:
    from socialmdp.env.world import SocialWorld
    from socialmdp.scenarios import Scenario


class Situation:
    """What the policies see when they choose one step's actions.

    Attributes:
        layout: The world.
        cells: The current state ``(yellow, red, *objects)``.
        t: The step index.
        planners: The state's `StatePlanners` (built on first use, shared by every Social MDP robot).

    Args:
        recent: The episode's planners of its last states (`StatePlanners`; `run_episode` passes one
            across steps). None builds every planner afresh.
    """

    def __init__(self, layout: Layout, cells: tuple[int, ...], t: int,
                 recent: OrderedDict[tuple, NestedPlanner] | None = None) -> None:
        self.layout = layout
        self.cells = tuple(int(c) for c in cells)
        self.t = t
        self.planners = StatePlanners(layout, self.cells, recent)

    def planner(self, config: PlannerConfig) -> NestedPlanner:
        """The step's `NestedPlanner` with ``config`` (`StatePlanners.planner`)."""
        return self.planners.planner(config)

    @property
    def graph_seconds(self) -> float:
        """Seconds spent building the shared state graph (0 if no policy asked for a planner, or the
        planner was reused)."""
        return self.planners.graph_seconds

    @property
    def graph_states(self) -> int:
        """That graph's size."""
        return self.planners.graph_states


@runtime_checkable
class Policy(Protocol):
    """Anything that plays one robot: a Social MDP robot, a scripted policy, an outside RL policy.

    Attributes:
        name: ``"yellow"`` or ``"red"``.
        belief: Its posterior over the other's type (`socialmdp.planning.agent.Belief`), or None.
    """

    name: str
    belief: Any

    def act(self, situation: Situation) -> int:
        """The action index (``socialmdp.world.grid.ACTIONS``) to take in ``situation``."""

    def observe(self, other_action: int) -> None:
        """Sees the other robot's action of the step just taken."""


@dataclass
class SocialPolicy:
    """A `SocialAgent` as a `Policy`: it plans on the step's shared planner."""

    agent: SocialAgent

    @property
    def name(self) -> str:
        return self.agent.name

    @property
    def belief(self):
        return self.agent.belief

    def act(self, situation: Situation) -> int:
        return self.agent.act(situation.planner(self.agent.config))

    def observe(self, other_action: int) -> None:
        self.agent.observe(other_action)


def as_policy(player: Policy | SocialAgent) -> Policy:
    """A `SocialAgent` wrapped as a `SocialPolicy`; any other `Policy` as it is."""
    return SocialPolicy(player) if isinstance(player, SocialAgent) else player


@dataclass(frozen=True)
class Decision:
    """Both robots' actions at one state, and what the decision cost.

    Attributes:
        actions: ``(yellow, red)`` action indices.
        seconds: Per robot, seconds its choice took (building the shared graph excluded).
        graph_seconds: Seconds spent building the shared state graph.
        graph_states: Its size.
    """

    actions: tuple[int, int]
    seconds: tuple[float, float]
    graph_seconds: float
    graph_states: int


def decide(policies: Sequence[Policy], situation: Situation) -> Decision:
    """Both policies choose at ``situation`` (beliefs are not updated)."""
    actions, seconds = [], []
    for policy in policies:
        built = situation.graph_seconds
        s = time.perf_counter()
        actions.append(int(policy.act(situation)))
        seconds.append(time.perf_counter() - s - (situation.graph_seconds - built))
    return Decision((actions[0], actions[1]), (seconds[0], seconds[1]), situation.graph_seconds,
                    situation.graph_states)


def observe(policies: Sequence[Policy], actions: tuple[int, int]) -> None:
    """Each robot scores the other's action against its predictions (Eq. 5-6)."""
    policies[0].observe(actions[1])
    policies[1].observe(actions[0])


@dataclass(frozen=True)
class EpisodeStart:
    """What recorders are told when an episode starts.

    Attributes:
        scenario: What runs.
        policies: ``(yellow, red)``.
        world: The World (before its reset).
        steps: The episode's length in discrete steps.
    """

    scenario: Scenario
    policies: tuple[Policy, Policy]
    world: SocialWorld
    steps: int


@dataclass(frozen=True)
class EpisodeEnd:
    """What recorders are told when an episode ends.

    Attributes:
        steps: Steps taken.
        final_cells: The state after the last step (the last good one when MuJoCo diverged).
        ended: ``"steps"`` (ran every step) or ``"diverged"``.
        world: The World.
    """

    steps: int
    final_cells: tuple[int, ...]
    ended: str
    world: SocialWorld


class Recorder:
    """Keeps something of an episode (a trajectory, a report, a video). Override what you need."""

    def start(self, episode: EpisodeStart) -> None:
        """Before the World resets."""

    def on_frame(self, frame: Any) -> None:
        """A frame of a MuJoCo world (`socialmdp.physical.episode.Frame`): model, data, index, time, step."""

    def on_step(self, record: StepRecord) -> None:
        """After each step."""

    def finish(self, end: EpisodeEnd) -> None:
        """After the last step."""


@dataclass
class EpisodeResult:
    """What `run_episode` returns (the recorders hold the rest).

    Attributes:
        records: One `StepRecord` per step.
        final_cells: The state at the end.
        ended: ``"steps"`` or ``"diverged"``.
    """

    records: list[StepRecord] = field(default_factory=list)
    final_cells: tuple[int, ...] = ()
    ended: str = "steps"


def run_episode(scenario: Scenario, agents: Sequence[Policy | SocialAgent], world: SocialWorld,
                recorders: Sequence[Recorder] = ()) -> EpisodeResult:
    """Runs one episode of ``scenario`` in ``world`` (see the module docstring).

    Args:
        scenario: What runs (its layout must be the world's).
        agents: ``(yellow, red)``: `SocialAgent`s or any `Policy`.
        world: A `GridWorld` or `MujocoWorld` of the scenario; its step count is the episode's length.
        recorders: Told of the start, every frame and step, and the end, in this order.

    Returns:
        The step records, the final state and how the episode ended.
    """
    policies = tuple(as_policy(a) for a in agents)
    if tuple(p.name for p in policies) != AGENTS:
        raise ValueError(f"agents must be {AGENTS} in this order, got {tuple(p.name for p in policies)}")
    start = EpisodeStart(scenario, (policies[0], policies[1]), world, world.max_steps)
    for r in recorders:
        r.start(start)
    world.frame_listeners = [r.on_frame for r in recorders]
    try:
        world.reset()
        result = EpisodeResult()
        recent: OrderedDict[tuple, NestedPlanner] = OrderedDict()
        while world.agents:
            cells = world.cells
            situation = Situation(world.layout, cells, world.t, recent)
            decision = decide(policies, situation)
            world.step(dict(zip(AGENTS, decision.actions, strict=True)))
            observe(policies, decision.actions)
            record = StepRecord.make(situation.t, cells, decision, policies, world.last_physical)
            result.records.append(record)
            for r in recorders:
                r.on_step(record)
        result.final_cells = world.cells
        result.ended = world.ended
    finally:
        world.frame_listeners = []
    end = EpisodeEnd(len(result.records), result.final_cells, result.ended, world)
    for r in recorders:
        r.finish(end)
    return result
