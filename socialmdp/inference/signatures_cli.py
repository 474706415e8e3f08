"""``socialmdp signatures``: run scenarios and their neutral counterparts, judge each signature, report.

The runs are kept in the run store under ``<out>/runs/`` (`socialmdp.run_store`), written as they finish, so
an interrupted run resumes; `socialmdp.inference.experiments.signature_report` writes the table
(``signatures.md``), the verdicts (``signatures.csv``) and a plot (``signatures.png``) at the end.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import asdict
from pathlib import Path

from socialmdp.command import add_object_margin_flag, int_at_least
from socialmdp.inference.experiments.evaluation import parse_scenarios
from socialmdp.inference.experiments.signature_report import write_signatures
from socialmdp.inference.experiments.signature_runs import (
    PARTNERS,
    export_scenarios,
    judge_cases,
    paper_cases,
    random_cases,
)
from socialmdp.scenarios import DEFAULT_LEVELS, MAX_STEPS, paper_scenarios
from socialmdp.settings import add_planner_flags, level_pair, planner_from_args


def progress(message: str) -> None:
    print(f"[signatures {time.strftime('%H:%M:%S')}] {message}", file=sys.stderr, flush=True)


def cmd_signatures(args: argparse.Namespace) -> int:
    if args.against is not None and not args.against.is_file():
        raise ValueError(f"--against {str(args.against)!r} is not a file (give a signatures.csv)")
    if args.random and args.object_margin:
        raise ValueError(f"--object-margin {args.object_margin}: it keeps the paper's scenarios' objects off "
                         "the edge; the random layouts (--random) have their own rules")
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
        wanted = set(parse_scenarios(args.scenarios))
        scenarios = [s for s in paper_scenarios(object_margin=args.object_margin) if s.number in wanted]
        if levels is not None:
            scenarios = [s.with_levels(*levels) for s in scenarios]
        cases = paper_cases(scenarios)
        title = f"Signatures on {len(cases)} paper scenarios"
    out = Path(args.out)
    found, episodes = judge_cases(cases, config, args.seed, args.steps, out, args.workers, progress=progress)
    if not args.random:
        export_scenarios(scenarios, config, args.seed, args.steps, out)
    settings = {"levels": sorted({k.levels for _, k in cases}), "steps": args.steps, "seed": args.seed,
                "planner": asdict(config)}
    text = write_signatures(out, found, cases, episodes, title, settings, args.against)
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
    add_object_margin_flag(p)
    p.add_argument("--steps", type=int_at_least(1, maximum=MAX_STEPS), default=30)
    p.add_argument("--seed", type=int_at_least(0), default=0)
    add_planner_flags(p)
    p.add_argument("--workers", type=int_at_least(1), default=1)
    p.add_argument("--out", type=Path, default=Path("renders/signatures"))
    p.add_argument("--against", type=Path, default=None, metavar="CSV",
                   help="the signatures.csv of an earlier run of the same cases: say, per interaction, which "
                        "robots gained or lost their signature, with a sign test")
    p.set_defaults(func=cmd_signatures)
