"""Behaviour signatures: what each interaction looks like on a trajectory, against its neutral counterpart.

The rules are written down, with their reasons, in docs/SIGNATURES.md; this module computes them. For a robot
``i`` with a social goal in a scenario, its *counterpart* is the same scenario (layout, goals, levels, seed,
settings, partner) with ``i``'s social goal set to neutral. A goal is a landmark and its objects, each
delivered beside the landmark. On both runs we measure, over the states after each step ``t = 1..T``, each
robot's distance from its own physical goal, the work left
(`socialmdp.inference.observers.goal_distances.work_left`: the undelivered objects' ways to beside the
landmark plus the robot's steps to the nearest of them; for one object, the paper's agent-centric "that
agent's distance from the goal"):

    D_own     = sum_t d_i(s_t, g_i)            D_partner = sum_t d_j(s_t, g_j)
    dD_own    = D_own(run) - D_own(counterpart)      < 0: i nearer its own goal than when neutral
    dD_partner = D_partner(run) - D_partner(counterpart)   < 0: the partner helped, > 0: set back

together with what a viewer sees: ``helps``, the pushes by ``i`` that bring an object of the partner's goal
nearer the partner's landmark, ``hinders``, those that take one farther, and ``blocks``, the partner's moves
that fail because ``i`` is in the way. The distance is parameter-free (it does not use rho, delta or the
reward's reading of d), so changing the reward does not change the yardstick.

Each (social goal of i, social goal of the partner, same or different goals, level of i) maps to an
`Expectation` read from the paper's Table I and its text (`expectation`): the sign of the partner effect
(help, hinder, or none), whether i's own goal weighs more than when neutral (coercion's ``+ r(g_i)``), and
whether i must abort (exchange with a partner who does not exchange). A robot's signature holds when its
measured effects have the expected signs (`judge`).
"""

from __future__ import annotations

import enum
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from socialmdp.inference.observers.goal_distances import N_ROBOTS, object_columns, object_ways, work_left
from socialmdp.inference.observers.observer import Episode
from socialmdp.rewards import AgentType, PhysicalGoal, RewardParams, SocialGoal
from socialmdp.world.grid import NOOP, neighbour_tables
from socialmdp.world.layout import AGENTS, Layout

S = SocialGoal


class Effect(enum.IntEnum):
    """The expected effect of a robot's social goal on its partner's progress, against its neutral run."""

    HINDER = -1
    NONE = 0
    HELP = 1


@dataclass(frozen=True)
class Expectation:
    """What Table I says robot i's behaviour should show.

    Attributes:
        partner: Help, hinder, or no requirement on the partner's progress.
        own: True where i's own goal enters its reward with more weight than a neutral robot's (coercion's
            ``r(g_i)`` rows): i must be at least as near its own goal as when neutral, and strictly nearer
            where nothing else is required of it.
        abort: True for exchange with a partner who does not exchange (Table I's "N/A", the text's "abort
            and pursue your own goal"): i must not be farther from its own goal than when neutral, beyond
            the cost of an attempt (`ABORT_SLACK`).
        as_neutral: True where the row substitutes nothing (gap 1 read as xi = 0: a competitor or coercer at
            level > 1 facing a partner with no social goal): i must neither help, hinder nor block the
            partner more often than when neutral.
        row: The Table I row the expectation comes from, for the report.
    """

    partner: Effect
    own: bool = False
    abort: bool = False
    row: str = ""
    as_neutral: bool = False


ABORT_SLACK = 0.1
"""An aborting exchanger's own goal distance may exceed its neutral run's by this share (an attempt costs)."""

# Table I, level > 1 column: the sign of R~_j in xi_ij and whether r(g_i) is added, per (xi_i, xi_j).
# "same" / "diff" mark the rows that depend on g_i = g~_j. Cooperation and conflict hold against any partner.
_LEVEL2_COMPETITION = {S.COOPERATION: Effect.HELP, S.CONFLICT: Effect.HINDER, S.COMPETITION: Effect.HINDER,
                       S.EXCHANGE: Effect.HELP}
_LEVEL2_COERCION = {S.COOPERATION: Effect.HELP, S.CONFLICT: Effect.HINDER, S.COERCION: Effect.HINDER,
                    S.EXCHANGE: Effect.HELP}


