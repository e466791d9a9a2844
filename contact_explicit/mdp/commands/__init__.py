"""Command terms."""

from contact_explicit.mdp.commands.bimanual import BimanualObjectCommand, HandContactCfg
from contact_explicit.mdp.commands.contact_goal import ContactGoalBase, ContactGoalCommand, contact_phases, foothold_positions
from contact_explicit.mdp.commands.gaits import GaitTable, landing_offsets, load_gaits, longest_stance, validate_gait
from contact_explicit.mdp.commands.velocity import UniformVelocityCommand
