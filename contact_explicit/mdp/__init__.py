"""MDP terms: observations, rewards, terminations, events, actions, commands and curricula.

Config files name terms by their bare names here (``func: track_lin_vel_xy_exp``).
"""

from contact_explicit.mdp.actions import *  # noqa: F401,F403
from contact_explicit.mdp.commands import *  # noqa: F401,F403
from contact_explicit.mdp.contact import *  # noqa: F401,F403
from contact_explicit.mdp.curriculum import *  # noqa: F401,F403
from contact_explicit.mdp.events import *  # noqa: F401,F403
from contact_explicit.mdp.manipulation import *  # noqa: F401,F403
from contact_explicit.mdp.observations import *  # noqa: F401,F403
from contact_explicit.mdp.rewards import *  # noqa: F401,F403
from contact_explicit.mdp.terminations import *  # noqa: F401,F403
