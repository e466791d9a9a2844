"""Batched MuJoCo-Warp simulation: one world per environment, torch views, captured graphs.

All per-step work is replayed from graphs captured once (CUDA graphs on the GPU; on the CPU
warp records the same launches), and every tensor exposed here aliases warp memory, so the
step path has no host synchronisation and no allocation.
"""

from __future__ import annotations

import gc
from dataclasses import dataclass, field

import mujoco
import numpy as np
import torch
import warp as wp

wp.config.log_level = wp.LOG_WARNING
import mujoco_warp as mjw  # noqa: E402  (warp's log level must be set first)

from contact_explicit.robots.robot_cfg import INTEGRATORS  # noqa: E402
from contact_explicit.utils.config import ConfigError  # noqa: E402


@dataclass
class SimCfg:
    """Physics settings."""

    dt: float = 0.005
    """Physics time step (s)."""
    decimation: int = 4
    """Physics steps per environment (policy) step."""
    iterations: int = 10
    """Constraint solver iterations."""
    ls_iterations: int = 20
    """Solver line-search iterations."""
    integrator: str | None = None
    """euler (implicit in joint damping only) or implicitfast (also in the actuators' velocity
    gains, so a PD's kd is stable at any value); None: the robot config's."""
    cone: str = "pyramidal"
    """Friction cone: pyramidal or elliptic."""
    impratio: float = 1.0
    """Frictional-to-normal constraint impedance ratio; above 1 friction slips less (grasps, elliptic cones)."""
    nconmax: int | None = None
    """Contacts per world (all worlds share one pool of nconmax * num_envs); None sizes it from the scene."""
    njmax: int | None = None
    """Constraint rows per world; None sizes it from the scene."""
    use_graph: bool = True
    """Capture step and reset as graphs and replay them (eager launches otherwise, for debugging)."""
    batched_fields: list[str] = field(default_factory=lambda: [
        "geom_friction", "body_mass", "body_ipos", "body_inertia", "body_subtreemass",
        "body_invweight0", "dof_invweight0", "actuator_acc0", "actuator_gainprm",
        "actuator_biasprm", "dof_damping", "dof_armature"])
    """Model fields given one copy per world, so events can randomise them per environment."""


def resolve_device(device: str) -> str:
    """``auto`` picks ``cuda:0`` when a GPU is visible, else ``cpu``; other values are checked."""
    if device == "auto":
        return "cuda:0" if torch.cuda.is_available() else "cpu"
    if device == "cpu":
        return device
    if device.startswith("cuda"):
        if not torch.cuda.is_available():
            raise ConfigError(f"device '{device}' requested but no CUDA device is available; valid: cpu, auto")
        return device if ":" in device else "cuda:0"
    raise ConfigError(f"unknown device '{device}'; valid: auto, cpu, cuda, cuda:<index>")


def _default_sizes(mjm: mujoco.MjModel) -> tuple[int, int]:
    """Per-world contact and constraint budget from a scene: every collision geom of a moving body
    may touch something with a few contact points; each contact needs up to 4 pyramidal rows."""
    moving = int(np.sum((mjm.geom_bodyid > 0) & ((mjm.geom_contype | mjm.geom_conaffinity) > 0)))
    nconmax = max(8, 2 * moving)
    njmax = max(64, 4 * nconmax + 2 * mjm.njnt + mjm.neq * 6)
    return nconmax, njmax


