"""Run the benchmarks and write docs/PERFORMANCE.md (machine, command, tables), section by section.

Each section is written as soon as it finishes, so an interrupted run keeps what it measured.
``python -m benchmarks.run --only planning,render`` runs a subset.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any


def machine() -> str:
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2 ** 30
    load = os.getloadavg()
    import mujoco
    import numpy

    return (f"{os.cpu_count()} cores ({cpu}), {mem:.0f} GiB, {platform.platform()}, Python "
            f"{platform.python_version()}, numpy {numpy.__version__}, mujoco {mujoco.__version__}; "
            f"load average at start {load[0]:.1f}")


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"
    if isinstance(v, dict):
        return ", ".join(f"{k} {x}" for k, x in v.items())
    return str(v)


def table(rows: list[dict[str, Any]], lone_as_fields: bool = True) -> str:
    """Markdown: one table per run of rows with the same fields; a lone wide row as field | value (unless
    ``lone_as_fields`` is False: a list whose length varies keeps one shape)."""
    if not rows:
        return "(no rows)\n"
    groups: list[list[dict[str, Any]]] = []
    for row in rows:
        if groups and list(groups[-1][0]) == list(row):
            groups[-1].append(row)
        else:
            groups.append([row])
    out = []
    for group in groups:
        keys = list(group[0])
        if lone_as_fields and len(group) == 1 and len(keys) > 8:
            lines = ["| field | value |", "|---|---|"] + [f"| {k} | {_fmt(v)} |" for k, v in group[0].items()]
        else:
            lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
            lines += ["| " + " | ".join(_fmt(r.get(k, "")) for k in keys) + " |" for r in group]
        out.append("\n".join(lines) + "\n")
    return "\n".join(out)


def measured_rows(variable: str, measure: Callable[[], list[dict[str, Any]]]) -> list[dict[str, Any]]:
    """The rows of a section: measured now, or read from the JSON files named in the environment
    variable ``variable`` (comma-separated; each the ``--json``/``--out`` of a part run on its own, e.g.
    ``python -m benchmarks.planning_bench --part agreement --worlds small5 --json F.json``), so that a long
    section can be measured part by part, in parallel, and written here without measuring it again."""
    import json

    files = _row_files(variable)
    return [r for f in files for r in json.loads(f.read_text())] if files else measure()


def _row_files(variable: str) -> list[Path]:
    """The JSON files named (comma-separated) in the environment variable ``variable``."""
    return [Path(f) for f in os.environ.get(variable, "").split(",") if f]


def rows_note(variable: str, command: str | None = None) -> str:
    """The sentences a section adds about its rows: with ``command``, that rows may come from ``variable``
    (the part run that writes them); when they do, when those files were written."""
    note = f" Rows from `{variable}` (`{command}`) when set." if command else ""
    files = _row_files(variable)
    if not files:
        return note
    stamps = ", ".join(f"{f.name} {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime(f.stat().st_mtime))}"
                       for f in files)
    return f"{note} These rows were measured part by part and written at: {stamps}."


SECTION_PLANNERS = ("baseline", "default")
"""The planners the planning sections measure side by side (`PLANNERS` says what they are); the other
candidates of `benchmarks.planning_bench` run with its ``--planners``."""

PLANNERS = ("baseline: the planner before issue 10 (lone values through the other objects, plain argmax); "
            "no_inert: lone values with the other objects as obstacles and the near-tie rule (the default "
            "until the third round of issue 10); default: the same and the belief that the other robot has "
            "stopped (docs/research/2026-12-16-issue10-waiting.md); rollout: the default with 30 joint "
            "steps of both robots "
            "beyond the search (level-2 models and up) before the lone values, and rollout_contested: the "
            "same only where the two goals cannot both hold; options not adopted "
            "(docs/research/2026-12-16-issue10-search.md, \"both robots beyond the search\"; measured again "
            "by regret in docs/research/2026-12-24-rollout-regret.md, with rollout-level1, the rollout from "
            "level-1 models); leaf-net-terms: values beyond the search that net the two robots' opposite "
            "terms of one goal (docs/research/2026-12-24-leaf-net-terms.md), not adopted")


def _planners() -> dict:
    from benchmarks import planning_bench as pb

    return {name: pb.candidate(name) for name in SECTION_PLANNERS}


def decisions_section() -> str:
    from benchmarks import planning_bench as pb

    rows = measured_rows("DECISION_ROWS", lambda: [{"planner": name, **row} for name, config in
                                                   _planners().items() for row in pb.decision_rows(config)])
    return "\n".join([
        "## Planning: seconds per decision\n",
        "Yellow's decisions (graph building included) along scenario 35 (the paper's world since "
        "2026-12-23; the 10x10 world before), 8 per level, red at level 1; horizon 6, state budget "
        "20,000, hypotheses below 1e-4 pruned. The first decision "
        "includes the lone-pursuit solves. *_s: wall clock; *_cpu_s: the process's CPU time (on a shared "
        f"machine the steadier figure). Peak RSS is the benchmark process's so far. {PLANNERS}. Target: "
        "level 2 median <= 0.3 s, maximum <= 2 s, peak memory <= 4 GiB; measured over every decision of the "
        "144 runs in the section on the paper's world below."
        f"{rows_note('DECISION_ROWS', 'planning_bench --part decisions --json F')}\n",
        table(rows)])


def regret_section() -> str:
    from benchmarks import planning_bench as pb

    measured = measured_rows("REGRET_ROWS", lambda: pb.regret_rows(_planners(), steps=5))
    rows = [r for r in measured if "world" in r]           # a part run's sign tests are reported apart
    summary = [{k: v for k, v in r.items() if k not in ("worst", "episode_regret")} for r in rows]
    worst = [{"world": r["world"], "pairing": r["pairing"], "planner": r["planner"], **w}
             for r in rows for w in r.get("worst", [])]
    return "\n".join([
        "## Planning: fast against exact solver, regret and agreement\n",
        "At every decision of fast-planner episodes (both robots, every step), the exact joint solver's "
        "values from the same belief at the same state (`planning/agreement.py`, `planning/regret.py`): "
        "the regret of the fast action, Q*(best) - Q*(chosen), in units of one move's cost "
        "(`RewardParams.move_cost`, 1), and agreement, the share of decisions whose fast action is "
        "exact-optimal (within 1e-6), which is the share of zero regret. Per world and pairing, 11 episodes "
        "of 5 steps: yellow with each of the six social goals at level 2 against a neutral red at level 1, "
        "then red with each of the five social goals at level 2 against a neutral yellow at level 1. "
        "below_1_move: the share of decisions with regret < 1 move; costly: how many have regret >= 1 "
        "move (costly_by_social: of those decided by a robot of each social goal). "
        f"{PLANNERS}. Targets (issue 28): on every row >= 99% of decisions below 1 move and mean regret "
        "<= 0.05 moves; moonshot: zero regret on 99% of decisions. An 11 x 11 world with one object is "
        "not measured: its exact solve has 121 x 120 x 119 = 1.7e6 joint states, the successors and "
        "rewards [M, 5, 5] take 345 MB each, and every policy evaluation of every nested model and "
        "hypothesis is a sparse direct solve of a 1.7e6-square system with up to 25 entries a row: "
        "beyond a shared 2-core machine (small5 has 13,800 joint states, corridor6 32,736)."
        f"{rows_note('REGRET_ROWS', 'planning_bench --part regret --worlds W --json F')}\n",
        table(summary),
        "The costliest decisions of each row (at most three with regret > 0; `pair` is the episode in the "
        "order above, `t` the step, `state` each entity's row,col, `exact_q` the exact Q of each action):\n",
        table(worst, lone_as_fields=False) if worst else "(no decision with regret)\n"])


def scenarios_section() -> str:
    from benchmarks import planning_bench as pb

    rows = measured_rows("FREEZE_ROWS", lambda: pb.paper_freeze_rows({"default": pb.candidate("default")}))
    rows = pb.published_rows() + [r for r in rows if r["planner"] != "the paper's"]
    summary = [{k: v for k, v in r.items() if k != "worst"} for r in rows]
    worst = [{"set": r["episodes"], **{k: f.get(k, "") for k in FREEZE_FIELDS}}
             for r in rows for f in r.get("worst", [])[:WORST_FREEZES]]
    return "\n".join([
        "## Planning on the paper's world: freezes, cycles, blocking and seconds per decision\n",
        "The paper's world (docs/PAPER_WORLD.md), the default planner, each episode run until the work is "
        "over (at most 75 steps), discrete, on worker processes (`workers`). Sets (the plan, written before "
        "the runs: docs/research/2026-12-23-issue28-paper-world-measures.md): the 72 scenarios with yellow "
        "at level 1 and at level 2, red at level 2 (the 144 videos' runs), and template arrangements "
        "(`world/arrangements.py`, seed 0) x yellow's six social goals against a neutral red, both at "
        "level 2, the two goals drawn per arrangement (the same with probability 1/2). A freeze "
        "(`world/freezes.py`, k = 5): a robot with an unfinished goal it could still reach alone that waits "
        "5 steps or more while nothing moves, paces back and forth, or goes round a loop of 3 to 8 joint "
        "states twice (cycle_episodes: the episodes with such a loop); when the other robot holds conflict, "
        "competition or coercion the run is *blocking*, counted apart (blocking_episodes), not among the "
        "freezes. Targets (issue 28): zero frozen episodes and zero cycle episodes on every set. "
        "standstill_episodes: the episodes in which nothing at all moves for 5 steps or more "
        "(`world.freezes.longest_standstill`; longest_standstill the most such steps in a row), whoever "
        "waits and why. The first rows measure the paper's own published runs (the odd half, robots' "
        "actions read off their moves) with the same detector, for scale. "
        "Decisions: every decision of a level-2 robot, the first of each episode included; level2_*_s is "
        "wall clock (its choice plus the step's graph, as `socialmdp` records them; on a shared machine "
        "the load inflates it), level2_*_cpu_s the process's CPU time of the step's planner (graph and "
        "values beyond the search, counted for each robot as if it had built them alone) and of its "
        "choice; peak_rss_mib the largest worker's. Targets: median <= 0.3 s, maximum <= 2 s, <= 4 GiB. "
        "process_ms_per_step: the workers' CPU time per step (both robots' choices, graph included). A "
        "set run with `--shared` (each layout's episodes in one process sharing their planners, "
        "`socialmdp.planning.shared`: the same trajectories, fewer solves) carries no decision seconds. "
        "Where the freezes come from, and the profile of a decision: "
        "docs/research/2026-12-23-issue28-paper-world-measures.md."
        f"{rows_note('FREEZE_ROWS', 'planning_bench --part paper --json F')}\n",
        table(summary),
        f"Every freeze of each set, the longest first (at most {WORST_FREEZES} a set; `state` each "
        "entity's row,col at the freeze's first step):\n",
        table(worst, lone_as_fields=False) if worst else "(no freeze)\n",
        *identity_part()])


WORST_FREEZES = 12
"""Freezes listed per set in the scenarios section."""
FREEZE_FIELDS = ("episode", "levels", "robot", "start", "length", "kind", "period", "blocked", "category",
                 "state")
"""The columns of a listed freeze (`planning_bench._episode`'s ``freeze_runs``; period: a cycle's)."""


def identity_part() -> list[str]:
    """The speed check against an older commit, when its rows are given (`IDENTITY_ROWS`): the same
    scenarios' trajectories under both commits' code, compared step by step, and their CPU time."""
    if not _row_files("IDENTITY_ROWS"):
        return []
    return [
        "Faster without changing a decision: the 72 scenarios (30 steps, seed 0) under a base commit's code "
        "and under this code (`code`, on `workers` processes; wall_s and the load are this code's run): "
        "discrete_identical counts the scenarios whose cells and actions are the same at every step, "
        "json_identical those whose whole trajectory JSON (beliefs to the last digit) is; cpu_ms_per_step "
        "is CPU time per step (both robots' choices, graph included)."
        + rows_note("IDENTITY_ROWS", "planning_bench --part trajectories --levels L --baseline REF --json F")
        + "\n",
        table(measured_rows("IDENTITY_ROWS", list))]


def shared_section() -> str:
    from benchmarks import shared_planning as sp

    rows = measured_rows("SHARED_ROWS", sp.timed_pairs)
    return "\n".join([
        "## Planning shared across runs\n",
        "The runs one scenario's two videos and their signatures need (scenario 35 at yellow's levels 1 and "
        "2, red at 2, and the neutral counterpart of each social robot: 6 runs, 12 steps at most each, "
        "discrete) one after the other in one process, with one store of planners "
        "(`socialmdp.planning.shared`: fast planners by layout, root state and settings, each keeping its "
        "nested models and its mixture solves by their inputs) and without. Command: `python -m "
        "benchmarks.shared_planning --scenarios 35 --steps 12 [--shared]`, each timed as a whole process "
        "(start-up and loading included), the two in turn, 3 pairs after a warm-up pair; medians, and the "
        "median of the paired CPU ratios. built / hits: planners built and found in the store; kept_mib: "
        "what the store held at the end; identical: every run printed the same digest of its trajectories "
        "(the JSON without timings), with the store and without (tests/planning/test_shared_planning.py "
        "checks the reference trajectories to the last digit through it)."
        f"{rows_note('SHARED_ROWS', 'python -m benchmarks.shared_planning, timed as whole processes')}\n",
        table(rows)])


PHYSICAL_TOTALS = ("bench", "episodes", "pushes", "pushes_delivered", "push_success_rate", "push_target",
                   "observed_steps", "matching_steps", "match_rate", "match_target", "time_limit_steps",
                   "failed_commands", "reissued_unchanged", "faults", "imperfect_episodes", "workers",
                   "wall_seconds", "load_at_start", "load_at_end")
"""Columns of the physical section's totals table (one row per part, baselines beside what they compare)."""


