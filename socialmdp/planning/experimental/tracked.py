"""A partner model that tracks the partner's belief (``--reading tracked-partner``, not adopted).

docs/research/2026-12-16-partner-models.md has the record; docs/READINGS.md the verdict.
"""

from __future__ import annotations

import numpy as np

from socialmdp.planning.bellman import softmax_policy


class TrackedPartners:
    """``PlannerConfig.partner_belief == "tracked"``: the partners a robot of level >= 3 models.

    For every hypothesis h about the other, a *shadow*: the level-(l-1) robot of type h, fed the owner's
    actions, so that it holds the belief about the owner that such a partner would hold. Its mixture
    policy replaces the nested model of h (which is sure of the owner's true type) in planning and in the
    belief update. Shadows track nothing themselves (one level deep); a hypothesis the owner prunes drops
    its shadow (a dead hypothesis stays dead).
    """

    def __init__(self, owner):
        goals, socials = owner.partner_space or (owner.goals, owner.socials)
        self.owner = owner
        self.shadows = [type(owner)(1 - owner.index, h, owner.level - 1, goals, owner.config, owner.lapse,
                                    socials=socials, shadow=True)
                        for h in owner.belief.hypotheses]
        self.predicted: dict[int, np.ndarray] = {}

    def models(self, planner) -> tuple[dict[int, np.ndarray], dict[int, np.ndarray]]:
        """The live shadows' policies over the graph, ``{h: Softmax(tau Q_h) [M, A]}`` (Eq. 4 and 7 under
        each shadow's own belief), and their predictions of the owner's action at the root, ``{h: [A]}``."""
        policies, predicted = {}, {}
        live = self.owner.belief.probs >= self.owner.config.prune_below
        for h in np.flatnonzero(live):
            shadow = self.shadows[h]
            if shadow is None:
                continue
            b = shadow.belief
            Q, predicted[h] = planner.mixture_q(shadow.level, shadow.index, shadow.agent_type, b.hypotheses,
                                                b.probs, 0, b.inert or 0.0)
            policies[h] = softmax_policy(Q, self.owner.config.tau)
        return policies, predicted

    def observe(self, own_action: int | None) -> None:
        """Each shadow scored at this step (`predicted`) updates its belief with the owner's action; a
        shadow not scored (its hypothesis pruned) is dropped."""
        if own_action is None:
            raise RuntimeError("observe() needs this robot's own action to update its shadows")
        for h, shadow in enumerate(self.shadows):
            if shadow is None:
                continue
            if h not in self.predicted:
                self.shadows[h] = None
                continue
            shadow._predicted = self.predicted[h]
            shadow.observe(own_action)
