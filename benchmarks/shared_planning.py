"""Planning shared across runs (`socialmdp.planning.shared`): the runs a scenario's two videos and their
signatures need, one after the other in this process, with or without one store of planners.

For each scenario: its runs at yellow's levels 1 and 2 (red at 2) and the neutral counterpart of each of
their social robots (`inference.experiments.signatures.runs_needed`), discrete, seed 0. Prints one JSON
line: the runs, their steps, the planners built and found in the store, what it held at the end, and a
digest of every trajectory (the JSON without timings), equal with and without ``--shared`` when sharing
changes nothing. Timed as a whole process, a run with ``--shared`` against one without, in turn:
``python -m benchmarks.shared_planning --scenarios 35 --steps 12 [--shared]``.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
from collections.abc import Sequence
from dataclasses import replace

from socialmdp.inference.experiments.signatures import RunKey, runs_needed
from socialmdp.planning.agent import make_agents
from socialmdp.planning.nested import PlannerConfig
from socialmdp.planning.shared import sharing
from socialmdp.scenarios import Scenario, paper_scenario
from socialmdp.simulate import run_discrete


def scenario_runs(numbers: Sequence[int], steps: int) -> list[Scenario]:
    """The runs of each scenario's two videos (yellow at levels 1 and 2) and their neutral counterparts."""
    out = []
    for n in numbers:
        cases = [paper_scenario(n).with_levels(yellow=lv) for lv in (1, 2)]
        keys = runs_needed(RunKey(s.layout, s.yellow, s.red, s.levels) for s in cases)
        out += [replace(cases[0], name=f"s{n} {k.yellow.social.value}/{k.red.social.value} {k.levels}",
                        layout=k.layout, yellow=k.yellow, red=k.red, levels=k.levels, steps=steps)
                for k in keys]
    return out


def run(numbers: Sequence[int], steps: int, shared: bool, config: PlannerConfig = PlannerConfig()) -> dict:
    """Every run of `scenario_runs`, in order, in one `sharing` block when ``shared``."""
    runs = scenario_runs(numbers, steps)
    digests, total_steps = [], 0
    with sharing() if shared else contextlib.nullcontext() as store:
        for s in runs:
            agents = make_agents(s.layout, s.yellow, s.red, s.levels, config)
            traj = run_discrete(s, config, agents=agents)
            text = json.dumps(traj.to_dict(timings=False), sort_keys=True)
            digests.append(hashlib.sha1(text.encode()).hexdigest()[:12])
            total_steps += len(traj.steps)
        held = {} if store is None else {"built": store.built, "hits": store.hits, "kept": len(store),
                                         "kept_mib": round(store.nbytes() / 2 ** 20, 1)}
    return {"scenarios": list(numbers), "runs": len(runs), "steps": total_steps, "shared": shared, **held,
            "trajectories": hashlib.sha1(" ".join(digests).encode()).hexdigest()[:16]}


def timed_pairs(numbers: Sequence[int] = (35,), steps: int = 12, pairs: int = 3) -> list[dict]:
    """This module's command with ``--shared`` and without, in turn (a warm-up pair first, not counted),
    each as a whole process: per mode the median CPU and wall seconds and peak RSS, and the median of the
    paired CPU ratios shared / alone; ``identical`` when every run printed the same trajectory digest."""
    import os
    import statistics
    import subprocess
    import sys
    import time

    base = [sys.executable, "-m", "benchmarks.shared_planning", "--scenarios", ",".join(map(str, numbers)),
            "--steps", str(steps)]
    runs: dict[bool, list[tuple[float, float, float, dict]]] = {True: [], False: []}
    for i in range(pairs + 1):
        for shared in (True, False):
            t0 = time.perf_counter()
            child = subprocess.Popen(base + ["--shared"] * shared, stdout=subprocess.PIPE, text=True)
            printed = child.stdout.read()
            _, status, usage = os.wait4(child.pid, 0)             # this child's own accounting
            wall = time.perf_counter() - t0
            if status != 0:
                raise RuntimeError(f"{' '.join(child.args)} exited with status {status}")
            if i:
                runs[shared].append((usage.ru_utime + usage.ru_stime, wall, usage.ru_maxrss / 1024,
                                     json.loads(printed)))
    ratios = [a[0] / b[0] for a, b in zip(runs[True], runs[False])]
    digests = {r[3]["trajectories"] for mode in runs.values() for r in mode}
    rows = [{"mode": "shared" if shared else "alone", "pairs": pairs,
             "cpu_s": statistics.median(r[0] for r in runs[shared]),
             "wall_s": statistics.median(r[1] for r in runs[shared]),
             "peak_rss_mib": statistics.median(r[2] for r in runs[shared]),
             **{k: v for k, v in runs[shared][0][3].items() if k not in ("trajectories", "shared")}}
            for shared in (True, False)]
    walls = [a[1] / b[1] for a, b in zip(runs[True], runs[False])]
    rows[0] |= {"cpu_ratio_shared_to_alone": statistics.median(ratios),
                "wall_ratio_shared_to_alone": statistics.median(walls), "identical": len(digests) == 1}
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.shared_planning", description=__doc__)
    parser.add_argument("--scenarios", default="35", help="paper scenarios, e.g. 2,35")
    parser.add_argument("--steps", type=int, default=12, help="the most steps of each run")
    parser.add_argument("--shared", action="store_true", help="one store of planners for every run")
    args = parser.parse_args(argv)
    print(json.dumps(run([int(x) for x in args.scenarios.split(",")], args.steps, args.shared)), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
