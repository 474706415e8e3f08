"""The cue-based observer (after Shu et al. 2020): hand-coded motion cues into logistic regressions.

Per step t (``cells[t] -> cells[t + 1]``) and robot k (the other robot j) the cues are:

- robot-robot: distance ``d(k, j)`` after the step, k's approach to j, j's approach to k,
  contact (adjacent after the step), k moved, k's move was blocked, k stayed;
- pushes: k pushed an object; k pushed j's *apparent* object toward / away from j's apparent
  landmark (help / hinder); k pushed its own apparent object toward its landmark; k pushed
  j's apparent object toward k's own landmark (taking it);
- progress: k's and j's agent-centric progress on their apparent goals, k's progress on j's
  apparent goal, k's approach to j's apparent object and j's to k's, whether both apparent
  goals coincide, how far j still is from its goal.

A robot's apparent goal is the physical goal on which its agent-centric distance
(`socialmdp.rewards.goal_distance`) has fallen the most so far (ties: the nearer one). The
social feature vector at t is ``[mean of the cues over steps 0..t, the cues of step t]``,
``[2 * N_CUES]``, fed to a multinomial `LogisticRegression` over the six social goals. The
physical goal is scored per (robot, goal) from goal-specific cues (cumulative progress,
current distance, pushes of its object toward its landmark, approach to its object) by a
binary logistic regression whose decision values are soft-maxed across the goals (a
conditional logit), so it applies to any layout's goal set. Row 0 of the posterior is uniform.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from socialmdp.inference.observer import SOCIALS, Episode, Observer, uniform_prior
from socialmdp.rewards import PhysicalGoal, default_goals
from socialmdp.world.grid import NOOP, distance_matrix, distance_to_adjacent

CUE_NAMES = ("dist_kj", "k_approach_j", "j_approach_k", "contact", "k_moved", "k_blocked", "k_noop",
             "k_pushed", "k_helps_push", "k_hinders_push", "k_own_push", "k_takes_push",
             "k_progress_own", "j_progress_own", "k_progress_on_j", "k_approach_j_object",
             "j_approach_k_object", "same_apparent_goal", "j_goal_distance")
N_CUES = len(CUE_NAMES)
GOAL_CUE_NAMES = ("cum_progress", "distance", "cum_pushes_toward", "cum_object_approach", "apparent")


@dataclass(frozen=True)
class _Geometry:
    """Per-step distances of one episode, shared by the social and the goal cues."""

    dist: np.ndarray          # [T+1, 2, G] agent-centric goal distance of each robot
    obj_dist: np.ndarray      # [T+1, G] object-to-landmark distance of each goal
    obj_adj: np.ndarray       # [T+1, 2, G] robot-to-object (adjacent) distance of each goal
    pushed: np.ndarray        # [T, 2, G] robot k moved goal g's object this step
    apparent: np.ndarray      # [T, 2] index of each robot's apparent goal after step t
    cum_progress: np.ndarray  # [T, 2, G]
    norm: float


def _geometry(ep: Episode, goals: tuple[PhysicalGoal, ...]) -> _Geometry:
    lay = ep.layout
    D, Dadj = distance_matrix(lay), distance_to_adjacent(lay)
    c = ep.cells
    obj = np.array([2 + lay.object_index(g.obj) for g in goals])               # [G]
    lm = np.array([lay.landmark_cell(g.landmark) for g in goals])              # [G]
    ocell = c[:, obj]                                                          # [T+1, G]
    obj_dist = D[ocell, lm[None, :]].astype(float)
    obj_adj = np.stack([Dadj[c[:, k][:, None], ocell] for k in (0, 1)], axis=1).astype(float)
    dist = obj_adj + obj_dist[:, None, :]
    moved = ocell[1:] != ocell[:-1]                                            # [T, G]
    pushed = np.stack([moved & (c[1:, k][:, None] == ocell[:-1]) for k in (0, 1)], axis=1)
    progress = dist[:-1] - dist[1:]                                            # [T, 2, G]
    cum = np.cumsum(progress, axis=0)
    score = cum - 1e-3 * dist[1:]                                              # ties: the nearer goal
    return _Geometry(dist, obj_dist, obj_adj, pushed, score.argmax(axis=2), cum,
                     float(lay.height + lay.width))


def step_cues(ep: Episode, goals: tuple[PhysicalGoal, ...] | None = None) -> np.ndarray:
    """The cues of every step for each robot: ``[T, 2, N_CUES]`` (order `CUE_NAMES`)."""
    goals = default_goals(ep.layout) if goals is None else goals
    geo = _geometry(ep, goals)
    D = distance_matrix(ep.layout)
    c, a = ep.cells, ep.actions
    T = ep.n_steps
    t = np.arange(T)
    out = np.zeros((T, 2, N_CUES))
    for k in (0, 1):
        j = 1 - k
        kc, jc, kn, jn = c[:-1, k], c[:-1, j], c[1:, k], c[1:, j]
        gk, gj = geo.apparent[:, k], geo.apparent[:, j]
        toward_j = geo.obj_dist[:-1, :] - geo.obj_dist[1:, :]                   # [T, G] > 0: toward landmark
        pk = geo.pushed[:, k]                                                   # [T, G]
        same_obj = np.array([[g.obj == h.obj for h in goals] for g in goals])   # [G, G]
        # pushes of j's apparent object (any goal with that object), measured against j's landmark
        push_j_obj = (pk & same_obj[gj]).any(axis=1)
        dj = toward_j[t, gj]
        # k pushing j's object toward k's own landmark: the goal with j's object and k's landmark
        take_goal = np.array([next((i for i, g in enumerate(goals)
                                    if g.obj == goals[x].obj and g.landmark == goals[y].landmark), x)
                              for x, y in zip(gj, gk, strict=True)])
        out[:, k] = np.stack([
            D[kn, jn] / geo.norm,
            (D[kc, jc] - D[kn, jc]).astype(float),
            (D[jc, kc] - D[jn, kc]).astype(float),
            (D[kn, jn] == 1).astype(float),
            (kn != kc).astype(float),
            ((a[:, k] != NOOP) & (kn == kc)).astype(float),
            (a[:, k] == NOOP).astype(float),
            pk.any(axis=1).astype(float),
            (push_j_obj & (dj > 0)).astype(float),
            (push_j_obj & (dj < 0)).astype(float),
            (pk[t, gk] & (toward_j[t, gk] > 0)).astype(float),
            (push_j_obj & (toward_j[t, take_goal] > 0) & (gj != gk)).astype(float),
            geo.dist[:-1, k][t, gk] - geo.dist[1:, k][t, gk],
            geo.dist[:-1, j][t, gj] - geo.dist[1:, j][t, gj],
            geo.dist[:-1, k][t, gj] - geo.dist[1:, k][t, gj],
            geo.obj_adj[:-1, k][t, gj] - geo.obj_adj[1:, k][t, gj],
            geo.obj_adj[:-1, j][t, gk] - geo.obj_adj[1:, j][t, gk],
            np.array([goals[x] == goals[y] for x, y in zip(gk, gj, strict=True)], dtype=float),
            geo.dist[1:, j][t, gj] / geo.norm,
        ], axis=1)
    return out


def social_features(ep: Episode, goals: tuple[PhysicalGoal, ...] | None = None) -> np.ndarray:
    """``[T, 2, 2 * N_CUES]``: running mean of the cues up to step t, then step t's cues."""
    cues = step_cues(ep, goals)
    mean = np.cumsum(cues, axis=0) / np.arange(1, cues.shape[0] + 1)[:, None, None]
    return np.concatenate([mean, cues], axis=2)


