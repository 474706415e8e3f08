"""Planning shared across runs (`socialmdp.planning.shared`): the runs a scenario's two videos and their
signatures need, one after the other in this process, with or without one store of planners.

For each scenario: its runs at yellow's levels 1 and 2 (red at 2) and the neutral counterpart of each of their
social robots (`inference.signatures.runs_needed`), discrete, seed 0. Prints one JSON line: the runs, their
steps, the planners built and found in the store, what it held at the end, and a digest of every trajectory
(the JSON without timings), equal with and without ``--shared`` when sharing changes nothing. Timed as a
whole process, a run with ``--shared`` against one without, in turn:
``python -m benchmarks.shared_planning --scenarios 35 --steps 12 [--shared]``.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
from collections.abc import Sequence
from dataclasses import replace

from socialmdp.inference.signatures import RunKey, runs_needed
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
