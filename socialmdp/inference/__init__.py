"""Observers of social interaction (Social MDP, inverse planning, cue-based) and their evaluation."""

from socialmdp.inference.cues import CueModel, CueObserver
from socialmdp.inference.hypotheses import HypothesisObserver, PlannerCache
from socialmdp.inference.inverse_planning import InverseObserver
from socialmdp.inference.observer import (
                                          INTERACTIONS,
                                          SOCIAL_NAMES,
                                          SOCIALS,
                                          Episode,
                                          Observer,
                                          Posterior,
                                          observe_all,
)
from socialmdp.inference.social_mdp import SocialMDPObserver

__all__ = ["CueModel", "CueObserver", "Episode", "HypothesisObserver", "INTERACTIONS", "InverseObserver",
           "Observer", "PlannerCache", "Posterior", "SOCIALS", "SOCIAL_NAMES", "SocialMDPObserver",
           "observe_all"]
