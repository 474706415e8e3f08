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

A goal is a landmark and its objects (one or two in the paper's world), each delivered beside the
landmark. Per goal the cues read its *objects' way* (the sum of its undelivered objects' geodesic steps to
beside the landmark) and a robot's *approach* to it (its steps to stand next to the nearest undelivered
object of the goal, or, once all are delivered, the nearest of them); their sum is a robot's distance
from the goal (for one object, the agent-centric distance of `socialmdp.rewards.goal_distance`). A push
of "j's object" is a push of any object of j's apparent goal. A robot's apparent goal is the physical
goal on which its distance has fallen the most so far (ties: the nearer one). The social feature vector at t
is ``[mean of the cues over steps 0..t, the cues of step t]``,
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

from socialmdp.inference.observers.goal_distances import N_ROBOTS
from socialmdp.inference.observers.observer import SOCIALS, Episode, Observer, episode_goals, uniform_prior
from socialmdp.rewards import PhysicalGoal
from socialmdp.world.grid import NOOP, UNREACHABLE, distance_matrix, distance_to_adjacent

CUE_NAMES = ("dist_kj", "k_approach_j", "j_approach_k", "contact", "k_moved", "k_blocked", "k_noop",
             "k_pushed", "k_helps_push", "k_hinders_push", "k_own_push", "k_takes_push",
             "k_progress_own", "j_progress_own", "k_progress_on_j", "k_approach_j_object",
             "j_approach_k_object", "same_apparent_goal", "j_goal_distance")
N_CUES = len(CUE_NAMES)
GOAL_CUE_NAMES = ("cum_progress", "distance", "cum_pushes_toward", "cum_object_approach", "apparent")


@dataclass(frozen=True)
class _Geometry:
    """Per-step distances of one episode, shared by the social and the goal cues."""

    dist: np.ndarray          # [T+1, 2, G] each robot's distance from each goal (obj_adj + obj_dist)
    obj_dist: np.ndarray      # [T+1, G] each goal's objects' way to beside its landmark (undelivered ones)
    obj_adj: np.ndarray       # [T+1, 2, G] robot k's steps to the nearest undelivered object of goal g
    #                           (all delivered: to the nearest of them; a reach goal: to beside its landmark)
    pushed: np.ndarray        # [T, 2, G] robot k moved an object of goal g this step
    pushed_obj: np.ndarray    # [T, 2, O] robot k moved object o this step
    ways: np.ndarray          # [T+1, O, n_landmarks] each object's way to beside each landmark
    member: np.ndarray        # [G, O] object o is one of goal g's
    goal_landmark: np.ndarray  # [G] index of goal g's landmark in layout.landmarks
    apparent: np.ndarray      # [T, 2] index of each robot's apparent goal after step t
    cum_progress: np.ndarray  # [T, 2, G]
    norm: float


def _geometry(ep: Episode, goals: tuple[PhysicalGoal, ...]) -> _Geometry:
    lay = ep.layout
    Dadj = distance_to_adjacent(lay)
    c = ep.cells
    robots, ocell = c[:, :N_ROBOTS], c[:, N_ROBOTS:]                           # [T+1, 2], [T+1, O]
    lm_cells = np.array(lay.landmark_cells)
    ways = distance_to_adjacent(lay.object_layout)[ocell[:, :, None], lm_cells[None, None, :]]  # [T+1, O, L]
    member = np.array([[o in g.objects for o in lay.objects] for g in goals], dtype=bool)
    member = member.reshape(len(goals), len(lay.objects))
    glm = np.array([lay.landmarks.index(g.landmark) for g in goals], dtype=np.int64)
    gway = ways[:, :, glm].transpose(0, 2, 1)                                  # [T+1, G, O]
    open_ = member[None] & (gway > 0)                                          # undelivered objects of g
    obj_dist = np.where(open_, gway, 0).sum(axis=2).astype(float)              # [T+1, G]
    walk = Dadj[robots[:, :, None], ocell[:, None, :]]                         # [T+1, 2, O]
    # the nearest undelivered object of g; once all are delivered, the nearest of them (as for one object,
    # whose approach cue keeps reading the robot's walk to it)
    near_open = np.where(open_[:, None], walk[:, :, None, :], UNREACHABLE).min(axis=3)  # [T+1, 2, G]
    near_any = np.where(member[None, None], walk[:, :, None, :], UNREACHABLE).min(axis=3)
    nearest = np.where(open_.any(axis=2)[:, None], near_open, near_any)
    reach = Dadj[robots[:, :, None], lm_cells[glm][None, None, :]]             # a reach goal's walk
    obj_adj = np.where(member.any(axis=1)[None, None], nearest, reach).astype(float)
    dist = obj_adj + obj_dist[:, None, :]
    moved = ocell[1:] != ocell[:-1]                                            # [T, O]
    pushed_obj = (robots[1:, :, None] == ocell[:-1, None, :]) & moved[:, None, :]  # [T, 2, O]
    pushed = (pushed_obj[:, :, None, :] & member[None, None]).any(axis=3)     # [T, 2, G]
    progress = dist[:-1] - dist[1:]                                            # [T, 2, G]
    cum = np.cumsum(progress, axis=0)
    score = cum - 1e-3 * dist[1:]                                              # ties: the nearer goal
    return _Geometry(dist, obj_dist, obj_adj, pushed, pushed_obj, ways, member, glm, score.argmax(axis=2),
                     cum, float(lay.height + lay.width))


def step_cues(ep: Episode, goals: tuple[PhysicalGoal, ...] | None = None) -> np.ndarray:
    """The cues of every step for each robot: ``[T, 2, N_CUES]`` (order `CUE_NAMES`)."""
    goals = episode_goals(ep) if goals is None else goals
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
        # pushes of an object of j's apparent goal, measured against j's landmark
        push_j = geo.pushed_obj[:, k] & geo.member[gj]                         # [T, O]
        push_j_obj = push_j.any(axis=1)
        dj = toward_j[t, gj]
        # k pushing an object of j's goal toward k's own landmark (its way there falls)
        lm_k = geo.goal_landmark[gk]
        to_k = geo.ways[:-1][t, :, lm_k] - geo.ways[1:][t, :, lm_k]           # [T, O]
        takes = (push_j & (to_k > 0)).any(axis=1)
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
            (takes & (gj != gk)).astype(float),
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
    goals = episode_goals(ep) if goals is None else goals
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
            goals = episode_goals(ep)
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
