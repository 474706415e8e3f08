"""Stimuli that show their labels: for each interaction, a scenario whose trajectory shows it.

A stimulus labelled with an interaction must show that interaction (docs/SIGNATURES.md). The model does
not make every scenario show its robots' social goals (docs/research/2026-12-16-issue9-interactions.md), so a
study's stimuli are *selected*, by the same check `socialmdp check` applies to a rendered set, before
anything is rendered (rendering is the slow part). The selection leaves the model alone: it says which
scenarios show what, and the model's rates stay what `socialmdp signatures` reports.

The rule (set before it was run on the paper's scenarios; docs/SIGNATURES.md, "Selecting stimuli"):

- the **candidates** of an interaction are the scenarios in which every social robot holds that
  interaction and the other, if any, is neutral, so that the video is about one interaction only.
  Scenarios in which both robots hold it come first, then those with one, each group in the given
  order. An exchange needs both robots: a lone exchanger aborts and acts as a neutral robot would,
  which is no exchange to show. "neutral" has one kind of candidate, both robots neutral;
- interactions are chosen in the order asked; for each, the first candidate whose every social robot's
  signature holds over the episode (for an exchange, each exchanger also pushes an object of the other's
  goal toward the other's landmark at least once: `Verdict.shown`), and whose trajectory differs from every
  scenario chosen before, is taken (`Choice.shows`). When none does, the first candidate with a trajectory
  of its own is kept and reported as not showing (the first candidate, if every one repeats a chosen
  trajectory: `Choice.repeats`), so a set always has one stimulus per interaction that has candidates, and
  says which fail;
- a study that wants k stimuli per label (``per_label``) gets, per label, the first k candidates that show
  it with trajectories of their own, as many as there are (the fallback above only when none shows).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from socialmdp.inference.experiments.signature_runs import judge_cases
from socialmdp.inference.experiments.signatures import RunKey, Verdict
from socialmdp.inference.observers.observer import Episode
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import SOCIAL_GOALS, SocialGoal
from socialmdp.scenarios import Scenario

#: The labels a selection can be asked for: no social goal, then the five interactions.
LABELS = tuple(s.value for s in SOCIAL_GOALS)


def _social(label: str) -> SocialGoal:
    if label not in LABELS:
        raise ValueError(f"interaction must be one of {', '.join(LABELS)}, got {label!r}")
    return SocialGoal(label)


def candidates(label: str, scenarios: Sequence[Scenario]) -> list[Scenario]:
    """The scenarios that can stand for ``label``, best first (module docstring: both robots holding it,
    then one; an exchange needs both; "neutral" needs both neutral).

    Raises:
        ValueError: naming ``label`` when it is not one of `LABELS`.
    """
    social = _social(label)
    both, one = [], []
    for s in scenarios:
        held = [t.social for t in (s.yellow, s.red)]
        if set(held) - {social, SocialGoal.NONE}:
            continue
        if held.count(social) == 2:
            both.append(s)
        elif held.count(social) == 1 and social is not SocialGoal.EXCHANGE:
            one.append(s)
    return both + one


@dataclass(frozen=True)
class Choice:
    """The scenario chosen for one label.

    Attributes:
        label: The interaction (or "neutral").
        scenario: The chosen scenario; None when the label has no candidate among the scenarios.
        shows: Every social robot of the chosen scenario shows its signature.
        tried: ``(scenario number, shows, own trajectory)`` of every candidate judged, in rank order (own:
            a trajectory no scenario chosen before has).
        verdicts: The chosen scenario's verdicts, one per social robot.
        repeats: The chosen scenario's trajectory is one chosen before (every candidate's was).
    """

    label: str
    scenario: Scenario | None
    shows: bool
    tried: tuple[tuple[int, bool, bool], ...]
    verdicts: tuple[Verdict, ...] = ()
    repeats: bool = False

    def line(self) -> str:
        """One line for a terminal."""
        if self.scenario is None:
            return f"{self.label}: no scenario has only this interaction"
        notes = {(True, True): "", (False, True): " (does not show)",
                 (True, False): " (repeats a chosen video)",
                 (False, False): " (does not show; repeats a chosen video)"}
        tried = ", ".join(f"{n:02d}{notes[ok, own]}" for n, ok, own in self.tried)
        state = "shows" if self.shows else "does NOT show (no candidate does)"
        if self.repeats:
            state += ", and repeats a video chosen before (every candidate does)"
        return f"{self.label}: scenario {self.scenario.number:02d} {state}; candidates judged: {tried}"


def _key(s: Scenario) -> RunKey:
    return RunKey(s.layout, s.yellow, s.red, s.levels)


def pick(labels: Sequence[str], ranked: Mapping[str, Sequence[Scenario]], episodes: Mapping[RunKey, Episode],
         judged: Mapping[int, Sequence[Verdict]], per_label: int = 1) -> list[Choice]:
    """The choices for each label from its ranked candidates, given every candidate's episode and verdicts
    (the rule of the module docstring; a pure function, so the rule is tested without running anything).
    Up to ``per_label`` choices per label, in label order."""
    if per_label < 1:
        raise ValueError(f"per_label must be >= 1, got {per_label}")
    chosen: list[Choice] = []
    seen: set[bytes] = set()
    for label in labels:
        tried: list[tuple[int, bool, bool]] = []
        found: list[tuple[Scenario, tuple]] = []
        first_own, since = None, 0
        for s in ranked[label]:
            key = episodes[_key(s)].behaviour_key
            own = key not in seen
            shows = all(v.shown for v in judged[s.number])
            tried.append((s.number, shows, own))
            if own and first_own is None:
                first_own = s
            if own and shows:
                found.append((s, tuple(tried[since:])))  # what was judged since the choice before
                since = len(tried)
                seen.add(key)
                if len(found) == per_label:
                    break
        if found:
            chosen += [Choice(label, s, True, t, tuple(judged[s.number])) for s, t in found]
            continue
        scenario = first_own or next(iter(ranked[label]), None)
        if scenario is None:
            chosen.append(Choice(label, None, False, ()))
            continue
        key = episodes[_key(scenario)].behaviour_key
        chosen.append(Choice(label, scenario, False, tuple(tried), tuple(judged[scenario.number]),
                             repeats=key in seen))
        seen.add(key)
    return chosen


def select_showing(scenarios: Sequence[Scenario], config: PlannerConfig, *, steps: int, seed: int = 0,
                   labels: Sequence[str] = LABELS, per_label: int = 1, out: Path,
                   workers: int = 1) -> list[Choice]:
    """Scenarios whose discrete trajectories show their labels over ``steps`` steps, up to ``per_label``
    per label (the module docstring's rule).

    Every candidate and the neutral counterparts of its social robots are run discretely with ``config``
    and ``seed`` (kept in the run store under ``out/runs``, as `socialmdp signatures` keeps them, so an
    interrupted selection resumes) and judged by the signature rules.

    Args:
        scenarios: Where to choose from, e.g. the paper's 72 on a layout; their numbers must differ.
        config: The planner settings the stimuli will be rendered with.
        steps: Discrete steps of each stimulus.
        seed: The episodes' seed.
        labels: Which labels to choose for, in this order (default: neutral and the five interactions).
        per_label: How many stimuli per label, at most.
        out: Folder of the run store (``out/runs``).
        workers: Processes that run the episodes.

    Raises:
        ValueError: a label that is not one of `LABELS`, two scenarios with one number, or ``per_label`` < 1.
    """
    numbers = [s.number for s in scenarios]
    if len(set(numbers)) != len(numbers):
        raise ValueError("scenarios: every scenario needs its own number to be reported by it")
    ranked = {label: candidates(label, scenarios) for label in labels}
    todo = list({s.number: s for label in labels for s in ranked[label]}.values())
    found, episodes = judge_cases([(str(s.number), _key(s)) for s in todo], config, seed, steps, out, workers)
    judged: dict[int, list[Verdict]] = {s.number: [] for s in todo}
    for v in found:
        judged[int(v.label)].append(v)
    return pick(labels, ranked, episodes, judged, per_label)
