"""A study's ratings beside the models: Table II's human row from the data, and the Fig. 2 scatter.

The per-interaction correlations and the Fig. 3 curves with the humans beside the models are the
evaluation's own (`socialmdp.inference.experiments.evaluation.human_correlations`, ``plot_curves``),
fed the mean ratings `socialmdp.study.data.read_study_ratings` makes.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from socialmdp.atomic import atomic_write, write_text_atomic
from socialmdp.inference.experiments.evaluation import (
    OBSERVER_TITLES,
    EvaluationRun,
    HumanRatings,
    human_correlations,
    rated_points,
    top_credit,
)
from socialmdp.inference.observers.observer import INTERACTIONS, SOCIALS
from socialmdp.study.data import StudyRatings, ratings_csv


def human_table_row(run: EvaluationRun, data: StudyRatings) -> dict[str, float]:
    """Table II's human row: each participant's top label at each video's last step, scored as
    `socialmdp.inference.experiments.evaluation.table_ii` scores an observer's (ties share the credit),
    against the evaluated episodes' true goals; physical: the goal each participant chose at the last step.

    Returns:
        The columns of ``table_ii`` (accuracies and the counts ``n_<goal>``, ``n_physical``).
    """
    credit: dict[str, list[float]] = {x.value: [] for x in SOCIALS}
    phys: list[float] = []
    last = data.last
    for n, k, social, goal in zip(last["scenario"], last["robot"], last["social"], last["goal"], strict=True):
        truth = run.episodes[int(n)].truth[int(k)]
        p = np.asarray(social, dtype=float)
        credit[truth.social.value].append(top_credit(p, SOCIALS.index(truth.social)))
        phys.append(1.0 if str(goal) == truth.goal.label else 0.0)
    row = {x.value: float(np.mean(credit[x.value])) if credit[x.value] else float("nan") for x in SOCIALS}
    scored = [row[x.value] for x in INTERACTIONS if credit[x.value]]
    row["overall"] = float(np.mean(scored)) if scored else float("nan")
    row["physical"] = float(np.mean(phys)) if phys else float("nan")
    for x in SOCIALS:
        row[f"n_{x.value}"] = len(credit[x.value])
    row["n_physical"] = len(phys)
    return row


def plot_scatter(run: EvaluationRun, ratings: HumanRatings, path: Path) -> Path:
    """Fig. 2: per interaction (columns) and observer (rows), the model's confidence against the humans'."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(run.settings.observers)
    corr = human_correlations(run, ratings)
    fig, axes = plt.subplots(len(names), len(INTERACTIONS), squeeze=False, sharex=True, sharey=True,
                             figsize=(2.4 * len(INTERACTIONS), 2.3 * len(names) + 0.5))
    for r, name in enumerate(names):
        model, human = rated_points(run, ratings, name)
        for c, x in enumerate(INTERACTIONS):
            ax = axes[r][c]
            ax.scatter(human[:, c], model[:, c], s=9, alpha=0.6)
            ax.set_ylim(-0.03, 1.03)
            ax.set_xlim(-3, 103)  # the study's scale, 0-100
            r_text = "n/a" if corr[name][x.value] != corr[name][x.value] else f"{corr[name][x.value]:.2f}"
            ax.set_title(f"{x.value}: r = {r_text}", fontsize=8)
            if c == 0:
                ax.set_ylabel(f"{OBSERVER_TITLES[name]}\nP(interaction)", fontsize=7)
            if r == len(names) - 1:
                ax.set_xlabel("human confidence (mean)", fontsize=7)
            ax.tick_params(labelsize=6)
    fig.suptitle(f"Model against human confidence, every rated step ({len(ratings.scenario)} points)",
                 fontsize=9)
    fig.tight_layout()

    def write(p: Path) -> None:
        fig.savefig(p, dpi=110, format="png")
    out = atomic_write(path, write)
    plt.close(fig)
    return out


def write_study_results(run: EvaluationRun, data: StudyRatings, out: Path,
                        figures: Path | None = None) -> dict[str, Path]:
    """Writes the mean ratings (the existing ratings format), the human Table II row (CSV) and the Fig. 2
    scatter; returns the paths by kind."""
    figures = Path(out) if figures is None else Path(figures)
    tag = run.source
    row = human_table_row(run, data)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    cols = list(row)
    w.writerow(["participants", *cols])
    w.writerow([len(data.participants), *(f"{row[c]:.6g}" for c in cols)])
    return {
        "human_ratings_csv": write_text_atomic(Path(out) / f"human_ratings_{tag}.csv",
                                               ratings_csv(data.ratings)),
        "human_table_csv": write_text_atomic(Path(out) / f"table2_human_{tag}.csv", buf.getvalue()),
        "scatter_png": plot_scatter(run, data.ratings, figures / f"human_scatter_{tag}.png"),
    }


def study_summary(run: EvaluationRun, data: StudyRatings) -> str:
    """What the evaluation printed of a study: who, the model-human correlations per interaction, and
    Table II's human row (beside the paper's)."""
    from socialmdp.inference.experiments.evaluation import table_markdown

    corr = human_correlations(run, data.ratings)
    head = "| Observer | " + " | ".join(x.value for x in INTERACTIONS) + " | overall |"
    lines = [f"Human ratings: {len(data.participants)} participant(s) ({', '.join(data.participants)}), "
             f"{len(data.ratings.scenario)} rated scenario steps and robots",
             "", "Correlation of model and human confidence (Pearson r; the paper's Social MDP: 0.784 "
             "overall)", "",
             head, "|" + "---|" * (len(INTERACTIONS) + 2)]
    for name, row in corr.items():
        lines.append(f"| {OBSERVER_TITLES[name]} | "
                     + " | ".join(_num(row[x.value]) for x in INTERACTIONS) + f" | {_num(row['overall'])} |")
    lines += ["", "Table II, human row from the data (top label at each video's last step)", "",
              table_markdown({"human": human_table_row(run, data)})]
    return "\n".join(lines)


def _num(x: float) -> str:
    return "n/a" if x != x else f"{x:.3f}"
