"""The paper's 72 scenarios under MuJoCo, each until its work is done: a resumable batch and its report.

``python -m benchmarks.physical_paper --out renders/physical_paper [--scenarios N ...] [--yellow-level 2]
[--steps N] [--workers 1] [--discrete] [--docs docs/EVALUATION_PHYSICAL.md] [--json F]``
(``make bench-paper-physical``).

Each scenario runs in closed loop (`socialmdp.env.mujoco_world.run_physical`) on its own arrangement of the
paper's world, yellow at ``--yellow-level`` (default 2), red at the scenario's level, the default planner and
physics, no frames, until the work is over (the scenario's rule: at most `PAPER_STEP_CAP` steps; ``--steps``
caps it lower, for tests). Its trajectory JSON goes to ``<out>/scenario_NN.json``, written atomically by the
process that ran it as soon as it finishes, with a ``batch`` record: the run's key
(`physical_key`: `socialmdp.run_store.run_record`, i.e. scenario, levels, layout and every setting, and the
digest of the models and the controllers' gains), its wall seconds and the code's commit. A rerun skips
every file whose key is the run's and runs the others (a file cut short, damaged, of other settings or of
other models or gains is run again), so an interruption loses only the episodes under way. The key holds
no code version (as in the run store): after a change to the code, use another folder or empty it.
The folder is one that ``socialmdp evaluate --physical --trajectories`` reads.

Rows, one per scenario, are read from its file (`scenario_row`): steps, observed and matching steps, pushes
delivered / partial / failed (`socialmdp.physical.report`), time-limit steps, failed commands, faults,
freezes and blocking runs (`socialmdp.world.freezes`), how the episode ended, whether each goal holds at
the end, wall seconds; with ``--discrete``, ``as_discrete``: whether the episode is the discrete one of the
same settings and seed, step for step (`discrete_twins`, the discrete runs kept by `socialmdp.run_store` in
``<out>/discrete``). `imperfections` lists every mismatched step and every push not delivered. Totals are
held against the targets: pushes delivered >= 99 %, steps matching >= 98 %. ``--docs`` writes the section
"The paper's 72 under MuJoCo" into a Markdown file between `BEGIN` and `END` (its last version replaced;
the rest of the file kept).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from benchmarks.physical_bench import PUSH_TARGET, totals_row
from socialmdp.atomic import check_output_dir, write_json_atomic
from socialmdp.doc_sections import markers, write_marked
from socialmdp.run_store import RunStore, run_record
from socialmdp.scenarios import PAPER_STEP_CAP, Scenario, paper_scenario
from socialmdp.settings import PhysicsSettings, Settings

SCENARIOS = tuple(range(1, 73))
"""The paper's scenarios, all run by default."""
YELLOW_LEVEL = 2
"""Yellow's level (red keeps the scenario's)."""
SCHEMA = 1
"""Version of the ``batch`` record; a file of another version is run again."""
SECTION = "physical_paper"
"""The name of this batch's section of a Markdown page (`socialmdp.doc_sections`)."""
BEGIN, END = markers(SECTION)
REPO = Path(__file__).resolve().parents[1]
Progress = Callable[[str], None]


def batch_settings(steps: int | None = None) -> Settings:
    """The batch's settings: defaults, no frames, no discrete comparison run, ``steps`` (None: the
    scenario's own cap)."""
    return Settings(physics=PhysicsSettings(compare_discrete=False, frames=False), steps=steps)


def batch_scenario(number: int, yellow_level: int = YELLOW_LEVEL) -> Scenario:
    """Paper scenario ``number`` with yellow at ``yellow_level`` (its arrangement at that level)."""
    return paper_scenario(number).with_levels(yellow_level)


def entry_path(out: Path, number: int) -> Path:
    return Path(out) / f"scenario_{number:02d}.json"


def stored(path: Path, key: dict[str, Any]) -> dict[str, Any] | None:
    """The trajectory document at ``path`` when it is complete and of the run ``key``, else None."""
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    batch = doc.get("batch") if isinstance(doc, dict) else None
    if (not isinstance(batch, dict) or batch.get("schema") != SCHEMA or batch.get("run") != key
            or not isinstance(doc.get("physical_report"), dict)):
        return None
    return doc


