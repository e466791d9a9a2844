"""rsl-rl's OnPolicyRunner with atomic, self-describing checkpoints, a one-line progress report and
evaluations during training."""

from __future__ import annotations

import contextlib
import copy
import functools
import io
import os
import statistics
import time
from pathlib import Path

import torch
from rsl_rl.runners import OnPolicyRunner

from contact_explicit.rl.agent_cfg import AgentCfg
from contact_explicit.rl.storage import use_trajectory_split
from contact_explicit.robots.robot_cfg import robot_record
from contact_explicit.utils.config import ConfigError, resolve_callable


def build_train_cfg(agent: AgentCfg) -> dict:
    """The dict rsl-rl's runner takes (a fresh copy: the runner mutates it)."""
    cfg = {
        "num_steps_per_env": agent.num_steps_per_env,
        "save_interval": agent.save_interval,
        "obs_groups": copy.deepcopy(agent.obs_groups),
        "logger": agent.logger,
        "algorithm": {"class_name": "contact_explicit.rl.ppo:EntropyDecayPPO", **copy.deepcopy(agent.algorithm)},
        "actor": copy.deepcopy(agent.actor),
        "critic": copy.deepcopy(agent.critic),
        "teacher": copy.deepcopy(agent.teacher),
        # rsl-rl's check syncs with the device three times per step; the env flags NaN on the
        # device instead and the runner checks once per iteration.
        "check_for_nan": False,
        "torch_compile_mode": agent.torch_compile_mode,
    }
    return cfg


def checkpoint_signature(env, groups=None) -> dict:
    """What a checkpoint must agree with to be loaded into ``env``: the sizes of the observation
    groups its networks read (``groups``; None: all of the env's) and of the action."""
    dims = env.observation_manager.group_dims
    return {
        "obs_dims": {k: int(v) for k, v in dims.items() if groups is None or k in groups},
        "num_actions": int(env.num_actions),
    }