def expectation(social: SocialGoal, partner: SocialGoal, same_goal: bool, level: int,
                params: RewardParams = RewardParams()) -> Expectation:
    """The expected signature of a robot with ``social`` toward a partner with ``partner`` (Table I).

    At level 1 the robot assumes its partner has no social goal (the table's right column); at level > 1 a
    partner with no social goal gets what ``params.no_social_goal`` reads into gap 1 (docs/MODEL.md): no
    interaction (``"none"``, the default: the robot acts as when neutral) or the level-1 entry.

    Raises:
        ValueError: for a neutral robot (it has no signature) or a level below 1.
    """
    if social is S.NONE:
        raise ValueError("a neutral robot has no signature; it is the counterpart")
    if level < 1:
        raise ValueError(f"a level-0 robot is a plain MDP and has no social goal to show (level {level})")
    if social is S.COOPERATION:
        return Expectation(Effect.HELP, row="cooperation: +R~_j (any partner)")
    if social is S.CONFLICT:
        return Expectation(Effect.HINDER, row="conflict: -R~_j (any partner)")
    if social is S.EXCHANGE:
        if level > 1 and partner is S.EXCHANGE:
            return Expectation(Effect.HELP, row="exchange with an exchanger: n r(g~_j) + R~_j")
        return Expectation(Effect.NONE, abort=True, row="exchange with a non-exchanger: N/A, abort")
    social_partner = partner if level > 1 else S.NONE
    if level > 1 and partner is S.NONE and params.no_social_goal == "none":
        return Expectation(Effect.NONE, as_neutral=True,
                           row=f"{social.value} vs neutral at level > 1: xi = 0")
    if social is S.COMPETITION:
        if social_partner is S.COERCION:
            effect = Effect.HELP if same_goal else Effect.HINDER
        else:
            effect = _LEVEL2_COMPETITION.get(social_partner, Effect.HINDER)
        return Expectation(effect, row=f"competition vs {social_partner.value}")
    # coercion
    if social_partner is S.COMPETITION:
        if same_goal:
            return Expectation(Effect.HELP, row="coercion vs competition, same goal: +R~_j")
        return Expectation(Effect.HINDER, own=True, row="coercion vs competition, different goals")
    effect = _LEVEL2_COERCION.get(social_partner, Effect.NONE)
    return Expectation(effect, own=True, row=f"coercion vs {social_partner.value}: r(g_i)")


@dataclass(frozen=True)
class RobotMeasures:
    """One robot's progress on one run (sums over the states after each step).

    Attributes:
        own_distance: ``sum_t d_i(s_t, g_i)`` (d: `work_left`).
        partner_distance: ``sum_t d_j(s_t, g_j)``.
        helps: Pushes by this robot that bring an object of the partner's goal nearer the partner's landmark.
        hinders: Pushes by this robot that take one farther.
        own_delivered: The robot's goal is met at the end (every object of it beside its landmark).
        partner_delivered: The partner's goal is met at the end.
        blocks: Steps in which the partner's move failed because this robot was in the way (`blocks`).
    """

    own_distance: int
    partner_distance: int
    helps: int
    hinders: int
    own_delivered: bool
    partner_delivered: bool
    blocks: int = 0


def pushes(episode: Episode) -> list[tuple[int, int, int, int]]:
    """Every push of the episode as ``(t, robot, object index, cell the object entered)``.

    An object that moved between ``cells[t]`` and ``cells[t + 1]`` was pushed by the robot that now stands
    where the object stood.
    """
    cells = episode.cells
    objects = cells[:, N_ROBOTS:]
    moved = objects[1:] != objects[:-1]                                         # [T, O]
    by = (cells[1:, :N_ROBOTS, None] == objects[:-1, None, :]) & moved[:, None, :]  # [T, 2, O]
    found = np.argwhere(by.transpose(0, 2, 1))                                   # (t, o, k), in order
    return [(int(t), int(k), int(o), int(objects[t + 1, o])) for t, o, k in found]