def goal_features(ep: Episode, goals: tuple[PhysicalGoal, ...] | None = None) -> np.ndarray:
    """``[T, 2, G, len(GOAL_CUE_NAMES)]``: per robot and candidate goal, after each step."""
    goals = default_goals(ep.layout) if goals is None else goals
    geo = _geometry(ep, goals)
    toward = (geo.obj_dist[:-1] - geo.obj_dist[1:]) > 0                        # [T, G]
    pushes = np.cumsum(geo.pushed & toward[:, None, :], axis=0)
    approach = np.cumsum(geo.obj_adj[:-1] - geo.obj_adj[1:], axis=0)
    apparent = geo.apparent[:, :, None] == np.arange(len(goals))[None, None, :]
    return np.stack([geo.cum_progress / geo.norm, geo.dist[1:] / geo.norm, pushes.astype(float),
                     approach / geo.norm, apparent.astype(float)], axis=3)


class CueModel:
    """The two logistic regressions of the cue-based observer.

    Args:
        C: Inverse regularisation strength of both regressions.
        seed: ``random_state`` of both (lbfgs is deterministic; kept for other solvers).
    """

    def __init__(self, C: float = 1.0, seed: int = 0):
        self.C = C
        self.seed = seed
        self.social = make_pipeline(StandardScaler(),
                                    LogisticRegression(C=C, max_iter=2000, random_state=seed))
        self.goal = make_pipeline(StandardScaler(),
                                  LogisticRegression(C=C, max_iter=2000, random_state=seed))
        self.training_layouts: tuple[str, ...] = ()

    def fit(self, episodes: list[Episode]) -> CueModel:
        """Fit on episodes with known types (every step of both robots is one sample)."""
        Xs, ys, Xg, yg = [], [], [], []
        for ep in episodes:
            if ep.truth is None:
                raise ValueError("training episodes need their true types")
            goals = default_goals(ep.layout)
            Xs.append(social_features(ep, goals).reshape(-1, 2 * N_CUES))
            ys.append(np.tile([SOCIALS.index(ep.truth[k].social) for k in (0, 1)], ep.n_steps))
            gf = goal_features(ep, goals)
            Xg.append(gf.reshape(-1, gf.shape[-1]))
            truth = np.array([[goals.index(ep.truth[k].goal) == g for g in range(len(goals))]
                              for k in (0, 1)])
            yg.append(np.broadcast_to(truth, gf.shape[:3]).reshape(-1))
        ys_all = np.concatenate(ys)
        missing = sorted(set(range(len(SOCIALS))) - set(ys_all.tolist()))
        if missing:
            raise ValueError(f"training episodes never show social goal {SOCIALS[missing[0]].value!r}")
        self.social.fit(np.concatenate(Xs), ys_all)
        self.goal.fit(np.concatenate(Xg), np.concatenate(yg).astype(int))
        self.training_layouts = tuple(ep.layout.render() for ep in episodes)
        return self

    def coefficients(self) -> tuple[np.ndarray, np.ndarray]:
        """``(social [6, 2 * N_CUES], goal [1, len(GOAL_CUE_NAMES)])`` coefficients (scaled features)."""
        return self.social[-1].coef_, self.goal[-1].coef_

    def predict(self, ep: Episode, goals: tuple[PhysicalGoal, ...]) -> tuple[np.ndarray, np.ndarray]:
        """``(social [T + 1, 2, 6], goal [T + 1, 2, G])`` with a uniform row 0."""
        T = ep.n_steps
        s0, g0 = uniform_prior(len(goals))
        social = np.empty((T + 1, 2, len(SOCIALS)))
        goal = np.empty((T + 1, 2, len(goals)))
        social[0], goal[0] = s0, g0
        if T:
            proba = self.social.predict_proba(social_features(ep, goals).reshape(-1, 2 * N_CUES))
            full = np.zeros((proba.shape[0], len(SOCIALS)))
            full[:, self.social[-1].classes_] = proba
            social[1:] = full.reshape(T, 2, len(SOCIALS))
            gf = goal_features(ep, goals)
            z = self.goal.decision_function(gf.reshape(-1, gf.shape[-1])).reshape(T, 2, len(goals))
            z = np.exp(z - z.max(axis=2, keepdims=True))
            goal[1:] = z / z.sum(axis=2, keepdims=True)
        return social, goal


class CueObserver(Observer):
    """The cue-based observer: a fitted `CueModel` applied to each episode.

    Args:
        model: The fitted model.
        name: The observer's name in results.
    """

    def __init__(self, model: CueModel, name: str = "cue_based"):
        self.model = model
        self.name = name
        self._rows: tuple[np.ndarray, np.ndarray] | None = None

    def reset(self, episode: Episode) -> tuple[np.ndarray, np.ndarray]:
        self._rows = self.model.predict(episode, self.goals_for(episode))
        return self._rows[0][0], self._rows[1][0]

    def update(self, t: int) -> tuple[np.ndarray, np.ndarray]:
        return self._rows[0][t + 1], self._rows[1][t + 1]
