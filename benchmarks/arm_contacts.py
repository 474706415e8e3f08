"""What the two arms were doing at each control update at which they touched: the modes of arm-arm contact.

``python -m benchmarks.arm_contacts --scenarios 1,4,6`` runs each paper scenario as `benchmarks.arm_bench`
does (robot kind "arm", `STEPS` steps, frames at every control update) and, at every update with a contact
between a yellow and a red geom, records each arm's state:

- ``rest``: holding (a Hold task, or a task already done or failed: a failed arm backs to where it started);
- ``move``: a GoTo under way;
- ``approach``: a Push's legs before or after its pushing leg (approach, lift-over, retract);
- ``push``: a Push's pushing leg.

It prints one line per (step, states, touching geom pairs) with the number of updates, then per scenario and
in total the updates and episodes in each mode: both resting, one moving while the other rests, both moving.

``--random-layouts N`` runs each scenario's goals and levels on each of the seeded random layouts 0..N-1 of
`socialmdp.world.random_layouts` (seed 0; with short internal walls) instead of the paper's layout: a check
outside the 72 episodes of the benchmark.
"""

from __future__ import annotations

import argparse
import collections
from typing import Any

from benchmarks.arm_bench import STEPS, ArmMonitor, _settings
from socialmdp.env.mujoco_world import run_physical
from socialmdp.scenarios import paper_scenario
from socialmdp.world.random_layouts import random_layout

MODES = ("both resting", "one moving, other resting", "both moving")


def arm_state(controller: Any) -> str:
    """``rest``, ``move``, ``approach`` or ``push``: a `controllers.ArmController` now (module docstring)."""
    task, status = controller.task, controller.status.name
    if task is None or type(task).__name__ == "Hold" or status in ("DONE", "FAILED", "IDLE"):
        return "rest"
    if type(task).__name__ == "GoTo":
        return "move"
    legs, leg = getattr(controller, "_legs", []), getattr(controller, "_leg", 0)
    return "push" if leg < len(legs) and legs[leg].pushing else "approach"


def mode(states: tuple[str, str]) -> str:
    """The contact mode (one of `MODES`) of the two arms' states."""
    resting = sum(s == "rest" for s in states)
    return MODES[2 - resting]


class ContactModes(ArmMonitor):
    """`ArmMonitor` that also keeps, per contact update, the step, both arms' states and the geom pairs.

    Attributes:
        updates: Counter of ``(step, (yellow state, red state), geom pairs)``.
    """

    def __init__(self) -> None:
        super().__init__()
        self.updates: collections.Counter = collections.Counter()

    def on_frame(self, frame: Any) -> None:
        before = self.arm_arm_frames
        super().on_frame(frame)
        if self.arm_arm_frames == before:
            return
        model, data, owner = frame.model, frame.data, self._bound[3]
        pairs = set()
        for c in data.contact[:data.ncon]:
            a, b = int(c.geom1), int(c.geom2)
            if owner[a] >= 0 and owner[b] >= 0 and owner[a] != owner[b]:
                pairs.add(tuple(sorted((model.geom(a).name, model.geom(b).name))))
        states = tuple(arm_state(c) for c in self.world.engine.controllers)
        self.updates[(frame.step, states, tuple(sorted(pairs)))] += 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", required=True, help="comma-separated paper scenario numbers")
    parser.add_argument("--steps", type=int, default=STEPS)
    parser.add_argument("--random-layouts", type=int, default=0, metavar="N",
                        help="run on random layouts 0..N-1 (seed 0) instead of the paper's layout")
    args = parser.parse_args(argv)
    total: collections.Counter = collections.Counter()
    episodes: dict[str, set] = collections.defaultdict(set)
    numbers = [int(n) for n in args.scenarios.split(",") if n.strip()]
    layouts = range(args.random_layouts) if args.random_layouts else [None]
    runs = [(number, index) for index in layouts for number in numbers]
    for number, index in runs:
        layout = None if index is None else random_layout(0, index)
        name = f"scenario {number}" + ("" if index is None else f" on random layout {index}")
        monitor = ContactModes()
        traj = run_physical(paper_scenario(number, layout), _settings(args.steps, frames=True),
                            recorders=(monitor,))
        tot = traj.physical_report["totals"]
        total.update({"episodes": 1, "contact episodes": int(monitor.arm_arm_frames > 0),
                      "pushes": tot["pushes"], "delivered": tot["pushes_delivered"],
                      "steps": tot["observed_steps"], "matching": tot["matching_steps"]})
        print(f"{name}: {monitor.arm_arm_frames} contact updates, pushes "
              f"{tot['pushes_delivered']}/{tot['pushes']}, steps matching {tot['matching_steps']}/"
              f"{tot['observed_steps']}")
        per: collections.Counter = collections.Counter()
        for (step, states, pairs), count in sorted(monitor.updates.items()):
            print(f"  step {step}: {states[0]}/{states[1]} x{count} {', '.join('-'.join(p) for p in pairs)}")
            per[mode(states)] += count
            episodes[mode(states)].add(number if index is None else (number, index))
        total.update(per)
        print("  " + "; ".join(f"{m}: {per[m]}" for m in MODES))
    print("total: " + "; ".join(f"{m}: {total[m]} updates in {len(episodes[m])} episodes "
                                f"{sorted(episodes[m])}" for m in MODES))
    print(f"total: {total['contact episodes']} of {total['episodes']} episodes with contact, pushes "
          f"{total['delivered']}/{total['pushes']}, steps matching {total['matching']}/{total['steps']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
