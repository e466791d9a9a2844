"""One policy from several task specialists: rsl-rl's Distillation (DAgger: the student acts, the
teachers label every step, the student regresses their actions) with a teacher that answers each
env with the specialist of that env's task.

Why: two policies of one task family can each master one task and not the other (the bimanual
lifting policy lost the reorient turns that an earlier policy of the same task makes; docs/results.md,
forty-fifth session), and PPO at a late run's exploration does not find a lost skill again.
Distilling both into one student restores it without retraining either.

The result is an ordinary policy checkpoint of the task (``actor_state_dict`` the student,
``critic_state_dict`` the critic it was initialised with, marked slim: no optimizer state, so a
resumed distillation starts a fresh Adam), so play.py, the evaluation
scripts and a PPO resume (``train.py --checkpoint``) take it as they take any other. Started with
``--checkpoint`` from a PPO run, a distillation continues its iteration count and curriculum::

    python train.py --task Humanoid-Bimanual --checkpoint checkpoints/Humanoid-Bimanual-crot1-it5742.pt \\
        --max_iterations 6042 cfg/recipes/bimanual_lift.yaml cfg/recipes/bimanual_distill.yaml
"""

from __future__ import annotations

import torch
import torch.nn as nn
from rsl_rl.algorithms import Distillation
from rsl_rl.storage import RolloutStorage
from rsl_rl.utils import resolve_callable, resolve_obs_groups
from tensordict import TensorDict

from contact_explicit.rl.runner import read_checkpoint_file
from contact_explicit.utils.config import ConfigError


class TaskRoutedTeacher(nn.Module):
    """A teacher made of one trained actor per task: each env's action is that of the actor of its
    task, read from a one-hot observation group (``route_group``, (num_envs, num_tasks)). Every
    actor runs on every env, so each keeps a consistent recurrent state; the route is a product
    with the one-hot, so the step needs no host sync.

    ``checkpoints`` lists a policy checkpoint per one-hot column, in the column order (for the
    bimanual tasks: repose, reorient), or a single one that teaches every env (no route). Each actor
    is rebuilt from the model config its checkpoint records and reads the teacher's observation
    groups (``obs_groups[obs_set]``): the student's, unless the agent's ``obs_groups`` names
    ``teacher`` groups of its own (a student that sees less than its teacher, e.g. the one-hot
    baseline taught by the contact-explicit policy)."""

    is_recurrent: bool = True

    def __init__(self, obs: TensorDict, obs_groups: dict[str, list[str]], obs_set: str, output_dim: int,
                 checkpoints: list[str], route_group: str | None = "task"):
        super().__init__()
        if not checkpoints:
            raise ConfigError("teacher checkpoints: none given (one policy checkpoint per task, or one for all)")
        if len(checkpoints) > 1:
            if route_group not in obs.keys():
                raise ConfigError(f"teacher route_group '{route_group}' is not an observation group of the env; "
                                  f"groups: {sorted(obs.keys())}")
            num_routes = obs[route_group].shape[-1]
            if len(checkpoints) != num_routes:
                raise ConfigError(f"teacher checkpoints: {len(checkpoints)} given, but observation group "
                                  f"'{route_group}' has {num_routes} columns (one checkpoint per task, or one for all)")
        # One checkpoint teaches every env: no route to read.
        self.route_group = route_group if len(checkpoints) > 1 else None
        groups = {obs_set: list(obs_groups[obs_set])}
        self.teachers = nn.ModuleList(_actor_from_checkpoint(path, obs, groups, obs_set, output_dim)
                                      for path in checkpoints)
        for param in self.parameters():
            param.requires_grad_(False)

    def forward(self, obs: TensorDict, masks: torch.Tensor | None = None, hidden_state=None,
                stochastic_output: bool = False) -> torch.Tensor:
        """Deterministic actions (num_envs, num_actions), each env's from its task's actor."""
        if self.route_group is None:
            return self.teachers[0](obs)
        actions = torch.stack([teacher(obs) for teacher in self.teachers])        # (tasks, num_envs, num_actions)
        route = obs[self.route_group].to(actions.dtype)                            # (num_envs, tasks), one-hot
        return torch.einsum("tna,nt->na", actions, route)

    def reset(self, dones: torch.Tensor | None = None, hidden_state=None) -> None:
        for i, teacher in enumerate(self.teachers):
            teacher.reset(dones, None if hidden_state is None else hidden_state[i])

    def get_hidden_state(self):
        return tuple(teacher.get_hidden_state() for teacher in self.teachers)

    def detach_hidden_state(self, dones: torch.Tensor | None = None) -> None:
        for teacher in self.teachers:
            teacher.detach_hidden_state(dones)


