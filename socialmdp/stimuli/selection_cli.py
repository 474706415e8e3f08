"""``socialmdp select``: which paper scenario to render for each interaction, so that each video shows it.

Runs the candidates discretely (no MuJoCo, no OpenGL), judges them by the signature rules and prints one
line per choice; writes ``OUT/selection.json`` (per layout and label, the chosen scenarios, whether each
shows, what was tried). ``--per-label K`` asks for K stimuli per label. With ``--random N`` it chooses on
N seeded random layouts and says, per label, on how many a scenario shows it. The rule is
`socialmdp.stimuli.selection`'s; docs/SIGNATURES.md ("Selecting stimuli") states it.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict
from pathlib import Path

from socialmdp.atomic import atomic_write
from socialmdp.command import int_at_least
from socialmdp.scenarios import DEMO_STEPS, MAX_STEPS
from socialmdp.stimuli.selection import LABELS, Choice, select_showing


def _labels(text: str) -> tuple[str, ...]:
    labels = LABELS if text == "all" else tuple(part.strip() for part in text.split(",") if part.strip())
    bad = [label for label in labels if label not in LABELS]
    if bad or not labels:
        raise argparse.ArgumentTypeError(f"--labels {text!r}: use 'all' or some of {','.join(LABELS)}")
    return labels


def selection_record(choices: list[Choice]) -> dict:
    """One layout's part of ``selection.json``: per label, a list of its choices (the scenario, whether it
    shows, whether it repeats a chosen video, the candidates judged for it)."""
    record: dict[str, list] = {}
    for c in choices:
        record.setdefault(c.label, []).append(
            {"scenario": None if c.scenario is None else c.scenario.number, "shows": c.shows,
             "repeats": c.repeats, "tried": [list(t) for t in c.tried]})
    return record


def _layouts(args: argparse.Namespace) -> list:
    """The layouts to choose on: ``--random N`` seeded maps, else ``--layout`` (default: the paper's)."""
    from socialmdp.world.layout import load_layout

    if args.random:
        if args.layout is not None:
            raise ValueError("give --layout or --random, not both")
        from socialmdp.world.random_layouts import random_layouts

        return random_layouts(args.random, seed=args.layout_seed)
    return [None if args.layout is None else load_layout(args.layout)]


def summary_table(per_layout: dict[str, list[Choice]]) -> str:
    """Per label, on how many layouts a scenario shows it (Markdown)."""
    lines = ["| label | layouts where a scenario shows it |", "|---|---|"]
    labels = dict.fromkeys(c.label for c in next(iter(per_layout.values()), []))
    for label in labels:
        shown = sum(any(c.shows for c in choices if c.label == label) for choices in per_layout.values())
        lines.append(f"| {label} | {shown} / {len(per_layout)} |")
    return "\n".join(lines)


def cmd_select(args: argparse.Namespace) -> int:
    from socialmdp.inference.experiments.evaluation import parse_scenarios
    from socialmdp.scenarios import paper_scenarios
    from socialmdp.settings import planner_from_args

    config = planner_from_args(args)
    wanted = set(parse_scenarios(args.scenarios))
    per_layout: dict[str, list[Choice]] = {}
    for layout in _layouts(args):
        scenarios = [s for s in paper_scenarios(layout) if s.number in wanted]
        if args.levels:
            scenarios = [s.with_levels(*args.levels) for s in scenarios]
        name = scenarios[0].layout.name
        choices = select_showing(scenarios, config, steps=args.steps, seed=args.seed, labels=args.labels,
                                 per_label=args.per_label, out=args.out, workers=args.workers)
        per_layout[name] = choices
        if args.random:
            print(f"{name}:")
        for c in choices:
            print(("  " if args.random else "") + c.line())
    settings = {"scenarios": args.scenarios, "layout": None if args.layout is None else str(args.layout),
                "random": args.random, "layout_seed": args.layout_seed, "levels": args.levels,
                "steps": args.steps, "seed": args.seed, "planner": asdict(config)}
    record = {"settings": settings,
              "layouts": {name: selection_record(choices) for name, choices in per_layout.items()}}
    path = args.out / "selection.json"
    atomic_write(path, lambda p: p.write_text(json.dumps(record, indent=1)))
    if args.random:
        print(summary_table(per_layout))
    if not args.random:
        numbers = ",".join(str(c.scenario.number) for c in per_layout[name] if c.scenario is not None)
        where = f" --layout {args.layout}" if args.layout is not None else ""
        levels = f" --yellow-level {args.levels[0]} --red-level {args.levels[1]}" if args.levels else ""
        print(f"to render them (with the same planner flags): socialmdp render --scenarios {numbers}{where}"
              f"{levels} --steps {args.steps} --seed {args.seed} --check-signatures")
    wanted_total = len(per_layout) * len(args.labels) * args.per_label
    shown = sum(c.shows for choices in per_layout.values() for c in choices)
    print(f"{shown} of {wanted_total} stimuli asked for show their label; written: {path}")
    return 0


def add_select_parser(sub: argparse._SubParsersAction) -> None:
    from socialmdp.settings import add_planner_flags, level_pair

    p = sub.add_parser(
        "select", help="choose, per interaction, a paper scenario whose video shows it",
        description="For each label (neutral and the five interactions) choose the scenario to render: the "
                    "first candidate (scenarios with only that interaction, both robots holding it first; "
                    "an exchange needs both) whose every social robot shows its signature over the "
                    "episode's discrete steps, with a trajectory none chosen before has. Discrete runs only; "
                    "cached under OUT/runs. Writes OUT/selection.json.")
    p.add_argument("--scenarios", default="1-72", help="paper scenarios to choose from, e.g. 1-36")
    p.add_argument("--layout", type=Path, default=None, help="an ASCII map file to run the scenarios on")
    p.add_argument("--random", type=int_at_least(0), default=0, metavar="N",
                   help="instead, choose on each of N seeded random layouts (socialmdp layouts --random N)")
    p.add_argument("--layout-seed", type=int_at_least(0), default=0, help="seed of the random layouts")
    p.add_argument("--levels", type=level_pair, default=None, metavar="Y,R",
                   help="yellow,red levels (default: the scenarios')")
    p.add_argument("--labels", type=_labels, default=LABELS, metavar="all|L[,L...]",
                   help="which labels, in the order chosen (default: all)")
    p.add_argument("--per-label", type=int_at_least(1), default=1, metavar="K",
                   help="up to K stimuli per label, each a trajectory of its own (default: 1)")
    p.add_argument("--steps", type=int_at_least(1, maximum=MAX_STEPS), default=DEMO_STEPS,
                   help=f"discrete steps of each stimulus (default: {DEMO_STEPS}, the demo's)")
    p.add_argument("--seed", type=int_at_least(0), default=0)
    add_planner_flags(p)
    p.add_argument("--workers", type=int_at_least(1), default=1)
    p.add_argument("--out", type=Path, default=Path("renders/selection"))
    p.set_defaults(func=cmd_select)
