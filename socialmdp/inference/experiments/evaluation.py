"""Evaluation of the observers on the 72 scenarios: Table II, confusion matrix, Fig. 3 curves, human ratings.

Scoring (Table II). At the last step of each scenario every robot whose true social goal is
not neutral is scored: the observer's top social label is correct when it is that robot's
true goal; a tie of k labels at the top earns 1/k if the true one is among them (the
accuracy of a uniformly random tie-break, in expectation). So a scenario can contribute two
scored robots (e.g. 7, cooperation and cooperation), one (e.g. 1: only red has a social goal) or
none (6 and 42). Per interaction the accuracy is the mean over its scored robots; "overall" is
the mean of the five interaction accuracies; robots whose true goal is neutral are scored
the same way and reported apart ("neutral"). Physical-goal accuracy is over every robot of
every scenario. Row order of every per-step array: see `socialmdp.inference.observers.observer`.

Caching. Trajectories (the run store, `socialmdp.run_store`, under ``<out>/runs``), the fitted cue model
and every observer's posteriors (``<out>/posteriors/<source>/<observer>/scenario_NN.npz``, with
the settings they were made with) are written atomically as they are made, so an interrupted
run resumes where it stopped; a file made with other settings is recomputed.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import pickle
import sys
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field, replace
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from socialmdp.atomic import atomic_write, write_text_atomic
from socialmdp.inference.observers.cue_training import TrainingSpec, training_episodes
from socialmdp.inference.observers.cues import CueModel, CueObserver
from socialmdp.inference.observers.hypotheses import ACTION_TAU, OBSERVER_HORIZON, PlannerCache
from socialmdp.inference.observers.inverse_planning import InverseObserver
from socialmdp.inference.observers.observer import (
    INTERACTIONS,
    SOCIAL_NAMES,
    SOCIALS,
    Episode,
    Observer,
    Posterior,
    observe_all,
)
from socialmdp.inference.observers.replay import ReplayObserver
from socialmdp.inference.observers.social_mdp import SocialMDPObserver
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import AgentType
from socialmdp.run_store import RunStore
from socialmdp.scenarios import Scenario
from socialmdp.settings import Settings
from socialmdp.world.layout import AGENTS

OBSERVERS = ("social_mdp_replay", "social_mdp", "inverse_planning", "cue_based")
OBSERVER_TITLES = {"social_mdp_replay": "Social MDP (replay)", "social_mdp": "Social MDP (point estimates)",
                   "inverse_planning": "Inverse planning", "cue_based": "Cue-based", "human": "Human"}
TABLE_COLUMNS = tuple(x.value for x in INTERACTIONS) + ("overall", "physical")
PAPER_TABLE_II: dict[str, tuple[float, ...]] = {
    "human": (0.934, 0.952, 0.623, 0.724, 0.876, 0.823, 0.974),
    "social_mdp": (0.845, 0.851, 0.471, 0.651, 0.814, 0.726, 0.831),
    "inverse_planning": (0.763, 0.784, 0.261, 0.283, 0.197, 0.457, 0.783),
    "cue_based": (0.461, 0.434, 0.127, 0.156, 0.083, 0.252, 0.432),
}
"""The paper's Table II, columns `TABLE_COLUMNS`."""
PAPER_MODEL = {"social_mdp_replay": "social_mdp", "social_mdp": "social_mdp",
               "inverse_planning": "inverse_planning", "cue_based": "cue_based"}
"""The paper's model each of our observers implements (its row follows the last of ours)."""
PAPER_TITLES = {"social_mdp": "Social MDP", "inverse_planning": "Inverse planning", "cue_based": "Cue-based"}
FIG3_SCENARIOS = (12, 14, 21, 28, 35, 42)
"""One scenario per interaction for the Fig. 3 curves: 12 (cooperation, the one the paper's text
names), 14 conflict, 21 competition, 28 coercion, 35 exchange (both robots share the goal in
14-35), 42 neutral."""
SOCIAL_MDP_MODEL = "v3: goal support 0.9/3, social confidence 0.5, exchange gate mixture"
"""Stored beside cached Social MDP posteriors: change it when the observer's model changes."""
RATING_COLUMNS = ("scenario", "step", "robot") + SOCIAL_NAMES
RUNS = "runs"
"""The run store's folder inside an evaluation's folder."""


def progress(message: str) -> None:
    """One progress line on stderr."""
    print(f"[evaluate {time.strftime('%H:%M:%S')}] {message}", file=sys.stderr, flush=True)


