"""The signatures' report: rates and reasons per interaction, the verdicts as CSV, a plot, freezes and
blocking, and the comparison with an earlier run of the same cases (``signatures.md``, ``.csv``, ``.png``)."""

from __future__ import annotations

import csv
import json
from collections.abc import Mapping, Sequence
from pathlib import Path

from socialmdp.atomic import atomic_write, write_csv_atomic, write_text_atomic
from socialmdp.inference.experiments.signatures import (
    RunKey,
    Verdict,
    distinct_trajectories,
    mutual_exchanges,
    rates,
    shared_trajectories,
)
from socialmdp.inference.observers.observer import Episode
from socialmdp.rewards import SOCIAL_GOALS, SocialGoal
from socialmdp.world.freezes import DEFAULT_K, Freeze, find_freezes

INTERACTION_NAMES = tuple(s.value for s in SOCIAL_GOALS if s is not SocialGoal.NONE)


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


def write_signatures(out: Path, found: Sequence[Verdict], cases: Sequence[tuple[str, RunKey]],
                     episodes: Mapping[RunKey, Episode], title: str, settings: dict,
                     against: Path | None = None) -> str:
    """Writes ``signatures.md`` (`report`, with the comparison with the ``signatures.csv`` of an earlier run
    ``against`` when given), ``signatures.csv`` (`verdict_rows`) and ``signatures.png`` (`plot`) into
    ``out``; returns the report's text."""
    text = report(found, [(label, episodes[k]) for label, k in cases], title, settings,
                  freeze_runs(cases, episodes))
    if against is not None:
        text += ("\n## Against " + str(against) + "\n\nThe same robots, verdict by verdict:\n\n"
                 + paired_comparison(found, read_verdicts(against)))
    write_text_atomic(out / "signatures.md", text)
    write_csv_atomic(out / "signatures.csv", verdict_rows(found))
    plot(found, out / "signatures.png", title)
    return text
