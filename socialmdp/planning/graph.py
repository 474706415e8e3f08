"""The joint state graph reachable from one state: built once per decision, shared by every solve.

States are encoded as integers ``key = sum_e cells[e] * n_cells**e`` so that sets of states
are sorted int64 arrays. ``succ[s, a_y, a_r]`` is the index of the state that joint action
``(a_y, a_r)`` leads to. A graph built with a finite horizon H holds every state within H
joint steps of the root; states first reached at depth H are *leaves* (their successors are
not expanded and their ``succ`` rows point to themselves). States are stored layer by layer, so
the expanded (*interior*) states are the first ``n_interior`` rows and the leaves the rest.
With ``horizon=None`` the graph is the whole reachable state space and has no leaves: the exact
solver works on that.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from socialmdp.world.grid import N_ACTIONS
from socialmdp.world.layout import Layout
from socialmdp.world.transition import step_all

# Joint actions in row-major order: index = a_y * N_ACTIONS + a_r.
JOINT_ACTIONS = np.stack(np.meshgrid(np.arange(N_ACTIONS), np.arange(N_ACTIONS), indexing="ij"),
                         axis=-1).reshape(-1, 2)


@dataclass(frozen=True)
class StateGraph:
    """Reachable joint states around a root.

    Attributes:
        layout: The world.
        cells: Int array ``[N, E]``, the states; index 0 is the root.
        succ: Int array ``[N, A, A]``, successor index per joint action (self on leaves).
        depth: Int array ``[N]``, joint steps from the root (BFS depth).
        leaf: Bool array ``[N]``, True where successors were not expanded.
        horizon: The depth expanded (the leaves lie there), None for the full space.
    """

    layout: Layout
    cells: np.ndarray
    succ: np.ndarray
    depth: np.ndarray
    leaf: np.ndarray
    horizon: int | None

    @property
    def n_states(self) -> int:
        return self.cells.shape[0]

    @property
    def n_interior(self) -> int:
        """States whose successors were expanded: rows ``0 .. n_interior - 1`` (the leaves follow)."""
        return self.n_states - int(self.leaf.sum())

    def index_of(self, cells: tuple[int, ...]) -> int:
        """Index of a state in the graph; ValueError if absent."""
        key = encode(self.layout, np.asarray([cells]))[0]
        keys = encode(self.layout, self.cells)
        hit = np.flatnonzero(keys == key)
        if hit.size == 0:
            raise ValueError(f"state {cells} is not in the graph")
        return int(hit[0])


def encode(layout: Layout, cells: np.ndarray) -> np.ndarray:
    """Int64 keys ``[N]`` for states ``[N, E]``."""
    base = np.int64(layout.n_cells) ** np.arange(layout.n_entities, dtype=np.int64)
    return cells.astype(np.int64) @ base


def decode(layout: Layout, keys: np.ndarray) -> np.ndarray:
    """States ``[N, E]`` of `encode`'s keys ``[N]``: each key's base-``n_cells`` digits."""
    base = np.int64(layout.n_cells) ** np.arange(layout.n_entities, dtype=np.int64)
    return (keys[:, None] // base[None, :]) % np.int64(layout.n_cells)


def build_graph(layout: Layout, root: tuple[int, ...], horizon: int | None = 8,
                max_states: int = 5_000_000, state_budget: int | None = None) -> StateGraph:
    """Breadth-first expansion of every joint action from ``root``.

    Args:
        layout: The world.
        root: The root state's cells ``(yellow, red, *objects)``.
        horizon: Depth limit in joint steps; None expands until closure.
        max_states: Safety limit; exceeding it raises ValueError naming the count.
        state_budget: If given, stop deepening before a layer would take the graph past this
            many states (at least depth 1 is kept): near objects pushes multiply the states,
            and this keeps the cost of a decision bounded. The depth reached is ``horizon``.

    Returns:
        The `StateGraph`, root at index 0.
    """
    if horizon is not None and horizon < 1:
        raise ValueError(f"horizon must be >= 1 or None, got {horizon}")
    n_joint = JOINT_ACTIONS.shape[0]
    layers = [np.asarray([root], dtype=np.int64)]
    layer_keys = [encode(layout, layers[0])]
    seen = np.sort(layer_keys[0])
    edges: list[np.ndarray] = []                 # per expanded layer: successor keys [n, A*A]
    depth = 0
    while horizon is None or depth < horizon:
        frontier = layers[-1]
        if frontier.shape[0] == 0:
            break
        if state_budget is not None and depth >= 2:
            # Predict the next layer from the last growth ratio, so that the expansion that
            # would overshoot the budget is not computed only to be thrown away.
            growth = layers[-1].shape[0] / max(layers[-2].shape[0], 1)
            if seen.size + growth * frontier.shape[0] > state_budget:
                break
        nxt_keys = encode(layout, step_all(layout, frontier).reshape(-1, layout.n_entities))
        ordered = np.sort(nxt_keys)                                      # rows: state, a_y, a_r
        uniq = ordered[np.r_[True, ordered[1:] != ordered[:-1]]]
        pos = np.searchsorted(seen, uniq)
        new = ~((pos < seen.size) & (seen[np.minimum(pos, seen.size - 1)] == uniq))
        if state_budget is not None and depth >= 1 and seen.size + new.sum() > state_budget:
            break
        edges.append(nxt_keys.reshape(-1, n_joint))
        layers.append(decode(layout, uniq[new]))
        layer_keys.append(uniq[new])
        # uniq[new] is sorted and disjoint from seen: a stable sort of the two runs merges them in linear
        # time (timsort), where np.union1d would sort and deduplicate the whole again
        seen = np.sort(np.concatenate([seen, uniq[new]]), kind="stable")
        depth += 1
        if seen.size > max_states:
            raise ValueError(f"state graph exceeds max_states={max_states} ({seen.size} states) "
                             f"at depth {depth}; use a smaller horizon")
    return _assemble(layout, layers, layer_keys, edges, horizon)


def _assemble(layout: Layout, layers: list[np.ndarray], layer_keys: list[np.ndarray], edges: list[np.ndarray],
              horizon: int | None) -> StateGraph:
    """The `StateGraph` of `build_graph`'s layers (cells and keys per depth) and the successor keys of each
    expanded layer: successors as rows, the unexpanded states self-looped leaves."""
    n_joint = JOINT_ACTIONS.shape[0]
    cells = np.concatenate(layers)
    keys = np.concatenate(layer_keys)
    depths = np.concatenate([np.full(layer.shape[0], d) for d, layer in enumerate(layers)])
    order = np.argsort(keys)
    n = cells.shape[0]
    succ = np.tile(np.arange(n)[:, None], (1, n_joint))
    n_expanded = sum(e.shape[0] for e in edges)
    if n_expanded:
        all_edges = np.concatenate(edges)
        succ[:n_expanded] = order[np.searchsorted(keys[order], all_edges)]
    leaf = np.arange(n) >= n_expanded
    reached = None if horizon is None and not leaf.any() else len(edges)
    return StateGraph(layout=layout, cells=cells, succ=succ.reshape(n, N_ACTIONS, N_ACTIONS),
                      depth=depths, leaf=leaf, horizon=reached)
