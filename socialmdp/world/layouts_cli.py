"""The ``socialmdp layouts`` command: the built-in maps, seeded random ones (``--random N --seed S``), or
seeded arrangements in the paper's template (``--template N --seed S``)."""

from __future__ import annotations

import argparse
from pathlib import Path


def cmd_layouts(args: argparse.Namespace) -> int:
    from socialmdp.atomic import atomic_write, check_output_dir
    from socialmdp.world.layout import builtin_layout
    from socialmdp.world.random_layouts import layout_map, random_layouts

    if args.out is not None:
        check_output_dir(args.out)
    if args.template is not None:
        from socialmdp.world.arrangements import template_arrangements

        layouts = template_arrangements(args.template, args.seed)
    elif args.random is None:
        from importlib import resources

        files = resources.files("socialmdp.world") / "layouts"
        layouts = [builtin_layout(p.name[:-4]) for p in sorted(files.iterdir(), key=lambda p: p.name)
                   if p.name.endswith(".txt")]
    else:
        layouts = random_layouts(args.random, args.seed)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
    for layout in layouts:
        text = f"; {layout.name}\n{layout_map(layout)}\n"
        if args.out is None:
            print(text)
        else:
            path = args.out / f"{layout.name}.txt"
            atomic_write(path, lambda p, text=text: p.write_text(text))
            print(path)
    return 0


def _count(text: str) -> int:
    n = int(text)
    if n < 1:
        raise argparse.ArgumentTypeError(f"need a count >= 1, got {n}")
    return n


def _seed(text: str) -> int:
    n = int(text)
    if n < 0:
        raise argparse.ArgumentTypeError(f"--seed must be >= 0, got {n}")
    return n


def add_layouts_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``layouts`` sub-command (its handler is in ``func``)."""
    p = subparsers.add_parser("layouts", help="print the built-in maps, or N seeded random 10x10 maps",
                              description=__doc__)
    p.add_argument("--random", type=_count, metavar="N",
                   help="draw N random 10x10 layouts (every goal reachable by each robot alone, the other "
                        "objects in the way)")
    p.add_argument("--template", type=_count, metavar="N",
                   help="draw N arrangements in the paper's template (its 11x11 frame, landmarks and cones; "
                        "robots on the bottom rows, objects on the middle rows)")
    p.add_argument("--seed", type=_seed, default=0, help="seed of the random layouts (default 0)")
    p.add_argument("--out", type=Path, help="write each map to DIR/<name>.txt instead of printing it")
    p.set_defaults(func=cmd_layouts)
    return p
