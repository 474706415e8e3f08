"""Inference: the observers (`observers`: Social MDP, inverse planning, cue-based) and the experiments on them
and on the robots (`experiments`: evaluation, signatures, targets, the paper's videos); the commands that run
them (`cli`: ``socialmdp evaluate``, `signatures_cli`, `paper_videos_cli`) only parse arguments and print.

The observers' public names are re-exported here."""

from socialmdp.inference.observers.cues import CueModel, CueObserver
from socialmdp.inference.observers.hypotheses import HypothesisObserver, PlannerCache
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
from socialmdp.inference.observers.social_mdp import SocialMDPObserver

__all__ = ["CueModel", "CueObserver", "Episode", "HypothesisObserver", "INTERACTIONS", "InverseObserver",
           "Observer", "PlannerCache", "Posterior", "SOCIALS", "SOCIAL_NAMES", "SocialMDPObserver",
           "observe_all"]