# ----- settings ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class EvaluationSettings:
    """Everything the results depend on.

    Attributes:
        scenarios: Paper scenario numbers to evaluate.
        observers: Observer names, from `OBSERVERS`.
        trajectory: The robots' planner settings when generating discrete trajectories (a reading's
            included), which the replay observer replays.
        seed: Seed of the generated trajectories.
        object_margin: The generated scenarios' objects kept this many cells off the lattice's edge
            (`socialmdp.world.Layout.object_margin`; 0, the default world).
        observer_horizon: Planner horizon of the model-based observers.
        observer_levels: Levels at which the Social MDP observer models ``(yellow, red)``.
        tau: Softmax temperature of the observers' models (how modelled robots model each other).
        action_tau: Temperature of the watched robot's own action choice in the observers'
            likelihood (the simulated robots act greedily: a large value).
        lapse: Lapse rate of the model-based observers.
        training: How the cue model's training episodes are generated.
    """

    scenarios: tuple[int, ...] = tuple(range(1, 73))
    observers: tuple[str, ...] = OBSERVERS
    trajectory: PlannerConfig = field(default_factory=PlannerConfig)
    seed: int = 0
    object_margin: int = 0
    observer_horizon: int = OBSERVER_HORIZON
    observer_levels: tuple[int, int] = (2, 2)
    tau: float = 2.0
    action_tau: float = ACTION_TAU
    lapse: float = 0.05
    training: TrainingSpec = field(default_factory=TrainingSpec)

    def __post_init__(self) -> None:
        unknown = [o for o in self.observers if o not in OBSERVERS]
        if unknown:
            raise ValueError(f"unknown observer {unknown[0]!r} (known: {list(OBSERVERS)})")
        bad = [n for n in self.scenarios if not 1 <= n <= 72]
        if bad:
            raise ValueError(f"scenario {bad[0]} is not between 1 and 72")
        if self.object_margin < 0:
            raise ValueError(f"object_margin must be >= 0, got {self.object_margin}")

    def observer_config(self) -> PlannerConfig:
        """The planner the model-based observers (Social MDP, inverse planning) model the robots with: the
        robots' own (`trajectory`, a reading's rewards and fields included) at the observers' horizon and
        tau."""
        return replace(self.trajectory, horizon=self.observer_horizon, tau=self.tau)

    def observer_key(self, name: str) -> str:
        """The settings an observer's posteriors depend on, as a string stored beside them."""
        if name == "cue_based":
            return json.dumps({"training": asdict(self.training)}, sort_keys=True)
        d = {"horizon": self.observer_horizon, "tau": self.tau, "lapse": self.lapse,
             "action_tau": self.action_tau, "planner": asdict(self.observer_config())}
        if name == "social_mdp":
            d["levels"] = list(self.observer_levels)
            d["model"] = SOCIAL_MDP_MODEL
        if name == "social_mdp_replay":
            d = {"planner": asdict(self.trajectory), "lapse": self.lapse,
                 "action_tau": self.action_tau, "levels": "the episode's"}
        return json.dumps(d, sort_keys=True)

    def robots(self) -> Settings:
        """The settings that generate the discrete trajectories: `trajectory` and the seed."""
        return Settings(planner=self.trajectory, seed=self.seed)

    def scenario(self, number: int) -> Scenario:
        """Paper scenario ``number`` as the evaluation generates it (its objects `object_margin` off the
        edge)."""
        from socialmdp.scenarios import paper_scenario

        return paper_scenario(number, object_margin=self.object_margin)


def parse_scenarios(text: str) -> tuple[int, ...]:
    """``"1-72"``, ``"3,5,10-12"`` -> scenario numbers (ValueError naming a bad part)."""
    out: list[int] = []
    for part in text.split(","):
        part = part.strip()
        try:
            a, b = (int(x) for x in part.split("-", 1)) if "-" in part[1:] else (int(part), int(part))
        except ValueError:
            raise ValueError(f"bad scenario range {part!r} (use e.g. 1-72 or 3,5,10-12)") from None
        if a > b:
            raise ValueError(f"scenario range {part!r} is empty: give the lower number first, {b}-{a}")
        out.extend(range(a, b + 1))
    bad = [n for n in out if not 1 <= n <= 72]
    if bad:
        raise ValueError(f"scenario {bad[0]} is not between 1 and 72")
    return tuple(sorted(set(out)))


# ----- trajectories --------------------------------------------------------------------------------
def discrete_episode(number: int, settings: EvaluationSettings, out: Path) -> Episode:
    """Scenario ``number`` run discretely with the robots' settings (`EvaluationSettings.robots`), kept in the
    run store under ``out/runs``."""
    return Episode.from_json(RunStore(out / RUNS).run(settings.scenario(number), settings.robots()))


def scenario_episodes(scenarios: Sequence[Scenario], robots: Settings, out: Path,
                      workers: int = 1) -> dict[int, Episode]:
    """The discrete episodes of ``scenarios`` (by number) under ``robots``, kept in the run store under
    ``out/runs``."""
    docs = RunStore(out / RUNS, progress).runs([(s, robots) for s in scenarios], workers)
    return {s.number: Episode.from_json(doc) for s, doc in zip(scenarios, docs, strict=True)}


