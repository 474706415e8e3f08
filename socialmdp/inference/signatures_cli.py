"""``socialmdp signatures``: run scenarios and their neutral counterparts, judge each signature, report.

The runs are cached as trajectory JSON under ``<out>/runs/`` (named by a digest of everything they depend
on), written atomically as they finish, so an interrupted run resumes; a table (``signatures.md``), the
verdicts (``signatures.csv``) and a plot (``signatures.png``) are written at the end.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import io
import json
import sys
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from socialmdp.atomic import atomic_write
from socialmdp.command import int_at_least
from socialmdp.inference.observer import Episode
from socialmdp.inference.signatures import (
    RunKey,
    Verdict,
    distinct_trajectories,
    mutual_exchanges,
    rates,
    runs_needed,
    shared_trajectories,
    verdicts,
)
from socialmdp.planning.nested import PlannerConfig
from socialmdp.planning.shared import sharing
from socialmdp.rewards import SOCIAL_GOALS, AgentType, SocialGoal, default_goals
from socialmdp.scenarios import DEFAULT_LEVELS, MAX_STEPS, Scenario, paper_scenarios
from socialmdp.settings import add_planner_flags, level_pair, planner_from_args
from socialmdp.world.freezes import DEFAULT_K, Freeze, find_freezes
from socialmdp.world.layout import Layout

INTERACTION_NAMES = tuple(s.value for s in SOCIAL_GOALS if s is not SocialGoal.NONE)


def progress(message: str) -> None:
    print(f"[signatures {time.strftime('%H:%M:%S')}] {message}", file=sys.stderr, flush=True)


def run_digest(key: RunKey, config: PlannerConfig, seed: int, steps: int, until_done: bool = True) -> str:
    """A name for a run's file: a digest of the layout, types, levels, planner settings, seed, steps and
    whether the run ends when both goals are met."""
    record = {"map": key.layout.render(), "walls": key.layout.walls,
              "yellow": [key.yellow.goal.label, key.yellow.social.value],
              "red": [key.red.goal.label, key.red.social.value], "levels": key.levels,
              "config": repr(config), "seed": seed, "steps": steps, "until_done": until_done}
    return hashlib.sha1(json.dumps(record, sort_keys=True).encode()).hexdigest()[:16]


def _run_one(key: RunKey, config: PlannerConfig, seed: int, steps: int, path: Path,
             until_done: bool = True) -> Path:
    from socialmdp.planning.agent import make_agents
    from socialmdp.simulate import run_discrete

    scenario = Scenario(0, path.stem, key.layout, key.yellow, key.red, key.levels, steps, until_done)
    agents = make_agents(key.layout, key.yellow, key.red, key.levels, config, seed)
    run_discrete(scenario, config, seed=seed, agents=agents).write(path, timings=False)
    return path


def run_all(keys: Sequence[RunKey], config: PlannerConfig, seed: int, steps: int, out: Path,
            workers: int = 1, until_done: bool = True) -> dict[RunKey, Episode]:
    """The episode of every run, from the cache under ``out/runs`` or run now (``workers`` processes).

    A run ends when both robots' goals are met (``until_done``, as the paper's episodes do), at most
    ``steps`` steps; ``until_done=False`` runs every step. Runs of one layout and pair of goals (a
    scenario's runs at each level and their neutral counterparts) run one after the other in one process,
    sharing their planners (`socialmdp.planning.shared`: the same trajectories, fewer solves)."""
    folder = out / "runs"
    folder.mkdir(parents=True, exist_ok=True)
    paths = {k: folder / f"{run_digest(k, config, seed, steps, until_done)}.json" for k in keys}
    todo = [k for k in keys if not paths[k].is_file()]
    progress(f"{len(keys)} runs, {len(keys) - len(todo)} cached, {len(todo)} to run on {workers} worker(s)")
    t0 = time.perf_counter()
    groups: dict[tuple, list[RunKey]] = {}
    for k in todo:
        groups.setdefault((k.layout, k.yellow.goal, k.red.goal), []).append(k)
    if workers > 1 and len(groups) < workers:                    # too few groups to keep the workers busy
        groups = {(i,): [k] for i, k in enumerate(todo)}
    jobs = [[(k, paths[k]) for k in group] for group in groups.values()]
    done = 0
    if workers <= 1:
        for job in jobs:
            done += len(_run_group(job, config, seed, steps, until_done))
            progress(f"{done}/{len(todo)} runs ({time.perf_counter() - t0:.0f} s)")
    elif jobs:
        with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
            futures = [pool.submit(_run_group, job, config, seed, steps, until_done) for job in jobs]
            for f in as_completed(futures):
                before, done = done, done + len(f.result())
                if before // 10 != done // 10 or done == len(todo):
                    progress(f"{done}/{len(todo)} runs ({time.perf_counter() - t0:.0f} s)")
    return {k: Episode.from_json(json.loads(paths[k].read_text())) for k in keys}


def _run_group(runs: Sequence[tuple[RunKey, Path]], config: PlannerConfig, seed: int, steps: int,
               until_done: bool = True) -> list[Path]:
    """`_run_one` of each run in turn, every one taking its planners from one store (`sharing`)."""
    with sharing():
        return [_run_one(k, config, seed, steps, path, until_done) for k, path in runs]


def judge_cases(cases: Sequence[tuple[str, RunKey]], config: PlannerConfig, seed: int, steps: int, out: Path,
                workers: int = 1, until_done: bool = True) -> tuple[list[Verdict], dict[RunKey, Episode]]:
    """Every case and its neutral counterparts run (`run_all`, cached under ``out``; ending when both goals
    are met unless ``until_done`` is False) and each social robot judged: ``(verdicts, episodes by run)``."""
    episodes = run_all(runs_needed(k for _, k in cases), config, seed, steps, out, workers, until_done)
    return verdicts(cases, episodes), episodes


def export_scenarios(scenarios: Sequence[Scenario], config: PlannerConfig, seed: int, steps: int,
                     out: Path) -> Path:
    """Copy each paper scenario's run to ``out/scenarios/scenario_NN.json`` with its number, so that
    ``socialmdp evaluate --trajectories out/scenarios`` scores the very trajectories judged here."""
    folder = out / "scenarios"
    folder.mkdir(parents=True, exist_ok=True)
    for s in scenarios:
        key = RunKey(s.layout, s.yellow, s.red, s.levels)
        name = run_digest(key, config, seed, steps)
        data = json.loads((out / "runs" / f"{name}.json").read_text())
        data["scenario"]["number"], data["scenario"]["name"] = s.number, s.name
        atomic_write(folder / f"scenario_{s.number:02d}.json", lambda p, d=data: p.write_text(json.dumps(d)))
    return folder


def paper_cases(scenarios: Sequence[Scenario]) -> list[tuple[str, RunKey]]:
    return [(f"{s.number:02d}", RunKey(s.layout, s.yellow, s.red, s.levels)) for s in scenarios]


def mutual_exchange_line(found: Sequence[Verdict]) -> str:
    """One sentence: the cases in which both robots exchange, and in how many each robot pushes an object of
    the other's goal toward the other's landmark (the exchange a viewer sees; an exchanger's verdict alone
    may be an abort)."""
    both, visible = mutual_exchanges(found)
    if not both:
        return "Mutual exchanges: no case has two exchangers."
    cases = f"{len(both)} case{'' if len(both) == 1 else 's'}"
    return (f"Mutual exchanges (both robots exchange): {cases} ({', '.join(both)}); in "
            f"{len(visible)} each robot pushes an object of the other's goal toward the other's landmark"
            f"{' (' + ', '.join(visible) + ')' if visible else ''}.")


PARTNERS = ("drawn", "same")


def random_cases(layouts: Sequence[Layout], per_layout: int, levels: tuple[int, int],
                 seed: int = 0, partners: str = "drawn") -> list[tuple[str, RunKey]]:
    """``per_layout`` seeded cases on each layout, the interactions spread evenly over them.

    Case ``c`` of layout ``i`` gives yellow interaction ``(per_layout * i + c) mod 5`` and red one drawn
    from the six social goals (``partners="same"``: red holds yellow's interaction, so that, e.g., every
    exchanger has an exchanging partner; the draws are the same, so the goals do not change); the goals are
    the paper's landmark goals (`default_goals`: the tree's bucket, the construction site's axe and log) and
    alternate between different (yellow a drawn landmark's, red another's) and the same (both a drawn
    landmark's), as in the paper's two halves.
    """
    if partners not in PARTNERS:
        raise ValueError(f"partners must be one of {PARTNERS}, got {partners!r}")
    rng = np.random.default_rng(seed)
    interactions = [s for s in SOCIAL_GOALS if s is not SocialGoal.NONE]
    out = []
    for i, layout in enumerate(layouts):
        for c in range(per_layout):
            ys = interactions[(per_layout * i + c) % len(interactions)]
            rs = SOCIAL_GOALS[int(rng.integers(len(SOCIAL_GOALS)))]
            rs = ys if partners == "same" else rs
            goals = default_goals(layout)
            x, y = (int(v) for v in rng.integers(len(goals), size=2))
            gy = goals[x]
            gr = gy if c % 2 or len(goals) < 2 else goals[(x + 1 + y % (len(goals) - 1)) % len(goals)]
            out.append((f"{layout.name}/{c}", RunKey(layout, AgentType(gy, ys), AgentType(gr, rs), levels)))
    return out


# ----- report --------------------------------------------------------------------------------------
def rate_table(found: Sequence[Verdict]) -> str:
    """Markdown: per interaction, signatures holding / robots holding it, and the share."""
    lines = ["| interaction | signature holds | share |", "|---|---|---|"]
    for name, (ok, n) in rates(found).items():
        lines.append(f"| {name} | {ok} / {n} | {ok / n:.0%} |")
    return "\n".join(lines) + "\n"


def why_table(found: Sequence[Verdict]) -> str:
    """Markdown: per interaction, how many robots fail for each reason (`Verdict.why_not`); "" if none
    fail."""
    counts: dict[str, dict[str, int]] = {}
    for v in found:
        if not v.holds:
            row = counts.setdefault(v.social.value, {})
            row[v.why_not] = row.get(v.why_not, 0) + 1
    if not counts:
        return ""
    lines = ["| interaction | fails | why (robots) |", "|---|---|---|"]
    for name in (n for n in INTERACTION_NAMES if n in counts):
        row = counts[name]
        reasons = ", ".join(f"{why} {n}" for why, n in sorted(row.items(), key=lambda kv: -kv[1]))
        lines.append(f"| {name} | {sum(row.values())} | {reasons} |")
    return "\n".join(lines) + "\n"


def verdict_rows(found: Sequence[Verdict]) -> list[dict[str, object]]:
    return [{"case": v.label, "robot": v.robot, "level": v.level, "social": v.social.value,
             "partner": v.partner.value, "same_goal": int(v.same_goal), "expected": v.expected.row,
             "dD_own": v.d_own, "dD_partner": v.d_partner, "helps": v.helps, "hinders": v.hinders,
             "helps_neutral": v.helps_neutral, "hinders_neutral": v.hinders_neutral,
             "blocks": v.blocks, "blocks_neutral": v.blocks_neutral, "identical_to_neutral": int(v.identical),
             "holds": int(v.holds), "shown": int(v.shown),
             "why_not": v.why_not}
            for v in found]


def write_csv(path: Path, rows: list[dict[str, object]]) -> None:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    atomic_write(path, lambda p: p.write_text(buf.getvalue()))


def plot(found: Sequence[Verdict], path: Path, title: str) -> None:
    """Left: share of robots whose signature holds, per interaction. Right: each robot's effect on its
    partner (dD_partner, negative = helped) by interaction, coloured by the expected effect."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1, 1.6]})
    r = rates(found)
    names = [n for n in INTERACTION_NAMES if n in r]
    shares = [r[n][0] / r[n][1] for n in names]
    ax0.bar(names, shares, color="#4C72B0")
    ax0.axhline(0.9, color="0.4", ls="--", lw=1)
    ax0.set_ylim(0, 1.05)
    ax0.set_ylabel("signature holds (share of robots)")
    ax0.tick_params(axis="x", rotation=30)
    colours = {1: "#009E73", -1: "#D55E00", 0: "#999999"}
    for i, n in enumerate(names):
        vs = [v for v in found if v.social.value == n]
        xs = [i + (k - len(vs) / 2) * 0.6 / max(len(vs), 1) for k in range(len(vs))]
        ax1.scatter(xs, [v.d_partner for v in vs], c=[colours[int(v.expected.partner)] for v in vs],
                    marker="o", s=18, edgecolors=["k" if not v.holds else "none" for v in vs])
    ax1.axhline(0, color="0.4", lw=1)
    ax1.set_xticks(range(len(names)), names, rotation=30)
    ax1.set_ylabel("dD_partner (cell-steps; < 0 helped)")
    ax1.set_title("green: should help, orange: should hinder, grey: no requirement; ringed: fails",
                  fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    atomic_write(path, lambda p: fig.savefig(p, dpi=110, format="png"))
    plt.close(fig)


def freeze_runs(cases: Sequence[tuple[str, RunKey]], episodes: Mapping[RunKey, Episode]
                ) -> dict[str, list[Freeze]]:
    """Each case's runs of the freeze detector (`socialmdp.world.freezes`, k = 5), told the robots' social
    goals, so that a wait for a conflicter, competitor or coercer is blocking, not a freeze."""
    out = {}
    for label, key in cases:
        ep = episodes[key]
        out[label] = find_freezes(ep.layout, ep.cells, ep.actions, (key.yellow.goal, key.red.goal),
                                  socials=(key.yellow.social, key.red.social))
    return out


def labels_with(runs: Mapping[str, Sequence[Freeze]], category: str = "freeze", kind: str | None = None
                ) -> list[str]:
    """The labels (in ``runs``' order) with a run of ``category`` (and of ``kind``, if given)."""
    return [label for label, found in runs.items()
            if any(f.category == category and (kind is None or f.kind == kind) for f in found)]


def frozen_labels(cases: Sequence[tuple[str, RunKey]], episodes: Mapping[RunKey, Episode]) -> list[str]:
    """The labels of the cases whose run holds a freeze (blocking left out, `freeze_runs`)."""
    return labels_with(freeze_runs(cases, episodes))


def _listed(labels: Sequence[str], n: int) -> str:
    return f"{len(labels)} of {n}" + (f" ({', '.join(labels)})" if labels else "")


def freeze_lines(runs: Mapping[str, Sequence[Freeze]], n_cases: int) -> list[str]:
    """The report's sentences on freezes (of them, cycles) and blocking, counted apart."""
    frozen, cycling = labels_with(runs), labels_with(runs, kind="cycle")
    blocking = labels_with(runs, "blocking")
    cycles = f"; {len(cycling)} of them go round a loop ({', '.join(cycling)})" if cycling else ""
    return [f"Episodes with a freeze (a robot with an open, reachable goal waits while nothing moves or "
            f"paces back and forth {DEFAULT_K} steps or more, or the two go round a loop of 3 to 8 joint "
            f"states twice, its partner no conflicter, competitor or coercer): "
            f"{_listed(frozen, n_cases)}{cycles}.",
            "",
            f"Episodes with blocking (the same, the partner a conflicter, competitor or coercer: its "
            f"standoff is the interaction, counted apart): {_listed(blocking, n_cases)}."]


def report(found: Sequence[Verdict], labelled: Sequence[tuple[str, Episode]], title: str, settings: dict,
           runs: Mapping[str, Sequence[Freeze]] | None = None) -> str:
    """``signatures.md``: settings, distinct and shared trajectories, freezes and blocking (`freeze_lines`,
    when ``runs`` are given), the rates, the failures."""
    n_cases = len(labelled)
    shared = shared_trajectories(labelled)
    same = f" Cases that share one trajectory: {'; '.join(' = '.join(g) for g in shared)}." if shared else ""
    lines = [f"# {title}", "", f"Settings: `{json.dumps(settings, sort_keys=True)}`", "",
             f"Distinct trajectories: {distinct_trajectories(ep for _, ep in labelled)} of {n_cases}.{same}",
             ""]
    if runs is not None:
        lines += [*freeze_lines(runs, n_cases), ""]
    lines += [mutual_exchange_line(found), "", rate_table(found)]
    fails = [v for v in found if not v.holds]
    if fails:
        lines += ["Why the others fail (the rules of docs/SIGNATURES.md that fail, and which way):", "",
                  why_table(found), "Robots whose signature does not hold:", ""]
        lines += [f"- {v.label} {v.robot} (level {v.level}) {v.social.value} vs {v.partner.value}"
                  f"{' same goal' if v.same_goal else ''}: expected {v.expected.row}; dD_partner "
                  f"{v.d_partner:+d}, dD_own {v.d_own:+d}, helps {v.helps} (neutral {v.helps_neutral}), "
                  f"hinders {v.hinders} (neutral {v.hinders_neutral}), blocks {v.blocks} (neutral "
                  f"{v.blocks_neutral})"
                  f"{', identical to neutral' if v.identical else ''} ({v.why_not})" for v in fails]
    return "\n".join(lines) + "\n"


def read_verdicts(path: Path) -> dict[tuple[str, str], tuple[str, bool]]:
    """``(case, robot) -> (interaction, holds)`` from a ``signatures.csv`` this command wrote."""
    with open(path, newline="") as f:
        return {(row["case"], row["robot"]): (row["social"], row["holds"] == "1")
                for row in csv.DictReader(f)}


def paired_comparison(found: Sequence[Verdict], before: Mapping[tuple[str, str], tuple[str, bool]]) -> str:
    """Markdown: robots whose verdict changed against an earlier run of the same cases, per interaction:
    gained (failed there, holds here), lost, and the two-sided sign test's p-value of gained against lost
    (the robots whose verdict did not change carry no evidence either way). A robot missing from the
    earlier run is left out and counted.

    Raises:
        ValueError: when no robot of this run is in the earlier one (not the same cases).
    """
    from scipy.stats import binomtest

    counts: dict[str, list[int]] = {}
    missing = 0
    for v in found:
        old = before.get((v.label, v.robot))
        if old is None:
            missing += 1
            continue
        for key in (v.social.value, "all"):
            row = counts.setdefault(key, [0, 0, 0])
            row[0 if v.holds and not old[1] else 1 if old[1] and not v.holds else 2] += 1
    if not counts:
        raise ValueError("--against: none of this run's robots is in the earlier run (other cases?)")
    lines = ["| interaction | gained | lost | unchanged | sign test p |", "|---|---|---|---|---|"]
    for name in [n for n in INTERACTION_NAMES if n in counts] + ["all"]:
        gained, lost, same = counts[name]
        p = binomtest(gained, gained + lost).pvalue if gained + lost else 1.0
        lines.append(f"| {name} | {gained} | {lost} | {same} | {p:.3g} |")
    note = f"\n{missing} robots of this run are not in the earlier one.\n" if missing else ""
    return "\n".join(lines) + "\n" + note


# ----- command -------------------------------------------------------------------------------------
def cmd_signatures(args: argparse.Namespace) -> int:
    if args.against is not None and not args.against.is_file():
        raise ValueError(f"--against {str(args.against)!r} is not a file (give a signatures.csv)")
    config = planner_from_args(args)
    levels = args.levels
    if args.random:
        from socialmdp.world.random_layouts import random_layouts

        layouts = random_layouts(args.random, seed=args.layout_seed)
        cases = random_cases(layouts, args.per_layout, levels or DEFAULT_LEVELS, seed=args.layout_seed,
                             partners=args.partners)
        title = (f"Signatures on {len(cases)} cases of {args.random} random layouts (seed {args.layout_seed}"
                 f"{', partners of the same interaction' if args.partners == 'same' else ''})")
    else:
        from socialmdp.inference.evaluation import parse_scenarios

        wanted = set(parse_scenarios(args.scenarios))
        scenarios = [s for s in paper_scenarios() if s.number in wanted]
        if levels is not None:
            scenarios = [s.with_levels(*levels) for s in scenarios]
        cases = paper_cases(scenarios)
        title = f"Signatures on {len(cases)} paper scenarios"
    out = Path(args.out)
    found, episodes = judge_cases(cases, config, args.seed, args.steps, out, args.workers)
    if not args.random:
        export_scenarios(scenarios, config, args.seed, args.steps, out)
    settings = {"levels": sorted({k.levels for _, k in cases}), "steps": args.steps, "seed": args.seed,
                "planner": asdict(config)}
    text = report(found, [(label, episodes[k]) for label, k in cases], title, settings,
                  freeze_runs(cases, episodes))
    if args.against is not None:
        text += ("\n## Against " + str(args.against) + "\n\nThe same robots, verdict by verdict:\n\n"
                 + paired_comparison(found, read_verdicts(args.against)))
    atomic_write(out / "signatures.md", lambda p: p.write_text(text))
    write_csv(out / "signatures.csv", verdict_rows(found))
    plot(found, out / "signatures.png", title)
    print(text)
    print(f"written: {out / 'signatures.md'}, {out / 'signatures.csv'}, {out / 'signatures.png'}")
    return 0


def add_signatures_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("signatures", help="judge each robot's interaction signature against its neutral run")
    p.add_argument("--scenarios", default="1-72", help="paper scenarios, e.g. 1-36 or 5,35")
    p.add_argument("--levels", type=level_pair, default=None, metavar="Y,R",
                   help="yellow,red levels (default: the scenarios')")
    p.add_argument("--random", type=int_at_least(0), default=0, metavar="N",
                   help="instead of the paper's scenarios, seeded cases on N random layouts")
    p.add_argument("--layout-seed", type=int_at_least(0), default=0,
                   help="seed of the random layouts and cases")
    p.add_argument("--per-layout", type=int_at_least(1), default=3, help="cases per random layout")
    p.add_argument("--partners", choices=PARTNERS, default="drawn",
                   help="red's social goal in the random cases: drawn from the six (default), or the same as "
                        "yellow's (every exchanger then has an exchanging partner)")
    p.add_argument("--steps", type=int_at_least(1, maximum=MAX_STEPS), default=30)
    p.add_argument("--seed", type=int_at_least(0), default=0)
    add_planner_flags(p)
    p.add_argument("--workers", type=int_at_least(1), default=1)
    p.add_argument("--out", type=Path, default=Path("renders/signatures"))
    p.add_argument("--against", type=Path, default=None, metavar="CSV",
                   help="the signatures.csv of an earlier run of the same cases: say, per interaction, which "
                        "robots gained or lost their signature, with a sign test")
    p.set_defaults(func=cmd_signatures)