class Runner(OnPolicyRunner):
    """OnPolicyRunner that writes checkpoints atomically with the task name and observation sizes,
    checks them on load, and prints one progress line per iteration."""

    def __init__(self, env, agent: AgentCfg, task_name: str, log_dir: str | None, device: str,
                 task_dict: dict | None = None):
        self.task_name = task_name
        self.task_dict = task_dict
        self.max_iterations_hint = agent.max_iterations
        self.loaded_infos: dict = {}
        """The ``infos`` of the last checkpoint loaded (task, sizes, training config, curricula)."""
        self.evaluations: list = []
        """:class:`~contact_explicit.rl.periodic_evaluation.PeriodicEvaluation` s run as they fall due
        (``agent.evaluations``; train.py builds them, on the main rank only)."""
        torch.set_float32_matmul_precision(agent.float32_matmul_precision)
        use_trajectory_split(vectorised=agent.vectorised_trajectory_split)
        try:
            super().__init__(env, build_train_cfg(agent), log_dir=log_dir, device=device)
        except TypeError as err:
            # rsl-rl passes unknown config keys on as keyword arguments.
            raise ConfigError(f"agent config: {err} (check agent.algorithm / agent.actor / agent.critic keys)") from None
        self._wrap_logger()

    def _configure_multi_gpu(self) -> None:
        """rsl-rl's torchrun setup (NCCL, one GPU per rank); ranks on the CPU (``--device cpu``)
        join a gloo process group instead, and rsl-rl's gradient averaging runs over it."""
        if self.device != "cpu" or int(os.getenv("WORLD_SIZE", "1")) <= 1:
            return super()._configure_multi_gpu()
        self.gpu_world_size = int(os.environ["WORLD_SIZE"])
        self.is_distributed = True
        self.gpu_local_rank = int(os.getenv("LOCAL_RANK", "0"))
        self.gpu_global_rank = int(os.getenv("RANK", "0"))
        self.cfg["multi_gpu"] = {"global_rank": self.gpu_global_rank, "local_rank": self.gpu_local_rank,
                                 "world_size": self.gpu_world_size}
        torch.distributed.init_process_group(backend="gloo", rank=self.gpu_global_rank,
                                             world_size=self.gpu_world_size)

    # Progress ------------------------------------------------------------------------------

    def _wrap_logger(self) -> None:
        """Replace the logger's per-step bookkeeping (one host sync per step) by device sums read
        once per iteration, and its multi-line report by one progress line."""
        logger = self.logger
        log_fn = logger.log
        start = time.time()
        dev = logger.device
        done_reward = torch.zeros((), device=dev)
        done_length = torch.zeros((), device=dev)
        done_count = torch.zeros((), device=dev)
        use_device_sums = not self.cfg["algorithm"].get("rnd_cfg")

        def process_env_step(rewards, dones, extras, intrinsic_rewards=None):
            if logger.writer is None:
                return
            if "log" in extras and extras["log"]:
                logger.ep_extras.append(extras["log"])
            logger.cur_reward_sum += rewards
            logger.cur_episode_length += 1
            d = (dones > 0).float()
            done_reward.add_((logger.cur_reward_sum * d).sum())
            done_length.add_((logger.cur_episode_length * d).sum())
            done_count.add_(d.sum())
            logger.cur_reward_sum.mul_(1.0 - d)
            logger.cur_episode_length.mul_(1.0 - d)

        if use_device_sums:
            logger.process_env_step = process_env_step

        # Check the rollout for NaN once, before it reaches the PPO update.
        compute_returns = self.alg.compute_returns

        def checked_compute_returns(obs):
            nan = getattr(self.env, "nan_report", lambda: None)()
            if nan:
                raise ValueError(f"iteration {self.current_learning_iteration}: {nan}")
            return compute_returns(obs)

        self.alg.compute_returns = checked_compute_returns

        def concise_log(**kw):
            if use_device_sums:
                n = float(done_count)
                if n > 0:
                    # The iteration's finished episodes stand in for rsl-rl's last-100 window.
                    logger.rewbuffer.clear()
                    logger.lenbuffer.clear()
                    logger.rewbuffer.append(float(done_reward) / n)
                    logger.lenbuffer.append(float(done_length) / n)
                for t in (done_reward, done_length, done_count):
                    t.zero_()
            with contextlib.redirect_stdout(io.StringIO()):
                log_fn(**kw)
            if logger.writer is None:
                return
            it, total = kw["it"], kw["total_it"]
            steps = self.cfg["num_steps_per_env"] * self.env.num_envs * logger.gpu_world_size
            fps = steps / max(kw["collect_time"] + kw["learn_time"], 1e-9)
            rew = statistics.mean(logger.rewbuffer) if len(logger.rewbuffer) else float("nan")
            length = statistics.mean(logger.lenbuffer) if len(logger.lenbuffer) else float("nan")
            done = it + 1 - kw["start_it"]
            eta = (time.time() - start) / done * (total - kw["start_it"] - done)
            # Curricula's values (numbers or 0-dim tensors; reading one here, once per iteration, is
            # outside the env step).
            curricula = "".join(f"  {name} {float(value):.2f}" for name, value in self.env.curriculum_manager.state.items()
                                if isinstance(value, (int, float)) or (isinstance(value, torch.Tensor) and value.numel() == 1))
            rate = f"{fps / 1e3:.0f}k" if fps >= 1e4 else f"{fps:.0f}"  # CPU runs make a few hundred
            print(f"[{self.task_name}] it {it + 1}/{total}  {rate} steps/s "
                  f"(collect {kw['collect_time']:.2f} s, learn {kw['learn_time']:.2f} s)  reward {rew:.2f}  "
                  f"ep len {length:.0f}  {_loss_note(kw['loss_dict'])}"
                  f"{curricula}  eta {eta / 60:.1f} min", flush=True)
            for evaluation in self.evaluations:
                if evaluation.due(it):
                    evaluation(self.alg.get_policy(), it, logger.writer, self.task_name)

        logger.log = concise_log

    # Checkpoints ---------------------------------------------------------------------------

    @functools.cached_property
    def robot_cfg_record(self) -> dict:
        """The robot as this run's checkpoints record it (:func:`robot_record`): the task config
        names its robot, whose YAML and MJCF may change after training. Built once, at the first
        save, since it compiles the MJCF."""
        return robot_record(self.env.robot.cfg)

    def save(self, path: str, infos: dict | None = None) -> None:
        # The groups the saved networks read: a distillation's teacher reads more (its route).
        read = {g for key in ("actor", "critic") for g in self.cfg["obs_groups"].get(key, [])}
        infos = {**(infos or {}), "task": self.task_name, **checkpoint_signature(self.env, read),
                 "curriculum": self.env.curriculum_manager.state_dict()}
        if getattr(self.alg, "saves_policy_checkpoint", False):
            infos["slim"] = True  # networks only: PPO resumes it as it resumes any slim checkpoint
            if self.loaded_infos.get("learning_rate") is not None:
                # ... at the PPO rate of the checkpoint the student started from.
                infos["learning_rate"] = self.loaded_infos["learning_rate"]
        if self.task_dict is not None:
            infos["task_cfg"] = self.task_dict
        infos["robot_cfg"] = self.robot_cfg_record
        tmp = f"{path}.tmp{os.getpid()}"
        super().save(tmp, infos)
        os.replace(tmp, path)  # a crash mid-write never leaves a truncated checkpoint behind

    def load(self, path: str, load_cfg: dict | None = None, strict: bool = True, map_location: str | None = None) -> dict:
        data = read_checkpoint(path, self.task_name, self.env, map_location=map_location or self.device)
        infos = data.get("infos") or {}
        slim = load_cfg is None and infos.get("slim")
        if slim:
            # A slim checkpoint has the networks but no optimizer state: Adam starts afresh.
            load_cfg = {"actor": True, "critic": True, "optimizer": False, "iteration": True}
        # rsl-rl's OnPolicyRunner.load, on the dict already read (it would read the file again).
        if self.alg.load(data, load_cfg, strict):
            self.current_learning_iteration = data["iter"]
        # The recorded rate is a PPO run's; a distillation keeps its own.
        ppo = not getattr(self.alg, "saves_policy_checkpoint", False)
        if slim and ppo and infos.get("learning_rate") is not None:
            # Continue at the rate the run had reached, as a full checkpoint's optimizer state would:
            # late in a run the adaptive schedule sits near its 1e-5 floor, and a fresh Adam stepping
            # at the config's starting 1e-3 first undoes part of the policy (docs/results.md,
            # twenty-fourth and twenty-fifth sessions).
            self.alg.learning_rate = float(infos["learning_rate"])
            for group in self.alg.optimizer.param_groups:
                group["lr"] = self.alg.learning_rate
        self.loaded_infos = infos
        # Curricula continue where they were (play and evaluation have none: nothing to restore).
        if "curriculum" in infos and self.env.curriculum_manager.terms:
            skipped = self.env.curriculum_manager.load_state_dict(infos["curriculum"])
            if skipped:
                print(f"note: '{path}' has curriculum state for {', '.join(skipped)}, which this task lacks")
        return infos

    def init_from(self, path: str, map_location: str | None = None) -> dict:
        """Start a fresh run from the networks of checkpoint ``path``, trained for this or another
        task with the same observation and action sizes (e.g. the joint bimanual task from a
        reorient-only policy): actor and critic (with their normalisers) are loaded; the
        optimizer, iteration count, entropy schedule and curricula start afresh."""
        data = read_checkpoint(path, None, self.env, map_location=map_location or self.device)
        self.alg.load(data, {"actor": True, "critic": True, "optimizer": False, "iteration": False}, True)
        self.loaded_infos = data.get("infos") or {}
        return self.loaded_infos