def load_trajectories(folder: Path) -> dict[int, Episode]:
    """Every trajectory JSON file in ``folder`` (discrete or physical), by scenario number.

    Raises:
        ValueError: naming a file that is not a trajectory, has no scenario number, or repeats one.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"trajectory folder {str(folder)!r} does not exist")
    out: dict[int, Episode] = {}
    for path in sorted(folder.glob("*.json")):
        try:
            ep = Episode.from_json(json.loads(path.read_text()))
        except (ValueError, KeyError, json.JSONDecodeError) as e:
            raise ValueError(f"{path}: not a trajectory: {e}") from None
        if not 1 <= ep.scenario <= 72:
            raise ValueError(f"{path}: scenario number {ep.scenario} is not a paper scenario (1-72)")
        if ep.scenario in out:
            raise ValueError(f"{path}: a second trajectory of scenario {ep.scenario}")
        out[ep.scenario] = ep
    if not out:
        raise ValueError(f"no trajectory JSON files in {str(folder)!r}")
    return out


def planner_mismatches(episodes: dict[int, Episode], planner: PlannerConfig) -> list[int]:
    """The scenarios whose episode records planner settings (`Episode.planner`, which every trajectory file
    this project writes holds) other than ``planner``: the replay observer inverts their generator only with
    the same settings. Episodes that record none are not listed."""
    want = json.loads(json.dumps(asdict(planner)))
    return [n for n, ep in sorted(episodes.items()) if ep.planner is not None and ep.planner != want]


# ----- observers -----------------------------------------------------------------------------------
def cue_model(settings: EvaluationSettings, out: Path | None = None, exclude=()) -> CueModel:
    """The cue model fitted on ``settings.training`` episodes (cached as a pickle under ``out``)."""
    digest = hashlib.sha1(settings.observer_key("cue_based").encode()).hexdigest()[:10]
    path = None if out is None else out / f"cue_model_{digest}.pkl"
    if path is not None and path.is_file():
        model = pickle.loads(path.read_bytes())
        excluded = {lay.render() for lay in exclude}
        if not excluded & set(model.training_layouts):
            return model
    t0 = time.perf_counter()
    model = CueModel(seed=settings.training.seed).fit(training_episodes(settings.training, tuple(exclude)))
    progress(f"cue model: {settings.training.n_episodes} training episodes generated and fitted in "
             f"{time.perf_counter() - t0:.1f} s")
    if path is not None:
        atomic_write(path, lambda p: p.write_bytes(pickle.dumps(model)))
    return model


def make_observers(settings: EvaluationSettings, model: CueModel | None) -> list[Observer]:
    """The observers named in ``settings``, the model-based ones sharing one planner cache."""
    cache = PlannerCache(settings.observer_config())
    out: list[Observer] = []
    for name in settings.observers:
        if name == "social_mdp_replay":
            out.append(ReplayObserver(config=settings.trajectory, lapse=settings.lapse,
                                      action_tau=settings.action_tau))
        elif name == "social_mdp":
            out.append(SocialMDPObserver(settings.observer_levels, lapse=settings.lapse, cache=cache,
                                         action_tau=settings.action_tau))
        elif name == "inverse_planning":
            out.append(InverseObserver(lapse=settings.lapse, cache=cache, action_tau=settings.action_tau))
        else:
            out.append(CueObserver(model))
    return out


def _posterior_path(out: Path, source: str, observer: str, number: int) -> Path:
    return out / "posteriors" / source / observer / f"scenario_{number:02d}.npz"


def load_posterior(path: Path, key: str) -> Posterior | None:
    """A cached posterior if it exists and was made with settings ``key``."""
    from socialmdp.rewards import PhysicalGoal

    if not path.is_file():
        return None
    with np.load(path) as z:
        if str(z["key"]) != key:
            return None
        return Posterior(str(z["observer"]), z["social"], z["goal"],
                         tuple(PhysicalGoal.parse(g) for g in z["goals"]))


def save_posterior(path: Path, post: Posterior, key: str) -> None:
    def write(p: Path) -> None:
        with open(p, "wb") as f:
            np.savez(f, observer=post.observer, social=post.social, goal=post.goal,
                     goals=np.array([g.label for g in post.goals]), key=key)
    atomic_write(path, write)


def _episode_digest(ep: Episode) -> str:
    """What the observers watched, so a cached posterior is reused only for the same episode (and, off the
    default world, the same object margin: it changes the pushes the models can make)."""
    h = hashlib.sha1(np.ascontiguousarray(ep.cells, dtype=np.int64).tobytes())
    h.update(np.ascontiguousarray(ep.actions, dtype=np.int64).tobytes())
    if ep.layout.object_margin:
        h.update(f"object_margin {ep.layout.object_margin}".encode())
    return "|episode " + h.hexdigest()[:16]


def _scenario_job(number: int, episode: Episode | None, settings: EvaluationSettings, model: CueModel | None,
                  out: Path, source: str) -> tuple[int, Episode, dict[str, Posterior], float]:
    """One scenario: its episode (generated if None) and every observer's posterior (cached)."""
    t0 = time.perf_counter()
    ep = episode if episode is not None else discrete_episode(number, settings, out)
    posts: dict[str, Posterior] = {}
    todo = []
    watched = _episode_digest(ep)
    for name in settings.observers:
        cached = load_posterior(_posterior_path(out, source, name, number),
                                settings.observer_key(name) + watched)
        if cached is not None and cached.n_steps == ep.n_steps:
            posts[name] = cached
        else:
            todo.append(name)
    if todo:
        observers = make_observers(replace(settings, observers=tuple(todo)), model)
        for name, post in observe_all(observers, ep).items():
            save_posterior(_posterior_path(out, source, name, number), post,
                           settings.observer_key(name) + watched)
            posts[name] = post
    return number, ep, posts, time.perf_counter() - t0