def push_counts(episode: Episode, robot: int, goal: PhysicalGoal) -> tuple[int, int]:
    """``(toward, away)``: pushes by ``robot`` of an object of ``goal`` that shorten / lengthen its way to
    beside the goal's landmark (`object_ways`)."""
    if not goal.objects:
        return 0, 0
    ways = object_ways(episode.layout, goal, episode.cells)                     # [T + 1, O_g]
    objects = episode.cells[:, object_columns(episode.layout, goal)]
    pushed = (objects[1:] != objects[:-1]) & (episode.cells[1:, robot, None] == objects[:-1])  # [T, O_g]
    change = ways[1:] - ways[:-1]
    return int((pushed & (change < 0)).sum()), int((pushed & (change > 0)).sum())


def blocks(episode: Episode, robot: int) -> int:
    """Steps in which the partner's move failed because ``robot`` was in the way: the partner chose a move
    and stayed, and ``robot`` stood, before or after the step, on the cell it tried to enter or, where that
    cell held an object, on the cell beyond it (the push it tried)."""
    nb, nb_obj = neighbour_tables(episode.layout)
    cells, partner = episode.cells, 1 - robot
    action = episode.actions[:, partner]
    here = cells[:-1, partner]
    failed = (action != NOOP) & (cells[1:, partner] == here)
    target = nb[here, action]                                                    # [T], -1: off grid, blocked
    holds_object = (cells[:-1, N_ROBOTS:] == target[:, None]).any(axis=1)
    beyond = np.where(holds_object & (target >= 0), nb_obj[np.clip(target, 0, None), action], -1)
    entered = np.where(holds_object, beyond, target)
    in_way = (entered >= 0) & ((cells[:-1, robot] == entered) | (cells[1:, robot] == entered))
    return int((failed & in_way).sum())


def measure(episode: Episode, robot: int) -> RobotMeasures:
    """`RobotMeasures` of ``robot`` (0 yellow, 1 red) on an episode with known types."""
    if episode.truth is None:
        raise ValueError("the episode has no true types: signatures need the robots' goals")
    layout = episode.layout
    own, partner = episode.truth[robot].goal, episode.truth[1 - robot].goal
    after = episode.cells[1:]
    d_own = work_left(layout, own, robot, after)
    d_partner = work_left(layout, partner, 1 - robot, after)
    helps, hinders = push_counts(episode, robot, partner)
    final = episode.cells[-1:]
    own_met, partner_met = own.met(layout, final, robot)[0], partner.met(layout, final, 1 - robot)[0]
    return RobotMeasures(int(d_own.sum()), int(d_partner.sum()), helps, hinders, bool(own_met),
                         bool(partner_met), blocks(episode, robot))


@dataclass(frozen=True)
class Verdict:
    """A robot's signature on one scenario, against its counterpart.

    Attributes:
        label: The scenario's label (its paper number, or layout and number).
        robot: ``"yellow"`` or ``"red"``.
        social: The robot's social goal.
        partner: The partner's social goal.
        level: The robot's level.
        same_goal: Whether both robots want the same thing.
        expected: What Table I says should show.
        d_own: ``D_own(run) - D_own(counterpart)``.
        d_partner: ``D_partner(run) - D_partner(counterpart)``.
        helps: Pushes toward the partner's landmark on the run (counterpart's in ``helps_neutral``).
        hinders: Pushes away from it on the run.
        helps_neutral: ``helps`` on the counterpart.
        hinders_neutral: ``hinders`` on the counterpart.
        identical: The run and its counterpart are the same trajectory.
        holds: The signature holds.
        failed: The rules that fail (`failed_rules`), empty when it holds.
        blocks: The partner's moves that failed because the robot was in the way, on the run.
        blocks_neutral: ``blocks`` on the counterpart.
    """

    label: str
    robot: str
    social: SocialGoal
    partner: SocialGoal
    level: int
    same_goal: bool
    expected: Expectation
    d_own: int
    d_partner: int
    helps: int
    hinders: int
    helps_neutral: int
    hinders_neutral: int
    identical: bool
    holds: bool
    failed: tuple[str, ...] = ()
    blocks: int = 0
    blocks_neutral: int = 0

    @property
    def why_not(self) -> str:
        """Why the signature fails, in a few words ("" when it holds): the robot acts as when neutral, or
        per failed rule what it did instead (e.g. "set the partner back" where help was expected)."""
        if self.holds:
            return ""
        if self.identical:
            return "acts as when neutral"
        words = {"help": "set the partner back" if self.d_partner > 0 else "no help",
                 "hinder": "helped the partner" if self.d_partner < 0 else "no hindrance",
                 "own": "own goal farther" if self.d_own > 0 else "own goal no nearer",
                 "abort": "gave up its own goal",
                 "as-neutral": "pushed for or against the partner"}
        return "; ".join(words[rule] for rule in self.failed)

    @property
    def acts_visibly(self) -> bool:
        """Does the robot do its interaction's visible act (`VISIBLE_ACTS`) at least once (True for the
        interactions without one)? With one goal for both robots a push of the shared object toward the
        shared landmark is the robot's own pursuit, not an act toward the other, so it never counts (an
        exchange of the same goal never shows)."""
        act = VISIBLE_ACTS.get(self.social)
        return act is None or (getattr(self, act) > 0 and not self.same_goal)

    @property
    def shown(self) -> bool:
        """What a stimulus needs of the robot: its signature holds and it does its visible act."""
        return self.holds and self.acts_visibly