def _loss_note(loss_dict: dict) -> str:
    """The progress line's training figure: PPO's entropy coefficient, or a distillation's loss."""
    if "behavior" in loss_dict:
        return f"behavior loss {loss_dict['behavior']:.4f}"
    return f"ent coef {loss_dict.get('entropy_coef', float('nan')):.4f}"


def save_slim_checkpoint(src: str | os.PathLike, dst: str | os.PathLike) -> Path:
    """Copy checkpoint ``src`` without optimizer state and with every tensor on the CPU: the
    form committed to the repository (a third of the size; loads for play, export and resume).
    The optimizer's current learning rate stays, as ``infos["learning_rate"]``, for a resume."""
    data = torch.load(src, weights_only=False, map_location="cpu")
    optimizer = data.pop("optimizer_state_dict", None) or {}
    data.pop("rnd_optimizer_state_dict", None)
    data["infos"] = {**(data.get("infos") or {}), "slim": True}
    if optimizer.get("param_groups"):
        data["infos"]["learning_rate"] = float(optimizer["param_groups"][0]["lr"])
    dst = Path(dst)
    tmp = dst.with_name(dst.name + f".tmp{os.getpid()}")
    torch.save(data, tmp)
    os.replace(tmp, dst)
    return dst


def check_checkpoint(path: str | os.PathLike, task_name: str | None, env, map_location: str = "cpu") -> dict:
    """The ``infos`` of checkpoint ``path``, after :func:`read_checkpoint`'s checks."""
    return read_checkpoint(path, task_name, env, map_location).get("infos") or {}