@dataclass
class EvaluationRun:
    """Episodes and posteriors of an evaluation.

    Attributes:
        source: ``"discrete"``, ``"physical"`` or ``"files"``.
        episodes: By scenario number.
        posteriors: ``{scenario: {observer: Posterior}}``.
        settings: What they were made with.
        seconds: Wall time of the run.
    """

    source: str
    episodes: dict[int, Episode]
    posteriors: dict[int, dict[str, Posterior]]
    settings: EvaluationSettings
    seconds: float = 0.0


def evaluate(settings: EvaluationSettings, out: Path, episodes: dict[int, Episode] | None = None,
             source: str = "discrete", workers: int = 1) -> EvaluationRun:
    """Run (or resume) the evaluation of ``settings`` and cache everything under ``out``.

    Args:
        settings: What to evaluate.
        out: Cache and results folder.
        episodes: Given episodes (from trajectory files); None generates the discrete ones.
        source: The episodes' origin, a label and cache folder name.
        workers: Worker processes, each taking whole scenarios.

    Returns:
        The `EvaluationRun`.
    """
    out = Path(out)
    t0 = time.perf_counter()
    numbers = list(settings.scenarios) if episodes is None else sorted(episodes)
    model = None
    if "cue_based" in settings.observers:
        test_layouts = {settings.scenario(n).layout for n in numbers}
        if episodes is not None:
            test_layouts |= {ep.layout for ep in episodes.values()}
        model = cue_model(settings, out, tuple(test_layouts))
    results: dict[int, tuple[Episode, dict[str, Posterior]]] = {}
    given = episodes or {}

    def done(n: int, ep: Episode, posts: dict[str, Posterior], secs: float) -> None:
        results[n] = (ep, posts)
        progress(f"{len(results)}/{len(numbers)} scenario {n:02d} ({secs:.1f} s, "
                 f"{time.perf_counter() - t0:.0f} s elapsed)")

    if workers <= 1:
        for n in numbers:
            done(*_scenario_job(n, given.get(n), settings, model, out, source))
    else:
        with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
            futures = [pool.submit(_scenario_job, n, given.get(n), settings, model, out, source)
                       for n in numbers]
            for f in as_completed(futures):
                done(*f.result())
    return EvaluationRun(source, {n: results[n][0] for n in numbers}, {n: results[n][1] for n in numbers},
                         settings, time.perf_counter() - t0)


# ----- scoring -------------------------------------------------------------------------------------
def top_credit(p: np.ndarray, true_index: int, tol: float = 1e-9) -> float:
    """1/k if ``true_index`` is among the k labels tied at the top of ``p [L]``, else 0."""
    top = np.flatnonzero(p >= p.max() - tol)
    return 1.0 / top.size if true_index in top else 0.0


