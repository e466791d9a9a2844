"""Command terms."""

from contact_explicit.mdp.commands.velocity import UniformVelocityCommand
