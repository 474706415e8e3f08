"""``socialmdp compare-paper``: the paper's scenarios run here and held against its published trajectories."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from socialmdp.atomic import write_text_atomic
from socialmdp.command import add_object_margin_flag
from socialmdp.inference.experiments.evaluation import parse_scenarios
from socialmdp.inference.experiments.paper_videos import (
    paired_table,
    paper_trajectories,
    parse_run_key,
    read_run_rows,
    run_key,
    run_paper_scenarios,
    write_comparison,
)


def _numbers(text: str) -> list[int] | str:
    """``"published"`` (kept as it is: the scenarios the compared trajectories cover), or ranges
    (`parse_scenarios`)."""
    if text == "published":
        return text
    try:
        return list(parse_scenarios(text))
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def comparable_levels(text: str, numbers: list[int], paper: dict) -> list[int]:
    """Yellow's levels from ``text`` (``"1,2"``), each one the trajectories ``paper`` hold runs of, with at
    least one of scenarios ``numbers`` among them (the others still run: over the 72 they give distinct
    trajectories and identical pairs).

    Raises:
        ValueError: naming the level, or the runs, that have nothing to be compared with.
    """
    try:
        levels = [int(x) for x in str(text).split(",")]
    except ValueError:
        raise ValueError(f"--levels must be yellow's levels separated by commas, e.g. 1,2; got {text!r}"
                         ) from None
    held = sorted({parse_run_key(k)[1] for k in paper})
    for level in levels:
        if level not in held:
            raise ValueError(f"--levels {level}: the paper's trajectories hold runs of yellow at levels "
                             f"{', '.join(map(str, held))} only")
    if not any(run_key(n, level) in paper for n in numbers for level in levels):
        runs = ", ".join(run_key(n, level) for n in numbers[:4] for level in levels)
        more = ", ..." if len(numbers) > 4 else ""
        raise ValueError(f"--scenarios: none of the runs asked for ({runs}{more}) "
                         "has a trajectory of the paper's to compare with (the shipped ones are the "
                         "odd-numbered scenarios; others by --trajectories FILE)")
    return levels


def add_compare_parser(sub: argparse._SubParsersAction) -> None:
    from socialmdp.settings import add_settings_flags

    p = sub.add_parser("compare-paper", help="run the paper's scenarios and compare them with its videos")
    p.add_argument("--scenarios", type=_numbers, default="published",
                   help="'published' (default: the scenarios the paper's trajectories cover, the "
                        "odd-numbered half unless --trajectories names others) or 1-72")
    add_object_margin_flag(p)
    p.add_argument("--trajectories", type=Path, metavar="FILE",
                   help="the paper's trajectories to compare with, in the format of the shipped odd half "
                        "(scenarios/data/paper/trajectories_odd.json), e.g. the held-back even half")
    p.add_argument("--levels", default="2", help="yellow's levels, e.g. 1,2 (default 2)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", type=Path, default=Path("renders/compare_paper"))
    p.add_argument("--figures", action="store_true",
                   help="also draw each run beside the paper's (OUT/figures/S{N}level{L}.png)")
    p.add_argument("--against", type=Path, metavar="DIR",
                   help="an earlier compare-paper's --out: wins and losses run by run on outcome and labour, "
                        "with a sign test (written to OUT/against.md)")
    add_settings_flags(p)
    p.set_defaults(func=cmd_compare)


def cmd_compare(args: argparse.Namespace) -> int:
    from socialmdp.settings import settings_from_args

    before = read_run_rows(args.against) if args.against else None       # fail before the runs
    paper = paper_trajectories(args.trajectories)                          # a bad file: one line, status 2
    numbers = (sorted({parse_run_key(k)[0] for k in paper}) if args.scenarios == "published"
               else args.scenarios)
    levels = comparable_levels(args.levels, numbers, paper)
    ours = run_paper_scenarios(numbers, levels, settings_from_args(args), args.out / "runs", args.workers,
                               progress=lambda m: print(m, file=sys.stderr, flush=True),
                               object_margin=args.object_margin)
    results, over_all = write_comparison(levels, ours, args.out, args.figures, paper)
    for result in results:
        print(" ".join(f"{k}={v}" for k, v in result.summary().items()))
    if before is not None:
        table = paired_table(results, before)
        write_text_atomic(args.out / "against.md", f"Against {args.against}:\n\n{table}")
        print(table)
    if over_all is not None:
        print(over_all)
    print(args.out / "summary.md")
    return 0
