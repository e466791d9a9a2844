"""IsaacLab-style managers: each owns one kind of term and is built from a dict of term configs."""

from contact_explicit.managers.action_manager import ActionManager, ActionTerm
from contact_explicit.managers.command_manager import CommandManager, CommandTerm
from contact_explicit.managers.curriculum_manager import CurriculumManager
from contact_explicit.managers.event_manager import EventManager
from contact_explicit.managers.manager_base import ManagerBase, ManagerTerm
from contact_explicit.managers.observation_manager import ObservationManager
from contact_explicit.managers.reward_manager import RewardManager
from contact_explicit.managers.term_cfg import (
    ActionTermCfg,
    CommandTermCfg,
    CurriculumTermCfg,
    EventTermCfg,
    NoiseCfg,
    ObservationGroupCfg,
    ObservationTermCfg,
    RewardTermCfg,
    TermCfg,
    TerminationTermCfg,
)
from contact_explicit.managers.termination_manager import TerminationManager