def top_share(p: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """``[L]``: 1/k on each of the k labels tied at the top of ``p``, 0 elsewhere."""
    top = p >= p.max() - tol
    return top / top.sum()


def table_ii(run: EvaluationRun) -> dict[str, dict[str, float]]:
    """Table II rows: ``{observer: {column: accuracy}}``, columns `TABLE_COLUMNS` plus ``neutral``
    and the counts ``n_<interaction>``, ``n_neutral``, ``n_physical`` (see the module docstring)."""
    rows: dict[str, dict[str, float]] = {}
    for name in run.settings.observers:
        credit: dict[str, list[float]] = {x.value: [] for x in SOCIALS}
        phys: list[float] = []
        for n, ep in run.episodes.items():
            post = run.posteriors[n][name]
            for k in (0, 1):
                truth = ep.truth[k]
                credit[truth.social.value].append(top_credit(post.social[-1, k], SOCIALS.index(truth.social)))
                phys.append(top_credit(post.goal[-1, k], post.goals.index(truth.goal)))
        row = {x.value: float(np.mean(credit[x.value])) if credit[x.value] else float("nan")
               for x in SOCIALS}
        row["overall"] = float(np.nanmean([row[x.value] for x in INTERACTIONS]))
        row["physical"] = float(np.mean(phys))
        for x in SOCIALS:
            row[f"n_{x.value}"] = len(credit[x.value])
        row["n_physical"] = len(phys)
        rows[name] = row
    return rows


def accuracy_by_robot(run: EvaluationRun) -> dict[str, dict[str, tuple[float, float]]]:
    """Diagnostics: ``{observer: {interaction: (yellow accuracy, red accuracy)}}`` (Table II's credit)."""
    out: dict[str, dict[str, tuple[float, float]]] = {}
    for name in run.settings.observers:
        acc: dict[str, list[list[float]]] = {x.value: [[], []] for x in INTERACTIONS}
        for n, ep in run.episodes.items():
            post = run.posteriors[n][name]
            for k in (0, 1):
                x = ep.truth[k].social
                if x.value in acc:
                    acc[x.value][k].append(top_credit(post.social[-1, k], SOCIALS.index(x)))
        out[name] = {x: tuple(float(np.mean(v)) if v else float("nan") for v in ks)   # type: ignore
                     for x, ks in acc.items()}
    return out


def trajectory_groups(run: EvaluationRun) -> list[list[int]]:
    """The scenarios grouped by trajectory (same cells and actions at every step), in scenario order."""
    groups: dict[bytes, list[int]] = {}
    for n, ep in sorted(run.episodes.items()):
        groups.setdefault(ep.behaviour_key, []).append(n)
    return list(groups.values())


def trajectory_ceiling(run: EvaluationRun) -> dict[str, float]:
    """Best Table II row any observer could reach: scenarios whose trajectories are identical (same
    cells and actions at every step) get identical posteriors from any observer, so per robot at
    most the most frequent true label of such a group can be right (ties split).

    Returns:
        ``{social goal or "overall": accuracy}`` (overall: mean of the five interactions), and
        ``"distinct"``, the number of distinct trajectories.
    """
    groups = trajectory_groups(run)
    credit: dict[str, list[float]] = {x.value: [] for x in SOCIALS}
    for members in groups:
        for k in (0, 1):
            labels = [run.episodes[n].truth[k].social for n in members]
            counts = {x: labels.count(x) for x in set(labels)}
            best = [x for x, c in counts.items() if c == max(counts.values())]
            for x in labels:
                credit[x.value].append(1.0 / len(best) if x in best else 0.0)
    out = {x: float(np.mean(v)) if v else float("nan") for x, v in credit.items()}
    out["overall"] = float(np.nanmean([out[x.value] for x in INTERACTIONS]))
    out["distinct"] = float(len(groups))
    return out


def reward_ceiling(run: EvaluationRun, params=None) -> dict[str, float]:
    """Best Table II row of an observer that knew everything but the social goal: a robot's social
    goal is identifiable only up to the social goals that give it the same Table I reward at its
    true level against the other's true type (the same reward means the same policy); credit
    1/(number of such goals). Needs the episodes' true levels. ``params``: the Table I reading (default: the
    robots', `EvaluationSettings.trajectory`)."""
    from socialmdp.rewards import level_reward

    params = run.settings.trajectory.params if params is None else params
    credit: dict[str, list[float]] = {x.value: [] for x in SOCIALS}
    for ep in run.episodes.values():
        if ep.levels is None:
            return {}
        for k in (0, 1):
            own, other = ep.truth[k], ep.truth[1 - k]
            true = level_reward(ep.levels[k], k, own, other, params)
            same = [x for x in SOCIALS
                    if level_reward(ep.levels[k], k, AgentType(own.goal, x), other, params) == true]
            credit[own.social.value].append(1.0 / len(same))
    out = {x: float(np.mean(v)) if v else float("nan") for x, v in credit.items()}
    out["overall"] = float(np.nanmean([out[x.value] for x in INTERACTIONS]))
    return out


def confusion_matrix(run: EvaluationRun, observer: str) -> np.ndarray:
    """``[6, 6]`` counts: row = a robot's true social goal, column = top label at the last step
    (a tie spreads one count over the tied labels); every robot of every scenario."""
    M = np.zeros((len(SOCIALS), len(SOCIALS)))
    for n, ep in run.episodes.items():
        post = run.posteriors[n][observer]
        for k in (0, 1):
            M[SOCIALS.index(ep.truth[k].social)] += top_share(post.social[-1, k])
    return M


# ----- human ratings -------------------------------------------------------------------------------
@dataclass(frozen=True)
class HumanRatings:
    """Human ratings per scenario, step and robot.

    Attributes:
        scenario: ``[R]`` scenario numbers.
        step: ``[R]`` step index t (0 = before any step; t = after seeing step t - 1, the
            observers' row t).
        robot: ``[R]`` 0 yellow, 1 red.
        social: ``[R, 6]`` ratings in `SOCIALS` order (any non-negative scale).
    """

    scenario: np.ndarray
    step: np.ndarray
    robot: np.ndarray
    social: np.ndarray


def read_human_ratings(path: Path | str, known: Iterable[int], text: str | None = None) -> HumanRatings:
    """Read a ratings CSV with columns `RATING_COLUMNS` (extra columns ignored).

    Args:
        path: The file (also the name in messages).
        known: The scenario numbers that were evaluated.
        text: The CSV's contents, to read instead of ``path``.

    The file may be UTF-8 (with or without the byte-order mark Excel's "CSV UTF-8" writes) or UTF-16 with its
    byte-order mark.

    Raises:
        ValueError: naming the file and a missing column, an unknown scenario or robot, a bad or negative
            value (with its line), or text that is not UTF-8 or UTF-16.
    """
    text = _ratings_text(Path(path)) if text is None else text.removeprefix("\ufeff")
    reader = csv.DictReader(io.StringIO(text))
    header = [h.strip().lower() for h in (reader.fieldnames or [])]
    missing = [c for c in RATING_COLUMNS if c not in header]
    if missing:
        raise ValueError(f"human ratings {path}: missing column {missing[0]!r} (need {list(RATING_COLUMNS)})")
    known = set(known)
    cols: dict[str, list] = {"scenario": [], "step": [], "robot": [], "social": []}
    for line, raw in enumerate(reader, start=2):
        row = {k.strip().lower(): (v or "").strip() for k, v in raw.items() if k is not None}
        try:
            n = int(row["scenario"])
        except ValueError:
            raise ValueError(f"human ratings {path} line {line}: "
                             f"unknown scenario {row['scenario']!r}") from None
        if n not in known:
            raise ValueError(f"human ratings {path} line {line}: unknown scenario {n} "
                             f"(evaluated: {min(known)}-{max(known)}, {len(known)} scenarios)")
        robot = row["robot"].lower()
        if robot not in AGENTS:
            raise ValueError(f"human ratings {path} line {line}: unknown robot {row['robot']!r} "
                             f"(known: {list(AGENTS)})")
        try:
            values = [float(row[c]) for c in SOCIAL_NAMES]
            step = int(row["step"])
        except ValueError:
            raise ValueError(f"human ratings {path} line {line}: a rating or step is not a number") from None
        if any(v < 0 for v in values):
            raise ValueError(f"human ratings {path} line {line}: a rating is negative ({values}); "
                             "ratings are on a non-negative scale")
        cols["scenario"].append(n)
        cols["step"].append(step)
        cols["robot"].append(AGENTS.index(robot))
        cols["social"].append(values)
    if not cols["scenario"]:
        raise ValueError(f"human ratings {path}: no rows")
    return HumanRatings(np.array(cols["scenario"]), np.array(cols["step"]), np.array(cols["robot"]),
                        np.array(cols["social"], dtype=float).reshape(-1, len(SOCIALS)))


def _ratings_text(path: Path) -> str:
    """A ratings file's text: UTF-8 (a leading byte-order mark dropped) or UTF-16 with its byte-order mark."""
    data = path.read_bytes()
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        encoding = "utf-16"
    else:
        encoding = "utf-8-sig"
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as err:
        raise ValueError(f"human ratings {path}: not {encoding.removesuffix('-sig').upper()} text (byte "
                         f"{err.start} is {data[err.start:err.start + 1]!r}); save it as CSV UTF-8") from None


def check_rating_steps(ratings, lengths: dict[int, int], path: Path) -> None:
    """Refuses a rating whose step lies outside its episode or whose value is not finite.

    Steps run ``0 <= step <= length`` (the state before each step and the final one, as
    ``human_correlations`` reads them). The message names the line (the header is line 1, as
    ``read_human_ratings`` counts), the scenario and the value.

    Args:
        ratings: What ``read_human_ratings`` read.
        lengths: Steps of each evaluated scenario's episode.
        path: The CSV, for the message.
    """
    limit = np.array([lengths[int(n)] for n in ratings.scenario])
    bad = np.flatnonzero((ratings.step < 0) | (ratings.step > limit))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"human ratings {path} line {i + 2}: step {int(ratings.step[i])} of scenario "
                         f"{int(ratings.scenario[i])} is outside its episode (0-{int(limit[i])})")
    bad = np.flatnonzero(~np.isfinite(ratings.social).all(axis=1))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"human ratings {path} line {i + 2}: a rating is not a finite number "
                         f"({ratings.social[i].tolist()})")