def physical_section() -> str:
    from benchmarks import physical_bench as phb

    # Rows measured part by part (`python -m benchmarks.physical_bench --part P --out F.json`) may be
    # given as PHYSICAL_ROWS=F1.json,F2.json instead of measuring again here.
    rows = measured_rows("PHYSICAL_ROWS", phb.run)
    totals = [{k: r.get(k, "") for k in PHYSICAL_TOTALS} for r in rows if r.get("scenario") == "total"]
    episodes = [r for r in rows if r.get("scenario") != "total"]
    return "\n".join([
        "## Physical episodes\n",
        "Closed-loop MuJoCo episodes (`benchmarks/physical_bench.py`, its docstring defines every figure): "
        "the 72 paper scenarios x 30 steps, each on its own arrangement of the paper's world, and 20 seeded "
        "random layouts x 30 steps, "
        f"default planner and levels, on {phb.DEFAULT_WORKERS} worker processes; a push is delivered when "
        "its object is read in the intended cell, a step matches when the observed state equals the discrete "
        "transition's prediction from the observed start. Targets: pushes >= 99 % (72 x 30) and >= 97 % "
        "(random), steps matching >= 98 % on both, no step at the time limit on the paper's layout, episode "
        ">= 20x real time, loop <= 1.5x bare `mj_step`. With `PHYSICAL_BASELINE=<git ref>` (or `--baseline`) "
        "each part is repeated with that commit's code (a `baseline` total row). The paper's world under "
        "MuJoCo, its 72 on their own arrangements until the work is done, is measured by `make "
        "bench-paper-physical` into docs/EVALUATION_PHYSICAL.md, and the 144 videos end to end in the "
        "section on them below.\n",
        "Totals:\n", table(totals), "Episodes and speed:\n", table(episodes)])