def read_checkpoint(path: str | os.PathLike, task_name: str | None, env, map_location: str = "cpu") -> dict:
    """The whole checkpoint dict at ``path`` (as rsl-rl saves it), read once; fails with a clear
    message when ``path`` is missing or was trained for another task (``task_name`` None: any
    task) or other observation and action sizes."""
    data = read_checkpoint_file(path, map_location)
    infos = data.get("infos") or {}
    ckpt_task = infos.get("task")
    if task_name is not None and ckpt_task is not None and ckpt_task != task_name:
        raise ConfigError(f"checkpoint '{path}' was trained for task '{ckpt_task}', not '{task_name}'; "
                          f"run with --task {ckpt_task}")
    want = checkpoint_signature(env)
    # The env may have more observation groups than the networks read (e.g. a distillation's route).
    fits = {"obs_dims": lambda got: all(want["obs_dims"].get(k) == v for k, v in got.items()),
            "num_actions": lambda got: got == want["num_actions"]}
    for key, fit in fits.items():
        if key in infos and not fit(infos[key]):
            task = f"task '{task_name}'" if task_name else "this task"
            raise ConfigError(f"checkpoint '{path}' has {key}={infos[key]} but {task} has {want[key]}")
    return data


def read_checkpoint_file(path: str | os.PathLike, map_location: str = "cpu") -> dict:
    """The checkpoint dict at ``path``; a missing or unreadable file raises :class:`ConfigError`."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"checkpoint '{path}' does not exist")
    try:
        return torch.load(path, weights_only=False, map_location=map_location)
    except Exception as err:
        raise ConfigError(f"checkpoint '{path}' cannot be read: {err}") from None


def load_policy(env, task, checkpoint: str | os.PathLike | None, trained_for: str | None = None):
    """A runner for ``task`` on ``env`` with ``checkpoint`` loaded (None keeps the untrained
    networks), and its deterministic inference policy, as ``(runner, policy)``.

    The checkpoint is checked against ``trained_for`` (default: the task's own name) and the env's
    observation and action sizes; a mismatch raises :class:`ConfigError`.
    """
    with contextlib.redirect_stdout(io.StringIO()):  # rsl-rl prints the model summaries
        runner = Runner(env, task.agent, trained_for or task.name, log_dir=None, device=env.device)
    if checkpoint is not None:
        runner.load(str(checkpoint))
    return runner, runner.get_inference_policy(device=env.device)


def load_for_rollout(task_name: str, overrides, checkpoint, num_envs: int, device: str = "auto",
                     curricula: bool = True, seed: int | None = None):
    """The task with ``overrides``, ``num_envs`` envs and noise-free policy observations (its
    curricula removed unless ``curricula``), its env and ``checkpoint``'s deterministic policy, as
    ``(task, env, policy)``: the setup of a script that rolls a trained policy out. Seeded with
    ``seed``, else the task's seed as play.py is, so that a rollout repeats. A bad task, override or
    checkpoint raises :class:`ConfigError`."""
    from contact_explicit.tasks import load_task

    task = load_task(task_name, [*overrides, f"env.num_envs={num_envs}",
                                 "env.observations.policy.enable_corruption=false"])
    if not curricula:
        task.env.curriculum = {}
    torch.manual_seed(task.seed if seed is None else seed)
    env = make_env(task, device=device, verbose=False)
    _, policy = load_policy(env, task, checkpoint)
    return task, env, policy


def make_env(task, device: str = "auto", verbose: bool = True):
    """Build the task's environment class from its config."""
    env_cls = resolve_callable(task.env_class, "task.env_class")
    return env_cls(task.env, device=device, verbose=verbose)