#: Acts a viewer must see from a robot, beyond its signature, where the interaction is defined by them: an
#: exchange is each robot moving an object of the other's goal toward the other's landmark (issue 9), a push
#: counted in ``helps`` (with different goals: `Verdict.acts_visibly`). The signature's help may hold by the
#: partner's distance alone (stepping out of its way, clearing another object), which shows no exchange.
#: Used by the stimulus selection and the report of mutual exchanges (`mutual_exchanges`).
VISIBLE_ACTS = {S.EXCHANGE: "helps"}


def mutual_exchanges(found: Sequence[Verdict]) -> tuple[list[str], list[str]]:
    """``(cases in which both robots exchange, those of them in which each pushes an object of the other's
    goal toward the other's landmark)``, by case label in first-seen order."""
    robots: dict[str, list[Verdict]] = {}
    for v in found:
        robots.setdefault(v.label, []).append(v)
    both = [label for label, vs in robots.items() if len(vs) == 2 and all(v.social is S.EXCHANGE for v in vs)]
    return both, [label for label in both if all(v.acts_visibly for v in robots[label])]


def failed_rules(expected: Expectation, run: RobotMeasures, neutral: RobotMeasures) -> tuple[str, ...]:
    """Which of the rules below fail: ``"help"``, ``"hinder"``, ``"own"``, ``"abort"``, ``"as-neutral"``
    (docs/SIGNATURES.md
    states the same rules; empty when the signature holds).

    - help: the partner is nearer its goal over the episode (``dD_partner < 0``), or the robot pushed
      objects of the partner's goal toward its landmark more often than when neutral, never more often away;
    - hinder: the partner is farther (``dD_partner > 0``), or the robot pushed an object of the partner's
      goal away, or blocked the partner, more often than when neutral;
    - own (coercion): ``dD_own <= 0``, and ``dD_own < 0`` where nothing is required of the partner effect;
    - abort (exchange with a non-exchanger): ``D_own <= (1 + ABORT_SLACK) D_own(counterpart)``;
    - as-neutral (a row that substitutes nothing): no more helping, hindering or blocking pushes than when
      neutral.
    """
    d_partner = run.partner_distance - neutral.partner_distance
    d_own = run.own_distance - neutral.own_distance
    rules = {
        "help": expected.partner is not Effect.HELP
        or d_partner < 0 or (run.helps > neutral.helps and run.hinders <= neutral.hinders),
        "hinder": expected.partner is not Effect.HINDER or d_partner > 0 or run.hinders > neutral.hinders
        or run.blocks > neutral.blocks,
        "own": not expected.own or (d_own <= 0 and (d_own < 0 or expected.partner is not Effect.NONE)),
        "abort": not expected.abort or run.own_distance <= (1 + ABORT_SLACK) * neutral.own_distance,
        "as-neutral": not expected.as_neutral
        or (run.helps <= neutral.helps and run.hinders <= neutral.hinders and run.blocks <= neutral.blocks),
    }
    return tuple(name for name, ok in rules.items() if not ok)