def module_section(title: str, module: str, intro: str = "") -> Callable[[], str]:
    def section() -> str:
        mod = __import__(module, fromlist=["run"])
        rows = mod.run()
        return f"## {title}\n\n{intro + chr(10) if intro else ''}{table(rows)}"
    return section


SECTIONS: dict[str, Callable[[], str]] = {
    "decisions": decisions_section,
    "regret": regret_section,
    "scenarios": scenarios_section,
    "shared": shared_section,
    "render": module_section("Rendering: FrameRenderer against bare mujoco.Renderer",
                             "benchmarks.render_bench"),
    "physical": physical_section,
    "pipeline": module_section(
        "Stimulus pipeline",
        "benchmarks.pipeline_bench",
        "`render_stimulus` end to end (scene, physics, FrameRenderer, MP4, sidecar) of scenario 35's first "
        "step in real time (`--step-seconds physical`), against a bare `mujoco.Renderer` with the preset's "
        "settings rendering each newly rendered state beside it. fps_pipeline counts every video frame "
        "(frames of a scene at rest repeat the last image, `socialmdp.stimuli.step_video.STILL_QPOS`); "
        "fps_bare is per rendered state. With the fast preset the pipeline composites moving geoms over a "
        "cached static background (`socialmdp.video.render.FrameRenderer`), hence ratios above 1; the "
        "stimulus preset (shadows) renders every frame in full. The whole 144 end to end: `stimulus_set`.\n"),
    "stimulus_set": lambda: __import__("benchmarks.stimulus_set_bench", fromlist=["section"]).section(),
    "arm": lambda: __import__("benchmarks.arm_bench", fromlist=["section"]).section(),
}


