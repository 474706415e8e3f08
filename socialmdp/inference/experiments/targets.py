"""The interactions issue's targets, measured in one evaluation run (docs/EVALUATION.md, "Targets").

Each target is stated as the issue states it, measured on this run's trajectories and settings, and
judged met or not by a rule a reader can check in the table itself:

- distinct trajectories of the 72 (at least 70);
- signature verdicts (docs/SIGNATURES.md), per interaction: at least 90 % of the robots holding it in
  the 72, at least 80 % on seeded random layouts (`signature_runs.random_cases`, two cases per layout);
- the Social MDP observer (the replay observer: the model at the levels that generated the behaviour)
  at least the paper's 0.726 overall and 0.831 physical, first of the three observers, with inverse
  planning above the cue model; the moonshot, within 0.05 of the identical-trajectory ceiling.

Nothing here changes a number; it collects them where the issue asks for them.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from socialmdp.inference.experiments.evaluation import (
    OBSERVER_TITLES,
    PAPER_TABLE_II,
    EvaluationRun,
    progress,
    table_ii,
    trajectory_ceiling,
)
from socialmdp.planning.nested import PlannerConfig
from socialmdp.scenarios import DEFAULT_STEPS
from socialmdp.settings import Settings

SOCIAL_MDP = "social_mdp_replay"
PAPER_OVERALL, PAPER_PHYSICAL = PAPER_TABLE_II["social_mdp"][5:7]     # the paper's Social MDP, Table II
MIN_DISTINCT = 70
MIN_SHARE_72, MIN_SHARE_RANDOM = 0.9, 0.8
MOONSHOT_GAP = 0.05


@dataclass(frozen=True)
class Target:
    """One target: what is asked, what this run measured, and whether it is met."""

    name: str
    wanted: str
    measured: str
    met: bool


@dataclass(frozen=True)
class SignatureRates:
    """Per interaction (and ``"all"``), ``(robots whose signature holds, robots holding it)``, where, and the
    wall seconds its runs took (cached runs cost nothing)."""

    where: str
    rates: Mapping[str, tuple[int, int]]
    seconds: float = 0.0


def measure_signatures(config: PlannerConfig, seed: int, steps: int, out: Path, workers: int = 1,
                       random_layouts: int = 20, per_layout: int = 2) -> list[SignatureRates]:
    """The signature rates of the 72 (their own levels) and, with ``random_layouts`` > 0, of that many seeded
    random layouts (seed 0, `per_layout` cases each), under ``config``; runs cached under ``out``."""
    from socialmdp.inference.experiments.signature_runs import judge_cases, paper_cases, random_cases
    from socialmdp.inference.experiments.signatures import rates
    from socialmdp.scenarios import DEFAULT_LEVELS, paper_scenarios
    from socialmdp.world.random_layouts import random_layouts as draw

    sets = [("the 72", paper_cases(paper_scenarios()))]
    if random_layouts > 0:
        sets.append((f"{random_layouts} random layouts (seed 0, {per_layout} cases each)",
                     random_cases(draw(random_layouts), per_layout, DEFAULT_LEVELS)))
    found = []
    for where, cases in sets:
        t0 = time.perf_counter()
        verdicts = judge_cases(cases, config, seed, steps, out, workers)[0]
        found.append(SignatureRates(where, rates(verdicts), time.perf_counter() - t0))
    return found


def measure_targets(run: EvaluationRun, robots: Settings, out: Path, workers: int = 1,
                    random_layouts: int = 20) -> str:
    """The interactions issue's targets on the evaluation ``run`` (the 72 under ``robots``), as the report's
    section; the signature runs are kept in the run store under ``out``."""
    steps = DEFAULT_STEPS if robots.steps is None else robots.steps
    progress("targets: signature verdicts of the 72"
             + (f" and of {random_layouts} random layouts" if random_layouts else ""))
    signatures = measure_signatures(robots.planner, robots.seed, steps, out, workers, random_layouts)
    found = targets(table_ii(run), trajectory_ceiling(run), len(run.episodes), signatures)
    return targets_section(found, signatures)


def _shares(rates: Mapping[str, tuple[int, int]]) -> dict[str, float]:
    return {k: ok / n for k, (ok, n) in rates.items() if k != "all" and n}


def signature_target(found: SignatureRates, minimum: float) -> Target:
    """At least ``minimum`` of the robots holding each interaction show its signature."""
    shares = _shares(found.rates)
    measured = ", ".join(f"{k} {ok}/{n}" for k, (ok, n) in found.rates.items())
    return Target(f"signatures, {found.where}", f">= {minimum:.0%} per interaction", measured,
                  bool(shares) and min(shares.values()) >= minimum)


def targets(table: Mapping[str, Mapping[str, float]], ceiling: Mapping[str, float], n_scenarios: int,
            signatures: Sequence[SignatureRates] = ()) -> list[Target]:
    """The targets of this run: ``table`` is Table II (`evaluation.table_ii`), ``ceiling`` the
    identical-trajectory ceiling (`evaluation.trajectory_ceiling`, with ``"distinct"``), ``signatures`` the
    72's rates and then the random layouts' (`measure_signatures`), judged at 90 % and 80 %."""
    out = [Target("distinct trajectories", f">= {MIN_DISTINCT} of 72",
                  f"{int(ceiling['distinct'])} of {n_scenarios}", n_scenarios == 72 and
                  ceiling["distinct"] >= MIN_DISTINCT)]
    for found, minimum in zip(signatures, (MIN_SHARE_72, MIN_SHARE_RANDOM)):
        out.append(signature_target(found, minimum))
    if SOCIAL_MDP in table:
        row = table[SOCIAL_MDP]
        out.append(Target("Social MDP observer", f"overall >= {PAPER_OVERALL}, physical >= {PAPER_PHYSICAL}",
                          f"overall {row['overall']:.3f}, physical {row['physical']:.3f}",
                          row["overall"] >= PAPER_OVERALL and row["physical"] >= PAPER_PHYSICAL))
        out.append(_ordering(table))
        gap = ceiling["overall"] - row["overall"]
        out.append(Target("moonshot: Social MDP observer near the ceiling",
                          f"within {MOONSHOT_GAP} of {ceiling['overall']:.3f}", f"{gap:.3f} below",
                          gap <= MOONSHOT_GAP))
    return out


def _ordering(table: Mapping[str, Mapping[str, float]]) -> Target:
    """The Social MDP observer first of the three, inverse planning above the cue model."""
    three = [k for k in (SOCIAL_MDP, "inverse_planning", "cue_based") if k in table]
    overall = {k: table[k]["overall"] for k in three}
    order = sorted(three, key=lambda k: -overall[k])
    met = len(three) == 3 and order == [SOCIAL_MDP, "inverse_planning", "cue_based"]
    return Target("ordering of the observers", "Social MDP > inverse planning > cue-based",
                  " > ".join(f"{OBSERVER_TITLES[k]} {overall[k]:.3f}" for k in order), met)


def targets_markdown(found: Sequence[Target]) -> str:
    """A table: target, wanted, measured, met."""
    lines = ["| target | wanted | measured | met |", "|---|---|---|---|"]
    lines += [f"| {t.name} | {t.wanted} | {t.measured} | {'yes' if t.met else '**no**'} |" for t in found]
    return "\n".join(lines) + "\n"


SECTION_INTRO = """\
Measured in this run, on its trajectories and settings. Signature verdicts follow docs/SIGNATURES.md, each
social robot against its neutral counterpart (`socialmdp signatures`), on the 72 and on seeded random
layouts the planner was not tuned on. The Social MDP observer is the replay observer, the model at the
levels that generated the behaviour.
"""


def targets_section(found: Sequence[Target], signatures: Sequence[SignatureRates] = ()) -> str:
    """The report's section: a heading, what is measured, the table, and what the signature runs cost."""
    cost = "".join(f"\nThe signature runs of {s.where} took {s.seconds:.0f} s (cached runs excluded)."
                   for s in signatures)
    return ("## Targets (the interactions issue)\n\n" + SECTION_INTRO + "\n" + targets_markdown(found)
            + ("\n" + cost[1:] + "\n" if cost else ""))