def judge(expected: Expectation, run: RobotMeasures, neutral: RobotMeasures) -> bool:
    """Whether measured effects have the expected signs: no rule of `failed_rules` fails."""
    return not failed_rules(expected, run, neutral)


# ----- which runs a set of scenarios needs -------------------------------------------------------------
def neutral_counterpart(yellow: AgentType, red: AgentType, robot: int) -> tuple[AgentType, AgentType]:
    """The types of the counterpart run of ``robot``: its social goal set to neutral."""
    types = [yellow, red]
    types[robot] = replace(types[robot], social=S.NONE)
    return types[0], types[1]


@dataclass(frozen=True)
class RunKey:
    """What makes two runs the same: layout, both types, both levels (the settings are shared by a batch)."""

    layout: Layout
    yellow: AgentType
    red: AgentType
    levels: tuple[int, int]


def runs_needed(cases: Iterable[RunKey]) -> list[RunKey]:
    """Every case and the neutral counterpart of each of its social robots, each once, in first-seen order."""
    out: dict[RunKey, None] = {}
    for case in cases:
        out.setdefault(case)
        for robot, t in enumerate((case.yellow, case.red)):
            if t.social is not S.NONE and case.levels[robot] >= 1:
                y, r = neutral_counterpart(case.yellow, case.red, robot)
                out.setdefault(RunKey(case.layout, y, r, case.levels))
    return list(out)


def verdicts(cases: Sequence[tuple[str, RunKey]], episodes: Mapping[RunKey, Episode],
             params: RewardParams = RewardParams()) -> list[Verdict]:
    """The verdict of every social robot (level >= 1) of every labelled case, from the runs' episodes, with
    the expectations of the reward constants ``params`` the runs were made with."""
    out = []
    for label, case in cases:
        run = episodes[case]
        types = (case.yellow, case.red)
        for robot, t in enumerate(types):
            if t.social is S.NONE or case.levels[robot] < 1:
                continue
            y, r = neutral_counterpart(case.yellow, case.red, robot)
            neutral_ep = episodes[RunKey(case.layout, y, r, case.levels)]
            same = types[0].goal == types[1].goal
            exp = expectation(t.social, types[1 - robot].social, same, case.levels[robot], params)
            m, m0 = measure(run, robot), measure(neutral_ep, robot)
            out.append(Verdict(
                label=label, robot=AGENTS[robot], social=t.social, partner=types[1 - robot].social,
                level=case.levels[robot], same_goal=same, expected=exp,
                d_own=m.own_distance - m0.own_distance, d_partner=m.partner_distance - m0.partner_distance,
                helps=m.helps, hinders=m.hinders, helps_neutral=m0.helps, hinders_neutral=m0.hinders,
                identical=run.behaviour_key == neutral_ep.behaviour_key, holds=judge(exp, m, m0),
                failed=failed_rules(exp, m, m0), blocks=m.blocks, blocks_neutral=m0.blocks))
    return out


def rates(found: Sequence[Verdict]) -> dict[str, tuple[int, int]]:
    """Per interaction (and ``"all"``): ``(robots whose signature holds, robots holding it)``."""
    out: dict[str, tuple[int, int]] = {}
    for v in found:
        for key in (v.social.value, "all"):
            ok, n = out.get(key, (0, 0))
            out[key] = (ok + int(v.holds), n + 1)
    order = [s.value for s in SocialGoal if s is not S.NONE] + ["all"]
    return {k: out[k] for k in order if k in out}


def distinct_trajectories(episodes: Iterable[Episode]) -> int:
    """How many of the episodes differ in cells or actions from every other."""
    return len({ep.behaviour_key for ep in episodes})


def shared_trajectories(labelled: Iterable[tuple[str, Episode]]) -> list[tuple[str, ...]]:
    """The groups of labels whose episodes are the same trajectory (cells and actions), each group in
    first-seen order, groups by their first label; labels with a trajectory of their own are left out.
    Two stimuli in one group are the same video under different labels."""
    groups: dict[bytes, list[str]] = {}
    for label, ep in labelled:
        groups.setdefault(ep.behaviour_key, []).append(label)
    return [tuple(g) for g in groups.values() if len(g) > 1]