def rated_points(run: EvaluationRun, ratings: HumanRatings, observer: str) -> tuple[np.ndarray, np.ndarray]:
    """``(model [R, 5], human [R, 5])``: the observer's P(interaction) and the human rating of every rated
    scenario, step and robot the observer has reached (the rows `human_correlations` correlates)."""
    idx = [SOCIALS.index(x) for x in INTERACTIONS]
    model, human = [], []
    for n, t, k, h in zip(ratings.scenario, ratings.step, ratings.robot, ratings.social, strict=True):
        post = run.posteriors[int(n)][observer]
        if 0 <= t <= post.n_steps:
            model.append(post.social[t, k, idx])
            human.append(h[idx])
    return np.array(model).reshape(-1, len(idx)), np.array(human).reshape(-1, len(idx))


def human_correlations(run: EvaluationRun, ratings: HumanRatings) -> dict[str, dict[str, float]]:
    """Pearson r between each observer's P(interaction) and the human rating, per interaction and
    pooled over the five ("overall"); rows whose step the observer has not reached are skipped.

    Returns:
        ``{observer: {interaction or "overall": r}}`` (NaN where a side is constant).
    """
    out: dict[str, dict[str, float]] = {}
    for name in run.settings.observers:
        m, h = rated_points(run, ratings, name)
        row = {x.value: _pearson(m[:, i], h[:, i]) for i, x in enumerate(INTERACTIONS)}
        row["overall"] = _pearson(m.ravel(), h.ravel())
        out[name] = row
    return out