def _actor_from_checkpoint(path: str, obs: TensorDict, obs_groups: dict, obs_set: str, output_dim: int) -> nn.Module:
    """The actor of policy checkpoint ``path``, rebuilt from the agent config it records, in eval mode."""
    data = read_checkpoint_file(path)
    actor_cfg = (((data.get("infos") or {}).get("task_cfg") or {}).get("agent") or {}).get("actor") or {}
    if "actor_state_dict" not in data or "class_name" not in actor_cfg:
        raise ConfigError(f"teacher checkpoint '{path}' is not a policy checkpoint that records its actor config "
                          "(infos.task_cfg.agent.actor); train it with this framework's train.py")
    actor = _build_model(actor_cfg, obs, obs_groups, obs_set, output_dim)
    try:
        actor.load_state_dict(data["actor_state_dict"])
    except RuntimeError as err:
        raise ConfigError(f"teacher checkpoint '{path}' does not fit the teacher's observations "
                          f"{obs_groups[obs_set]} and {output_dim} actions: {err}") from None
    return actor.eval()


class PolicyDistillation(Distillation):
    """rsl-rl's Distillation with the runner's actor as the student, plus a critic that it carries
    along unchanged, so that its checkpoints are policy checkpoints (``actor_state_dict``,
    ``critic_state_dict``) that play and that PPO resumes. Config: the agent's ``actor`` and
    ``critic``, ``teacher`` (e.g. :class:`TaskRoutedTeacher` with its checkpoints), and
    ``algorithm`` with Distillation's kwargs (others, such as PPO's, are ignored) plus
    ``critic_from``, a policy checkpoint whose critic the run starts with (for a student built
    from scratch; ``--init_from`` and ``--checkpoint`` load actor and critic together)."""

    saves_policy_checkpoint = True
    """Checkpoints hold no PPO optimizer state: the runner marks them slim."""

    def __init__(self, student, teacher, storage, *, critic: nn.Module, **kwargs):
        super().__init__(student, teacher, storage, **kwargs)
        self.critic = critic.to(self.device)
        # The teachers come from their own checkpoints, loaded when the teacher is built.
        self.teacher_loaded = True
        self.ppo_num_updates: int | None = None
        """The PPO update count of the checkpoint the student came from, passed on so that PPO
        resumes its entropy schedule where that run stood (not at its start)."""

    @staticmethod
    def construct_algorithm(obs: TensorDict, env, cfg: dict, device: str) -> PolicyDistillation:
        alg_class = resolve_callable(cfg["algorithm"]["class_name"])
        alg_cfg = {k: v for k, v in cfg["algorithm"].items() if k != "class_name"}
        for extension in ("rnd_cfg", "symmetry_cfg"):
            if alg_cfg.pop(extension, None) is not None:
                raise ConfigError(f"agent.algorithm.{extension}: not available with distillation")
        if not cfg.get("teacher"):
            raise ConfigError("distillation needs agent.teacher (a model config with class_name, e.g. "
                              "contact_explicit.rl.distillation:TaskRoutedTeacher with its checkpoints)")
        critic_from = alg_cfg.pop("critic_from", None)
        groups = dict(cfg["obs_groups"])
        # The student is the runner's actor; the teachers read what it reads unless given their own groups.
        groups["student"] = groups.get("actor", ["policy"])
        groups.setdefault("teacher", groups["student"])
        groups = resolve_obs_groups(obs, groups, ["student", "teacher", "critic"])
        cfg["obs_groups"] = groups

        student = _build_model(cfg["actor"], obs, groups, "student", env.num_actions).to(device)
        teacher = _build_model(cfg["teacher"], obs, groups, "teacher", env.num_actions).to(device)
        critic = _build_model(cfg["critic"], obs, groups, "critic", 1).to(device)
        if critic_from is not None:
            _load_critic(critic, critic_from)
        storage = RolloutStorage("distillation", env.num_envs, cfg["num_steps_per_env"], obs, [env.num_actions], device)
        return alg_class(student, teacher, storage, critic=critic, device=device, **alg_cfg,
                         multi_gpu_cfg=cfg["multi_gpu"])

    def update(self) -> dict[str, float]:
        # rsl-rl's update sets the teacher's recurrent state to the one it kept from the last update
        # (None at first) and never runs the teacher, so a recurrent teacher would begin each
        # rollout from zeros or a stale state; its state at the end of the rollout carries on instead.
        teacher_state = _clone_state(self.teacher.get_hidden_state())
        loss_dict = super().update()
        self.teacher.reset(hidden_state=teacher_state)
        return loss_dict

    def save(self) -> dict:
        # No optimizer state: PPO could not use the student's, so the runner marks the file slim.
        saved = {"actor_state_dict": self._raw_student.state_dict(), "critic_state_dict": self.critic.state_dict()}
        if self.ppo_num_updates is not None:
            saved["num_updates"] = self.ppo_num_updates
        return saved

    def load(self, loaded_dict: dict, load_cfg: dict | None, strict: bool) -> bool:
        """Load a policy checkpoint: its actor into the student and its critic (an optimizer state
        is not loaded: the student's Adam starts afresh)."""
        load_cfg = load_cfg or {"actor": True, "critic": True, "iteration": True}
        if load_cfg.get("actor"):
            self._raw_student.load_state_dict(loaded_dict["actor_state_dict"], strict=strict)
        if load_cfg.get("critic"):
            self.critic.load_state_dict(loaded_dict["critic_state_dict"], strict=strict)
        if "num_updates" in loaded_dict:
            self.ppo_num_updates = int(loaded_dict["num_updates"])
        return bool(load_cfg.get("iteration", False))


