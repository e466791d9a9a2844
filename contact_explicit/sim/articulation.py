"""Named, batched views of the robot inside a :class:`Simulation` (base, joints, end-effectors)."""

from __future__ import annotations

import re

import mujoco
import torch

from contact_explicit.robots.robot_cfg import RobotCfg
from contact_explicit.sim.scene import EE_SENSOR, Scene
from contact_explicit.sim.simulation import Simulation
from contact_explicit.utils.batched import masked_assign_, masked_write_
from contact_explicit.utils.config import ConfigError
from contact_explicit.utils.math import quat_apply_inverse


def _index(sel: list[int], device: str) -> slice | torch.Tensor:
    """A slice when the addresses are contiguous (a view, no gather), else a device index tensor
    (indexing with a Python list would copy the list to the device at every call)."""
    if sel and sel == list(range(sel[0], sel[0] + len(sel))):
        return slice(sel[0], sel[0] + len(sel))
    return torch.tensor(sel, dtype=torch.long, device=device)


class Articulation:
    """The floating-base robot: state views in named terms, shapes ``(num_envs, ...)``.

    Frames: ``_w`` world, ``_b`` base (body) frame. Joint order is MJCF order of the robot's
    hinge/slide joints; end-effector order is the robot config's.
    """

    def __init__(self, scene: Scene, sim: Simulation):
        self.cfg: RobotCfg = scene.robot
        self.sim = sim
        mjm = sim.mj_model
        device = sim.device
        self.base_body_id = mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_BODY, self.cfg.base_body)
        if self.base_body_id < 0:
            raise ConfigError(f"robot '{self.cfg.name}': base_body '{self.cfg.base_body}' is not a body of the MJCF")
        free = [j for j in range(mjm.njnt) if mjm.jnt_type[j] == int(mujoco.mjtJoint.mjJNT_FREE)
                and mjm.jnt_bodyid[j] == self.base_body_id]
        self.fixed_base = not free
        if self.fixed_base and not self.cfg.fixed_base:
            raise ConfigError(f"robot '{self.cfg.name}': base body '{self.cfg.base_body}' has no free joint "
                              "(set fixed_base: true for a welded base)")
        self.root_qpos_adr = int(mjm.jnt_qposadr[free[0]]) if free else -1
        self.root_dof_adr = int(mjm.jnt_dofadr[free[0]]) if free else -1
        self._zero_vel = torch.zeros(sim.num_envs, 3, device=device)

        joints = [j for j in range(mjm.njnt) if int(mjm.jnt_type[j]) in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))]
        self.joint_names: list[str] = [mjm.joint(j).name for j in joints]
        self.mj_joint_ids: list[int] = joints
        """MuJoCo joint id of each joint, in joint order (for plain-MuJoCo lookups)."""
        self.num_joints = len(joints)
        self._qpos_idx = _index([int(mjm.jnt_qposadr[j]) for j in joints], device)
        self._dof_idx = _index([int(mjm.jnt_dofadr[j]) for j in joints], device)

        # Actuators driving robot joints, in joint order.
        act_of_joint = {int(mjm.actuator_trnid[a, 0]): a for a in range(mjm.nu)
                        if int(mjm.actuator_trntype[a]) == int(mujoco.mjtTrn.mjTRN_JOINT)}
        self.actuated_joints = [i for i, j in enumerate(joints) if j in act_of_joint]
        self.actuator_ids = [act_of_joint[joints[i]] for i in self.actuated_joints]
        self._act_idx = _index(self.actuator_ids, device)
        self._act_dof_idx = _index([int(mjm.jnt_dofadr[joints[i]]) for i in self.actuated_joints], device)

        default = torch.zeros(self.num_joints)
        for i, name in enumerate(self.joint_names):
            for pattern, value in self.cfg.default_joint_pos.items():
                if re.fullmatch(pattern, name):
                    default[i] = value
                    break
        self.default_joint_pos = default.to(device)
        """Default joint angles, (num_joints,)."""
        self.joint_limits = torch.tensor(mjm.jnt_range[joints], dtype=torch.float32, device=device)
        """Joint position limits, (num_joints, 2)."""
        self.default_root_pos = torch.tensor(self.cfg.init_pos, dtype=torch.float32, device=device)
        self.default_root_quat = torch.tensor(self.cfg.init_quat, dtype=torch.float32, device=device)
        self.effort_limits = torch.tensor(
            [mjm.actuator_forcerange[a, 1] if mjm.actuator_forcelimited[a] else float("inf") for a in self.actuator_ids],
            dtype=torch.float32, device=device)
        """Torque limit per actuated joint, (num_actuated,)."""

        self.ee_names = [ee.name for ee in self.cfg.end_effectors]
        self.num_ee = len(self.ee_names)
        self.ee_site_ids = [mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_SITE, ee.site) for ee in self.cfg.end_effectors]
        for ee, sid in zip(self.cfg.end_effectors, self.ee_site_ids):
            if sid < 0:
                raise ConfigError(f"robot '{self.cfg.name}': end-effector '{ee.name}' names site '{ee.site}', which the MJCF lacks")
        self._ee_sites = _index(self.ee_site_ids, device)
        self.ee_geom_ids = [mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_GEOM, ee.geom) for ee in self.cfg.end_effectors]
        self.ee_geom_index = _index(self.ee_geom_ids, device)
        """End-effector geom ids as an index for batched model fields."""
        ee_sensor = scene.sensors[EE_SENSOR]
        self._ee_found = _index(ee_sensor.found_adr, device)
        self._ee_force = torch.tensor(ee_sensor.force_adr, device=device)[:, None] + torch.arange(3, device=device)
        self.gravity_dir_w = torch.tensor([0.0, 0.0, -1.0], device=device).expand(sim.num_envs, 3)
        self.default_ee_pos_b = self._default_ee_pos_b(mjm, [int(mjm.jnt_qposadr[j]) for j in joints])
        """End-effector site positions in the base frame at the default joint pose, (num_ee, 3)."""

    def _default_ee_pos_b(self, mjm: mujoco.MjModel, qpos_adr: list[int]) -> torch.Tensor:
        # Plain MuJoCo forward kinematics once, at build time, on the CPU.
        data = mujoco.MjData(mjm)
        data.qpos[qpos_adr] = self.default_joint_pos.cpu().numpy()
        mujoco.mj_kinematics(mjm, data)
        base_pos = torch.tensor(data.xpos[self.base_body_id], dtype=torch.float32)
        base_quat = torch.tensor(data.xquat[self.base_body_id], dtype=torch.float32)
        sites = torch.tensor(data.site_xpos[self.ee_site_ids], dtype=torch.float32)
        local = quat_apply_inverse(base_quat.expand(self.num_ee, 4), sites - base_pos)
        return local.to(self.sim.device)

    def joint_index(self, pattern: str) -> slice | torch.Tensor:
        """Index (slice or device tensor, cached) of the joints matching ``pattern``, for the step path."""
        cache = self.__dict__.setdefault("_joint_index_cache", {})
        if pattern not in cache:
            cache[pattern] = _index(self.find_joints(pattern), self.sim.device)
        return cache[pattern]

    def find_joints(self, pattern: str) -> list[int]:
        """Indices of the joints whose names fully match ``pattern``; an empty match is an error."""
        ids = [i for i, n in enumerate(self.joint_names) if re.fullmatch(pattern, n)]
        if not ids:
            raise ConfigError(f"joint pattern '{pattern}' matches no joint of robot '{self.cfg.name}'; "
                              f"joints: {', '.join(self.joint_names)}")
        return ids

    # Base ---------------------------------------------------------------------------------

    @property
    def root_pos_w(self) -> torch.Tensor:
        """Base position, (num_envs, 3)."""
        if self.fixed_base:
            return self.sim.xpos[:, self.base_body_id]
        return self.sim.qpos[:, self.root_qpos_adr:self.root_qpos_adr + 3]

    @property
    def root_quat_w(self) -> torch.Tensor:
        """Base orientation (w, x, y, z), (num_envs, 4)."""
        if self.fixed_base:
            return self.sim.xquat[:, self.base_body_id]
        return self.sim.qpos[:, self.root_qpos_adr + 3:self.root_qpos_adr + 7]

    @property
    def root_lin_vel_w(self) -> torch.Tensor:
        """Base linear velocity in the world frame, (num_envs, 3) (MuJoCo free-joint convention)."""
        if self.fixed_base:
            return self._zero_vel
        return self.sim.qvel[:, self.root_dof_adr:self.root_dof_adr + 3]

    @property
    def root_ang_vel_b(self) -> torch.Tensor:
        """Base angular velocity in the base frame, (num_envs, 3) (MuJoCo free-joint convention)."""
        if self.fixed_base:
            return self._zero_vel
        return self.sim.qvel[:, self.root_dof_adr + 3:self.root_dof_adr + 6]

    @property
    def root_lin_vel_b(self) -> torch.Tensor:
        """Base linear velocity in the base frame, (num_envs, 3)."""
        return quat_apply_inverse(self.root_quat_w, self.root_lin_vel_w)

    @property
    def projected_gravity_b(self) -> torch.Tensor:
        """Unit gravity direction in the base frame, (num_envs, 3)."""
        return quat_apply_inverse(self.root_quat_w, self.gravity_dir_w)

    # Joints -------------------------------------------------------------------------------

    @property
    def joint_pos(self) -> torch.Tensor:
        """Joint positions, (num_envs, num_joints)."""
        return self.sim.qpos[:, self._qpos_idx]

    @property
    def joint_vel(self) -> torch.Tensor:
        """Joint velocities, (num_envs, num_joints)."""
        return self.sim.qvel[:, self._dof_idx]

    @property
    def joint_acc(self) -> torch.Tensor:
        """Joint accelerations of the last physics step, (num_envs, num_joints)."""
        return self.sim.qacc[:, self._dof_idx]

    @property
    def joint_torque(self) -> torch.Tensor:
        """Motor torques of the last physics step, (num_envs, num_actuated): the actuators' plus the
        feedforward an action term writes to ``qfrc_applied`` (gravity compensation; zero without)."""
        return self.sim.actuator_force[:, self._act_idx] + self.sim.qfrc_applied[:, self._act_dof_idx]

    def write_joint_state(self, mask: torch.Tensor, pos: torch.Tensor, vel: torch.Tensor) -> None:
        """Set joint positions and velocities (num_envs, num_joints) where ``mask`` (num_envs,) is set."""
        m = mask[:, None]
        masked_write_(self.sim.qpos, self._qpos_idx, m, pos)
        masked_write_(self.sim.qvel, self._dof_idx, m, vel)

    def write_root_state(self, mask: torch.Tensor, pos: torch.Tensor, quat: torch.Tensor,
                         lin_vel_w: torch.Tensor, ang_vel_b: torch.Tensor) -> None:
        """Set base pose and velocity where ``mask`` is set; shapes (num_envs, 3 / 4 / 3 / 3).

        A welded base (``fixed_base``) stays where the scene put it.
        """
        if self.fixed_base:
            return
        m = mask[:, None]
        q, v = self.root_qpos_adr, self.root_dof_adr
        masked_assign_(self.sim.qpos[:, q:q + 3], m, pos)
        masked_assign_(self.sim.qpos[:, q + 3:q + 7], m, quat)
        masked_assign_(self.sim.qvel[:, v:v + 3], m, lin_vel_w)
        masked_assign_(self.sim.qvel[:, v + 3:v + 6], m, ang_vel_b)

    # End-effectors ------------------------------------------------------------------------

    @property
    def ee_pos_w(self) -> torch.Tensor:
        """End-effector site positions, (num_envs, num_ee, 3)."""
        return self.sim.site_xpos[:, self._ee_sites]

    @property
    def ee_contact(self) -> torch.Tensor:
        """Whether each end-effector touches anything but the robot (only the object named by
        ``scene.ee_contact_with`` when set), (num_envs, num_ee) bool."""
        return self.sim.sensordata[:, self._ee_found] > 0

    @property
    def ee_contact_force(self) -> torch.Tensor:
        """Net force each end-effector exerts through the contacts ``ee_contact`` counts, in the world
        frame (MuJoCo's netforce reduction sums the contacts in the global frame: a standing foot
        pushes down, -z), (num_envs, num_ee, 3)."""
        return self.sim.sensordata[:, self._ee_force]