def _pearson(a: np.ndarray, b: np.ndarray) -> float:
    """Pearson r, NaN where a side is constant; each side scaled to at most 1 first (r does not change), so
    that ratings as large as 1e308 do not overflow."""
    a, b = _unit_scale(a), _unit_scale(b)
    if a.size < 2 or np.std(a) == 0 or np.std(b) == 0:
        return float("nan")
    return float(np.corrcoef(a, b)[0, 1])


def _unit_scale(x: np.ndarray) -> np.ndarray:
    top = np.max(np.abs(x)) if x.size else 0.0
    return x / top if top > 0 else x


def human_posteriors(ratings: HumanRatings, scenario: int, robot: int) -> tuple[np.ndarray, np.ndarray]:
    """``(steps [S], normalised ratings [S, 6])`` of one scenario and robot, for plotting."""
    sel = (ratings.scenario == scenario) & (ratings.robot == robot)
    order = np.argsort(ratings.step[sel])
    r = ratings.social[sel][order]
    r = r / np.maximum(r.max(axis=1, keepdims=True), 1e-300)  # no overflow in the sum below
    return ratings.step[sel][order], r / np.maximum(r.sum(axis=1, keepdims=True), 1e-12)


# ----- writing results -----------------------------------------------------------------------------
def table_markdown(rows: dict[str, dict[str, float]], paper: bool = True) -> str:
    """Our Table II rows (and the paper's beside them) as a Markdown table."""
    head = "| Model | " + " | ".join(c.capitalize() for c in TABLE_COLUMNS) + " | Neutral |"
    lines = [head, "|" + "---|" * (len(TABLE_COLUMNS) + 2)]
    if paper:
        lines.append("| *Human (paper)* | " + " | ".join(f"*{v:.3f}*" for v in PAPER_TABLE_II["human"])
                     + " | |")
    names = list(rows)
    for i, name in enumerate(names):
        row = rows[name]
        lines.append(f"| {OBSERVER_TITLES[name]} (ours) | "
                     + " | ".join(f"**{_num(row[c])}**" for c in TABLE_COLUMNS)
                     + f" | {_num(row['neutral'])} |")
        model = PAPER_MODEL.get(name)
        last_of_model = i + 1 == len(names) or PAPER_MODEL.get(names[i + 1]) != model
        if paper and model in PAPER_TABLE_II and last_of_model:
            lines.append(f"| {PAPER_TITLES[model]} (paper) | "
                         + " | ".join(f"{v:.3f}" for v in PAPER_TABLE_II[model]) + " | |")
    return "\n".join(lines) + "\n"


def _num(x: float) -> str:
    return "n/a" if x != x else f"{x:.3f}"


def table_csv(rows: dict[str, dict[str, float]], source: str) -> str:
    cols = list(TABLE_COLUMNS) + ["neutral"] + [f"n_{x.value}" for x in SOCIALS] + ["n_physical"]
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["source", "observer"] + cols)
    for name, row in rows.items():
        w.writerow([source, name] + [f"{row[c]:.6g}" for c in cols])
    for name, vals in PAPER_TABLE_II.items():
        w.writerow(["paper", name] + [f"{v:.3f}" for v in vals] + [""] * (len(cols) - len(vals)))
    return buf.getvalue()


def confusion_csv(run: EvaluationRun) -> str:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["observer", "true"] + list(SOCIAL_NAMES))
    for name in run.settings.observers:
        M = confusion_matrix(run, name)
        for i, x in enumerate(SOCIAL_NAMES):
            w.writerow([name, x] + [f"{v:.4g}" for v in M[i]])
    return buf.getvalue()


def _savefig(fig, path: Path) -> Path:
    def write(p: Path) -> None:
        fig.savefig(p, dpi=110, format="png")
    return atomic_write(path, write)