MARK = "<!-- section: "


def _read_sections(path: Path) -> dict[str, str]:
    """The sections of an existing report, by name, so a partial re-run keeps the rest."""
    if not path.is_file():
        return {}
    out: dict[str, str] = {}
    for chunk in path.read_text().split(MARK)[1:]:
        name, _, body = chunk.partition(" -->\n")
        if name in SECTIONS:
            out[name] = body.rstrip("\n") + "\n"   # the separator "\n" is added again on writing
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("docs/PERFORMANCE.md"))
    parser.add_argument("--only", default=",".join(SECTIONS), help="comma-separated sections")
    args = parser.parse_args(argv)
    chosen = [s.strip() for s in args.only.split(",") if s.strip()]
    unknown = [s for s in chosen if s not in SECTIONS]
    if unknown:
        parser.error(f"unknown section {unknown[0]!r} (known: {', '.join(SECTIONS)})")
    head = ["# Performance\n", f"Machine: {machine()}.\n",
            "Command: `make bench` (`python -m benchmarks.run`; `--only SECTION,...` re-runs some and keeps "
            "the others). These machines are shared: every comparison is made side by side in one run. "
            "Each section says when it was measured.\n"]
    sections = _read_sections(args.out)
    for name in chosen:
        t0 = time.perf_counter()
        print(f"[bench] {name} ...", file=sys.stderr, flush=True)
        try:
            body = SECTIONS[name]()
        except Exception as e:  # a failing section is reported, the others still run
            body = f"## {name}\n\nFAILED: {type(e).__name__}: {e}\n"
        stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
        sections[name] = f"{body}\n({name}: measured {stamp}, {time.perf_counter() - t0:.0f} s, "\
                         f"load average {os.getloadavg()[0]:.1f})\n"
        ordered = [f"{MARK}{n} -->\n{sections[n]}" for n in SECTIONS if n in sections]
        tmp = args.out.with_suffix(".md.tmp")
        tmp.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text("\n".join(head + ordered))
        os.replace(tmp, args.out)
    print(f"[bench] wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
