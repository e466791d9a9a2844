"""Gravity torques and the arm action's gravity compensation, against plain MuJoCo."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import torch

from contact_explicit.rl.runner import make_env
from contact_explicit.sim.gravity import GravityTorque, PayloadTorque
from contact_explicit.sim.kinematics import gravity_held_targets
from contact_explicit.utils.config import ConfigError
from tests.conftest import small_task

ARM = ".*_(shoulder|elbow|wrist).*_joint"
# The box moved to the far side of the table, out of the hands' reach: they only carry their arms.
NO_BOX = ("env.scene.objects.object.pos=[0.55,0.0,0.895]", "env.events.object_friction=null")


def _env(*overrides):
    torch.manual_seed(0)
    return make_env(small_task("Humanoid-Bimanual", 3, (*NO_BOX, *overrides)), device="cpu", verbose=False)


def test_gravity_torques_equal_mujocos_bias_at_rest_per_world_masses():
    env = _env()
    sim, mjm = env.sim, env.sim.mj_model
    names = [n for n in env.robot.joint_names if "waist" in n or "knee" in n or "shoulder" in n or "wrist" in n
             or "elbow" in n]
    ids = [mjm.joint(n).id for n in names]
    gravity = GravityTorque(sim, ids)
    gen = torch.Generator().manual_seed(1)
    sim.model_fields["body_mass"].mul_(0.5 + torch.rand(sim.model_fields["body_mass"].shape, generator=gen))
    qpos = sim.qpos.clone()
    for n in names:
        qpos[:, mjm.jnt_qposadr[mjm.joint(n).id]] += 0.6 * torch.randn(3, generator=gen)
    sim.qpos.copy_(qpos)
    sim.qvel.zero_()
    sim.forward()
    tau = gravity().numpy()
    for w in range(3):
        mjm.body_mass[:] = sim.model_fields["body_mass"][w].numpy()
        data = mujoco.MjData(mjm)
        data.qpos[:] = qpos[w].numpy()
        mujoco.mj_forward(mjm, data)   # qvel 0: qfrc_bias is gravity alone
        expected = data.qfrc_bias[mjm.jnt_dofadr[ids]]
        assert np.abs(expected).max() > 1.0
        np.testing.assert_allclose(tau[w], expected, atol=1e-4, rtol=1e-4)


def test_gravity_torques_need_hinge_or_slide_joints():
    env = _env()
    with pytest.raises(ConfigError, match="hinge or slide.*root"):
        GravityTorque(env.sim, [env.sim.mj_model.joint("root").id])


def _arm_sag(env, steps: int = 50) -> float:
    """Largest gap (rad) between an arm joint and its target after ``steps`` of zero actions."""
    env.reset()
    zero = torch.zeros(env.num_envs, env.num_actions)
    for _ in range(steps):
        env.step(zero)
    assert not env.robot.ee_contact.any()
    arm = env.robot.find_joints(ARM)
    return float((env.robot.joint_pos[:, arm] - env.action_manager.terms["arms"].target).abs().max())


def test_gravity_compensation_holds_the_soft_arms_at_their_targets():
    # The bimanual arm gains (kp 14) let the arms sag by a tenth of a radian under their own
    # weight (cfg/robots/g1_arms.yaml); fed forward, gravity no longer moves them.
    assert _arm_sag(_env()) > 0.08
    assert _arm_sag(_env("env.actions.arms.params.gravity_compensation=true")) < 0.01


def test_held_targets_leave_out_the_links_weight_when_it_is_fed_forward():
    env = _env()
    mjm = env.sim.mj_model
    data = mujoco.MjData(mjm)
    data.qpos[:] = env.sim.qpos[0].numpy()
    term = env.action_manager.terms["arms"]
    joints = [mjm.joint(env.robot.joint_names[j]).id for j in term.joint_ids]
    q = data.qpos[mjm.jnt_qposadr[joints]].copy()
    np.testing.assert_allclose(gravity_held_targets(mjm, data, joints, term.actuator_ids, links=False), q)
    sagging = gravity_held_targets(mjm, data, joints, term.actuator_ids)
    assert np.abs(sagging - q).max() > 0.05


def test_motor_torques_include_the_feedforward():
    # With the feedforward carrying the arms, the PD's share is near zero at rest: robot.joint_torque
    # (the torque penalty's input) must still show the motors holding the arms' weight.
    env = _env("env.actions.arms.params.gravity_compensation=true")
    _arm_sag(env, steps=100)
    term = env.action_manager.terms["arms"]
    mjm = env.sim.mj_model
    gravity = GravityTorque(env.sim, [mjm.joint(env.robot.joint_names[j]).id for j in term.joint_ids])()
    motor = env.robot.joint_torque[:, [env.robot.actuated_joints.index(j) for j in term.joint_ids]]
    assert gravity.abs().max() > 2.0
    torch.testing.assert_close(motor, gravity, atol=0.05, rtol=0.05)


def test_payload_torques_are_the_jacobian_transpose_of_the_shared_weight():
    # Per world a different arm pose, object mass and set of holding hands: both, the left only,
    # none. Ground truth: plain MuJoCo's site Jacobians times each holding hand's share of m g.
    env = _env()
    sim, mjm = env.sim, env.sim.mj_model
    term = env.action_manager.terms["arms"]
    ids = [env.robot.mj_joint_ids[j] for j in term.joint_ids]
    body = int(mjm.geom_bodyid[env.objects["object"].geom_id])
    payload = PayloadTorque(sim, ids, env.robot.ee_site_ids, body)
    gen = torch.Generator().manual_seed(2)
    sim.model_fields["body_mass"][:, body] = torch.tensor([0.6, 1.5, 0.9])
    qpos = sim.qpos.clone()
    for j in ids:
        qpos[:, mjm.jnt_qposadr[j]] += 0.5 * torch.randn(3, generator=gen)
    sim.qpos.copy_(qpos)
    sim.forward()
    holding = torch.tensor([[True, True], [True, False], [False, False]])
    tau = payload(holding).numpy()
    dofs = mjm.jnt_dofadr[ids]
    for w in range(3):
        data = mujoco.MjData(mjm)
        data.qpos[:] = qpos[w].numpy()
        mujoco.mj_kinematics(mjm, data)
        mujoco.mj_comPos(mjm, data)
        expected = np.zeros(len(ids))
        n = int(holding[w].sum())
        for e, site in enumerate(env.robot.ee_site_ids):
            if holding[w, e]:
                jacp = np.zeros((3, mjm.nv))
                mujoco.mj_jacSite(mjm, data, jacp, None, site)
                weight = float(sim.model_fields["body_mass"][w, body]) * -mjm.opt.gravity / n
                expected += jacp[:, dofs].T @ weight
        if n:
            assert np.abs(expected).max() > 0.3
        np.testing.assert_allclose(tau[w], expected, atol=1e-4, rtol=1e-4)


def test_payload_needs_gravity_compensation_a_known_object_and_its_contacts():
    with pytest.raises(ConfigError, match=r"arms\.params\.payload needs gravity_compensation: true"):
        _env("env.actions.arms.params.payload=object")
    with pytest.raises(ConfigError, match=r"payload: unknown object 'box'; the scene has: object"):
        _env("env.actions.arms.params.gravity_compensation=true", "env.actions.arms.params.payload=box")
    with pytest.raises(ConfigError, match=r"needs scene\.ee_contact_with: object .*got None"):
        _env("env.actions.arms.params.gravity_compensation=true", "env.actions.arms.params.payload=object",
             "env.scene.ee_contact_with=null")


def test_payload_compensation_keeps_a_held_box_higher():
    # The box squeezed between the hands 5 cm up, the targets held where the reset put them: the
    # box's weight pulls the soft arms down unless it is fed forward.
    def box_height(*overrides) -> float:
        torch.manual_seed(0)
        env = make_env(small_task("Humanoid-Bimanual", 2, ("cfg/recipes/g1_damped_arms.yaml",
                                                           "env.commands.object_pose.params.tasks=[repose]",
                                                           "env.events.hands_on_object.params.fraction=1.0",
                                                           *overrides)), device="cpu", verbose=False)
        env.reset()
        held = env.action_manager.action.clone()     # the raw actions that keep the reset's targets
        for _ in range(40):
            env.step(held)
        obj = env.objects["object"]
        assert not obj.supported.any() and env.robot.ee_contact.all()
        return float(obj.pos_w[:, 2].mean())

    plain, carried = box_height(), box_height("cfg/recipes/payload_compensation.yaml")
    assert carried > plain + 0.01, (plain, carried)