class Simulation:
    """``num_envs`` copies of one MjModel stepped together by mujoco-warp.

    Tensors (zero-copy views, shape ``(num_envs, ...)``): ``qpos``, ``qvel``, ``qacc``, ``ctrl``,
    ``xpos``, ``xquat``, ``cvel``, ``site_xpos``, ``geom_xpos``, ``sensordata``,
    ``actuator_force``, ``overflow``; batched model fields are in :attr:`model_fields`.
    """

    def __init__(self, mjm: mujoco.MjModel, cfg: SimCfg, num_envs: int, device: str = "auto"):
        if not isinstance(num_envs, int) or isinstance(num_envs, bool) or num_envs < 1:
            raise ConfigError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        if cfg.decimation < 1:
            raise ConfigError(f"sim.decimation must be >= 1, got {cfg.decimation}")
        if cfg.cone not in ("pyramidal", "elliptic"):
            raise ConfigError(f"sim.cone: unknown cone '{cfg.cone}'; valid: pyramidal, elliptic")
        if cfg.integrator is not None and cfg.integrator not in INTEGRATORS:
            raise ConfigError(f"sim.integrator: unknown integrator '{cfg.integrator}'; valid: {', '.join(INTEGRATORS)}")
        self.cfg = cfg
        self.num_envs = num_envs
        self.device = resolve_device(device)
        self.mj_model = mjm
        mjm.opt.timestep = cfg.dt
        mjm.opt.iterations = cfg.iterations
        mjm.opt.ls_iterations = cfg.ls_iterations
        if cfg.impratio <= 0:
            raise ConfigError(f"sim.impratio must be > 0, got {cfg.impratio}")
        mjm.opt.impratio = cfg.impratio
        if cfg.integrator is not None:  # else the scene's, from the robot config
            mjm.opt.integrator = INTEGRATORS[cfg.integrator]
        mjm.opt.cone = mujoco.mjtCone.mjCONE_PYRAMIDAL if cfg.cone == "pyramidal" else mujoco.mjtCone.mjCONE_ELLIPTIC
        auto_ncon, auto_njmax = _default_sizes(mjm)
        self.nconmax = cfg.nconmax or auto_ncon
        self.njmax = cfg.njmax or auto_njmax

        self.wp_device = wp.get_device(self.device)
        with wp.ScopedDevice(self.wp_device):
            try:
                self.model = mjw.put_model(mjm, batch_sizes={f: num_envs for f in cfg.batched_fields})
            except ValueError as err:
                raise ConfigError(f"sim.batched_fields: {err}") from None
            self.data = mjw.make_data(mjm, nworld=num_envs, nconmax=self.nconmax, njmax=self.njmax)
        # Overflows are reported through `overflow` (sticky per world until reset), not printed
        # by every world every step.
        self.model.opt.warn_overflow = 0
        self._stream = None
        if self.wp_device.is_cuda:
            # One stream for warp and torch, so their launches stay ordered without syncs. It
            # must be warp's own stream: graphs cannot be captured on torch's legacy default one.
            self._stream = self.wp_device.stream
            torch.cuda.set_stream(wp.stream_to_torch(self._stream))

        d = self.data
        t = wp.to_torch
        self.qpos, self.qvel, self.qacc, self.ctrl = t(d.qpos), t(d.qvel), t(d.qacc), t(d.ctrl)
        self.xpos, self.xquat, self.cvel = t(d.xpos), t(d.xquat), t(d.cvel)
        self.xipos, self.xanchor, self.xaxis = t(d.xipos), t(d.xanchor), t(d.xaxis)
        # Generalised forces written by torch before a step (e.g. a controller's feedforward
        # torques); the captured step graph reads them where they lie.
        self.qfrc_applied = t(d.qfrc_applied)
        self.site_xpos, self.geom_xpos = t(d.site_xpos), t(d.geom_xpos)
        self.sensordata, self.actuator_force = t(d.sensordata), t(d.actuator_force)
        self.overflow = t(d.overflow)
        self.model_fields: dict[str, torch.Tensor] = {f: t(getattr(self.model, f)) for f in cfg.batched_fields}
        self.default_model_fields = {k: v.clone() for k, v in self.model_fields.items()}

        # Inputs of the captured graphs: persistent buffers written by torch before replay.
        self.ctrl_target = torch.zeros_like(self.ctrl)
        self.reset_mask = torch.zeros(num_envs, dtype=torch.bool, device=self.device)
        self._ctrl_target_wp = wp.from_torch(self.ctrl_target)
        self._reset_mask_wp = wp.from_torch(self.reset_mask, dtype=wp.bool)

        self._graphs: dict[str, object] = {}
        if cfg.use_graph:
            self._graphs["step"] = self._capture(self._step_launches)
            self._graphs["reset"] = self._capture(self._reset_launches)
            self._graphs["forward"] = self._capture(self._forward_launches)
        # Bring every world to a consistent state (positions from qpos0, kinematics filled).
        self.reset_mask.fill_(True)
        self.reset()
        self.forward()
        self.reset_mask.fill_(False)

    # ---------------------------------------------------------------------------------
    # Launch sequences (captured once)
    # ---------------------------------------------------------------------------------

    def _step_launches(self) -> None:
        wp.copy(self.data.ctrl, self._ctrl_target_wp)
        for _ in range(self.cfg.decimation):
            mjw.step(self.model, self.data)

    def _reset_launches(self) -> None:
        mjw.reset_data(self.model, self.data, reset=self._reset_mask_wp)

    def _forward_launches(self) -> None:
        # Positions-only update: after integration and after resets xpos, site_xpos and
        # geom_xpos must describe the current qpos for rewards and observations.
        mjw.kinematics(self.model, self.data)

    def _capture(self, launches):
        gc_was_enabled = gc.isenabled()
        gc.disable()  # a collection during capture may free arrays the graph still refers to
        try:
            with wp.ScopedDevice(self.wp_device):
                launches()  # warm-up: compiles every kernel before recording
                with wp.ScopedCapture(device=self.wp_device, stream=self._stream) as capture:
                    launches()
        finally:
            if gc_was_enabled:
                gc.enable()
        return capture.graph

    def _run(self, name: str, launches) -> None:
        graph = self._graphs.get(name)
        with wp.ScopedDevice(self.wp_device):
            if graph is not None:
                wp.capture_launch(graph, stream=self._stream)
            elif self._stream is not None:
                with wp.ScopedStream(self._stream):
                    launches()
            else:
                launches()

    # ---------------------------------------------------------------------------------
    # Public API
    # ---------------------------------------------------------------------------------

    @property
    def dt(self) -> float:
        """Physics time step (s)."""
        return self.cfg.dt

    @property
    def step_dt(self) -> float:
        """Environment step (s): ``dt * decimation``."""
        return self.cfg.dt * self.cfg.decimation

    def step(self) -> None:
        """Copy ``ctrl_target`` into ``ctrl`` and advance ``decimation`` physics steps."""
        self._run("step", self._step_launches)

    def reset(self) -> None:
        """Reset the worlds flagged in ``reset_mask`` to the model defaults (others untouched)."""
        self._run("reset", self._reset_launches)

    def forward(self) -> None:
        """Recompute positions (bodies, sites, geoms) from ``qpos`` in every world."""
        self._run("forward", self._forward_launches)

    def recompute_constants(self) -> None:
        """Refresh mass-derived constants after body mass or inertia changed (eager, not for the step path)."""
        with wp.ScopedDevice(self.wp_device):
            mjw.set_const(self.model, self.data)

    #: Overflow bits that mean lost contacts or constraints (solver iteration limits are not).
    BUFFER_OVERFLOWS = int(mjw.OverflowType.ALL) & ~int(mjw.OverflowType.ITERATIONS | mjw.OverflowType.LS_ITERATIONS)

    def overflowed_worlds(self) -> torch.Tensor:
        """Worlds whose contact or constraint buffers overflowed since their last reset, (num_envs,) bool."""
        return (self.overflow & self.BUFFER_OVERFLOWS) != 0

    def overflow_report(self) -> str | None:
        """A message naming the overflowing buffer and the config key to raise, or None (host sync)."""
        flags = int(np.bitwise_or.reduce(self.overflow.cpu().numpy()))
        if not flags:
            return None
        worlds = int((self.overflow != 0).sum())
        parts = []
        if flags & int(mjw.OverflowType.NEFC):
            parts.append(f"constraint rows (njmax={self.njmax}; raise sim.njmax)")
        if flags & int(mjw.OverflowType.BROADPHASE | mjw.OverflowType.NARROWPHASE):
            parts.append(f"contacts (nconmax={self.nconmax}; raise sim.nconmax)")
        other = flags & ~int(mjw.OverflowType.NEFC | mjw.OverflowType.BROADPHASE | mjw.OverflowType.NARROWPHASE
                             | mjw.OverflowType.ITERATIONS | mjw.OverflowType.LS_ITERATIONS)
        if other:
            parts.append(f"other buffers (flags {mjw.OverflowType(other)!r})")
        if not parts:
            return None
        return f"physics overflow in {worlds}/{self.num_envs} worlds: " + ", ".join(parts)