def plot_confusion(run: EvaluationRun, path: Path) -> Path:
    """One row-normalised confusion matrix per observer, side by side (PNG)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(run.settings.observers)
    fig, axes = plt.subplots(1, len(names), figsize=(4.6 * len(names), 4.4), squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        M = confusion_matrix(run, name)
        R = M / np.maximum(M.sum(axis=1, keepdims=True), 1e-12)
        ax.imshow(R, vmin=0, vmax=1, cmap="Blues")
        for i in range(R.shape[0]):
            for j in range(R.shape[1]):
                ax.text(j, i, f"{R[i, j]:.2f}", ha="center", va="center", fontsize=7,
                        color="white" if R[i, j] > 0.6 else "black")
        ax.set_xticks(range(len(SOCIALS)), SOCIAL_NAMES, rotation=45, ha="right", fontsize=8)
        ax.set_yticks(range(len(SOCIALS)), [f"{x} ({int(M[i].sum())})" for i, x in enumerate(SOCIAL_NAMES)],
                      fontsize=8)
        ax.set_xlabel("top label at the last step")
        ax.set_title(OBSERVER_TITLES[name], fontsize=10)
    axes[0][0].set_ylabel("true social goal (robots)")
    fig.suptitle(f"Confusion matrices, {run.source} trajectories, {len(run.episodes)} scenarios", fontsize=10)
    fig.tight_layout()
    out = _savefig(fig, path)
    plt.close(fig)
    return out


def plot_curves(run: EvaluationRun, scenarios: Iterable[int], path: Path,
                ratings: HumanRatings | None = None, robot: int = 0) -> Path:
    """Fig. 3: per-step social-goal posteriors of ``robot``, observers in rows, scenarios in columns."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenarios = [n for n in scenarios if n in run.episodes]
    if not scenarios:
        raise ValueError("none of the chosen scenarios was evaluated")
    names = list(run.settings.observers) + (["human"] if ratings is not None else [])
    fig, axes = plt.subplots(len(names), len(scenarios), squeeze=False, sharey=True,
                             figsize=(2.7 * len(scenarios), 2.0 * len(names) + 0.6))
    colours = plt.get_cmap("tab10")
    for c, n in enumerate(scenarios):
        ep = run.episodes[n]
        truth = ep.truth[robot].social.value
        for r, name in enumerate(names):
            ax = axes[r][c]
            if name == "human":
                steps, P = human_posteriors(ratings, n, robot)
            else:
                P = run.posteriors[n][name].social[:, robot]
                steps = np.arange(P.shape[0])
            for i, x in enumerate(SOCIAL_NAMES):
                ax.plot(steps, P[:, i] if len(steps) else [], color=colours(i), lw=2.2 if x == truth else 1.0,
                        label=x)
            ax.set_ylim(0, 1)
            if r == 0:
                ax.set_title(f"#{n} {AGENTS[robot]}: {truth}", fontsize=9)
            if c == 0:
                ax.set_ylabel(OBSERVER_TITLES[name], fontsize=8)
            if r == len(names) - 1:
                ax.set_xlabel("step", fontsize=8)
            ax.tick_params(labelsize=7)
    axes[0][-1].legend(fontsize=6, loc="upper right")
    fig.suptitle(f"Per-step social-goal posteriors ({run.source} trajectories; thick line: true goal)",
                 fontsize=10)
    fig.tight_layout()
    out = _savefig(fig, path)
    plt.close(fig)
    return out


def write_results(run: EvaluationRun, out: Path, figures: Path | None = None,
                  ratings: HumanRatings | None = None,
                  curves: Iterable[int] = FIG3_SCENARIOS) -> dict[str, Path]:
    """Write the tables (Markdown and CSV), the confusion matrix (CSV and PNG), the curves (PNG),
    and the correlations with human ratings (CSV) when given. Figures go to ``figures``
    (default: ``out``), with a copy of the CSVs beside them. Returns the written paths by kind."""
    figures = Path(out) if figures is None else Path(figures)
    rows = table_ii(run)
    tag = run.source
    paths = {
        "table_md": write_text_atomic(Path(out) / f"table2_{tag}.md", table_markdown(rows)),
        "table_csv": write_text_atomic(Path(out) / f"table2_{tag}.csv", table_csv(rows, tag)),
        "confusion_csv": write_text_atomic(Path(out) / f"confusion_{tag}.csv", confusion_csv(run)),
        "confusion_png": plot_confusion(run, figures / f"confusion_{tag}.png"),
    }
    if figures != Path(out):
        paths["table_csv"] = write_text_atomic(figures / f"table2_{tag}.csv", table_csv(rows, tag))
        paths["confusion_csv"] = write_text_atomic(figures / f"confusion_{tag}.csv", confusion_csv(run))
    chosen = [n for n in curves if n in run.episodes]
    if chosen:
        paths["curves_png"] = plot_curves(run, chosen, figures / f"curves_{tag}.png", ratings)
    if ratings is not None:
        corr = human_correlations(run, ratings)
        buf = io.StringIO()
        w = csv.writer(buf)
        w.writerow(["observer"] + [x.value for x in INTERACTIONS] + ["overall"])
        for name, row in corr.items():
            w.writerow([name] + [f"{row[x.value]:.4f}" for x in INTERACTIONS] + [f"{row['overall']:.4f}"])
        paths["human_csv"] = write_text_atomic(Path(out) / f"human_correlation_{tag}.csv", buf.getvalue())
    return paths