def _load_critic(critic: nn.Module, path: str) -> None:
    """Initialise ``critic`` (with its normaliser) from policy checkpoint ``path``: a student that
    starts from scratch, because its actor cannot take another task's weights, still gets a critic
    that knows the returns, so PPO can take over from the distillation."""
    data = read_checkpoint_file(path)
    if "critic_state_dict" not in data:
        raise ConfigError(f"agent.algorithm.critic_from: '{path}' is not a policy checkpoint (no critic_state_dict)")
    try:
        critic.load_state_dict(data["critic_state_dict"])
    except RuntimeError as err:
        raise ConfigError(f"agent.algorithm.critic_from: the critic of '{path}' does not fit this task's "
                          f"critic observations: {err}") from None


def _build_model(model_cfg: dict, obs: TensorDict, obs_groups: dict, obs_set: str, output_dim: int) -> nn.Module:
    """The model that ``model_cfg`` (rsl-rl model kwargs with ``class_name``) describes, reading ``obs_set``."""
    kwargs = {k: v for k, v in model_cfg.items() if k != "class_name"}
    return resolve_callable(model_cfg["class_name"])(obs, obs_groups, obs_set, output_dim, **kwargs)


def _clone_state(state):
    """A copy of a (nested tuple of) recurrent state tensor(s); None stays None."""
    if state is None:
        return None
    if isinstance(state, tuple):
        return tuple(_clone_state(s) for s in state)
    return state.clone()