def commit() -> str:
    """The code's commit, with ``+changes`` when tracked files differ from it ("" outside git)."""
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True,
                              text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=REPO,
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""
    return head + ("+changes" if dirty else "")


def physical_key(scenario, settings) -> dict[str, Any]:
    """A stored run's key: `run_record` and the models' and gains' digest
    (`socialmdp.physical.assets.physical_inputs_digest`), so that new physics runs again."""
    from socialmdp.physical.assets import physical_inputs_digest

    return {**run_record(scenario, settings), "physical_inputs": physical_inputs_digest()}


def run_entry(number: int, yellow_level: int, steps: int | None, out: Path, code: str) -> dict[str, Any]:
    """Worker: runs one scenario, writes its file atomically and returns the document as `stored` reads it."""
    from socialmdp.env.mujoco_world import run_physical

    scenario, settings = batch_scenario(number, yellow_level), batch_settings(steps)
    t0 = time.perf_counter()
    doc = run_physical(scenario, settings).to_dict(timings=True)
    doc["batch"] = {"schema": SCHEMA, "run": physical_key(scenario, settings),
                    "wall_seconds": round(time.perf_counter() - t0, 1), "code": code,
                    "finished": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    path = write_json_atomic(entry_path(out, number), doc)
    return json.loads(path.read_text(encoding="utf-8"))


def run_batch(out: Path, numbers: Sequence[int] = SCENARIOS, yellow_level: int = YELLOW_LEVEL,
              steps: int | None = None, workers: int = 1,
              progress: Progress | None = None) -> list[dict[str, Any]]:
    """Every scenario's trajectory document, in the order of ``numbers``: stored ones read, the others run on
    ``workers`` processes (1: in this one) and stored as each finishes; a progress line per scenario."""
    say = progress or (lambda line: None)
    keys = {n: physical_key(batch_scenario(n, yellow_level), batch_settings(steps)) for n in numbers}
    docs = {n: stored(entry_path(out, n), keys[n]) for n in numbers}
    todo = [n for n in numbers if docs[n] is None]
    say(f"{len(numbers)} scenarios, {len(numbers) - len(todo)} stored in {out}, {len(todo)} to run on "
        f"{workers} worker(s)")
    for n in numbers:
        if docs[n] is not None:
            say(f"scenario {n:2d} stored: {progress_text(docs[n])}")
    t0 = time.perf_counter()
    code = commit()
    for k, (n, doc) in enumerate(_computed(todo, yellow_level, steps, out, code, workers), start=1):
        docs[n] = doc
        say(f"{k}/{len(todo)} scenario {n:2d}: {progress_text(doc)} ({time.perf_counter() - t0:.0f} s)")
    return [docs[n] for n in numbers]


def _computed(todo: Sequence[int], yellow_level: int, steps: int | None, out: Path, code: str, workers: int):
    """Yields ``(number, document)`` of each scenario as it finishes."""
    if workers <= 1:
        for n in todo:
            yield n, run_entry(n, yellow_level, steps, out, code)
        return
    with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
        futures = {pool.submit(run_entry, n, yellow_level, steps, out, code): n for n in todo}
        for future in as_completed(futures):
            yield futures[future], future.result()


def progress_text(doc: dict[str, Any]) -> str:
    r = scenario_row(doc)
    return (f"{r['steps']} steps ({r['ended']}), {r['matching_steps']}/{r['observed_steps']} matching, "
            f"pushes delivered {r['pushes_delivered']}/{r['pushes']}, freezes {r['freezes']}, "
            f"{r['wall_seconds']} s")


def scenario_row(doc: dict[str, Any]) -> dict[str, Any]:
    """One scenario's counts, from its trajectory document."""
    tot = doc["physical_report"]["totals"]
    runs = doc.get("freezes", {}).get("runs", [])
    goals = doc["physical_report"]["goals"]
    row = {"scenario": doc["scenario"]["number"],
           "levels": f"{doc['scenario']['yellow']['level']}/{doc['scenario']['red']['level']}"}
    row.update({k: tot[k] for k in ("steps", "observed_steps", "matching_steps", "pushes", "pushes_delivered",
                                    "pushes_partial", "pushes_failed", "time_limit_steps", "failed_commands",
                                    "reissued_unchanged", "faults")})
    row.update({"freezes": sum(1 for f in runs if f.get("category") != "blocking"),
                "blocking": sum(1 for f in runs if f.get("category") == "blocking"),
                "ended": doc["ended"],
                "goals_at_end": "/".join("yes" if g["physical"]["at_end"] else "no" for g in goals.values()),
                "wall_seconds": doc.get("batch", {}).get("wall_seconds", "")})
    return row


def imperfections(doc: dict[str, Any]) -> list[dict[str, Any]]:
    """Every mismatched step and every push not delivered of one scenario, by step."""
    rep, number = doc["physical_report"], doc["scenario"]["number"]
    out = [{"scenario": number, "t": d["t"], "what": "step mismatch",
            "detail": "; ".join(f"{n} at {tuple(v['observed'])} not {tuple(v['intended'])}"
                                for n, v in d["entities"].items())} for d in rep["divergences"]]
    out += [{"scenario": number, "t": p["t"], "what": f"push {p['result']}",
             "detail": f"{p['robot']} pushed the {p['object']} {tuple(p['from'])} -> {tuple(p['intended'])}, "
                       f"ended at {tuple(p['observed'])} ({p['outcome']}"
                       f"{': ' + p['reason'] if p['reason'] else ''})"}
            for p in rep["pushes"] if p["result"] != "delivered"]
    out += [{"scenario": number, "t": t, "what": "time limit", "detail": "a task still running"}
            for t in rep["time_limit_steps"]]
    return sorted(out, key=lambda x: (x["t"], x["what"]))


def batch_totals(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The totals of `physical_bench.totals_row` over the scenario rows, with freezes and episodes done."""
    total = totals_row("paper72", list(rows), PUSH_TARGET)
    total.update({"freezes": sum(r["freezes"] for r in rows), "blocking": sum(r["blocking"] for r in rows),
                  "as_discrete": sum(1 for r in rows if r.get("as_discrete") == "yes") or "",
                  "episodes_done": sum(1 for r in rows if r["ended"] == "done"),
                  "steps": sum(r["steps"] for r in rows)})
    return total


def discrete_twins(docs: Sequence[dict[str, Any]], folder: Path, yellow_level: int = YELLOW_LEVEL,
                   steps: int | None = None, workers: int = 1,
                   progress: Progress | None = None) -> list[bool]:
    """Per document, whether its episode is the discrete one (`socialmdp.run_store.RunStore` in ``folder``:
    same scenario, settings and seed): the same cells and actions at every step and the same end."""
    requests = [(batch_scenario(d["scenario"]["number"], yellow_level), batch_settings(steps)) for d in docs]
    twins = RunStore(folder, progress).runs(requests, workers)

    def path(doc: dict[str, Any]) -> list:
        return [(s["cells"], s["actions"]) for s in doc["steps"]] + [doc["final_cells"]]

    return [path(d) == path(t) for d, t in zip(docs, twins, strict=True)]


TOTAL_FIELDS = ("episodes", "episodes_done", "steps", "observed_steps", "matching_steps", "match_rate",
                "match_target", "match_ok", "pushes", "pushes_delivered", "pushes_partial", "pushes_failed",
                "push_success_rate", "push_target", "push_ok", "time_limit_steps", "failed_commands",
                "reissued_unchanged", "faults", "freezes", "blocking", "as_discrete")
"""The totals table's fields, in order."""


def section(docs: Sequence[dict[str, Any]], command: str, seconds: float,
            twins: Sequence[bool] | None = None) -> str:
    """The Markdown section: what was run, the totals against the targets, the imperfections, per scenario
    (with ``twins``, `discrete_twins`, whether each episode is the discrete one)."""
    from benchmarks.run import machine, table

    rows = with_twins([scenario_row(d) for d in docs], twins)
    total = batch_totals(rows)
    flaws = [f for d in docs for f in imperfections(d)]
    codes = sorted({d.get("batch", {}).get("code", "") for d in docs} - {""})
    levels = sorted({r["levels"] for r in rows})
    return "\n".join([
        "## The paper's 72 under MuJoCo\n",
        f"The paper's scenarios ({len(rows)}) on their own arrangements of the paper's world "
        "(docs/PAPER_WORLD.md), in closed loop under MuJoCo (`benchmarks/physical_paper.py`, its docstring "
        f"defines every figure), levels yellow/red {', '.join(levels)}, default planner and physics, "
        f"each until its work is done (at most {PAPER_STEP_CAP} steps). A push is delivered when its object "
        "is read in the intended cell; a step matches when its observed cells equal the discrete "
        "transition's prediction from the observed start. Targets: pushes delivered >= 99 %, steps "
        "matching >= 98 %.\n",
        f"Command: `{command}`. Machine: {machine()}. Written "
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; the episodes' wall time "
        f"{sum(float(r['wall_seconds'] or 0) for r in rows) / 60:.0f} min in all (this invocation "
        f"{seconds / 60:.0f} min), code {', '.join(codes) or 'unknown'}.\n",
        "Totals:\n", table([{k: total[k] for k in TOTAL_FIELDS}]),
        "Every mismatched step, push not delivered and step at the time limit:\n",
        table(flaws) if flaws else "(none)\n",
        "Per scenario (freezes: runs of a robot with an open goal getting nowhere; blocking: the same "
        "against a hindering partner, counted apart; goals_at_end: yellow/red; as_discrete: the same cells "
        "and actions at every step as the discrete episode of the same settings and seed, when compared):\n",
        table(rows)])


def with_twins(rows: list[dict[str, Any]], twins: Sequence[bool] | None) -> list[dict[str, Any]]:
    """The rows with ``as_discrete`` ("yes" / "no", or "" when not compared)."""
    marks = ["" for _ in rows] if twins is None else ["yes" if t else "no" for t in twins]
    return [dict(r, as_discrete=m) for r, m in zip(rows, marks, strict=True)]


def write_section(path: Path, text: str) -> Path:
    """Writes ``text`` between `BEGIN` and `END` in ``path``: in place of the last version, else appended;
    ``socialmdp evaluate --docs`` keeps it when it rewrites the page."""
    return write_marked(path, SECTION, text)


def say(line: str) -> None:
    """A progress line on stderr."""
    print(f"[physical_paper] {line}", file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=Path("renders/physical_paper"),
                        help="folder of the trajectory files (kept between runs)")
    parser.add_argument("--scenarios", type=int, nargs="+", default=list(SCENARIOS))
    parser.add_argument("--yellow-level", type=int, default=YELLOW_LEVEL)
    parser.add_argument("--steps", type=int, default=None, help="cap below the scenarios' own (tests)")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--docs", type=Path, help="write the section into this Markdown file")
    parser.add_argument("--json", type=Path, help="also write the rows and totals here")
    parser.add_argument("--discrete", action="store_true",
                        help="also compare each episode with the discrete one (run store in OUT/discrete)")
    args = parser.parse_args(argv)
    bad = [n for n in args.scenarios if n not in SCENARIOS]
    if bad:
        parser.error(f"scenario {bad[0]} is not a paper scenario (1-72)")
    check_output_dir(args.out)
    t0 = time.perf_counter()
    docs = run_batch(args.out, args.scenarios, args.yellow_level, args.steps, args.workers, say)
    twins = discrete_twins(docs, args.out / "discrete", args.yellow_level, args.steps, args.workers,
                           say) if args.discrete else None
    rows = with_twins([scenario_row(d) for d in docs], twins)
    total = batch_totals(rows)
    print(json.dumps({k: total[k] for k in TOTAL_FIELDS}))
    if args.json:
        write_json_atomic(args.json, {"rows": rows, "totals": total,
                                      "imperfections": [f for d in docs for f in imperfections(d)]})
    if args.docs:
        argv_text = " ".join(argv if argv is not None else sys.argv[1:])
        write_section(args.docs, section(docs, f"python -m benchmarks.physical_paper {argv_text}",
                                         time.perf_counter() - t0, twins))
        print(f"[physical_paper] wrote the section into {args.docs}", file=sys.stderr)
    return 0 if total["push_ok"] and total["match_ok"] else 1


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    raise SystemExit(main())
